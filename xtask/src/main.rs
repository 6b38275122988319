//! `cargo xtask`: the reproduction of the report and repository checks.
//!
//! ```text
//! cargo xtask reproduce [--chapter N]... [--experiment ID]... [--quick] [--out DIR] [--fresh]
//!                       [--wait] [--check] [--update-docs] [--gait-data DIR] [--list]
//! cargo xtask tidy
//! ```

use std::ffi::OsString;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use xtask::chapters;
use xtask::harness::progress::RunProgress;
use xtask::harness::report::Counts;
use xtask::harness::{Ctx, HarnessError, Result, io, is_ci, run};

const USAGE: &str = "usage:
  cargo xtask reproduce [--chapter N]... [--experiment ID]... [--quick] [--out DIR] [--fresh]
                        [--wait] [--check] [--update-docs] [--gait-data DIR] [--list]
      runs every experiment of the report (or those of the chosen chapters / experiment ids,
      e.g. --experiment ch2.compliant_basin) and writes claims.json, REPORT.md, index.html and
      chN/ (SVG figures, CSV data) into DIR (default target/reproduce), replacing it as a whole.
      Results are cached per experiment in DIR/.cache/ (keyed by mode, build and input data):
      a run computes only what is missing or stale, and a run of some experiments merges them
      into the report with the cached results of all others; when nothing changed, DIR is left
      untouched. On 2 cores a full run takes 3 to 9 minutes (idle to busy with other builds),
      a run with nothing to compute half a second.
      --quick: reduced grids (what `cargo test` runs): 28 s on 2 cores busy with other builds
      (17 s of CPU time).
      --fresh: recompute the chosen experiments even when their cached results are current.
      --wait: if another run is writing into DIR, wait for it instead of failing.
      --check: fail if docs/reproduction.md differs from this run's REPORT.md.
      --update-docs: write this run's REPORT.md to docs/reproduction.md.
      --list: print the ids, chapters and titles of the chosen experiments; run nothing.
      Gait data (chapter 1): --gait-data DIR or VIA_GAIT_DATA=DIR (laid out like shared/data/).
  cargo xtask --help | --version
  cargo xtask tidy
      checks the architecture invariants of ARCHITECTURE.md and repository hygiene.
  cargo xtask check-html DIR [--screenshot PNG]
      loads DIR/index.html in headless Chromium and checks the rendered page against
      DIR/claims.json (figures present and non-empty, counts, links); saves a screenshot.";

#[derive(Debug, Default)]
struct Args {
    chapters: Vec<u32>,
    experiments: Vec<String>,
    quick: bool,
    out: Option<PathBuf>,
    check: bool,
    update_docs: bool,
    gait_data: Option<PathBuf>,
    fresh: bool,
    wait: bool,
    list: bool,
}

/// An argument as text; a non-UTF-8 argument is a usage error naming it (never a panic).
fn text(arg: OsString) -> Result<String> {
    arg.into_string().map_err(|bad| {
        HarnessError::Usage(format!(
            "argument `{}` is not valid UTF-8",
            bad.to_string_lossy()
        ))
    })
}

fn parse(mut it: impl Iterator<Item = OsString>) -> Result<Args> {
    let mut a = Args::default();
    while let Some(arg) = it.next() {
        let arg = text(arg)?;
        // paths may be any OS string; other values must be text
        let mut raw = |name: &str| {
            it.next()
                .ok_or_else(|| HarnessError::Usage(format!("{name} needs a value")))
        };
        match arg.as_str() {
            "--out" => a.out = Some(PathBuf::from(raw("--out")?)),
            "--gait-data" => a.gait_data = Some(PathBuf::from(raw("--gait-data")?)),
            _ => {}
        }
        let mut value = |name: &str| raw(name).and_then(text);
        match arg.as_str() {
            "--out" | "--gait-data" => {}
            "--chapter" => {
                let v = value("--chapter")?;
                let n: u32 = v
                    .parse()
                    .map_err(|_| HarnessError::Usage(format!("--chapter {v}: not a number")))?;
                if !(1..=6).contains(&n) {
                    return Err(HarnessError::Usage(format!(
                        "--chapter {n}: the report has chapters 1 to 6"
                    )));
                }
                a.chapters.push(n);
            }
            "--experiment" => a.experiments.push(value("--experiment")?),
            "--quick" => a.quick = true,
            "--check" => a.check = true,
            "--update-docs" => a.update_docs = true,
            "--fresh" => a.fresh = true,
            "--wait" => a.wait = true,
            "--list" => a.list = true,
            "-V" | "--version" => return Err(HarnessError::Version),
            "-h" | "--help" => return Err(HarnessError::Help),
            other => return Err(HarnessError::Usage(format!("unknown argument `{other}`"))),
        }
    }
    Ok(a)
}

fn reproduce(args: Args) -> Result<()> {
    let root = xtask::tidy::workspace_root();
    let gait_data = args
        .gait_data
        .or_else(|| std::env::var_os("VIA_GAIT_DATA").map(PathBuf::from));
    let ctx = Ctx {
        quick: args.quick,
        gait_data,
        ci: is_ci(),
        show_progress: std::io::stderr().is_terminal(),
    };
    let registry = chapters::registry();
    let mut experiments = chapters::select(&args.chapters);
    if !args.experiments.is_empty() {
        if let Some(unknown) = args
            .experiments
            .iter()
            .find(|id| !experiments.iter().any(|e| e.id == id.as_str()))
        {
            return Err(HarnessError::Usage(format!(
                "--experiment {unknown}: no such experiment (in the chosen chapters); \
                 `cargo xtask reproduce --list` lists them"
            )));
        }
        experiments.retain(|e| args.experiments.iter().any(|id| id == e.id));
    }
    if args.list {
        let w = experiments.iter().map(|e| e.id.len()).max().unwrap_or(0);
        for e in &experiments {
            println!("{:<w$}  chapter {}  {}", e.id, e.chapter, e.title);
        }
        return Ok(());
    }
    let whole_run = experiments.len() == registry.len();
    for (asked, flag) in [(args.update_docs, "--update-docs"), (args.check, "--check")] {
        if asked && !whole_run {
            return Err(HarnessError::Usage(format!(
                "{flag} needs a run of all experiments"
            )));
        }
    }
    let out = output_dir(args.out.unwrap_or_else(|| root.join("target/reproduce")))?;
    let t0 = Instant::now();
    eprintln!(
        "running {} experiment(s){} into {} ...",
        experiments.len(),
        if ctx.quick { " in quick mode" } else { "" },
        out.display()
    );
    let opts = run::Options {
        out: out.clone(),
        fresh: args.fresh,
        wait: args.wait,
        whole: whole_run,
    };
    let progress = RunProgress::new(std::io::stderr().is_terminal());
    let outcome = run::reproduce(&ctx, &experiments, &registry, &opts, &progress)?;
    if outcome.merged > 0 {
        let stale = &outcome.merged_stale;
        eprintln!(
            "merged the cached results of {} other experiment(s) into the report{}",
            outcome.merged,
            if stale.is_empty() {
                String::new()
            } else {
                format!(
                    "; {} of them computed by another build or from other gait data \
                     (a run of all experiments brings them up to date)",
                    stale.len()
                )
            }
        );
    }
    for id in &outcome.uncacheable {
        eprintln!("note: the results of {id} cannot be cached exactly; every run computes them");
    }
    let counts = Counts::of(outcome.outputs.iter().flat_map(|o| o.part.claims.iter()));
    eprintln!(
        "{} ({:.1} s)",
        counts.sentence(),
        t0.elapsed().as_secs_f64()
    );
    // Wall time per experiment, slowest first (stderr only: output files stay reproducible).
    let mut times = outcome.computed.clone();
    times.sort_by(|a, b| b.1.total_cmp(&a.1));
    if !times.is_empty() {
        let shown: Vec<String> = times
            .iter()
            .take(8)
            .map(|(id, t)| format!("{id} {t:.1} s"))
            .collect();
        eprintln!("slowest: {}", shown.join(", "));
    }
    if outcome.written {
        eprintln!("wrote {}", out.join("index.html").display());
    } else {
        eprintln!("nothing changed: {} left as it is", out.display());
    }
    let report = xtask::harness::report::report_md(ctx.quick, &outcome.outputs);
    let docs = root.join("docs/reproduction.md");
    if args.update_docs {
        io::write_atomic(&docs, report.as_bytes())?;
        eprintln!("updated {}", docs.display());
    }
    if args.check {
        let committed = std::fs::read_to_string(&docs).map_err(|source| HarnessError::Io {
            path: docs.clone(),
            source,
        })?;
        if committed != report {
            let line = committed
                .lines()
                .zip(report.lines())
                .position(|(a, b)| a != b)
                .map(|i| i + 1)
                .unwrap_or(committed.lines().count().min(report.lines().count()) + 1);
            return Err(HarnessError::CheckFailed {
                what: format!(
                    "docs/reproduction.md differs from this run's REPORT.md (first at line {line}); \
                     run `cargo xtask reproduce{} --update-docs` and commit",
                    if ctx.quick { " --quick" } else { "" }
                ),
            });
        }
        eprintln!("docs/reproduction.md is current");
    }
    Ok(())
}

/// `--out` as an absolute path with a file name (the lock and staging directory are its
/// siblings); a symbolic link is followed, so that the directory it names is replaced.
fn output_dir(out: PathBuf) -> Result<PathBuf> {
    let bad = |why: &str| HarnessError::Usage(format!("--out {}: {why}", out.display()));
    let abs = std::path::absolute(&out).map_err(|e| bad(&e.to_string()))?;
    let abs = if abs.is_symlink() {
        std::fs::canonicalize(&abs).map_err(|e| bad(&e.to_string()))?
    } else {
        abs
    };
    match abs.file_name() {
        Some(_) if abs.parent().is_some() => Ok(abs),
        _ => Err(bad("needs a directory name (not `/`, `.` or `..`)")),
    }
}

fn check_html(args: Vec<OsString>) -> Result<()> {
    let mut dir = None;
    let mut shot = None;
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        match a.to_str().unwrap_or("") {
            "-h" | "--help" => return Err(HarnessError::Help),
            "--screenshot" => {
                shot = Some(PathBuf::from(it.next().ok_or_else(|| {
                    HarnessError::Usage("--screenshot needs a path".into())
                })?))
            }
            _ if dir.is_none() => dir = Some(PathBuf::from(a)),
            _ => {
                return Err(HarnessError::Usage(format!(
                    "unknown argument `{}`",
                    a.to_string_lossy()
                )));
            }
        }
    }
    let dir = dir.ok_or_else(|| HarnessError::Usage("check-html needs DIR".into()))?;
    let fail = |what: String| HarnessError::CheckFailed { what };
    let dom = xtask::browser::rendered_dom(&dir).map_err(fail)?;
    let summary = xtask::browser::check_dom(&dom, &dir).map_err(|v| fail(v.join("; ")))?;
    eprintln!(
        "check-html: {} claims, {} figures, {} in-page links: all present",
        summary.claims, summary.figures, summary.links
    );
    if let Some(png) = shot {
        xtask::browser::screenshot(&dir, &png, 900).map_err(fail)?;
        eprintln!("saved {}", png.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    let mut it = std::env::args_os().skip(1);
    let cmd = it.next().map(text);
    let result = match cmd {
        Some(Err(e)) => Err(e),
        Some(Ok(cmd)) => match cmd.as_str() {
            "-h" | "--help" | "help" => Err(HarnessError::Help),
            "-V" | "--version" => Err(HarnessError::Version),
            "reproduce" => parse(it).and_then(reproduce),
            "tidy" => match xtask::tidy::run() {
                Ok(()) => {
                    eprintln!("tidy: all invariants hold");
                    Ok(())
                }
                Err(v) => {
                    for line in &v {
                        eprintln!("tidy: {line}");
                    }
                    Err(HarnessError::CheckFailed {
                        what: format!("{} invariant(s) violated", v.len()),
                    })
                }
            },
            "check-html" => check_html(it.collect()),
            other => Err(HarnessError::Usage(format!("unknown command `{other}`"))),
        },
        None => Err(HarnessError::Usage(String::new())),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(HarnessError::Help) => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        Err(HarnessError::Version) => {
            println!("xtask {}", env!("CARGO_PKG_VERSION"));
            ExitCode::SUCCESS
        }
        Err(HarnessError::Usage(msg)) => {
            if !msg.is_empty() {
                eprintln!("error: {msg}");
            }
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
