//! The simulator's volumetric side: tetrahedral meshes ([`TetMesh`]), hyperelastic materials
//! ([`material`]), their energy assembled over a mesh ([`ElasticPotential`]), and the
//! implicit-Euler IPC simulator ([`Simulator`], [`solver`]).
//!
//! Positions are flat row-major `&[f64]` of length `3 * num_vertices` (`x0, y0, z0, x1, ...`),
//! as everywhere in the crate; a tetrahedron is `[usize; 4]` with positive signed volume
//! $\frac16 (x_1 - x_0) \cdot ((x_2 - x_0) \times (x_3 - x_0)) > 0$.

pub mod elasticity;
pub mod material;
pub mod solver;
pub mod tet_mesh;
pub mod vertex_repulsion;

pub use elasticity::{ElasticParameters, ElasticPotential, ParameterGradient, ParameterJacobian};
pub use material::{Lame, Material, MaterialModel};
pub use solver::{BarrierStiffness, Gradients, Rollout, Simulator, SolverOptions, StepDiagnostics, StepRecordData};
pub use tet_mesh::{BoundarySurface, TetMesh};
pub use vertex_repulsion::{PairRepulsion, RepulsionPair, VertexRepulsion};
