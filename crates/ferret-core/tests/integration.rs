//! The crate's integration tests, as one test binary: each `tests/*.rs`
//! file is a module of this crate root (`autotests = false` and one
//! `[[test]]` target in Cargo.toml). Why one binary: every test binary
//! links all of the crate's dependencies, and CI, on 2 cores, links one
//! binary per crate instead of one per file. A new test file is a `mod`
//! line below.

// Helpers shared by the files below, declared once.
mod common;

mod adapt;
mod answer;
mod checker_agrees;
mod coverage;
mod errors;
mod exact;
mod exact_brute;
mod index;
mod lookahead;
mod margin;
mod noise;
mod paper;
mod paths;
mod readme;
mod relations;
mod robustness;
mod search;
mod steady;
mod strategies;
mod table1;
mod trace;
mod where_prior;
