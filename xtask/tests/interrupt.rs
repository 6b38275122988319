//! Interrupting `cargo xtask reproduce` (SIGINT at several instants of a run)
//! leaves no truncated output file, and re-running produces identical files.
#![cfg(unix)]

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

use xtask::harness::io::TMP_PREFIX;

mod common;
use common::tree as files;

fn reproduce(out: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_xtask"));
    // Chapters whose quick experiments take well under a second: the property
    // under test is the harness's file writing, not the experiments.
    c.args([
        "reproduce",
        "--quick",
        "--chapter",
        "3",
        "--chapter",
        "4",
        "--chapter",
        "6",
        "--out",
    ])
    .arg(out)
    .stdout(Stdio::null())
    .stderr(Stdio::null());
    c
}

#[test]
fn sigint_leaves_no_truncated_file_and_rerun_is_identical() {
    let base = std::env::temp_dir().join(format!("via-interrupt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let reference = base.join("reference");
    let t0 = Instant::now();
    assert!(reproduce(&reference).status().unwrap().success());
    let duration = t0.elapsed();
    let want = files(&reference);
    assert!(want.contains_key(Path::new("claims.json")));

    let out = base.join("interrupted");
    // Interrupt at 10 %, 50 %, 90 % and 99 % of a run (the files are written at the end).
    for frac in [0.1, 0.5, 0.9, 0.99] {
        let mut child = reproduce(&out).spawn().unwrap();
        std::thread::sleep(duration.mul_f64(frac));
        let _ = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status();
        let _ = child.wait();
        for (rel, contents) in files(&out) {
            let name = rel.file_name().unwrap().to_string_lossy().into_owned();
            if name.starts_with(TMP_PREFIX) {
                continue; // a temporary of the interrupted write, removed by the next run
            }
            assert_eq!(
                Some(&contents),
                want.get(&rel),
                "{} is truncated or differs after SIGINT at {frac} of the run",
                rel.display()
            );
        }
    }
    // Re-running over the interrupted directory gives the reference files exactly,
    // and no temporary is left.
    assert!(reproduce(&out).status().unwrap().success());
    assert_eq!(files(&out), want);
    let _ = std::fs::remove_dir_all(&base);
}
