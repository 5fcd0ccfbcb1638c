//! Integration tests of the public Rust API: one binary, one module per concern.
mod barrier;
mod linalg;
mod scalar;
mod verify;
