//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The root of the shared third-party data: `$MEDIALMARK_DATA`, else `../shared/data` beside the
/// repository. `None` (with the reason printed) when it is absent, so data tests can skip.
pub fn data_root() -> Option<PathBuf> {
    let root = std::env::var_os("MEDIALMARK_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data"));
    if root.is_dir() {
        Some(root)
    } else {
        eprintln!(
            "skipping: shared data not found at {} (set MEDIALMARK_DATA)",
            root.display()
        );
        None
    }
}

/// Sorted files with extension `ext` in `dir`.
pub fn files_in(dir: &std::path::Path, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext)))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The seed the property tests draw their cases from: `PROPTEST_RNG_SEED` when set (a number,
/// e.g. `PROPTEST_RNG_SEED=$RANDOM` to explore new cases), else a fixed one, so that a run, CI's
/// included, tests the same cases every time and passes or fails on the code alone.
pub fn proptest_seed() -> proptest::test_runner::RngSeed {
    use proptest::test_runner::{Config, RngSeed};
    match Config::default().rng_seed {
        RngSeed::Random => RngSeed::Fixed(20_261_222),
        fixed => fixed,
    }
}
