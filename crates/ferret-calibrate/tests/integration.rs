//! The crate's integration tests, as one test binary: each `tests/*.rs`
//! file is a module of this crate root (`autotests = false` and one
//! `[[test]]` target in Cargo.toml). Why one binary: every test binary
//! links all of the crate's dependencies, and CI, on 2 cores, links one
//! binary per crate instead of one per file. A new test file is a `mod`
//! line below.

mod chosen;
mod docs;
mod simulated;
mod synthetic;
mod unique;
