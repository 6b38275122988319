//! The output directory of `cargo xtask reproduce` is replaced as a whole: a run killed at any
//! step of the protocol leaves the old complete set or the new complete set (or the old set
//! aside, which the next run puts back); a second run into the same directory fails at once
//! naming the lock and its holder (or waits, with `--wait`); cached results give the same files
//! as computed ones, a run with nothing to do leaves the directory untouched, and a run of one
//! experiment merges into the report.
//!
//! The runs use two chapter-6 experiments whose quick mode takes milliseconds: the property
//! under test is the harness's, not the experiments'.
#![cfg(unix)]

use std::collections::BTreeMap;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use xtask::harness::io::{STEPS, lock_path};

mod common;
use common::tree;

const A: &str = "ch6.fig_6_2_wrench";
const B: &str = "ch6.errata";

/// (inode, modification time) of every file: unchanged iff nothing was rewritten.
fn stamps(dir: &Path) -> BTreeMap<PathBuf, (u64, i64, i64)> {
    tree(dir)
        .into_keys()
        .map(|rel| {
            let m = std::fs::metadata(dir.join(&rel)).unwrap();
            (rel, (m.ino(), m.mtime(), m.mtime_nsec()))
        })
        .collect()
}

fn copy_dir(from: &Path, to: &Path) {
    for (rel, bytes) in tree(from) {
        let p = to.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, bytes).unwrap();
    }
}

fn xtask(out: &Path, experiments: &[&str], extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_xtask"));
    c.args(["reproduce", "--quick"]);
    for e in experiments {
        c.args(["--experiment", e]);
    }
    c.args(extra)
        .arg("--out")
        .arg(out)
        .env_remove("VIA_XTASK_KILL_AT")
        .env_remove("VIA_XTASK_STOP_AT")
        .stdin(Stdio::null());
    c
}

fn run_ok(out: &Path, experiments: &[&str], extra: &[&str]) -> Output {
    let o = xtask(out, experiments, extra).output().unwrap();
    assert!(
        o.status.success(),
        "{experiments:?} {extra:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Names beside `out` that belong to it (lock, staging directories, old sets).
fn siblings(out: &Path) -> Vec<String> {
    let name = out.file_name().unwrap().to_string_lossy().into_owned();
    let mut v: Vec<String> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(&format!(".{name}.")))
        .collect();
    v.sort();
    v
}

fn base(test: &str) -> PathBuf {
    let b = std::env::temp_dir().join(format!("via-outdir-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&b);
    std::fs::create_dir_all(&b).unwrap();
    b
}

#[test]
fn a_kill_at_any_step_leaves_the_old_or_the_new_complete_set() {
    let base = base("kill");
    // the old set: experiment A; the new set: A (from the cache) and B
    let old_dir = base.join("old");
    run_ok(&old_dir, &[A], &[]);
    let old = tree(&old_dir);
    let new_dir = base.join("new");
    copy_dir(&old_dir, &new_dir);
    run_ok(&new_dir, &[B], &[]);
    let new = tree(&new_dir);
    assert_ne!(old, new);
    assert!(new.contains_key(Path::new("claims.json")));
    for step in STEPS {
        let out = base.join(format!("out-{step}"));
        copy_dir(&old_dir, &out);
        let o = xtask(&out, &[B], &[])
            .env("VIA_XTASK_KILL_AT", step)
            .output()
            .unwrap();
        assert!(!o.status.success(), "{step}: the run was not killed");
        if out.exists() {
            let got = tree(&out);
            assert!(
                got == old || got == new,
                "{step}: a mix of the old and the new set"
            );
        } else {
            assert_eq!(step, "old-aside", "{step}: the output directory is gone");
            assert!(
                siblings(&out).iter().any(|n| n.contains(".old-")),
                "{step}: the old set is neither in place nor aside"
            );
        }
        // the next run repairs first: after the repair the old or the new set is in place
        // and nothing but the (free) lock is left beside it
        let o = xtask(&out, &[B], &[])
            .env("VIA_XTASK_KILL_AT", "recovered")
            .output()
            .unwrap();
        assert!(!o.status.success());
        let got = tree(&out);
        assert!(got == old || got == new, "{step}: not repaired");
        if step == "old-aside" {
            assert!(got == old, "{step}: the old set was not put back");
        }
        assert_eq!(
            siblings(&out),
            vec![lock_path(&out).file_name().unwrap().to_string_lossy()],
            "{step}: leftovers beside the output directory"
        );
        // and a complete run gives the new set, leaving nothing beside it
        run_ok(&out, &[B], &[]);
        assert!(tree(&out) == new, "{step}: the run after the kill differs");
        assert!(siblings(&out).is_empty(), "{step}: {:?}", siblings(&out));
    }
    let _ = std::fs::remove_dir_all(&base);
}

/// Whether process `pid` is stopped (state `T` in `/proc/<pid>/stat`).
fn stopped(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| {
            s.rsplit_once(") ")
                .map(|(_, rest)| rest.starts_with('T') || rest.starts_with('t'))
        })
        .unwrap_or(false)
}

fn wait_stopped(pid: u32) {
    let t0 = Instant::now();
    while !stopped(pid) {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "{pid} never stopped"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

fn cont(pid: u32) {
    assert!(
        Command::new("kill")
            .args(["-CONT", &pid.to_string()])
            .status()
            .unwrap()
            .success()
    );
}

#[test]
fn a_second_run_into_the_same_directory_fails_at_once_or_waits() {
    let base = base("lock");
    let reference = base.join("reference");
    run_ok(&reference, &[A], &[]);
    let want = tree(&reference);

    // the first run stops while it holds the lock, in the middle of writing
    let out = base.join("out");
    let mut first = xtask(&out, &[A], &[])
        .env("VIA_XTASK_STOP_AT", "staging")
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_stopped(first.id());
    let t0 = Instant::now();
    let second = xtask(&out, &[A], &[]).output().unwrap();
    let took = t0.elapsed();
    assert_eq!(second.status.code(), Some(1));
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(
        err.contains(&lock_path(&out).display().to_string()),
        "the message names the lock: {err}"
    );
    assert!(
        err.contains(&format!("pid {}", first.id())),
        "the message names the holder: {err}"
    );
    assert!(err.contains("--wait"), "{err}");
    // at once: well below the time of a run (the harness's start and the lock only)
    assert!(took < Duration::from_secs(10), "{took:?}");
    cont(first.id());
    assert!(first.wait().unwrap().success());
    assert!(tree(&out) == want, "the first run's output is not intact");
    assert!(siblings(&out).is_empty());

    // with --wait, the second run starts when the first is done; both complete
    let mut first = xtask(&out, &[A], &["--fresh"])
        .env("VIA_XTASK_STOP_AT", "locked")
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_stopped(first.id());
    let mut waiting = xtask(&out, &[A], &["--wait"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    assert!(
        waiting.try_wait().unwrap().is_none(),
        "--wait returned while the lock was held"
    );
    cont(first.id());
    assert!(first.wait().unwrap().success());
    let o = waiting.wait_with_output().unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("waiting for another run"), "{err}");
    assert!(tree(&out) == want);
    assert!(siblings(&out).is_empty());
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn cached_results_give_the_files_of_a_fresh_run_and_an_idle_run_writes_nothing() {
    let base = base("cache");
    // all at once, from nothing
    let fresh = base.join("fresh");
    run_ok(&fresh, &[A, B], &[]);
    // one after the other: B's run takes A from the cache and merges it
    let merged = base.join("merged");
    run_ok(&merged, &[A], &[]);
    let o = run_ok(&merged, &[B], &[]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("merged the cached results of 1"));
    assert!(
        tree(&merged) == tree(&fresh),
        "merged run differs from a fresh one"
    );
    let claims: serde_json::Value =
        serde_json::from_slice(&std::fs::read(fresh.join("claims.json")).unwrap()).unwrap();
    let ids: Vec<&str> = claims["experiments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, [A, B]);

    // nothing to do: every file left as it was (same inode, same modification time)
    let before = stamps(&fresh);
    for extra in [&[][..], &["--fresh"][..]] {
        let o = run_ok(&fresh, &[A, B], extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("left as it is"), "{extra:?}: {err}");
        assert_eq!(stamps(&fresh), before, "{extra:?}: files were rewritten");
    }
    // a run of one experiment keeps the others in the report: nothing changes either
    let o = run_ok(&fresh, &[B], &["--fresh"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("left as it is"));
    assert_eq!(stamps(&fresh), before);

    // a file of the user's (a screenshot) is kept; a directory that is not an output is refused
    std::fs::write(fresh.join("screenshot.png"), b"png").unwrap();
    let o = run_ok(&fresh, &[A], &[]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("left as it is"));
    // a damaged set (a file removed by hand) is written anew, the screenshot with it
    let want = tree(&fresh);
    std::fs::remove_file(fresh.join("REPORT.md")).unwrap();
    let o = run_ok(&fresh, &[A], &[]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("wrote"));
    assert!(tree(&fresh) == want);
    std::fs::create_dir(fresh.join("mine")).unwrap();
    let o = xtask(&fresh, &[A], &[]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`mine`"));
    let foreign = base.join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), b"mine").unwrap();
    let o = xtask(&foreign, &[A], &[]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("holds no claims.json"));
    assert_eq!(std::fs::read(foreign.join("notes.txt")).unwrap(), b"mine");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_failed_experiment_keeps_the_report_and_caches_what_was_computed() {
    let base = base("failed");
    let out = base.join("out");
    run_ok(&out, &[A], &[]);
    let report = std::fs::read(out.join("claims.json")).unwrap();
    // chapter 1 fails (its data directory does not exist); B is computed
    let missing = base.join("no-such-data");
    let o = xtask(&out, &["ch1.sec_1_1_gait_events", B], &[])
        .env("VIA_GAIT_DATA", &missing)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no-such-data"), "{err}");
    assert!(err.contains("kept the results of 1 computed"), "{err}");
    assert_eq!(std::fs::read(out.join("claims.json")).unwrap(), report);
    assert!(out.join(".cache/quick").join(format!("{B}.json")).is_file());
    assert!(siblings(&out).is_empty());
    // the next run takes B from the cache
    let o = run_ok(&out, &[B], &[]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("1 experiment(s) taken from the cache"));
    // the same from nothing: the directory then holds the cache only, and stays usable
    let first = base.join("first");
    let o = xtask(&first, &["ch1.sec_1_1_gait_events", B], &[])
        .env("VIA_GAIT_DATA", &missing)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(!first.join("claims.json").exists());
    let o = run_ok(&first, &[B], &[]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("1 experiment(s) taken from the cache"));
    let _ = std::fs::remove_dir_all(&base);
}
