//! Integration tests of the public Rust API: one binary, one module per concern.
mod mesh;
mod scalar;
