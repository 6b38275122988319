//! `cargo xtask tidy`: the architecture invariants of `ARCHITECTURE.md`, checked
//! from `cargo metadata`, plus repository hygiene.
//!
//! - `phs-core` and `screw-zmp` depend on no workspace crate (any dependency kind);
//! - no crate depends on `xtask`;
//! - models never depend on controllers (`vsa-control` is a controller crate; the
//!   model crates are listed in [`MODELS`]);
//! - every library crate has a `README.md` that is its crate documentation;
//! - no gait data (Winter's copyrighted tables) is tracked by git;
//! - a crate's copies of `LICENSE-MIT` / `LICENSE-APACHE` equal the root files;
//! - the DAG table of `ARCHITECTURE.md` lists exactly the real workspace dependencies;
//! - experiment code (`xtask/src/chapters/`) wires and the libraries compute: no use of the
//!   step-by-step ODE API (`stepper`, `Stepper`, `.step()`), no hand-written integrator, and no
//!   walk loop (a loop that applies a stride or a map and carries its result into the next
//!   pass): [`check_experiment_code`].

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

/// Crates that must not depend on any workspace crate.
pub const LEAVES: &[&str] = &["phs-core", "screw-zmp"];
/// Model crates.
pub const MODELS: &[&str] = &[
    "phs-core",
    "screw-zmp",
    "vsa-designs",
    "gait-limit-cycle",
    "human-gait-data",
];
/// Controller crates.
pub const CONTROLLERS: &[&str] = &["vsa-control"];

/// A workspace package as seen by the checks.
#[derive(Debug, Clone)]
pub struct Package {
    /// Package name.
    pub name: String,
    /// Directory of its manifest.
    pub dir: PathBuf,
    /// Names of the workspace packages it depends on (all dependency kinds).
    pub workspace_deps: Vec<String>,
    /// Whether it has a library target.
    pub is_lib: bool,
}

/// Read the workspace packages with `cargo metadata --no-deps`.
///
/// # Errors
/// A message when cargo cannot be run or its output cannot be parsed.
pub fn workspace_packages(root: &Path) -> Result<Vec<Package>, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(root)
        .output()
        .map_err(|e| format!("cannot run cargo metadata: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let v: Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("cargo metadata output: {e}"))?;
    let pkgs = v["packages"].as_array().cloned().unwrap_or_default();
    let names: Vec<String> = pkgs
        .iter()
        .filter_map(|p| p["name"].as_str().map(str::to_string))
        .collect();
    Ok(pkgs
        .iter()
        .map(|p| {
            let deps = p["dependencies"].as_array().cloned().unwrap_or_default();
            let manifest = PathBuf::from(p["manifest_path"].as_str().unwrap_or(""));
            Package {
                name: p["name"].as_str().unwrap_or("").to_string(),
                dir: manifest.parent().map(Path::to_path_buf).unwrap_or_default(),
                workspace_deps: deps
                    .iter()
                    .filter_map(|d| d["name"].as_str())
                    .filter(|n| names.iter().any(|m| m == n))
                    .map(str::to_string)
                    .collect(),
                is_lib: p["targets"]
                    .as_array()
                    .map(|t| {
                        t.iter().any(|t| {
                            t["kind"]
                                .as_array()
                                .is_some_and(|k| k.iter().any(|k| k == "lib"))
                        })
                    })
                    .unwrap_or(false),
            }
        })
        .collect())
}

/// The invariants on a list of packages; returns every violation.
pub fn check_packages(pkgs: &[Package]) -> Vec<String> {
    let mut bad = Vec::new();
    for p in pkgs {
        if LEAVES.contains(&p.name.as_str()) && !p.workspace_deps.is_empty() {
            bad.push(format!(
                "{} must not depend on workspace crates, depends on {:?}",
                p.name, p.workspace_deps
            ));
        }
        if p.workspace_deps.iter().any(|d| d == "xtask") {
            bad.push(format!("{} depends on xtask", p.name));
        }
        if MODELS.contains(&p.name.as_str()) {
            for d in &p.workspace_deps {
                if CONTROLLERS.contains(&d.as_str()) {
                    bad.push(format!(
                        "model crate {} depends on controller crate {d}",
                        p.name
                    ));
                }
            }
        }
        if p.is_lib && p.name != "xtask" {
            let readme = p.dir.join("README.md");
            let lib = std::fs::read_to_string(p.dir.join("src/lib.rs")).unwrap_or_default();
            if !readme.exists() {
                bad.push(format!("{} has no README.md", p.name));
            }
            if !lib.contains("#![doc = include_str!(\"../README.md\")]") {
                bad.push(format!(
                    "{}: src/lib.rs must start with #![doc = include_str!(\"../README.md\")]",
                    p.name
                ));
            }
        }
    }
    bad
}

/// The DAG table of `ARCHITECTURE.md` (lines `crate  dep, dep` after the header line
/// starting with `crate` and containing `depends on`, up to the closing fence; `—` for none)
/// must list exactly the workspace dependencies `cargo metadata` reports.
pub fn check_documented_dag(architecture: &str, pkgs: &[Package]) -> Vec<String> {
    let mut bad = Vec::new();
    let mut lines = architecture.lines();
    if !lines
        .by_ref()
        .any(|l| l.starts_with("crate ") && l.contains("depends on"))
    {
        return vec!["ARCHITECTURE.md has no crate DAG table".to_string()];
    }
    let mut documented = std::collections::BTreeMap::new();
    for l in lines.take_while(|l| !l.starts_with("```")) {
        let mut parts = l.splitn(2, char::is_whitespace);
        let name = parts.next().unwrap_or("").trim();
        let rest = parts.next().unwrap_or("").trim();
        let deps: std::collections::BTreeSet<String> = if name == "xtask" || rest == "—" {
            Default::default()
        } else {
            rest.split(',').map(|d| d.trim().to_string()).collect()
        };
        documented.insert(name.to_string(), deps);
    }
    for p in pkgs.iter().filter(|p| p.name != "xtask") {
        let real: std::collections::BTreeSet<String> = p
            .workspace_deps
            .iter()
            .filter(|d| d.as_str() != "xtask")
            .cloned()
            .collect();
        match documented.get(&p.name) {
            None => bad.push(format!("ARCHITECTURE.md DAG does not list {}", p.name)),
            Some(d) if *d != real => bad.push(format!(
                "ARCHITECTURE.md DAG says {} depends on {d:?}, cargo metadata says {real:?}",
                p.name
            )),
            Some(_) => {}
        }
    }
    bad
}

/// Tracked files that look like gait data (must never be committed).
pub fn tracked_gait_data(root: &Path) -> Vec<String> {
    let Ok(out) = Command::new("git")
        .args(["ls-files"])
        .current_dir(root)
        .output()
    else {
        return Vec::new();
    };
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| {
            let lower = l.to_ascii_lowercase();
            lower.contains("winter-appendix")
                || lower.contains("winter-natural")
                || (lower.ends_with(".csv")
                    && [
                        "a1.csv",
                        "a3.csv",
                        "a4.csv",
                        "a5.csv",
                        "a7.csv",
                        "angles.csv",
                    ]
                    .iter()
                    .any(|n| lower.ends_with(&format!("/{n}")) || lower == *n))
        })
        .map(str::to_string)
        .collect()
}

/// The workspace root (parent of `xtask/`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// Experiment code wires, the libraries compute: the violations in one source file of
/// `xtask/src/chapters/` (`name` for the messages). Flags the step-by-step ODE API
/// (`stepper(`, `Stepper`, `.step()`), a hand-written integrator (`fn rk4`, `fn euler`, an
/// RK4 update `… 6.0 * (k1 …`), and a
/// walk loop: a `for`/`while`/`loop` whose body applies a stride or a map (`.stride(`,
/// `stride_from(`, `simulate_stride(`, `.apply(`) and assigns a variable declared before the
/// loop (`x = …`, the state carried to the next pass). Loops of independent evaluations
/// (accumulating with `+=`, pushing results) are wiring and pass.
pub fn check_experiment_code(name: &str, source: &str) -> Vec<String> {
    let mut bad = Vec::new();
    let lines: Vec<&str> = source.lines().collect();
    let indent = |l: &str| l.len() - l.trim_start().len();
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        if t.starts_with("//") {
            continue;
        }
        for pat in [
            "stepper(",
            "Stepper",
            ".step()",
            "fn rk4",
            "fn euler",
            "6.0 * (k1",
        ] {
            if t.contains(pat) {
                bad.push(format!(
                    "{name}:{}: `{pat}`: integration loops belong in the libraries",
                    i + 1
                ));
            }
        }
        if !["for ", "while ", "loop {"]
            .iter()
            .any(|k| t.starts_with(k))
        {
            continue;
        }
        // the loop body: the following lines indented deeper than the header
        let body: Vec<&str> = lines[i + 1..]
            .iter()
            .take_while(|b| b.trim().is_empty() || indent(b) > indent(l))
            .copied()
            .collect();
        let applies = body.iter().any(|b| {
            [".stride(", "stride_from(", "simulate_stride(", ".apply("]
                .iter()
                .any(|p| b.contains(p))
        });
        let declared_before: Vec<&str> = lines[..i]
            .iter()
            .filter_map(|b| b.trim_start().strip_prefix("let mut "))
            .filter_map(|r| r.split([' ', ':', '=']).next())
            .collect();
        let carries = body.iter().any(|b| {
            b.split("=>")
                .last()
                .unwrap_or(b)
                .trim_start()
                .split_once(" = ")
                .is_some_and(|(lhs, _)| declared_before.contains(&lhs.trim()))
        });
        if applies && carries {
            bad.push(format!(
                "{name}:{}: a walk loop (strides carried from pass to pass): use the \
                 library's walker analyses (gait_limit_cycle::{{walk, trial, Walk, …}})",
                i + 1
            ));
        }
    }
    bad
}

/// Run every check; `Err` lists the violations.
///
/// # Errors
/// One line per violated invariant.
pub fn run() -> Result<(), Vec<String>> {
    let root = workspace_root();
    let pkgs = workspace_packages(&root).map_err(|e| vec![e])?;
    let mut bad = check_packages(&pkgs);
    for p in &pkgs {
        if p.name == "xtask" {
            continue;
        }
        for lic in ["LICENSE-MIT", "LICENSE-APACHE"] {
            let copy = p.dir.join(lic);
            if copy.exists() && std::fs::read(&copy).ok() != std::fs::read(root.join(lic)).ok() {
                bad.push(format!("{}/{lic} differs from the root {lic}", p.name));
            }
        }
    }
    let arch = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap_or_default();
    bad.extend(check_documented_dag(&arch, &pkgs));
    for f in tracked_gait_data(&root) {
        bad.push(format!("gait data must not be committed: {f}"));
    }
    let chapters = root.join("xtask/src/chapters");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&chapters)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.sort();
    for f in files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "rs"))
    {
        let src = std::fs::read_to_string(f).unwrap_or_default();
        let name = f.strip_prefix(&root).unwrap_or(f).display().to_string();
        bad.extend(check_experiment_code(&name, &src));
    }
    if bad.is_empty() { Ok(()) } else { Err(bad) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pkg(name: &str, deps: &[&str]) -> Package {
        Package {
            name: name.into(),
            dir: PathBuf::new(),
            workspace_deps: deps.iter().map(|s| s.to_string()).collect(),
            is_lib: false,
        }
    }

    #[test]
    fn documented_dag_must_match() {
        let doc = "x\n```text\ncrate   depends on\na       —\nb       a, c\nxtask   all\n```\n";
        let ok = [pkg("a", &[]), pkg("b", &["c", "a"])];
        assert!(check_documented_dag(doc, &ok).is_empty());
        let wrong = [pkg("a", &["b"]), pkg("b", &["a"]), pkg("d", &[])];
        assert_eq!(check_documented_dag(doc, &wrong).len(), 3);
    }

    #[test]
    fn walk_loops_and_steppers_in_experiment_code_are_found() {
        let walk = "fn f() {\n    let mut z = z0;\n    for _ in 0..5 {\n        match map.apply(&z, false)? {\n            Step { z: n, .. } => z = n,\n            _ => {}\n        }\n    }\n}\n";
        assert_eq!(check_experiment_code("a.rs", walk).len(), 1);
        let sum = "fn f() {\n    let mut v = 0.0;\n    for zk in &orbit {\n        let s = w.stride_from(zk, 0.0)?;\n        v += s.speed;\n    }\n}\n";
        assert!(check_experiment_code("b.rs", sum).is_empty());
        let step = "fn f() {\n    let o = s.step()?;\n}\n";
        assert_eq!(check_experiment_code("c.rs", step).len(), 1);
    }

    #[test]
    fn violations_are_found() {
        let bad = check_packages(&[
            pkg("phs-core", &["screw-zmp"]),
            pkg("vsa-designs", &["vsa-control"]),
            pkg("hexapod-cpg", &["xtask"]),
            pkg("vsa-control", &["vsa-designs", "phs-core"]),
        ]);
        assert_eq!(bad.len(), 3, "{bad:?}");
    }
}
