//! Pictures compared with references: the comparison and golden harness on synthetic images
//! (`output::compare`, `output::golden`), and golden frames of the drawing primitives and of
//! every mode against the references in tests/golden/ (`support` holds the adapter policy and
//! `UPDATE_GOLDEN=1`). One test binary; tests/README.md says where a new test goes.

#[path = "../cli_support/mod.rs"]
mod cli_support;

mod compare;
mod modes;
mod primitives;
mod support;
