//! Exact intersection tests: whether a mesh intersects itself (segments crossing in 2D, an
//! edge piercing a triangle in 3D), decided with exact orientation predicates so rounding
//! never hides or invents an intersection.

mod edge_face_grid;
mod edge_triangle_intersect;
mod has_intersections;
mod predicates;
mod segment_segment_intersect;

pub use edge_triangle_intersect::edge_triangle_intersect;
pub use has_intersections::has_intersections;
pub use predicates::{orient2d, orient3d};
pub use segment_segment_intersect::segment_segment_intersect;
