//! Running experiments and writing the outputs of a run.

use std::path::Path;

use rayon::prelude::*;

use super::report::{ExperimentOutput, artefact_path, claims_json, index_html, report_md};
use super::{Ctx, HarnessError, Result, io};
use crate::chapters::Experiment;

/// Run `experiments` (in parallel, results in registry order). Every experiment
/// is deterministic on its own, so the outputs do not depend on the thread count.
///
/// # Errors
/// The first failing experiment's error (in registry order); nothing is written.
pub fn run(ctx: &Ctx, experiments: &[Experiment]) -> Result<Vec<ExperimentOutput>> {
    let results: Vec<Result<ExperimentOutput>> = experiments
        .par_iter()
        .map(|e| {
            let t0 = std::time::Instant::now();
            let part = (e.run)(ctx)?;
            Ok(ExperimentOutput {
                wall_seconds: t0.elapsed().as_secs_f64(),
                id: e.id.to_string(),
                chapter: e.chapter,
                title: e.title.to_string(),
                part,
            })
        })
        .collect();
    results.into_iter().collect()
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

/// Write the outputs of a run below `dir`, each file atomically. Names must be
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
