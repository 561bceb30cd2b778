//! The crate's integration tests, as one test binary: each `tests/*.rs`
//! file is a module of this crate root (`autotests = false` and one
//! `[[test]]` target in Cargo.toml). Why one binary: every test binary
//! links all of the crate's dependencies, and CI, on 2 cores, links one
//! binary per crate instead of one per file. A new test file is a `mod`
//! line below.

// Helpers shared by the files below, declared once.
mod common;

mod architecture;
mod architecture_issue10;
mod calibrate;
mod cli;
mod eval;
mod explain;
mod generated;
mod limits;
mod mcap;
mod run;
mod serve;
mod solve;
