//! Runs a validated job: scene -> draw -> render -> output.
