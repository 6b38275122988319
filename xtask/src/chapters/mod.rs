//! The registry of experiments, one module per part of the report.
//!
//! An [`Experiment`] is a named function `fn(&Ctx) -> Result<ChapterPart>`.
//! To add one: write it in the chapter's module and list it in that module's
//! `experiments()`; [`registry`] collects them all in report order. Each
//! experiment must be deterministic (same result bitwise for any thread count)
//! and, in quick mode, take a few seconds at most (it runs inside `cargo test`).

use crate::harness::{ChapterPart, Ctx, Result};

pub mod ch1;
pub mod ch2;
pub mod ch2_compliant;
pub mod ch2_hexapod;
pub mod ch2_hexapod_knee;
pub mod ch2_hexapod_study;
pub mod ch5;
pub mod ch6;
pub mod integrators;
pub mod phs;
pub mod vsa;

/// One registered experiment of the report.
#[derive(Debug, Clone, Copy)]
pub struct Experiment {
    /// Stable id, `chN.<artefact>` (e.g. `ch4.fig_4_2_power_continuity`); used for
    /// the snapshot names.
    pub id: &'static str,
    /// Chapter of the report.
    pub chapter: u32,
    /// One-line title.
    pub title: &'static str,
    /// The computation.
    pub run: fn(&Ctx) -> Result<ChapterPart>,
}

/// Every experiment, in report order (chapter, then registration order).
pub fn registry() -> Vec<Experiment> {
    let mut all = Vec::new();
    all.extend(ch1::experiments());
    all.extend(ch2::experiments());
    all.extend(ch2_compliant::experiments());
    all.extend(ch2_hexapod::experiments());
    all.extend(ch2_hexapod_knee::experiments());
    all.extend(ch2_hexapod_study::experiments());
    all.extend(phs::experiments());
    all.extend(integrators::experiments());
    all.extend(vsa::experiments());
    all.extend(ch5::experiments());
    all.extend(ch6::experiments());
    // Chapter modules register here (keep one line per module):
    all.sort_by_key(|e| e.chapter);
    all
}

/// The experiments of the chosen chapters (all when `chapters` is empty).
pub fn select(chapters: &[u32]) -> Vec<Experiment> {
    registry()
        .into_iter()
        .filter(|e| chapters.is_empty() || chapters.contains(&e.chapter))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_unique_and_prefixed_by_chapter() {
        let r = registry();
        for (i, e) in r.iter().enumerate() {
            assert!(
                e.id.starts_with(&format!("ch{}.", e.chapter)),
                "{} must start with ch{}.",
                e.id,
                e.chapter
            );
            assert!(r[..i].iter().all(|o| o.id != e.id), "duplicate id {}", e.id);
        }
    }
}
