//! The four candidate pairs a broad phase reports, named as in IPC Toolkit.

/// Two vertices whose boxes overlap (codimensional vertices only); `vertex0_id < vertex1_id`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct VertexVertexCandidate {
    /// The smaller vertex index.
    pub vertex0_id: usize,
    /// The larger vertex index.
    pub vertex1_id: usize,
}

/// An edge and a vertex not on it whose boxes overlap.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct EdgeVertexCandidate {
    /// Row of the edge in the edge list.
    pub edge_id: usize,
    /// Index of the vertex.
    pub vertex_id: usize,
}

/// Two edges without a common vertex whose boxes overlap; `edge0_id < edge1_id`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct EdgeEdgeCandidate {
    /// The smaller edge row.
    pub edge0_id: usize,
    /// The larger edge row.
    pub edge1_id: usize,
}

/// A face and a vertex not on it whose boxes overlap.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FaceVertexCandidate {
    /// Row of the face in the face list.
    pub face_id: usize,
    /// Index of the vertex.
    pub vertex_id: usize,
}
