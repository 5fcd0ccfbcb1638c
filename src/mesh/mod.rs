//! Collision meshes: vertices, edges and faces with the adjacency, areas and codimensional
//! elements the broad phase, collision sets and potentials need; planes as obstacles; mesh
//! files (PLY, OBJ, CSV) and generated meshes for tests and benchmarks.
//!
//! Vertex positions are flat row-major slices `&[f64]` of length `num_vertices * dim`
//! (`x0, y0, z0, x1, ...`), the layout of gradients and of numpy `(N, d)` C-order arrays.
//! Edges are `[usize; 2]`, faces `[usize; 3]`, tetrahedra `[usize; 4]`.

mod adjacency;
mod areas;
mod collision_mesh;
mod edges;
pub mod generate;
pub mod io;
mod plane;
mod points;
mod tetrahedra_boundary_faces;
mod world_bbox_diagonal_length;

pub use adjacency::Adjacency;
pub use collision_mesh::CollisionMesh;
pub use edges::edges;
pub use io::{TriangleMesh, read_mesh};
pub use plane::Plane;
pub(crate) use points::check_indices;
pub use points::{check_dim, check_positions, point};
pub use tetrahedra_boundary_faces::tetrahedra_boundary_faces;
pub use world_bbox_diagonal_length::world_bbox_diagonal_length;
