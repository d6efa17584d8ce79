//! Command-line arguments -> validated jobs.
