//! Integration tests of the public Rust API: one binary, one module per concern.
mod broad_phase;
mod scalar;
