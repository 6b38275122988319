//! Running experiments and writing the outputs of a run.
//!
//! [`reproduce`] is what `cargo xtask reproduce` does: under the output directory's lock it
//! takes every selected experiment whose cached result is current from the cache
//! ([`super::cache`]), computes the others, merges (for a run of some experiments only) the
//! cached results of all other experiments, and replaces the output directory as a whole
//! ([`io::Transaction`]); when nothing would change it leaves the directory untouched.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::cache::{self, Key};
use super::progress::RunProgress;
use super::report::{ExperimentOutput, artefact_path, claims_json, index_html, report_md};
use super::{ChapterPart, Ctx, HarnessError, Result, io};
use crate::chapters::Experiment;

/// Run `experiments` (in parallel, results in registry order). Every experiment
/// is deterministic on its own, so the outputs do not depend on the thread count.
///
/// # Errors
/// The first failing experiment's error (in registry order); nothing is written.
pub fn run(ctx: &Ctx, experiments: &[Experiment]) -> Result<Vec<ExperimentOutput>> {
    run_reporting(ctx, experiments, &|_| {})
}

/// [`run`], calling `done` with each output as soon as its experiment has finished (from the
/// worker thread that ran it).
///
/// # Errors
/// As [`run`].
pub fn run_reporting(
    ctx: &Ctx,
    experiments: &[Experiment],
    done: &(dyn Fn(&ExperimentOutput) + Sync),
) -> Result<Vec<ExperimentOutput>> {
    run_each(ctx, experiments, done).into_iter().collect()
}

/// Every experiment's result, in the order of `experiments` (as [`run_reporting`]).
fn run_each(
    ctx: &Ctx,
    experiments: &[Experiment],
    done: &(dyn Fn(&ExperimentOutput) + Sync),
) -> Vec<Result<ExperimentOutput>> {
    experiments
        .par_iter()
        .map(|e| {
            let t0 = std::time::Instant::now();
            let part = (e.run)(ctx)?;
            let o = ExperimentOutput {
                wall_seconds: t0.elapsed().as_secs_f64(),
                id: e.id.to_string(),
                chapter: e.chapter,
                title: e.title.to_string(),
                part,
            };
            done(&o);
            Ok(o)
        })
        .collect()
}

/// How a run of [`reproduce`] uses the output directory.
#[derive(Debug, Clone)]
pub struct Options {
    /// The output directory (absolute, with a file name).
    pub out: PathBuf,
    /// Recompute the selected experiments even when their cached results are current.
    pub fresh: bool,
    /// Wait for another run holding the output directory's lock instead of failing.
    pub wait: bool,
    /// Whether every registered experiment is selected (no merge of other results).
    pub whole: bool,
}

/// What a run of [`reproduce`] did.
#[derive(Debug)]
pub struct Outcome {
    /// The results in the report, in registry order (selected and merged).
    pub outputs: Vec<ExperimentOutput>,
    /// Ids of the experiments computed by this run, with their wall times (s).
    pub computed: Vec<(String, f64)>,
    /// Selected experiments taken from the cache.
    pub cached: usize,
    /// Experiments not selected whose cached results were merged into the report.
    pub merged: usize,
    /// Of those, results computed by another build or from other input data.
    pub merged_stale: Vec<String>,
    /// Computed experiments whose results cannot be cached exactly (recomputed every run).
    pub uncacheable: Vec<String>,
    /// Whether the output directory was replaced (`false`: nothing changed, left untouched).
    pub written: bool,
    /// Repairs of what an interrupted run had left (also printed to stderr when made).
    pub repairs: Vec<String>,
}

/// The input data of chapter 1 as a key component: `none` without data, the directory's
/// hash with it, `None` (not cacheable) if it cannot be read.
fn gait_inputs(ctx: &Ctx) -> Option<String> {
    match &ctx.gait_data {
        None => Some("none".into()),
        Some(d) if d.is_dir() => cache::dir_hash(d),
        Some(_) => None,
    }
}

/// Every file below `dir` (relative paths), skipping the top-level names in `skip`.
fn list_files(dir: &Path, skip: &[String]) -> BTreeSet<PathBuf> {
    let mut set = BTreeSet::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            let rel = p.strip_prefix(dir).unwrap_or(&p).to_path_buf();
            if d == dir && skip.iter().any(|s| rel.as_os_str() == s.as_str()) {
                continue;
            }
            if p.is_dir() {
                stack.push(p);
            } else {
                set.insert(rel);
            }
        }
    }
    set
}

/// Whether `out/rel` holds exactly `contents`.
fn same_contents(out: &Path, rel: &Path, contents: &[u8]) -> bool {
    std::fs::read(out.join(rel)).is_ok_and(|b| b == contents)
}

/// After a failed experiment: the results that were computed go into the cache of `out`, in a
/// new set that otherwise holds the current files unchanged (the report stays as it was), so
/// that the next run does not compute them again.
fn keep_computed(
    out: &Path,
    todo: &[Experiment],
    results: &[Result<ExperimentOutput>],
    key: &dyn Fn(&Experiment) -> Option<Key>,
    mode: &str,
) -> Result<()> {
    let entries: Vec<(PathBuf, String)> = todo
        .iter()
        .zip(results)
        .filter_map(|(e, r)| {
            let o = r.as_ref().ok()?;
            let text = cache::encode(&key(e)?, &o.part)?;
            let rel = cache::entry_path(mode, e.id);
            (!same_contents(out, &rel, text.as_bytes())).then_some((rel, text))
        })
        .collect();
    if entries.is_empty() {
        return Ok(());
    }
    let mut tx = io::Transaction::begin(out)?;
    for rel in list_files(out, &[]) {
        if !entries.iter().any(|(r, _)| *r == rel) {
            tx.keep(&rel)?;
        }
    }
    for (rel, text) in &entries {
        tx.write(rel, text.as_bytes())?;
    }
    tx.commit()?;
    eprintln!(
        "kept the results of {} computed experiment(s) in the cache of {} (the report is \
         unchanged); the next run computes only the others",
        entries.len(),
        out.display()
    );
    Ok(())
}

/// Run `selected` (of `registry`) into `opts.out`, using and updating the cache; see the
/// module documentation. `progress` hears of every computed experiment.
///
/// # Errors
/// [`HarnessError::Locked`] if another run writes into the directory (and not `opts.wait`),
/// [`HarnessError::Usage`] if `opts.out` is not an output directory, the first failing
/// experiment's error (the report is then unchanged; the results computed are added to the
/// cache), [`HarnessError::Io`] on file-system errors.
pub fn reproduce(
    ctx: &Ctx,
    selected: &[Experiment],
    registry: &[Experiment],
    opts: &Options,
    progress: &RunProgress,
) -> Result<Outcome> {
    let out = opts.out.as_path();
    let _lock = io::OutputLock::acquire(out, opts.wait)?;
    let repairs = io::recover(out)?;
    for line in &repairs {
        eprintln!("{line}");
    }
    let foreign = io::foreign_files(out)?;
    let mode = cache::mode(ctx.quick);
    let build = cache::build_id();
    let ch1_inputs = if registry.iter().any(|e| e.chapter == 1) {
        gait_inputs(ctx)
    } else {
        Some("none".into())
    };
    let key = |e: &Experiment| -> Option<Key> {
        let inputs = if e.chapter == 1 {
            ch1_inputs.clone()?
        } else {
            "none".to_string()
        };
        Some(Key {
            experiment: e.id.to_string(),
            mode: mode.to_string(),
            build: build.clone()?,
            inputs,
        })
    };
    // selected experiments: current cache entries, or to compute
    let mut hits: Vec<Option<ChapterPart>> = Vec::new();
    let mut todo = Vec::new();
    for e in selected {
        let hit = if opts.fresh {
            None
        } else {
            key(e).and_then(|k| cache::load(out, mode, e.id).filter(|(got, _)| *got == k))
        };
        if hit.is_none() {
            todo.push(*e);
        }
        hits.push(hit.map(|(_, part)| part));
    }
    progress.start(todo.len(), selected.len() - todo.len());
    let computed = std::thread::scope(|s| {
        s.spawn(|| progress.tick());
        let r = run_each(ctx, &todo, &|o| progress.finished(&o.id, o.wall_seconds));
        progress.finish();
        r
    });
    if computed.iter().any(Result::is_err) {
        keep_computed(out, &todo, &computed, &key, mode)?;
        return Err(computed
            .into_iter()
            .find_map(Result::err)
            .unwrap_or_else(|| HarnessError::experiment("run", "an experiment failed")));
    }
    let computed: Vec<ExperimentOutput> = computed.into_iter().flatten().collect();
    // the report: registry order, selected results and (for a partial run) cached others
    let mut outcome = Outcome {
        outputs: Vec::new(),
        computed: computed
            .iter()
            .map(|o| (o.id.clone(), o.wall_seconds))
            .collect(),
        cached: selected.len() - todo.len(),
        merged: 0,
        merged_stale: Vec::new(),
        uncacheable: Vec::new(),
        written: false,
        repairs,
    };
    let mut new_entries: Vec<(PathBuf, String)> = Vec::new();
    let mut computed = computed.into_iter();
    for e in registry {
        let output = |part: ChapterPart, wall_seconds: f64| ExperimentOutput {
            id: e.id.to_string(),
            chapter: e.chapter,
            title: e.title.to_string(),
            part,
            wall_seconds,
        };
        if let Some(i) = selected.iter().position(|s| s.id == e.id) {
            if let Some(part) = hits[i].take() {
                outcome.outputs.push(output(part, 0.0));
            } else if let Some(o) = computed.next() {
                match key(e).and_then(|k| cache::encode(&k, &o.part)) {
                    Some(text) => new_entries.push((cache::entry_path(mode, e.id), text)),
                    None => outcome.uncacheable.push(e.id.to_string()),
                }
                outcome.outputs.push(o);
            }
        } else if !opts.whole
            && let Some((k, part)) = cache::load(out, mode, e.id)
        {
            outcome.merged += 1;
            if key(e).is_none_or(|want| want != k) {
                outcome.merged_stale.push(e.id.to_string());
            }
            outcome.outputs.push(output(part, 0.0));
        }
    }
    let report_files = files(ctx.quick, &outcome.outputs);
    for (i, (name, _)) in report_files.iter().enumerate() {
        if report_files[..i].iter().any(|(n, _)| n == name) {
            return Err(HarnessError::experiment(
                "output",
                format!("two experiments write `{name}`"),
            ));
        }
    }
    // cache entries of the new set: new results, and every other current entry of a
    // registered experiment (both modes) kept as it is
    let recomputed: Vec<PathBuf> = outcome
        .computed
        .iter()
        .map(|(id, _)| cache::entry_path(mode, id))
        .collect();
    let mut kept: Vec<PathBuf> = Vec::new();
    for m in ["quick", "full"] {
        for e in registry {
            let rel = cache::entry_path(m, e.id);
            if out.join(&rel).is_file() && !recomputed.contains(&rel) {
                kept.push(rel);
            }
        }
    }
    new_entries.retain(|(rel, text)| {
        let same = same_contents(out, rel, text.as_bytes());
        if same {
            kept.push(rel.clone());
        }
        !same
    });
    let expected: BTreeSet<PathBuf> = report_files
        .iter()
        .map(|(n, _)| PathBuf::from(n))
        .chain(kept.iter().cloned())
        .collect();
    let unchanged = new_entries.is_empty()
        && list_files(out, &foreign) == expected
        && report_files
            .iter()
            .all(|(n, c)| same_contents(out, Path::new(n), c.as_bytes()));
    if unchanged {
        return Ok(outcome);
    }
    let mut tx = io::Transaction::begin(out)?;
    for rel in &kept {
        tx.keep(rel)?;
    }
    for (rel, text) in &new_entries {
        tx.write(rel, text.as_bytes())?;
    }
    for (name, contents) in &report_files {
        tx.write(Path::new(name), contents.as_bytes())?;
    }
    for name in &foreign {
        tx.keep(Path::new(name))?;
    }
    tx.commit()?;
    outcome.written = true;
    Ok(outcome)
}

/// All files of a run, as (relative path, contents), in a fixed order.
pub fn files(quick: bool, outputs: &[ExperimentOutput]) -> Vec<(String, String)> {
    let mut v = vec![
        ("claims.json".to_string(), claims_json(quick, outputs)),
        ("REPORT.md".to_string(), report_md(quick, outputs)),
        ("index.html".to_string(), index_html(quick, outputs)),
    ];
    for o in outputs {
        for f in &o.part.figures {
            let p = artefact_path(o.chapter, &f.stem, "svg");
            v.push((p.to_string_lossy().into_owned(), f.svg.clone()));
        }
        for t in &o.part.tables {
            let p = artefact_path(o.chapter, &t.stem, "csv");
            v.push((p.to_string_lossy().into_owned(), t.to_csv()));
        }
        for f in &o.part.files {
            // a plain file name: no directory components may escape chN/
            let name = std::path::Path::new(&f.name)
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            v.push((format!("ch{}/{name}", o.chapter), f.contents.clone()));
        }
    }
    v
}

/// Write the outputs of a run below `dir`, each file atomically (not as one set: `cargo xtask
/// reproduce` uses [`reproduce`], which replaces the directory as a whole). Names must be
/// unique: a duplicate figure or table stem is an error (nothing is written).
///
/// # Errors
/// [`HarnessError::Io`] on file-system errors; [`HarnessError::Experiment`] for
/// duplicate output names.
pub fn write(dir: &Path, quick: bool, outputs: &[ExperimentOutput]) -> Result<()> {
    let files = files(quick, outputs);
    for (i, (name, _)) in files.iter().enumerate() {
        if files[..i].iter().any(|(n, _)| n == name) {
            return Err(HarnessError::experiment(
                "output",
                format!("two experiments write `{name}`"),
            ));
        }
    }
    io::clean_stale_temporaries(dir);
    for (name, contents) in &files {
        io::write_atomic(&dir.join(name), contents.as_bytes())?;
    }
    Ok(())
}
