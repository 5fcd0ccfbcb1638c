//! Squared distances between mesh primitives, their distance types, and the edge-edge
//! mollifier, each generic over the scalar with handwritten f64 gradients and Hessians.
//!
//! All distances are **squared**; derivatives are with respect to the row-flattened vertices.

mod edge_edge_cross_squarednorm;
mod edge_edge_distance_type;
mod edge_edge_mollifier;
mod mollifier;
mod stencil;

pub use edge_edge_cross_squarednorm::{
    EdgeEdgeCrossSquaredNorm, edge_edge_cross_squarednorm, edge_edge_cross_squarednorm_gradient,
    edge_edge_cross_squarednorm_hessian,
};
pub use edge_edge_distance_type::{
    EDGE_EDGE_PARALLEL_THRESHOLD, EdgeEdgeDistanceType, edge_edge_distance_type,
    edge_edge_parallel_distance_type,
};
pub use edge_edge_mollifier::{
    EdgeEdgeMollifier, edge_edge_mollifier, edge_edge_mollifier_gradient,
    edge_edge_mollifier_hessian, edge_edge_mollifier_threshold,
};
pub use mollifier::{Mollifier, mollifier, mollifier_derivative, mollifier_second_derivative};
