//! The result cache of `cargo xtask reproduce`: one file per experiment and mode,
//! `<out>/.cache/<mode>/<experiment id>.json`, holding the experiment's whole
//! [`ChapterPart`] and the key it was computed under.
//!
//! A key is the experiment id, the mode (`quick` or `full`), the build (a hash of the bytes of
//! the running executable: every build, whatever changed, makes every entry stale) and the
//! inputs (for chapter 1, a hash of the gait-data directory's file names and contents; `none`
//! when no data were supplied). An entry is used only when its key equals the run's.
//!
//! Entries are exact: the numbers of a part are stored by their bit patterns (JSON text is not
//! read back bit for bit by every parser), NaN and ±∞ of claims and tables (which JSON cannot
//! hold) included, and an entry is written only if it reads back equal to the part it stores,
//! compared by the `Debug` text, which tells every `f64` apart. A part that does not survive
//! the trip is never cached: its experiment is recomputed by every run.

use std::hash::Hasher;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::{Map, Number, Value};

use super::ChapterPart;

/// The directory of the cache inside the output directory.
pub const DIR: &str = ".cache";

/// What an entry was computed from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Key {
    /// Experiment id.
    pub experiment: String,
    /// `quick` or `full`.
    pub mode: String,
    /// Hash of the executable that computed it.
    pub build: String,
    /// Hash of the experiment's input files (`none` when it reads none).
    pub inputs: String,
}

/// The mode's name in keys and cache paths.
pub fn mode(quick: bool) -> &'static str {
    if quick { "quick" } else { "full" }
}

/// Relative path of an entry inside the output directory.
pub fn entry_path(mode: &str, id: &str) -> PathBuf {
    Path::new(DIR).join(mode).join(format!("{id}.json"))
}

/// A 128-bit hash (two SipHash-1-3 streams with different prefixes; stable within a build of
/// the standard library, and the build is part of every key) of byte chunks, as hex.
#[derive(Default)]
struct Hash128(std::hash::DefaultHasher, std::hash::DefaultHasher);

impl Hash128 {
    fn new() -> Self {
        let mut h = Self::default();
        h.0.write_u8(1);
        h.1.write_u8(2);
        h
    }
    fn chunk(&mut self, bytes: &[u8]) {
        // length-prefixed, so that chunk boundaries are part of the hash
        self.0.write_u64(bytes.len() as u64);
        self.0.write(bytes);
        self.1.write_u64(bytes.len() as u64);
        self.1.write(bytes);
    }
    fn hex(&self) -> String {
        format!("{:016x}{:016x}", self.0.finish(), self.1.finish())
    }
}

/// The build id: a hash of the running executable's bytes (`None` if it cannot be read;
/// nothing is then cached).
pub fn build_id() -> Option<String> {
    let exe = std::env::current_exe().ok()?;
    let bytes = std::fs::read(exe).ok()?;
    let mut h = Hash128::new();
    h.chunk(&bytes);
    Some(h.hex())
}

/// A hash of every file below `dir` (relative paths and contents, in sorted order), or `None`
/// if a file cannot be read.
pub fn dir_hash(dir: &Path) -> Option<String> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).ok()? {
            let p = e.ok()?.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                files.push(p);
            }
        }
    }
    files.sort();
    let mut h = Hash128::new();
    for f in files {
        let rel = f.strip_prefix(dir).ok()?;
        h.chunk(rel.to_string_lossy().as_bytes());
        h.chunk(&std::fs::read(&f).ok()?);
    }
    Some(h.hex())
}

/// The tag of an encoded floating-point number.
const F64_TAG: &str = "f64-bits";

/// Replace every floating-point number by `{"f64-bits": "<16 hex digits>"}`.
fn encode_floats(v: Value) -> Value {
    match v {
        Value::Number(n) if n.is_f64() => {
            let bits = n.as_f64().map(f64::to_bits).unwrap_or_default();
            let mut m = Map::new();
            m.insert(F64_TAG.into(), Value::String(format!("{bits:016x}")));
            Value::Object(m)
        }
        Value::Array(a) => Value::Array(a.into_iter().map(encode_floats).collect()),
        Value::Object(o) => {
            Value::Object(o.into_iter().map(|(k, x)| (k, encode_floats(x))).collect())
        }
        other => other,
    }
}

/// The inverse of [`encode_floats`].
fn decode_floats(v: Value) -> Option<Value> {
    match v {
        Value::Object(o) if o.len() == 1 && o.contains_key(F64_TAG) => {
            let hex = o.get(F64_TAG)?.as_str()?;
            let x = f64::from_bits(u64::from_str_radix(hex, 16).ok()?);
            Number::from_f64(x).map(Value::Number)
        }
        Value::Array(a) => a
            .into_iter()
            .map(decode_floats)
            .collect::<Option<Vec<_>>>()
            .map(Value::Array),
        Value::Object(o) => o
            .into_iter()
            .map(|(k, x)| decode_floats(x).map(|x| (k, x)))
            .collect::<Option<Map<_, _>>>()
            .map(Value::Object),
        other => Some(other),
    }
}

#[derive(Serialize, Deserialize)]
struct Entry {
    key: Key,
    part: Value,
    /// The non-finite numbers of claims and tables: (index in [`visit_floats`] order, bits);
    /// `part` holds 0 in their places.
    #[serde(default)]
    non_finite: Vec<(usize, String)>,
}

/// Every `f64` of the claims and tables of `part`, in a fixed order.
fn visit_floats(part: &mut ChapterPart, f: &mut impl FnMut(&mut f64)) {
    use super::Tolerance;
    for c in &mut part.claims {
        for x in [&mut c.paper, &mut c.reference, &mut c.ours]
            .into_iter()
            .flatten()
        {
            f(x);
        }
        if let Some(Tolerance::Abs(x) | Tolerance::Rel(x) | Tolerance::Bound(x)) = &mut c.tolerance
        {
            f(x);
        }
        if let Some(cr) = &mut c.criterion {
            f(&mut cr.measure);
            f(&mut cr.threshold);
        }
    }
    for t in &mut part.tables {
        for x in t.rows.iter_mut().flatten() {
            f(x);
        }
    }
}

/// The text of an entry, or `None` when `part` would not read back exactly.
pub fn encode(key: &Key, part: &ChapterPart) -> Option<String> {
    let mut finite = part.clone();
    let mut non_finite = Vec::new();
    let mut i = 0;
    visit_floats(&mut finite, &mut |x| {
        if !x.is_finite() {
            non_finite.push((i, format!("{:016x}", x.to_bits())));
            *x = 0.0;
        }
        i += 1;
    });
    let value = serde_json::to_value(&finite).ok()?;
    let entry = Entry {
        key: key.clone(),
        part: encode_floats(value),
        non_finite,
    };
    let mut text = serde_json::to_string(&entry).ok()?;
    text.push('\n');
    let (_, back) = decode(&text)?;
    (format!("{back:?}") == format!("{part:?}")).then_some(text)
}

/// Key and part of an entry's text (`None` if it is not a valid entry).
pub fn decode(text: &str) -> Option<(Key, ChapterPart)> {
    let entry: Entry = serde_json::from_str(text).ok()?;
    let mut part: ChapterPart = serde_json::from_value(decode_floats(entry.part)?).ok()?;
    let mut values = Vec::with_capacity(entry.non_finite.len());
    for (at, hex) in &entry.non_finite {
        values.push((*at, f64::from_bits(u64::from_str_radix(hex, 16).ok()?)));
    }
    let (mut i, mut next) = (0, values.iter().peekable());
    visit_floats(&mut part, &mut |x| {
        if let Some((_, v)) = next.next_if(|(at, _)| *at == i) {
            *x = *v;
        }
        i += 1;
    });
    // every recorded number must have found its place
    next.peek().is_none().then_some((entry.key, part))
}

/// The entry of experiment `id` in `mode` stored in output directory `out`, if any.
pub fn load(out: &Path, mode: &str, id: &str) -> Option<(Key, ChapterPart)> {
    let text = std::fs::read_to_string(out.join(entry_path(mode, id))).ok()?;
    decode(&text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::{Claim, DataTable, Tolerance};

    fn key() -> Key {
        Key {
            experiment: "ch9.x".into(),
            mode: "quick".into(),
            build: "b".into(),
            inputs: "none".into(),
        }
    }

    #[test]
    fn entries_read_back_bit_for_bit() {
        let mut part = ChapterPart::new();
        // values whose shortest decimal form is hard to parse back exactly
        let hard = [
            0.1 + 0.2,
            2.225_073_858_507_201e-308,
            5e-324,
            f64::MAX,
            -0.0,
            1.0 / 3.0,
            9_007_199_254_740_993.0,
        ];
        for (i, x) in hard.iter().enumerate() {
            part.claims.push(Claim::reproduce(
                format!("ch9.x.{i}"),
                9,
                "(9.1)",
                "a value",
                "0.3",
                *x,
                "",
                Tolerance::Abs(0.05),
            ));
        }
        part.tables
            .push(DataTable::new("t", &["a"], vec![hard.to_vec()]));
        let text = encode(&key(), &part).expect("finite parts are cached");
        let (k, back) = decode(&text).unwrap();
        assert_eq!(k, key());
        for (a, b) in part.tables[0].rows[0].iter().zip(&back.tables[0].rows[0]) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert_eq!(format!("{back:?}"), format!("{part:?}"));
    }

    #[test]
    fn non_finite_numbers_read_back_bit_for_bit() {
        let mut part = ChapterPart::new();
        let odd = [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1.5];
        part.tables
            .push(DataTable::new("t", &["a"], vec![odd.to_vec()]));
        part.claims.push(Claim::check(
            "ch9.c",
            9,
            "a fraction over an empty sweep",
            crate::harness::Criterion::fraction("none", 0, 0, 1.0),
        ));
        let text = encode(&key(), &part).expect("non-finite numbers are cached");
        let (_, back) = decode(&text).unwrap();
        for (a, b) in odd.iter().zip(&back.tables[0].rows[0]) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        let measure = |p: &ChapterPart| p.claims[0].criterion.as_ref().unwrap().measure;
        assert_eq!(measure(&back).to_bits(), measure(&part).to_bits());
        assert_eq!(format!("{back:?}"), format!("{part:?}"));
    }

    #[test]
    fn a_damaged_entry_is_not_read() {
        let mut part = ChapterPart::new();
        part.tables
            .push(DataTable::new("t", &["a"], vec![vec![f64::NAN]]));
        let text = encode(&key(), &part).unwrap();
        assert!(decode(&text.replace("\"non_finite\":[[0,", "\"non_finite\":[[7,")).is_none());
        assert!(decode(&text[..text.len() / 2]).is_none());
    }

    #[test]
    fn hashes_see_names_and_contents() {
        let dir = std::env::temp_dir().join(format!("via-cache-hash-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/a.csv"), "1,2\n").unwrap();
        let h1 = dir_hash(&dir).unwrap();
        assert_eq!(dir_hash(&dir).unwrap(), h1);
        std::fs::write(dir.join("sub/a.csv"), "1,3\n").unwrap();
        let h2 = dir_hash(&dir).unwrap();
        assert_ne!(h1, h2);
        std::fs::rename(dir.join("sub/a.csv"), dir.join("sub/b.csv")).unwrap();
        assert_ne!(dir_hash(&dir).unwrap(), h2);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
