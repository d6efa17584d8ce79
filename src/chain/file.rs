//! Chains from TOML files.
