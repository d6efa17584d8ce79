//! The mathematics (`so3`, `se3`): maps, representations, interpolation, metrics and averages,
//! against properties, hard cases and SciPy references (tests/data/, made by scripts/). One test
//! binary, one module per topic; tests/README.md says where a new test goes.

mod average;
mod interp;
mod maps;
mod metrics;
mod reference;
mod representations;
mod se3;
