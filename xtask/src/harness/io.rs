//! Atomic output.
//!
//! A single file ([`write_atomic`]) is written to a temporary sibling and renamed into place.
//! The output directory of a run is replaced as a whole ([`Transaction`]): the run holds a
//! lock beside it ([`OutputLock`], `<parent>/.<name>.lock`), writes the new set into a staging
//! directory beside it (`.<name>.staging-<pid>`, same parent, so that renames are atomic),
//! then renames the old set aside (`.<name>.old-<pid>`), the new set in, and removes the old
//! one. A reader sees the old complete set, then (for the instant between the two renames) no
//! directory, then the new complete set; never a mix. A run killed at any point leaves the
//! old or the new set in place, or the old set aside, which the next run puts back
//! ([`recover`]) before anything else; stale staging directories are removed then.
//!
//! For tests, [`step`] names the points of this protocol: `VIA_XTASK_KILL_AT=<step>` aborts
//! the process there (as a `kill -9` would), `VIA_XTASK_STOP_AT=<step>` stops it with
//! `SIGSTOP` (it continues on `SIGCONT`).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::{HarnessError, Result};

/// Prefix of temporary files; stale ones (from a killed run) are removed by
/// [`clean_stale_temporaries`].
pub const TMP_PREFIX: &str = ".tmp-via-";

fn io_err(path: &Path, source: std::io::Error) -> HarnessError {
    HarnessError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Write `contents` to `path` atomically (temp file in the same directory, fsync, rename).
///
/// # Errors
/// [`HarnessError::Io`] on any file-system error; the target is then untouched.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!("{TMP_PREFIX}{}-{name}", std::process::id()));
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = fs::remove_file(&tmp);
        return Err(io_err(path, e));
    }
    Ok(())
}

/// The steps of a run at which [`step`] may abort or stop the process, in the order a run
/// passes them (`cache-file` and `file` once per run, after the first file of each kind).
pub const STEPS: [&str; 9] = [
    "locked",
    "recovered",
    "staging",
    "cache-file",
    "file",
    "staged",
    "old-aside",
    "new-in",
    "old-removed",
];

/// A named point of the output protocol: aborts the process if `VIA_XTASK_KILL_AT` names it,
/// stops it (`SIGSTOP`, Unix) if `VIA_XTASK_STOP_AT` does; otherwise nothing.
pub fn step(name: &str) {
    if std::env::var_os("VIA_XTASK_KILL_AT").is_some_and(|v| v == name) {
        eprintln!("xtask: aborting at step `{name}` (VIA_XTASK_KILL_AT)");
        std::process::abort();
    }
    #[cfg(unix)]
    if std::env::var_os("VIA_XTASK_STOP_AT").is_some_and(|v| v == name) {
        eprintln!("xtask: stopping at step `{name}` (VIA_XTASK_STOP_AT)");
        let _ = std::process::Command::new("kill")
            .args(["-STOP", &std::process::id().to_string()])
            .status();
    }
}

/// `<parent>/.<name>.<what>` for the output directory `out` (absolute, with a file name).
fn sibling(out: &Path, what: &str) -> PathBuf {
    let name = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    out.with_file_name(format!(".{name}.{what}"))
}

/// The lock file of output directory `out`.
pub fn lock_path(out: &Path) -> PathBuf {
    sibling(out, "lock")
}

/// The lock of an output directory: an exclusive `flock` on `<parent>/.<name>.lock`, which
/// records the holder's pid. The kernel releases it when the holder exits, however it
/// exits, so the lock of a dead run is never in the way (no pid check, which a reused pid
/// would fool); the file is removed when the lock is dropped.
#[derive(Debug)]
pub struct OutputLock {
    file: fs::File,
    path: PathBuf,
}

impl OutputLock {
    /// Take the lock of `out`. With `wait`, block until the holder (if any) is done (a line on
    /// stderr says whom it waits for); without, fail at once.
    ///
    /// # Errors
    /// [`HarnessError::Locked`] if another live run holds it (and not `wait`);
    /// [`HarnessError::Io`] if the lock file cannot be created.
    pub fn acquire(out: &Path, wait: bool) -> Result<Self> {
        let path = lock_path(out);
        let dir = path.parent().unwrap_or(Path::new("."));
        fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        loop {
            let file = fs::OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&path)
                .map_err(|e| io_err(&path, e))?;
            match file.try_lock() {
                Ok(()) => {}
                Err(fs::TryLockError::WouldBlock) => {
                    let holder = holder(&path);
                    if !wait {
                        return Err(HarnessError::Locked {
                            out: out.to_path_buf(),
                            lock: path,
                            holder,
                        });
                    }
                    eprintln!(
                        "waiting for another run ({holder}) writing into {} to finish ...",
                        out.display()
                    );
                    file.lock().map_err(|e| io_err(&path, e))?;
                }
                Err(fs::TryLockError::Error(e)) => return Err(io_err(&path, e)),
            }
            // The holder before us may have removed the file after we opened it: the lock is
            // ours only if the path still names the file we locked.
            if !same_file(&file, &path) {
                continue;
            }
            let mut file = file;
            let record = format!("pid {}\n", std::process::id());
            file.set_len(0)
                .and_then(|()| file.write_all(record.as_bytes()))
                .and_then(|()| file.sync_all())
                .map_err(|e| io_err(&path, e))?;
            step("locked");
            return Ok(Self { file, path });
        }
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        // removed while still held, so nobody else holds a lock on this file
        let _ = fs::remove_file(&self.path);
        let _ = self.file.unlock();
    }
}

/// The holder recorded in lock file `path` (`pid 1234`), or `pid unknown`.
fn holder(path: &Path) -> String {
    // the holder writes its pid right after locking: give it a moment
    for _ in 0..20 {
        if let Ok(s) = fs::read_to_string(path)
            && s.starts_with("pid ")
            && s.ends_with('\n')
        {
            return s.trim().to_string();
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    "pid unknown".to_string()
}

#[cfg(unix)]
fn same_file(file: &fs::File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_file: &fs::File, path: &Path) -> bool {
    path.exists()
}

fn staging_prefix(out: &Path) -> String {
    name_of(&sibling(out, "staging-"))
}

fn old_prefix(out: &Path) -> String {
    name_of(&sibling(out, "old-"))
}

fn name_of(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Siblings of `out` whose names start with `prefix`, sorted.
fn siblings_with(out: &Path, prefix: &str) -> Vec<PathBuf> {
    let parent = out.parent().unwrap_or(Path::new("."));
    let mut v: Vec<PathBuf> = fs::read_dir(parent)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(prefix))
        .map(|e| e.path())
        .collect();
    v.sort();
    v
}

/// Repair what a killed run left beside `out` (call it holding the lock): if `out` is missing
/// and an old set was renamed aside, put it back; then remove every staging directory and
/// every old set left aside. Returns what was done, one line per repair.
///
/// # Errors
/// [`HarnessError::Io`] if the old set cannot be put back or a leftover cannot be removed.
pub fn recover(out: &Path) -> Result<Vec<String>> {
    let mut done = Vec::new();
    let olds = siblings_with(out, &old_prefix(out));
    if !out.exists()
        && let Some(old) = olds.last()
    {
        fs::rename(old, out).map_err(|e| io_err(out, e))?;
        done.push(format!(
            "put back {} (an interrupted run had renamed it aside)",
            out.display()
        ));
    }
    for p in siblings_with(out, &old_prefix(out))
        .into_iter()
        .chain(siblings_with(out, &staging_prefix(out)))
    {
        fs::remove_dir_all(&p).map_err(|e| io_err(&p, e))?;
        done.push(format!(
            "removed {} (left by an interrupted run)",
            p.display()
        ));
    }
    step("recovered");
    Ok(done)
}

/// Top-level names a run writes into its output directory (besides [`TMP_PREFIX`] files of
/// earlier versions): `claims.json`, `REPORT.md`, `index.html`, `chN/` and the cache.
pub fn is_output_name(name: &str) -> bool {
    matches!(
        name,
        "claims.json" | "REPORT.md" | "index.html" | super::cache::DIR
    ) || name.starts_with(TMP_PREFIX)
        || name
            .strip_prefix("ch")
            .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
}

/// The files of an existing output directory that a run does not write (e.g. a screenshot
/// saved into it), which the new set keeps. `out` must be missing, hold only what runs write,
/// or hold a `claims.json` (the output of an earlier run), and no directory of its own.
///
/// # Errors
/// [`HarnessError::Usage`] if `out` is not an output directory (a run replaces it as a whole
/// and would delete what is in it).
pub fn foreign_files(out: &Path) -> Result<Vec<String>> {
    let Ok(entries) = fs::read_dir(out) else {
        if out.exists() {
            return Err(HarnessError::Usage(format!(
                "--out {}: not a directory",
                out.display()
            )));
        }
        return Ok(Vec::new());
    };
    let names: Vec<(String, bool)> = entries
        .flatten()
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                e.file_type().is_ok_and(|t| t.is_dir()),
            )
        })
        .collect();
    let refuse = |why: &str| {
        Err(HarnessError::Usage(format!(
            "--out {}: {why}; a run replaces the directory as a whole, so it must be new, empty \
             or the output of an earlier run",
            out.display()
        )))
    };
    if !out.join("claims.json").is_file() && names.iter().any(|(n, _)| !is_output_name(n)) {
        return refuse("the directory is not empty and holds no claims.json");
    }
    let mut foreign = Vec::new();
    for (name, is_dir) in names {
        if is_output_name(&name) {
            continue;
        }
        if is_dir {
            return refuse(&format!("it holds a directory `{name}` that no run writes"));
        }
        foreign.push(name);
    }
    foreign.sort();
    Ok(foreign)
}

/// A new output set being written beside `out`, installed by [`Transaction::commit`]. Dropped
/// without commit (an error), it removes its staging directory.
#[derive(Debug)]
pub struct Transaction {
    out: PathBuf,
    staging: PathBuf,
    committed: bool,
    first_file: bool,
}

impl Transaction {
    /// Start writing a new set for `out` (hold its [`OutputLock`]).
    ///
    /// # Errors
    /// [`HarnessError::Io`] if the staging directory cannot be created.
    pub fn begin(out: &Path) -> Result<Self> {
        let staging = sibling(out, &format!("staging-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging).map_err(|e| io_err(&staging, e))?;
        }
        fs::create_dir_all(&staging).map_err(|e| io_err(&staging, e))?;
        step("staging");
        Ok(Self {
            out: out.to_path_buf(),
            staging,
            committed: false,
            first_file: true,
        })
    }

    fn target(&self, rel: &Path) -> Result<PathBuf> {
        let p = self.staging.join(rel);
        if let Some(dir) = p.parent() {
            fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        }
        Ok(p)
    }

    fn after_file(&mut self, rel: &Path) {
        if rel.starts_with(super::cache::DIR) {
            step("cache-file");
        } else if std::mem::take(&mut self.first_file) {
            step("file");
        }
    }

    /// Write `contents` as `rel` (a relative path) in the new set.
    ///
    /// # Errors
    /// [`HarnessError::Io`] on a file-system error.
    pub fn write(&mut self, rel: &Path, contents: &[u8]) -> Result<()> {
        let p = self.target(rel)?;
        (|| {
            let mut f = fs::File::create(&p)?;
            f.write_all(contents)?;
            f.sync_all()
        })()
        .map_err(|e| io_err(&p, e))?;
        self.after_file(rel);
        Ok(())
    }

    /// Take `rel` unchanged from the current set (a hard link; a copy where the file system
    /// has none).
    ///
    /// # Errors
    /// [`HarnessError::Io`] on a file-system error.
    pub fn keep(&mut self, rel: &Path) -> Result<()> {
        let from = self.out.join(rel);
        let p = self.target(rel)?;
        if fs::hard_link(&from, &p).is_err() {
            fs::copy(&from, &p).map_err(|e| io_err(&p, e))?;
        }
        self.after_file(rel);
        Ok(())
    }

    /// Install the new set in place of the current one.
    ///
    /// # Errors
    /// [`HarnessError::Io`] if a rename fails (the current set is then in place, or aside
    /// and put back by the next run).
    pub fn commit(mut self) -> Result<()> {
        sync_dir(&self.staging);
        step("staged");
        let out = self.out.clone();
        if out.exists() {
            let old = sibling(&out, &format!("old-{}", std::process::id()));
            fs::rename(&out, &old).map_err(|e| io_err(&out, e))?;
            step("old-aside");
            if let Err(e) = fs::rename(&self.staging, &out) {
                let _ = fs::rename(&old, &out);
                return Err(io_err(&out, e));
            }
            self.committed = true;
            sync_dir(out.parent().unwrap_or(Path::new(".")));
            step("new-in");
            fs::remove_dir_all(&old).map_err(|e| io_err(&old, e))?;
        } else {
            fs::rename(&self.staging, &out).map_err(|e| io_err(&out, e))?;
            self.committed = true;
            sync_dir(out.parent().unwrap_or(Path::new(".")));
            step("new-in");
        }
        step("old-removed");
        Ok(())
    }
}

impl Drop for Transaction {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// Flush a directory's entries (renames) to disk; best effort (not every platform can).
fn sync_dir(dir: &Path) {
    if let Ok(d) = fs::File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Remove temporary files left by an interrupted run below `dir` (one level of
/// sub-directories, which is how the output is laid out).
pub fn clean_stale_temporaries(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let p = entry.path();
        if p.is_dir() {
            clean_stale_temporaries_flat(&p);
        } else if is_tmp(&p) {
            let _ = fs::remove_file(&p);
        }
    }
}

fn clean_stale_temporaries_flat(dir: &Path) {
    if let Ok(entries) = fs::read_dir(dir) {
        for entry in entries.flatten() {
            let p = entry.path();
            if p.is_file() && is_tmp(&p) {
                let _ = fs::remove_file(&p);
            }
        }
    }
}

fn is_tmp(p: &Path) -> bool {
    p.file_name()
        .map(|n| n.to_string_lossy().starts_with(TMP_PREFIX))
        .unwrap_or(false)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("via-io-test-{}", std::process::id()));
        let p = dir.join("sub").join("a.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "two");
        let leftovers: Vec<_> = fs::read_dir(p.parent().unwrap())
            .unwrap()
            .flatten()
            .filter(|e| is_tmp(&e.path()))
            .collect();
        assert!(leftovers.is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }
}
