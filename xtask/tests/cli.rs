//! The command line: `--help`, `--version` and `--list` succeed, progress is one updating line on a
//! terminal and one line per experiment elsewhere, bad arguments (including arguments that
//! are not UTF-8) are usage errors with exit status 2 and a message that names them — never a
//! panic.

use std::process::{Command, Output};

fn xtask(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .output()
        .expect("the xtask binary runs")
}

fn os(s: &str) -> &std::ffi::OsStr {
    std::ffi::OsStr::new(s)
}

#[test]
fn help_and_version_exit_zero() {
    for args in [
        vec![os("--help")],
        vec![os("help")],
        vec![os("reproduce"), os("--help")],
        vec![os("check-html"), os("--help")],
    ] {
        let o = xtask(&args);
        assert!(o.status.success(), "{args:?}: {:?}", o.status);
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("cargo xtask reproduce"),
            "{args:?}: the usage goes to stdout"
        );
    }
    let o = xtask(&[os("--version")]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("xtask "));
}

#[test]
fn bad_arguments_are_usage_errors() {
    for (args, names) in [
        (
            vec![os("reproduce"), os("--chapter"), os("7")],
            "--chapter 7",
        ),
        (vec![os("reproduce"), os("--nope")], "--nope"),
        (vec![os("frobnicate")], "frobnicate"),
        (
            vec![os("reproduce"), os("--chapter")],
            "--chapter needs a value",
        ),
    ] {
        let o = xtask(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(names), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[cfg(unix)]
#[test]
fn non_utf8_arguments_are_usage_errors() {
    use std::os::unix::ffi::OsStrExt;
    let bad = std::ffi::OsStr::from_bytes(b"--exp\xffriment");
    for args in [
        vec![bad],
        vec![os("reproduce"), bad],
        vec![os("reproduce"), os("--experiment"), bad],
    ] {
        let o = xtask(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("not valid UTF-8"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn list_prints_the_experiments_and_runs_nothing() {
    let out = std::env::temp_dir().join(format!("via-cli-list-{}", std::process::id()));
    let o = xtask(&[os("reproduce"), os("--list"), os("--out"), out.as_os_str()]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    let ids: Vec<&str> = xtask::chapters::registry().iter().map(|e| e.id).collect();
    assert_eq!(text.lines().count(), ids.len());
    for (line, e) in text.lines().zip(xtask::chapters::registry()) {
        assert!(line.starts_with(e.id), "{line}");
        assert!(line.contains(&format!("chapter {}", e.chapter)), "{line}");
        assert!(line.ends_with(e.title), "{line}");
    }
    assert!(!out.exists(), "--list wrote {}", out.display());
    let o = xtask(&[os("reproduce"), os("--list"), os("--chapter"), os("6")]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.lines().count() > 0 && text.lines().all(|l| l.starts_with("ch6.")));
    let o = xtask(&[os("reproduce"), os("--version")]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("xtask "));
}

fn quick_run(out: &std::path::Path) -> std::ffi::OsString {
    let mut cmd = std::ffi::OsString::from(env!("CARGO_BIN_EXE_xtask"));
    cmd.push(" reproduce --quick --experiment ch6.errata --experiment ch6.fig_6_2_wrench --out ");
    cmd.push(out);
    cmd
}

#[test]
fn progress_is_one_line_per_experiment_off_a_terminal() {
    let out = std::env::temp_dir().join(format!("via-cli-plain-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new("sh")
        .arg("-c")
        .arg(quick_run(&out))
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains('\r'), "{err}");
    for id in ["ch6.errata", "ch6.fig_6_2_wrench"] {
        let line = err
            .lines()
            .find(|l| l.starts_with("[") && l.contains(id))
            .unwrap_or_else(|| panic!("no line for {id}: {err}"));
        assert!(line.ends_with(" s"), "{line}");
    }
    assert!(err.contains("[1/2] ") && err.contains("[2/2] "), "{err}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn progress_is_one_updating_line_on_a_terminal() {
    // `script` (util-linux) runs the command on a pseudo-terminal and copies what it draws
    let out = std::env::temp_dir().join(format!("via-cli-tty-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new("script")
        .arg("-qec")
        .arg(quick_run(&out))
        .arg("/dev/null")
        .output()
        .expect("script (util-linux) runs");
    assert!(o.status.success(), "{o:?}");
    let tty = String::from_utf8_lossy(&o.stdout);
    assert!(tty.contains("\rexperiment 1/2, "), "{tty:?}");
    assert!(tty.contains("ETA"), "{tty:?}");
    assert!(
        tty.contains("experiment 2/2 done in ") && tty.contains("\x1b[K\r\n"),
        "the line is ended once the run is done: {tty:?}"
    );
    assert!(!tty.contains("[1/2]"), "{tty:?}");
    let _ = std::fs::remove_dir_all(&out);
}
