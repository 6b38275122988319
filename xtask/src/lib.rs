//! The reproduction harness of via-locomotion (see `xtask/README.md`).
//!
//! `cargo xtask reproduce` runs every registered experiment of the report
//! (D5.1) and writes claims, figures, data and a report. The library part exists
//! so that the snapshot tests (`xtask/tests/snapshots.rs`) can run the same
//! experiments in quick mode.
#![deny(missing_docs)]

pub mod browser;
pub mod chapters;
pub mod harness;
pub mod tidy;

/// The examples of the repository README, compiled and run as doctests (only under
/// `cfg(doctest)`, so that a packaged xtask, which has no repository README, still builds).
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
mod readme_examples {}
