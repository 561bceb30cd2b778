//! The crate's integration tests, as one test binary: each `tests/*.rs`
//! file is a module of this crate root (`autotests = false` and one
//! `[[test]]` target in Cargo.toml). Why one binary: every test binary
//! links all of the crate's dependencies, and CI, on 2 cores, links one
//! binary per crate instead of one per file. A new test file is a `mod`
//! line below.

mod check_engine_agree;
mod check_fuzz;
mod check_render;
mod check_resolve;
mod check_table;
mod language_doc;
mod limits;
mod paper_domain;
mod parse_accept;
mod parse_reject;
mod print_roundtrip;
mod relations;
mod render;
mod sensor;
mod target;
mod where_prior;
