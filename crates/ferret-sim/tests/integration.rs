//! The crate's integration tests, as one test binary: each `tests/*.rs`
//! file is a module of this crate root (`autotests = false` and one
//! `[[test]]` target in Cargo.toml). Why one binary: every test binary
//! links all of the crate's dependencies, and CI, on 2 cores, links one
//! binary per crate instead of one per file. A new test file is a `mod`
//! line below.

// Helpers shared by the files below, declared once.
mod common;
mod generate_support;

mod accepted;
mod approach;
mod coverage;
mod coverage_e2e;
mod default_strategy;
mod determinism;
mod docs;
mod errors;
mod floors;
mod generate;
mod generate_houses;
mod generate_relations;
mod generate_series1;
mod generate_series2;
mod geometry;
mod hostile;
mod montecarlo;
mod path_costs;
mod primitives;
mod relations;
mod scenario_files;
mod scenarios;
mod sight;
mod validation;
