"""Type stubs of ``diffipc._core``, the Rust extension (re-exported by ``diffipc``).

Conventions (as in IPC Toolkit 1.6.1): every distance ``d`` or ``s`` is a *squared*
distance, in the squared units of the positions; ``dhat``, ``dmin`` and ``min_distance``
are (unsquared) distances in the units of the positions. Derivatives are with respect to
the row-flattened stencil (x0, y0, z0, x1, ...), or the row-flattened vertices of the mesh
(length ``ndof = num_vertices * dim``). Positions are (num_vertices, dim) arrays, dim 2 or
3, any real dtype and memory order; indices are int32 or int64. Hessians of potentials are
``scipy.sparse.csc_matrix``. Bad input raises ``ValueError`` (or ``TypeError``) naming the
argument. Long calls release the GIL. Every class pickles.

Potentials: barrier ``B(x) = kappa * sum_k w_k m_k(x) b(s_k(x) - dmin^2, s_hat)`` with
``s_hat = dhat (dhat + 2 dmin)`` (units of b times kappa); lagged friction
``D(v) = sum_k w_k lambda_k mu_k f0(|T_k^T v_rel,k|)`` with ``f0`` of width ``eps_v`` (a
speed, or a displacement per step), ``lambda_k = -kappa b'(s - dmin^2, s_hat) 2 sqrt(s)``.
"""

import os
from collections.abc import Sequence
from typing import Any, ClassVar, Union

import numpy as np
import scipy.sparse
from numpy.typing import ArrayLike, NDArray

__version__: str
"""The package version."""

Barrier = Union["ClampedLogBarrier", "NormalizedClampedLogBarrier", "ClampedLogSqBarrier", "CubicBarrier", "TwoStageBarrier"]
"""Any barrier function object: ``b(d, dhat)`` of a squared distance ``d``."""

class AdditiveCCD:
    """Additive CCD (Li et al. 2021): conservative advancement with a lower bound on the distance.
    Each step advances by `conservative_rescaling` times the time the distance bound certifies;
    the search stops once the gap falls below (1 - conservative_rescaling) times its initial
    value, or after `max_iterations` steps (reporting the time reached: conservative). Every
    method returns (is_colliding, toi): toi never later than the true time of impact, so a
    head-on approach reports conservative_rescaling times it; (False, tmax) when no impact."""
    DEFAULT_CONSERVATIVE_RESCALING: ClassVar[float]
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def conservative_rescaling(self) -> float:
        """Fraction of the certified step taken, in (0, 1) (ipctk also takes 1: no margin for rounding)."""
    @conservative_rescaling.setter
    def conservative_rescaling(self, value: float) -> None: ...
    def edge_edge_ccd(self, ea0_t0: ArrayLike, ea1_t0: ArrayLike, eb0_t0: ArrayLike, eb1_t0: ArrayLike, ea0_t1: ArrayLike, ea1_t1: ArrayLike, eb0_t1: ArrayLike, eb1_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0) -> tuple[bool, float]:
        """Two edges, 3D: (is_colliding, toi)."""
    @property
    def max_iterations(self) -> int:
        """Steps after which the search stops with a conservative impact (-1: no limit)."""
    @max_iterations.setter
    def max_iterations(self, value: int) -> None: ...
    def point_edge_ccd(self, p_t0: ArrayLike, e0_t0: ArrayLike, e1_t0: ArrayLike, p_t1: ArrayLike, e0_t1: ArrayLike, e1_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0) -> tuple[bool, float]:
        """A point and an edge, 2D or 3D: (is_colliding, toi)."""
    def point_point_ccd(self, p0_t0: ArrayLike, p1_t0: ArrayLike, p0_t1: ArrayLike, p1_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0) -> tuple[bool, float]:
        """Two points, 2D or 3D: (is_colliding, toi)."""
    def point_triangle_ccd(self, p_t0: ArrayLike, t0_t0: ArrayLike, t1_t0: ArrayLike, t2_t0: ArrayLike, p_t1: ArrayLike, t0_t1: ArrayLike, t1_t1: ArrayLike, t2_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0) -> tuple[bool, float]:
        """A point and a triangle, 3D: (is_colliding, toi)."""
    def __init__(self, max_iterations: int = 10000000, conservative_rescaling: float = 0.9) -> None: ...

class BarrierPotential:
    """The barrier potential $B(x) = \\kappa \\sum_k w_k m_k(x)\\, b(d_k(x) - d_{min}^2, \\hat s)$ over a
    collision set, with $\\hat s = \\hat d (\\hat d + 2 d_{min})$ and $m_k$ the edge-edge mollifier
    (1 for other types). `dhat` is a distance; $d_k$ are squared distances."""
    def __call__(self, collisions: Collisions, mesh: CollisionMesh, vertices: ArrayLike) -> float:
        """Call self as a function."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def barrier(self) -> Barrier:
        """The barrier function b."""
    @property
    def derivatives(self) -> Derivatives:
        """Which derivatives the gradient and Hessian use."""
    @property
    def dhat(self) -> float:
        """The activation distance."""
    def gradient(self, collisions: Collisions, mesh: CollisionMesh, vertices: ArrayLike) -> NDArray[np.float64]:
        """The gradient of B, length ndof (row-flattened vertices)."""
    def hessian(self, collisions: Collisions, mesh: CollisionMesh, vertices: ArrayLike, project_hessian_to_psd: PSDProjectionMethod = ...) -> scipy.sparse.csc_matrix:
        """The Hessian of B as a scipy.sparse.csc_matrix (ndof x ndof), each collision's local
        Hessian projected by `project_hessian_to_psd` (NONE, CLAMP or ABS) before assembly."""
    @property
    def stiffness(self) -> float:
        """The barrier stiffness kappa."""
    def __init__(self, dhat: float, stiffness: float = 1.0, barrier: Barrier | None = None, derivatives: Derivatives = ...) -> None: ...

class BroadPhaseMethod:
    """The broad-phase method: which pairs of inflated (swept) boxes overlap. Every method gives
    the same candidates; they differ in speed."""
    BRUTE_FORCE: ClassVar[BroadPhaseMethod]
    BVH: ClassVar[BroadPhaseMethod]
    HASH_GRID: ClassVar[BroadPhaseMethod]
    SPATIAL_HASH: ClassVar[BroadPhaseMethod]
    SWEEP_AND_PRUNE: ClassVar[BroadPhaseMethod]
    SWEEP_AND_TINIEST_QUEUE: ClassVar[BroadPhaseMethod]
    ALL: ClassVar[list[BroadPhaseMethod]]
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as `getattr(cls, name)`: unpickles to the member itself."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def name(self) -> str:
        """The member's name."""

class Candidates:
    """The candidate pairs of a collision mesh whose inflated (or swept) boxes overlap."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __getstate__(self) -> dict[str, Any]:
        """The compact state pickling stores: the four (n, 2) int64 arrays of `to_array`."""
    def __len__(self, /) -> int:
        """Return len(self)."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def __setstate__(self, state: dict[str, Any]) -> None:
        """Restores the state `__getstate__` returned (checked: ids in range, finite data)."""
    def build(self, mesh: CollisionMesh, vertices_t0: ArrayLike, vertices_t1: ArrayLike | None = None, inflation_radius: float = 0.0, broad_phase_method: BroadPhaseMethod | None = None, broad_phase: object | None = None) -> None:
        """Finds the candidates of `mesh` at `vertices_t0`, or swept from `vertices_t0` to
        `vertices_t1`, with boxes inflated by `inflation_radius` (same units as positions)."""
    def clear(self) -> None:
        """Removes every candidate."""
    def compute_collision_free_stepsize(self, mesh: CollisionMesh, vertices_t0: ArrayLike, vertices_t1: ArrayLike, min_distance: float = 0.0, narrow_phase_ccd: TightInclusionCCD | AdditiveCCD | None = None) -> float:
        """The earliest time of impact over these candidates (built on swept boxes inflated by at
        least `min_distance / 2`), 1.0 if there is none: a collision-free step size. The start
        state is assumed intersection free, as in IPC Toolkit (the free function
        `compute_collision_free_stepsize` checks it)."""
    @property
    def ee_candidates(self) -> list[EdgeEdgeCandidate]:
        """Edge-edge candidates."""
    def empty(self) -> bool:
        """Whether there is no candidate."""
    @property
    def ev_candidates(self) -> list[EdgeVertexCandidate]:
        """Edge-vertex candidates."""
    @property
    def fv_candidates(self) -> list[FaceVertexCandidate]:
        """Face-vertex candidates."""
    def is_step_collision_free(self, mesh: CollisionMesh, vertices_t0: ArrayLike, vertices_t1: ArrayLike, min_distance: float = 0.0, narrow_phase_ccd: TightInclusionCCD | AdditiveCCD | None = None) -> bool:
        """Whether no candidate may come within `min_distance` during the step (the start state
        assumed intersection free, as in `compute_collision_free_stepsize` of this class)."""
    def to_array(self, kind: str) -> NDArray[np.int64]:
        """The candidates of one type (`"vv"`, `"ev"`, `"ee"` or `"fv"`) as an (n, 2) int64 array
        of element ids, in canonical (sorted) order; faster than the lists of objects."""
    @property
    def vv_candidates(self) -> list[VertexVertexCandidate]:
        """Vertex-vertex candidates."""
    def __init__(self) -> None: ...

class ClampedLogBarrier:
    """Clamped log barrier (Li et al. 2020): b(d) = -(d - dhat)^2 ln(d / dhat) on 0 < d < dhat, 0 beyond, +inf at d <= 0."""
    def __call__(self, d: float, dhat: float) -> float:
        """Call self as a function."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def first_derivative(self, d: ArrayLike, dhat: float) -> float:
        """db/dd."""
    def second_derivative(self, d: ArrayLike, dhat: float) -> float:
        """d^2b/dd^2."""
    def units(self, dhat: float) -> float:
        """The units of the barrier's value for this dhat (scales the barrier stiffness)."""
    def __init__(self) -> None: ...

class ClampedLogSqBarrier:
    """Clamped log-squared barrier (Huang et al. 2024): b(d) = (d - dhat)^2 ln^2(d / dhat) on 0 < d < dhat, 0 beyond."""
    def __call__(self, d: float, dhat: float) -> float:
        """Call self as a function."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def first_derivative(self, d: ArrayLike, dhat: float) -> float:
        """db/dd."""
    def second_derivative(self, d: ArrayLike, dhat: float) -> float:
        """d^2b/dd^2."""
    def units(self, dhat: float) -> float:
        """The units of the barrier's value for this dhat (scales the barrier stiffness)."""
    def __init__(self) -> None: ...

class CollisionMesh:
    """A surface (or 2D curve) mesh on which collisions are computed: rest positions (|V| x dim,
    dim 2 or 3), edges (|E| x 2) and faces (|F| x 3, empty in 2D), with adjacency, vertex and
    edge areas, codimensional elements and planes (half-space obstacles)."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as `CollisionMesh._from_state(state)`: the rest positions, edges, faces,
        planes and the map to the full mesh."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @staticmethod
    def _from_state(state: dict[str, Any]) -> CollisionMesh:
        """The mesh a `__reduce__` state describes (checked as the constructors check)."""
    @staticmethod
    def build_from_full_mesh(full_rest_positions: ArrayLike, edges: ArrayLike, faces: ArrayLike) -> CollisionMesh:
        """A collision mesh of the surface of a full mesh: only the vertices its edges and faces
        use are kept; `vertices(full_positions)` maps full-mesh positions onto it."""
    @property
    def codim_edges(self) -> NDArray[np.int64]:
        """Edges in no face."""
    @property
    def codim_vertices(self) -> NDArray[np.int64]:
        """Vertices in no edge and no face."""
    @property
    def dim(self) -> int:
        """2 or 3."""
    @property
    def edge_areas(self) -> NDArray[np.float64]:
        """Per-edge areas (a third of the incident face areas, or the length of a free edge)."""
    @property
    def edges(self) -> NDArray[np.int64]:
        """Edges, |E| x 2 vertex indices."""
    @property
    def faces(self) -> NDArray[np.int64]:
        """Faces, |F| x 3 vertex indices."""
    @property
    def faces_to_edges(self) -> NDArray[np.int64]:
        """For each face, the indices of its three edges (corner j to corner j+1)."""
    @staticmethod
    def from_tetrahedra(rest_positions: ArrayLike, tetrahedra: ArrayLike) -> CollisionMesh:
        """The collision mesh of the boundary of a tetrahedral mesh (faces oriented outward)."""
    @property
    def full_num_vertices(self) -> int:
        """Number of vertices of the full mesh it was built from."""
    def map_displacements(self, full_displacements: ArrayLike) -> NDArray[np.float64]:
        """The collision mesh's displacements from full-mesh displacements."""
    @property
    def ndof(self) -> int:
        """Degrees of freedom, num_vertices * dim."""
    @property
    def num_edges(self) -> int:
        """Number of edges."""
    @property
    def num_faces(self) -> int:
        """Number of faces."""
    @property
    def num_vertices(self) -> int:
        """Number of vertices of the collision mesh."""
    @property
    def planes(self) -> list[tuple[list[float], list[float]]]:
        """Planes as a list of (origin, unit normal)."""
    @property
    def rest_positions(self) -> NDArray[np.float64]:
        """Rest positions, |V| x dim."""
    @property
    def vertex_areas(self) -> NDArray[np.float64]:
        """Per-vertex areas (IPC Toolkit's rule: a third of the incident face areas in 3D, half
        the incident edge lengths for vertices on edges only, 1 for isolated vertices)."""
    def vertices(self, full_positions: ArrayLike) -> NDArray[np.float64]:
        """The collision mesh's vertex positions from full-mesh positions."""
    def with_planes(self, planes: Sequence[tuple[ArrayLike, ArrayLike]]) -> CollisionMesh:
        """A copy of this mesh with half-space obstacles: `planes` is a sequence of
        (origin, normal) pairs, each normal nonzero (normalized here)."""
    def __init__(self, rest_positions: ArrayLike, edges: ArrayLike | None = None, faces: ArrayLike | None = None) -> None: ...

class Collisions:
    """The active collisions of a mesh: pairs closer than dhat (plus dmin), each demoted to the
    type of its closest features, duplicates merged by summing weights."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __getstate__(self) -> dict[str, Any]:
        """The compact state pickling stores: a dict of numbers and numpy arrays, one row per
        collision (ids, weights, edge-edge types and mollifier thresholds, planes)."""
    def __len__(self, /) -> int:
        """Return len(self)."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def __setstate__(self, state: dict[str, Any]) -> None:
        """Restores the state `__getstate__` returned (checked: ids in range, finite data)."""
    @staticmethod
    def _from_state(state: dict[str, Any]) -> Collisions:
        """The set a `__getstate__` dict describes, exactly (checked: ids in range, finite data)."""
    def build(self, *args: Any, dmin: float | None = None, broad_phase_method: BroadPhaseMethod | None = None, broad_phase: object | None = None) -> None:
        """Builds the set: `build(mesh, vertices, dhat, dmin=0, broad_phase_method=None)`, or
        from given candidates `build(candidates, mesh, vertices, dhat, dmin=0)` (IPC Toolkit's
        two forms). dhat is a distance (not squared), dmin >= 0 the thickness."""
    def clear(self) -> None:
        """Removes every collision."""
    def compute_minimum_distance(self, mesh: CollisionMesh, vertices: ArrayLike) -> float:
        """The smallest squared distance over the collisions at `vertices` (dhat^2 when empty)."""
    @property
    def dhat(self) -> float:
        """The activation distance the set was built with."""
    @property
    def dmin(self) -> float:
        """The thickness the set was built with."""
    @property
    def ee_collisions(self) -> list[EdgeEdgeCollision]:
        """Edge-edge collisions."""
    def empty(self) -> bool:
        """Whether the set is empty."""
    @property
    def ev_collisions(self) -> list[EdgeVertexCollision]:
        """Edge-vertex collisions."""
    @property
    def fv_collisions(self) -> list[FaceVertexCollision]:
        """Face-vertex collisions."""
    @property
    def pv_collisions(self) -> list[PlaneVertexCollision]:
        """Plane-vertex collisions."""
    def to_array(self, kind: str) -> NDArray[np.int64]:
        """The collisions of one type (`"vv"`, `"ev"`, `"ee"`, `"fv"`, `"pv"`) as an (n, 2)
        int64 array of element ids (vertex, edge, face or plane ids as in the lists)."""
    @property
    def use_area_weighting(self) -> bool:
        """Whether each collision is weighted by the area of its elements (Li et al. 2023)."""
    @use_area_weighting.setter
    def use_area_weighting(self, value: bool) -> None: ...
    @property
    def use_improved_max_approximator(self) -> bool:
        """Whether the improved max approximator (Li et al. 2023) removes duplicate lower-dimensional terms."""
    @use_improved_max_approximator.setter
    def use_improved_max_approximator(self, value: bool) -> None: ...
    @property
    def vv_collisions(self) -> list[VertexVertexCollision]:
        """Vertex-vertex collisions."""
    def __init__(self, use_area_weighting: bool = False, use_improved_max_approximator: bool = False) -> None: ...

class CubicBarrier:
    """Cubic barrier (Ando 2024): b(d) = -2/(3 dhat) (d - dhat)^3 on d < dhat, 0 beyond (finite, continued below 0)."""
    def __call__(self, d: float, dhat: float) -> float:
        """Call self as a function."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def first_derivative(self, d: ArrayLike, dhat: float) -> float:
        """db/dd."""
    def second_derivative(self, d: ArrayLike, dhat: float) -> float:
        """d^2b/dd^2."""
    def units(self, dhat: float) -> float:
        """The units of the barrier's value for this dhat (scales the barrier stiffness)."""
    def __init__(self) -> None: ...

class Derivatives:
    """Which derivatives a potential assembles: closed-form kernels or forward-mode autodiff of
    the same energy (to compare the two on a whole problem)."""
    AUTODIFF: ClassVar[Derivatives]
    HANDWRITTEN: ClassVar[Derivatives]
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as `getattr(cls, name)`: unpickles to the member itself."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""

class DiffWRT:
    """The variable a friction force Jacobian is taken with respect to (IPC Toolkit's
    `TangentialPotential.DiffWRT`; also `FrictionPotential.DiffWRT`)."""
    LAGGED_DISPLACEMENTS: ClassVar[DiffWRT]
    REST_POSITIONS: ClassVar[DiffWRT]
    VELOCITIES: ClassVar[DiffWRT]
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as `getattr(cls, name)`: unpickles to the member itself."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def name(self) -> str:
        """The member's name, as in IPC Toolkit."""

class EdgeEdgeCandidate:
    """A candidate pair of edges."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def ccd(self, vertices_t0: ArrayLike, vertices_t1: ArrayLike, edges: ArrayLike | None = None, faces: ArrayLike | None = None, min_distance: float = 0.0, tmax: float = 1.0, narrow_phase_ccd: TightInclusionCCD | AdditiveCCD | None = None) -> tuple[bool, float]:
        """Conservative CCD of this pair: (is_colliding, toi), toi the earliest time in
        [0, tmax] at which it may come within `min_distance`. Either the mesh's (N, dim)
        `vertices_t0`/`vertices_t1` with `edges` and `faces`, or (IPC Toolkit 1.6) the
        stencil's own vertices (`vertices(...)` order) without `edges`/`faces`."""
    @property
    def edge0_id(self) -> int:
        """Index of the first edge in the mesh's edges."""
    @property
    def edge1_id(self) -> int:
        """Index of the second edge in the mesh's edges."""
    def __init__(self, edge0_id: int, edge1_id: int) -> None: ...

class EdgeEdgeCollision:
    """An edge-edge collision (mollified when nearly parallel)."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def dtype(self) -> EdgeEdgeDistanceType:
        """The edge-edge distance type (which features are closest), fixed at build."""
    @property
    def edge0_id(self) -> int:
        """Index of the first edge in the mesh's edges."""
    @property
    def edge1_id(self) -> int:
        """Index of the second edge in the mesh's edges."""
    @property
    def eps_x(self) -> float:
        """The mollifier threshold eps_x = 1e-3 |ea_rest|^2 |eb_rest|^2 (squared length units, to the fourth power)."""
    @property
    def vertex_ids(self) -> list[int]:
        """Vertex ids of the stencil, in the order of its derivatives."""
    @property
    def weight(self) -> float:
        """Weight (area weight, or the number of merged duplicates)."""
    def __init__(self, edge0_id: int, edge1_id: int, eps_x: float, dtype: EdgeEdgeDistanceType, vertex_ids: ArrayLike, weight: float) -> None: ...

class EdgeEdgeDistanceType:
    """Python mirror of [`core::EdgeEdgeDistanceType`]."""
    AUTO: ClassVar[EdgeEdgeDistanceType]
    EA0_EB: ClassVar[EdgeEdgeDistanceType]
    EA0_EB0: ClassVar[EdgeEdgeDistanceType]
    EA0_EB1: ClassVar[EdgeEdgeDistanceType]
    EA1_EB: ClassVar[EdgeEdgeDistanceType]
    EA1_EB0: ClassVar[EdgeEdgeDistanceType]
    EA1_EB1: ClassVar[EdgeEdgeDistanceType]
    EA_EB: ClassVar[EdgeEdgeDistanceType]
    EA_EB0: ClassVar[EdgeEdgeDistanceType]
    EA_EB1: ClassVar[EdgeEdgeDistanceType]
    ALL: ClassVar[list[EdgeEdgeDistanceType]]
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as `getattr(cls, name)`: unpickles to the member itself."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def name(self) -> str:
        """The member's name, as in IPC Toolkit."""

class EdgeVertexCandidate:
    """A candidate edge-vertex pair."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def ccd(self, vertices_t0: ArrayLike, vertices_t1: ArrayLike, edges: ArrayLike | None = None, faces: ArrayLike | None = None, min_distance: float = 0.0, tmax: float = 1.0, narrow_phase_ccd: TightInclusionCCD | AdditiveCCD | None = None) -> tuple[bool, float]:
        """Conservative CCD of this pair: (is_colliding, toi), toi the earliest time in
        [0, tmax] at which it may come within `min_distance`. Either the mesh's (N, dim)
        `vertices_t0`/`vertices_t1` with `edges` and `faces`, or (IPC Toolkit 1.6) the
        stencil's own vertices (`vertices(...)` order) without `edges`/`faces`."""
    @property
    def edge_id(self) -> int:
        """Index of the edge in the mesh's edges."""
    @property
    def vertex_id(self) -> int:
        """Index of the vertex."""
    def __init__(self, edge_id: int, vertex_id: int) -> None: ...

class EdgeVertexCollision:
    """An edge-vertex collision."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def edge_id(self) -> int:
        """Index of the edge in the mesh's edges."""
    @property
    def vertex_id(self) -> int:
        """Index of the vertex."""
    @property
    def vertex_ids(self) -> list[int]:
        """Vertex ids of the stencil, in the order of its derivatives."""
    @property
    def weight(self) -> float:
        """Weight (area weight, or the number of merged duplicates)."""
    def __init__(self, edge_id: int, vertex_id: int, vertex_ids: ArrayLike, weight: float) -> None: ...

class FaceVertexCandidate:
    """A candidate face-vertex pair."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def ccd(self, vertices_t0: ArrayLike, vertices_t1: ArrayLike, edges: ArrayLike | None = None, faces: ArrayLike | None = None, min_distance: float = 0.0, tmax: float = 1.0, narrow_phase_ccd: TightInclusionCCD | AdditiveCCD | None = None) -> tuple[bool, float]:
        """Conservative CCD of this pair: (is_colliding, toi), toi the earliest time in
        [0, tmax] at which it may come within `min_distance`. Either the mesh's (N, dim)
        `vertices_t0`/`vertices_t1` with `edges` and `faces`, or (IPC Toolkit 1.6) the
        stencil's own vertices (`vertices(...)` order) without `edges`/`faces`."""
    @property
    def face_id(self) -> int:
        """Index of the face in the mesh's faces."""
    @property
    def vertex_id(self) -> int:
        """Index of the vertex."""
    def __init__(self, face_id: int, vertex_id: int) -> None: ...

class FaceVertexCollision:
    """A face-vertex collision."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def face_id(self) -> int:
        """Index of the face in the mesh's faces."""
    @property
    def vertex_id(self) -> int:
        """Index of the vertex."""
    @property
    def vertex_ids(self) -> list[int]:
        """Vertex ids of the stencil, in the order of its derivatives."""
    @property
    def weight(self) -> float:
        """Weight (area weight, or the number of merged duplicates)."""
    def __init__(self, face_id: int, vertex_id: int, vertex_ids: ArrayLike, weight: float) -> None: ...

class FrictionCollisions:
    """Friction collisions: for each normal collision, its normal force magnitude, closest-point
    coordinates, tangent basis and friction coefficients, fixed at the lagged state."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __getstate__(self) -> dict[str, Any]:
        """The compact state pickling stores: a dict of numpy arrays, one row per friction
        collision (vertex ids; closest point, tangent basis, relative-velocity weights, normal
        force, weight, mu_s, mu_k) and the normal collisions they came from."""
    def __len__(self, /) -> int:
        """Return len(self)."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def __setstate__(self, state: dict[str, Any]) -> None:
        """Restores the state `__getstate__` returned (checked: ids in range, finite data)."""
    @staticmethod
    def _from_state(state: dict[str, Any]) -> FrictionCollisions:
        """The set a `__getstate__` dict describes, exactly (checked: ids in range, finite data,
        lists aligned with their normal collisions)."""
    def build(self, mesh: CollisionMesh, vertices: ArrayLike, collisions: Collisions, *args: Any) -> None:
        """Builds the set at the lagged `vertices` from `collisions` (built on `mesh`):
        `build(mesh, vertices, collisions, dhat, barrier_stiffness, mu[, mu_k])` (the tutorial's
        form, clamped log barrier) or `build(mesh, vertices, collisions, barrier_potential, mu[,
        mu_k])` (IPC Toolkit 1.6). `mu` (static) and `mu_k` (kinetic, default = mu) are numbers
        or arrays of one coefficient per vertex. Normal force: -kappa b'(s - dmin^2, s_hat) 2 sqrt(s)."""
    def empty(self) -> bool:
        """Whether the set is empty."""
    @property
    def normal_force_magnitudes(self) -> NDArray[np.float64]:
        """Normal force magnitudes, one per friction collision (vv, ev, ee, fv, pv order)."""
    def __init__(self) -> None: ...

class FrictionPotential:
    """The lagged friction potential $D(v) = \\sum_k w_k \\lambda_k \\mu_k f_0(\\lVert T_k^\\top \\Gamma_k v \\rVert)$
    over friction collisions, with the smooth mollifier $f_0$ of width `eps_v` (a speed, or a
    displacement per step when v is a displacement)."""
    DiffWRT: ClassVar[type]
    def __call__(self, collisions: FrictionCollisions, mesh: CollisionMesh, velocities: ArrayLike) -> float:
        """Call self as a function."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def derivatives(self) -> Derivatives:
        """Which derivatives the gradient and Hessian use."""
    @property
    def eps_v(self) -> float:
        """The mollifier width."""
    def force(self, collisions: FrictionCollisions, mesh: CollisionMesh, rest_positions: ArrayLike, lagged_displacements: ArrayLike, velocities: ArrayLike, normal_potential: BarrierPotential, dmin: float = 0.0, no_mu: bool = False) -> NDArray[np.float64]:
        """The friction force (length ndof) at the lagged positions `rest_positions +
        lagged_displacements` and `velocities` (each |V| x dim), with the normal force
        magnitudes recomputed there by `normal_potential` (its dhat, stiffness and barrier) and
        `dmin`; `no_mu` leaves the friction coefficient out. As IPC Toolkit's
        `TangentialPotential.force`."""
    def force_jacobian(self, collisions: FrictionCollisions, mesh: CollisionMesh, rest_positions: ArrayLike, lagged_displacements: ArrayLike, velocities: ArrayLike, normal_potential: BarrierPotential, wrt: DiffWRT, dmin: float = 0.0) -> scipy.sparse.csc_matrix:
        """The Jacobian (scipy.sparse.csc_matrix, ndof x ndof) of the friction force with
        respect to `wrt` (a DiffWRT): the rest positions, the lagged displacements or the
        velocities. Arguments as `force`. As IPC Toolkit's `TangentialPotential.force_jacobian`."""
    def gradient(self, collisions: FrictionCollisions, mesh: CollisionMesh, velocities: ArrayLike) -> NDArray[np.float64]:
        """The gradient of D with respect to the velocities, length ndof."""
    def hessian(self, collisions: FrictionCollisions, mesh: CollisionMesh, velocities: ArrayLike, project_hessian_to_psd: PSDProjectionMethod = ...) -> scipy.sparse.csc_matrix:
        """The Hessian of D with respect to the velocities (scipy.sparse.csc_matrix), each local
        Hessian made PSD by `project_hessian_to_psd`."""
    def __init__(self, eps_v: float, derivatives: Derivatives = ...) -> None: ...

class NormalizedClampedLogBarrier:
    """Normalized clamped log barrier (Li et al. 2023): b(d) = -(d/dhat - 1)^2 ln(d/dhat) on 0 < d < dhat, 0 beyond; unitless."""
    def __call__(self, d: float, dhat: float) -> float:
        """Call self as a function."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def first_derivative(self, d: ArrayLike, dhat: float) -> float:
        """db/dd."""
    def second_derivative(self, d: ArrayLike, dhat: float) -> float:
        """d^2b/dd^2."""
    def units(self, dhat: float) -> float:
        """The units of the barrier's value for this dhat (scales the barrier stiffness)."""
    def __init__(self) -> None: ...

class PSDProjectionMethod:
    """How a local Hessian is made positive semi-definite."""
    ABS: ClassVar[PSDProjectionMethod]
    CLAMP: ClassVar[PSDProjectionMethod]
    NONE: ClassVar[PSDProjectionMethod]
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as `getattr(cls, name)`: unpickles to the member itself."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def name(self) -> str:
        """The member's name, as in IPC Toolkit."""

class PlaneVertexCollision:
    """A plane-vertex collision."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def plane_id(self) -> int:
        """Index of the plane in the mesh's planes."""
    @property
    def vertex_id(self) -> int:
        """Index of the vertex."""
    @property
    def vertex_ids(self) -> list[int]:
        """Vertex ids of the stencil, in the order of its derivatives."""
    @property
    def weight(self) -> float:
        """Weight (area weight, or the number of merged duplicates)."""
    def __init__(self, plane_id: int, vertex_id: int, vertex_ids: ArrayLike, weight: float) -> None: ...

class PointEdgeDistanceType:
    """Python mirror of [`core::PointEdgeDistanceType`]."""
    AUTO: ClassVar[PointEdgeDistanceType]
    P_E: ClassVar[PointEdgeDistanceType]
    P_E0: ClassVar[PointEdgeDistanceType]
    P_E1: ClassVar[PointEdgeDistanceType]
    ALL: ClassVar[list[PointEdgeDistanceType]]
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as `getattr(cls, name)`: unpickles to the member itself."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def name(self) -> str:
        """The member's name, as in IPC Toolkit."""

class PointTriangleDistanceType:
    """Python mirror of [`core::PointTriangleDistanceType`]."""
    AUTO: ClassVar[PointTriangleDistanceType]
    P_E0: ClassVar[PointTriangleDistanceType]
    P_E1: ClassVar[PointTriangleDistanceType]
    P_E2: ClassVar[PointTriangleDistanceType]
    P_T: ClassVar[PointTriangleDistanceType]
    P_T0: ClassVar[PointTriangleDistanceType]
    P_T1: ClassVar[PointTriangleDistanceType]
    P_T2: ClassVar[PointTriangleDistanceType]
    ALL: ClassVar[list[PointTriangleDistanceType]]
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as `getattr(cls, name)`: unpickles to the member itself."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def name(self) -> str:
        """The member's name, as in IPC Toolkit."""

class TightInclusionCCD:
    """Tight-Inclusion continuous collision detection (Wang et al. 2021) with the strategy of
    IPC Toolkit's `TightInclusionCCD`: a search with a small added separation, a rerun without
    it when the time of impact is below `SMALL_TOI`, then scaled by `conservative_rescaling`.
    Conservative: never later than the true time of impact."""
    DEFAULT_CONSERVATIVE_RESCALING: ClassVar[float]
    DEFAULT_MAX_ITERATIONS: ClassVar[int]
    DEFAULT_TOLERANCE: ClassVar[float]
    SMALL_TOI: ClassVar[float]
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def conservative_rescaling(self) -> float:
        """Conservative rescaling of the time of impact, in (0, 1]."""
    def edge_edge_ccd(self, ea0_t0: ArrayLike, ea1_t0: ArrayLike, eb0_t0: ArrayLike, eb1_t0: ArrayLike, ea0_t1: ArrayLike, ea1_t1: ArrayLike, eb0_t1: ArrayLike, eb1_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0) -> tuple[bool, float]:
        """Edge-edge CCD (3D) with these settings: (is_colliding, toi)."""
    @property
    def max_iterations(self) -> int:
        """Maximum number of boxes examined per search (at least 1)."""
    def point_edge_ccd(self, p_t0: ArrayLike, e0_t0: ArrayLike, e1_t0: ArrayLike, p_t1: ArrayLike, e0_t1: ArrayLike, e1_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0) -> tuple[bool, float]:
        """Point-edge CCD (2D or 3D) with these settings: (is_colliding, toi)."""
    def point_point_ccd(self, p0_t0: ArrayLike, p1_t0: ArrayLike, p0_t1: ArrayLike, p1_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0) -> tuple[bool, float]:
        """Point-point CCD with these settings: (is_colliding, toi), toi the earliest time in
        [0, tmax] at which the points may be within `min_distance`."""
    def point_triangle_ccd(self, p_t0: ArrayLike, t0_t0: ArrayLike, t1_t0: ArrayLike, t2_t0: ArrayLike, p_t1: ArrayLike, t0_t1: ArrayLike, t1_t1: ArrayLike, t2_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0) -> tuple[bool, float]:
        """Point-triangle CCD (3D) with these settings: (is_colliding, toi)."""
    @property
    def tolerance(self) -> float:
        """Solver tolerance (positive)."""
    def __init__(self, tolerance: float = 1e-6, max_iterations: int = 10000000, conservative_rescaling: float = 0.8) -> None: ...

class TwoStageBarrier:
    """Two-stage barrier (Chen et al. 2025): -dhat^2/4 (ln(2d/dhat) - 1/2) on 0 < d < dhat/2, (dhat - d)^2 / 2 on dhat/2 <= d < dhat, 0 beyond; C^2 at dhat/2."""
    def __call__(self, d: float, dhat: float) -> float:
        """Call self as a function."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def first_derivative(self, d: ArrayLike, dhat: float) -> float:
        """db/dd."""
    def second_derivative(self, d: ArrayLike, dhat: float) -> float:
        """d^2b/dd^2."""
    def units(self, dhat: float) -> float:
        """The units of the barrier's value for this dhat (scales the barrier stiffness)."""
    def __init__(self) -> None: ...

class VertexVertexCandidate:
    """A candidate pair of vertices."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    def ccd(self, vertices_t0: ArrayLike, vertices_t1: ArrayLike, edges: ArrayLike | None = None, faces: ArrayLike | None = None, min_distance: float = 0.0, tmax: float = 1.0, narrow_phase_ccd: TightInclusionCCD | AdditiveCCD | None = None) -> tuple[bool, float]:
        """Conservative CCD of this pair: (is_colliding, toi), toi the earliest time in
        [0, tmax] at which it may come within `min_distance`. Either the mesh's (N, dim)
        `vertices_t0`/`vertices_t1` with `edges` and `faces`, or (IPC Toolkit 1.6) the
        stencil's own vertices (`vertices(...)` order) without `edges`/`faces`."""
    @property
    def vertex0_id(self) -> int:
        """Index of the first vertex."""
    @property
    def vertex1_id(self) -> int:
        """Index of the second vertex."""
    def __init__(self, vertex0_id: int, vertex1_id: int) -> None: ...

class VertexVertexCollision:
    """A vertex-vertex collision."""
    def __eq__(self, value: object, /) -> bool:
        """Return self==value."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Helper for pickle."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def vertex0_id(self) -> int:
        """Index of the first vertex."""
    @property
    def vertex1_id(self) -> int:
        """Index of the second vertex."""
    @property
    def vertex_ids(self) -> list[int]:
        """Vertex ids of the stencil, in the order of its derivatives."""
    @property
    def weight(self) -> float:
        """Weight (area weight, or the number of merged duplicates)."""
    def __init__(self, vertex0_id: int, vertex1_id: int, vertex_ids: ArrayLike, weight: float) -> None: ...

def backward_many(rollouts: Sequence[Rollout], dloss_dpositions: Sequence[ArrayLike | None] | None = None, dloss_dvelocities: Sequence[ArrayLike | None] | None = None) -> list[dict[str, Any]]:
    """The backward passes of many rollouts in parallel (rayon, GIL released): entry i is
    ``rollouts[i].backward(dloss_dpositions[i], dloss_dvelocities[i])``, bit for bit. The lists
    are None or have one entry (None or an array) per rollout. Errors name the rollout."""

def barrier(d: ArrayLike, dhat: float) -> float:
    """The clamped log barrier b(d, dhat) = -(d - dhat)^2 ln(d / dhat) on 0 < d < dhat, 0 beyond."""

def barrier_first_derivative(d: ArrayLike, dhat: float) -> float:
    """b'(d) = (dhat - d)(2 ln(d / dhat) - dhat / d + 1) on 0 < d < dhat, 0 beyond."""

def barrier_second_derivative(d: ArrayLike, dhat: float) -> float:
    """b''(d) = (dhat / d + 2) dhat / d - 2 ln(d / dhat) - 3 on 0 < d < dhat, 0 beyond."""

def compute_collision_free_stepsize(mesh: CollisionMesh, vertices_t0: ArrayLike, vertices_t1: ArrayLike, min_distance: float = 0.0, broad_phase: object | None = None, narrow_phase_ccd: TightInclusionCCD | AdditiveCCD | None = None, broad_phase_method: BroadPhaseMethod | None = None, check_intersections: bool = True) -> float:
    """The largest fraction in [0, 1] of the linear step from `vertices_t0` to `vertices_t1`
    that keeps every pair of elements farther than `min_distance` apart (1.0: the full step;
    0.0: no step, which is also the answer for a start state already within `min_distance`
    or intersecting). Broad phase on swept boxes (`broad_phase`: an object such as
    `diffipc.HashGrid()` or a `BroadPhaseMethod`; or `broad_phase_method=`), then the
    narrow phase `narrow_phase_ccd` (default `TightInclusionCCD()`) in parallel.
    `check_intersections=False` skips the exact intersection test of the start state (IPC
    Toolkit assumes it intersection free), which costs about one more broad phase."""

def edge_edge_ccd(ea0_t0: ArrayLike, ea1_t0: ArrayLike, eb0_t0: ArrayLike, eb1_t0: ArrayLike, ea0_t1: ArrayLike, ea1_t1: ArrayLike, eb0_t1: ArrayLike, eb1_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0, tolerance: float = 1e-6, max_iterations: int = 10000000) -> tuple[bool, float]:
    """Conservative continuous collision detection (`edge_edge_ccd`): linear trajectories from the `_t0` to the `_t1` positions; returns (is_colliding, toi), toi the earliest time in [0, tmax] at which the primitives may be within `min_distance` (a distance). Never misses a contact; an iteration cap ends it conservatively."""

def edge_edge_cross_squarednorm(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike) -> float:
    """Squared distance in 3D; see the Rust `diffipc::distance::edge_edge_cross_squarednorm`."""

def edge_edge_cross_squarednorm_gradient(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike) -> NDArray[np.float64]:
    """Gradient of `edge_edge_cross_squarednorm` with respect to the row-flattened points."""

def edge_edge_cross_squarednorm_hessian(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike) -> NDArray[np.float64]:
    """Hessian of `edge_edge_cross_squarednorm` with respect to the row-flattened points."""

def edge_edge_distance(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike, dtype: EdgeEdgeDistanceType = ...) -> float:
    """Squared distance in 3D; see the Rust `diffipc::distance::edge_edge_distance`."""

def edge_edge_distance_gradient(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike, dtype: EdgeEdgeDistanceType = ...) -> NDArray[np.float64]:
    """Gradient of `edge_edge_distance` with respect to the row-flattened points."""

def edge_edge_distance_hessian(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike, dtype: EdgeEdgeDistanceType = ...) -> NDArray[np.float64]:
    """Hessian of `edge_edge_distance` with respect to the row-flattened points."""

def edge_edge_distance_type(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike) -> EdgeEdgeDistanceType:
    """The closest pair of features of the edges (ea0, ea1) and (eb0, eb1); nearly parallel edges (|u x v|^2 < 2.5e-16 |u|^2 |v|^2) take the parallel classification."""

def edge_edge_mollifier(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike, eps_x: float) -> float:
    """Squared distance in 3D; see the Rust `diffipc::distance::edge_edge_mollifier`."""

def edge_edge_mollifier_gradient(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike, eps_x: float) -> NDArray[np.float64]:
    """Gradient of `edge_edge_mollifier` with respect to the row-flattened points."""

def edge_edge_mollifier_hessian(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike, eps_x: float) -> NDArray[np.float64]:
    """Hessian of `edge_edge_mollifier` with respect to the row-flattened points."""

def edge_edge_mollifier_threshold(ea0_rest: ArrayLike, ea1_rest: ArrayLike, eb0_rest: ArrayLike, eb1_rest: ArrayLike) -> float:
    """The mollifier threshold $\\epsilon_x = 10^{-3} \\lVert e_a \\rVert^2 \\lVert e_b \\rVert^2$ from rest positions."""

def edge_edge_parallel_distance_type(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike) -> EdgeEdgeDistanceType:
    """The closest pair of features of two edges taken as parallel (point-edge or point-point)."""

def edges(faces: ArrayLike) -> NDArray[np.int64]:
    """The unique undirected edges of a triangle mesh, in IPC Toolkit's order."""

def has_intersections(mesh: CollisionMesh, vertices: ArrayLike, broad_phase: object | None = None, broad_phase_method: BroadPhaseMethod | None = None) -> bool:
    """Whether the mesh at `vertices` intersects itself (2D: two edges without a common vertex
    share a point; 3D: an edge meets a triangle it shares no vertex with), decided with exact
    predicates; touching counts."""

def icosphere(subdivisions: int, radius: float = 1.0) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """A subdivided icosahedron on a sphere: (vertices |V| x 3, faces |F| x 3); 5 subdivisions
    give 10,242 vertices, 6 give 40,962."""

def initial_barrier_stiffness(bbox_diagonal: float, barrier: Barrier, dhat: float, average_mass: float, grad_energy: ArrayLike, grad_barrier: ArrayLike, min_barrier_stiffness_scale: float = 1e11, dmin: float = 0.0) -> tuple[float, float]:
    """The initial barrier stiffness and its maximum, `(kappa, max_kappa)`.

    bbox_diagonal: length of the scene's bounding-box diagonal (a length). barrier: the
    barrier function (e.g. `BarrierPotential.barrier`). dhat, dmin: distances (not squared).
    average_mass: mean vertex mass (divide by the mean collision weight when area weighting).
    grad_energy: gradient of the elastic/inertial energy; grad_barrier: gradient of the
    barrier potential at stiffness 1 (same length). kappa_min = s * average_mass /
    (4 d0 b''(d0 - dmin^2, dhat (dhat + 2 dmin))) with d0 = (1e-8 bbox_diagonal + dmin)^2,
    s = min_barrier_stiffness_scale; max_kappa = 100 kappa_min; kappa = clamp(-grad_energy .
    grad_barrier / |grad_barrier|^2, kappa_min, max_kappa)."""

def is_step_collision_free(mesh: CollisionMesh, vertices_t0: ArrayLike, vertices_t1: ArrayLike, min_distance: float = 0.0, broad_phase: object | None = None, narrow_phase_ccd: TightInclusionCCD | AdditiveCCD | None = None, broad_phase_method: BroadPhaseMethod | None = None) -> bool:
    """Whether the whole linear step keeps every pair of elements farther than `min_distance`
    apart (False when the conservative narrow phase finds any possible impact; a start state
    within `min_distance` is not collision free). Arguments as
    `compute_collision_free_stepsize`."""

def line_line_distance(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike) -> float:
    """Squared distance in 3D; see the Rust `diffipc::distance::line_line_distance`."""

def line_line_distance_gradient(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike) -> NDArray[np.float64]:
    """Gradient of `line_line_distance` with respect to the row-flattened points."""

def line_line_distance_hessian(ea0: ArrayLike, ea1: ArrayLike, eb0: ArrayLike, eb1: ArrayLike) -> NDArray[np.float64]:
    """Hessian of `line_line_distance` with respect to the row-flattened points."""

def mollifier(x: float, eps_x: float) -> float:
    """The scalar mollifier $m(x) = (2 - x/\\epsilon_x)(x/\\epsilon_x)$ for $x < \\epsilon_x$, 1 beyond."""

def point_edge_ccd(p_t0: ArrayLike, e0_t0: ArrayLike, e1_t0: ArrayLike, p_t1: ArrayLike, e0_t1: ArrayLike, e1_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0, tolerance: float = 1e-6, max_iterations: int = 10000000) -> tuple[bool, float]:
    """Conservative continuous collision detection (`point_edge_ccd`): linear trajectories from the `_t0` to the `_t1` positions; returns (is_colliding, toi), toi the earliest time in [0, tmax] at which the primitives may be within `min_distance` (a distance). Never misses a contact; an iteration cap ends it conservatively."""

def point_edge_distance(p: ArrayLike, e0: ArrayLike, e1: ArrayLike, dtype: PointEdgeDistanceType = ...) -> float:
    """Squared distance; see the Rust `diffipc::distance::point_edge_distance`."""

def point_edge_distance_gradient(p: ArrayLike, e0: ArrayLike, e1: ArrayLike, dtype: PointEdgeDistanceType = ...) -> NDArray[np.float64]:
    """Gradient of `point_edge_distance` with respect to the row-flattened points."""

def point_edge_distance_hessian(p: ArrayLike, e0: ArrayLike, e1: ArrayLike, dtype: PointEdgeDistanceType = ...) -> NDArray[np.float64]:
    """Hessian of `point_edge_distance` with respect to the row-flattened points."""

def point_edge_distance_type(p: ArrayLike, e0: ArrayLike, e1: ArrayLike) -> PointEdgeDistanceType:
    """The closest feature of the edge `(e0, e1)` to the point `p` (2D or 3D)."""

def point_line_distance(p: ArrayLike, e0: ArrayLike, e1: ArrayLike) -> float:
    """Squared distance; see the Rust `diffipc::distance::point_line_distance`."""

def point_line_distance_gradient(p: ArrayLike, e0: ArrayLike, e1: ArrayLike) -> NDArray[np.float64]:
    """Gradient of `point_line_distance` with respect to the row-flattened points."""

def point_line_distance_hessian(p: ArrayLike, e0: ArrayLike, e1: ArrayLike) -> NDArray[np.float64]:
    """Hessian of `point_line_distance` with respect to the row-flattened points."""

def point_plane_distance(p: ArrayLike, t0: ArrayLike, t1: ArrayLike, t2: ArrayLike) -> float:
    """Squared distance in 3D; see the Rust `diffipc::distance::point_plane_distance`."""

def point_plane_distance_from_normal(p: ArrayLike, origin: ArrayLike, normal: ArrayLike) -> float:
    """Squared distance in 3D; see the Rust `diffipc::distance::point_plane_distance_from_normal`."""

def point_plane_distance_from_normal_gradient(p: ArrayLike, origin: ArrayLike, normal: ArrayLike) -> NDArray[np.float64]:
    """Gradient of `point_plane_distance_from_normal` with respect to the row-flattened points."""

def point_plane_distance_from_normal_hessian(p: ArrayLike, origin: ArrayLike, normal: ArrayLike) -> NDArray[np.float64]:
    """Hessian of `point_plane_distance_from_normal` with respect to the row-flattened points."""

def point_plane_distance_gradient(p: ArrayLike, t0: ArrayLike, t1: ArrayLike, t2: ArrayLike) -> NDArray[np.float64]:
    """Gradient of `point_plane_distance` with respect to the row-flattened points."""

def point_plane_distance_hessian(p: ArrayLike, t0: ArrayLike, t1: ArrayLike, t2: ArrayLike) -> NDArray[np.float64]:
    """Hessian of `point_plane_distance` with respect to the row-flattened points."""

def point_point_ccd(p0_t0: ArrayLike, p1_t0: ArrayLike, p0_t1: ArrayLike, p1_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0, tolerance: float = 1e-6, max_iterations: int = 10000000) -> tuple[bool, float]:
    """Conservative continuous collision detection (`point_point_ccd`): linear trajectories from the `_t0` to the `_t1` positions; returns (is_colliding, toi), toi the earliest time in [0, tmax] at which the primitives may be within `min_distance` (a distance). Never misses a contact; an iteration cap ends it conservatively."""

def point_point_distance(p0: ArrayLike, p1: ArrayLike) -> float:
    """Squared distance; see the Rust `diffipc::distance::point_point_distance`."""

def point_point_distance_gradient(p0: ArrayLike, p1: ArrayLike) -> NDArray[np.float64]:
    """Gradient of `point_point_distance` with respect to the row-flattened points."""

def point_point_distance_hessian(p0: ArrayLike, p1: ArrayLike) -> NDArray[np.float64]:
    """Hessian of `point_point_distance` with respect to the row-flattened points."""

def point_triangle_ccd(p_t0: ArrayLike, t0_t0: ArrayLike, t1_t0: ArrayLike, t2_t0: ArrayLike, p_t1: ArrayLike, t0_t1: ArrayLike, t1_t1: ArrayLike, t2_t1: ArrayLike, min_distance: float = 0.0, tmax: float = 1.0, tolerance: float = 1e-6, max_iterations: int = 10000000) -> tuple[bool, float]:
    """Conservative continuous collision detection (`point_triangle_ccd`): linear trajectories from the `_t0` to the `_t1` positions; returns (is_colliding, toi), toi the earliest time in [0, tmax] at which the primitives may be within `min_distance` (a distance). Never misses a contact; an iteration cap ends it conservatively."""

def point_triangle_distance(p: ArrayLike, t0: ArrayLike, t1: ArrayLike, t2: ArrayLike, dtype: PointTriangleDistanceType = ...) -> float:
    """Squared distance in 3D; see the Rust `diffipc::distance::point_triangle_distance`."""

def point_triangle_distance_gradient(p: ArrayLike, t0: ArrayLike, t1: ArrayLike, t2: ArrayLike, dtype: PointTriangleDistanceType = ...) -> NDArray[np.float64]:
    """Gradient of `point_triangle_distance` with respect to the row-flattened points."""

def point_triangle_distance_hessian(p: ArrayLike, t0: ArrayLike, t1: ArrayLike, t2: ArrayLike, dtype: PointTriangleDistanceType = ...) -> NDArray[np.float64]:
    """Hessian of `point_triangle_distance` with respect to the row-flattened points."""

def point_triangle_distance_type(p: ArrayLike, t0: ArrayLike, t1: ArrayLike, t2: ArrayLike) -> PointTriangleDistanceType:
    """The closest feature of the triangle `(t0, t1, t2)` to the point `p`."""

def project_to_pd(A: ArrayLike, eps: float = 1e-8) -> NDArray[np.float64]:
    """The symmetric matrix `A` projected onto the positive definite cone: eigenvalues <= 0
    become `eps`."""

def project_to_psd(A: ArrayLike, method: PSDProjectionMethod = ...) -> NDArray[np.float64]:
    """The symmetric matrix `A` projected onto the positive semi-definite cone (only its lower
    triangle is read): eigenvalues clamped to 0 (CLAMP) or replaced by |lambda| (ABS)."""


def rollout_many(sims: Sequence[Simulator], num_steps: int, forces: Sequence[ArrayLike | None] | None = None, progress: bool | None = None) -> list[Rollout]:
    """Advances every simulation (each object at most once) ``num_steps`` steps in parallel
    (rayon, GIL released), each as ``sims[i].rollout(num_steps, forces[i])``, bit for bit; returns
    their Rollouts in order. ``forces``: None or one entry (None or (num_steps, N, 3)) per
    simulation; ``progress``: one tqdm bar over all steps. Errors name the simulation; when
    steps fail the others run on, and the exception (RuntimeError for a step that did not
    converge) names every failed one and carries ``rollouts``: every simulation's Rollout of
    the steps it took."""

def write_surface(
    path: str | os.PathLike[str],
    vertices: ArrayLike,
    faces: ArrayLike,
    binary: bool = True,
) -> None:
    """Writes the triangle surface `vertices` (V, 3), `faces` (F, 3) to `path`: PLY (binary
    little-endian, or ASCII with `binary=False`) for a `.ply` suffix, OBJ for `.obj`; positions
    are written exactly. ValueError on malformed arrays or another suffix, OSError when the file
    cannot be written."""

def read_mesh(path: str | os.PathLike[str]) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Reads a triangle mesh from a PLY (ASCII or binary, either byte order) or OBJ file:
    returns (vertices |V| x 3, faces |F| x 3). ValueError on a malformed file, OSError (e.g.
    FileNotFoundError) when it cannot be read."""

def torus(major_segments: int, minor_segments: int, major_radius: float = 1.0, minor_radius: float = 0.25) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """A torus surface of major_segments x minor_segments vertices: (vertices, faces)."""

def update_barrier_stiffness(prev_min_distance: float, min_distance: float, max_barrier_stiffness: float, barrier_stiffness: float, bbox_diagonal: float, dhat_epsilon_scale: float = 1e-9, dmin: float = 0.0) -> float:
    """The barrier stiffness after a step: doubled (at most max_barrier_stiffness) when the
    squared minimum distance is below (dhat_epsilon_scale (bbox_diagonal + dmin))^2 and still
    decreasing. prev_min_distance and min_distance are squared distances, as
    `Collisions.compute_minimum_distance` returns them."""

def world_bbox_diagonal_length(vertices: ArrayLike) -> float:
    """The length of the diagonal of the vertices' axis-aligned bounding box."""

NormalCollisions = Collisions
TangentialCollisions = FrictionCollisions


# Tetrahedral meshes, materials and the vertex repulsion (arguments typed loosely: see the docstrings).

class Material:
    """A hyperelastic material: an energy density $\\Psi(F)$ of the deformation gradient with
    Young's modulus $E$ (`youngs_modulus`, Pa) and Poisson's ratio $\\nu$ (`poissons_ratio`),
    each one number or one per tetrahedron. Lamé parameters:
    $\\mu_L = E / (2(1 + \\nu))$, $\\lambda_L = E \\nu / ((1 + \\nu)(1 - 2\\nu))$; $E > 0$ and
    $-1 < \\nu < 1/2$ or ValueError.
    
    `model` is "NeoHookean" ($\\frac{\\mu}{2}(I_C - 3) - \\mu \\ln J + \\frac{\\lambda}{2}(\\ln J)^2$,
    infinite for $J \\le 0$), "StableNeoHookean" (Smith et al. 2018, finite for inverted
    elements, with the paper's $\\mu = \\frac43\\mu_L$, $\\lambda = \\lambda_L + \\frac56\\mu_L$) or
    "FixedCorotated" ($\\mu\\|F - R\\|^2 + \\frac{\\lambda}{2}(J - 1)^2$), $I_C = \\|F\\|_F^2$,
    $J = \\det F$. Over a mesh the energy is $\\Psi(x) = \\sum_e V_e \\Psi(F_e(x))$ (J when $E$ is
    in Pa and lengths in m), with gradient, sparse Hessian and derivatives with respect to
    $E$ and $\\nu$. `derivatives` chooses handwritten kernels (default) or autodiff."""
    def __repr__(self) -> Any:
        """Return repr(self)."""
    def __eq__(self, value: Any) -> Any:
        """Return self==value."""
    def __reduce__(self) -> Any:
        """Pickles as the constructor call of its class: `Material(model, E, nu, derivatives)`, or
        `NeoHookean(E, nu, derivatives)` and so on for the named models (per-element values kept)."""
    def energy_density(self, F: Any) -> Any:
        """$\\Psi(F)$ (J/m^3 when $E$ is in Pa) of `F` (3, 3) -> float, or (M, 3, 3) -> (M,)
        (M = number of elements for per-element parameters). NeoHookean gives inf for
        $\\det F \\le 0$."""
    def first_piola_kirchhoff_stress(self, F: Any) -> Any:
        """The first Piola-Kirchhoff stress $P = \\partial\\Psi/\\partial F$ (Pa), same shape as `F`.
        NaN where a NeoHookean element is inverted."""
    def first_piola_kirchhoff_stress_analytic(self, F: Any) -> Any:
        """Same as `first_piola_kirchhoff_stress` (torch-diffsim's clamped variant's name; here
        exact, nothing is clamped)."""
    def compute_elastic_forces(self, F: Any, Dm_inv: Any, volume: Any) -> Any:
        """Elastic forces on the 4 vertices of every element (M, 4, 3), $f_a = -V P \\nabla N_a$ with
        $\\nabla N_a$ row $a - 1$ of $D_m^{-1}$ ($a \\ge 1$) and $\\nabla N_0 = -\\sum_a \\nabla N_a$:
        minus the gradient of $V \\Psi(F)$. `F`, `Dm_inv` (M, 3, 3), `volume` (M,)."""
    def energy(self, mesh: Any, x: Any) -> Any:
        """$\\Psi(x) = \\sum_e V_e \\Psi(F_e(x))$ over `mesh` at positions `x` (N, 3); inf when a
        NeoHookean element is inverted."""
    def gradient(self, mesh: Any, x: Any) -> Any:
        """$\\nabla\\Psi(x)$, flat (3N,) row-major like `x.ravel()`; ValueError naming the element
        when a NeoHookean element is inverted."""
    def hessian(self, mesh: Any, x: Any, project_hessian_to_psd: Any = ...) -> Any:
        """$\\nabla^2\\Psi(x)$ as a scipy.sparse.csc_matrix (3N x 3N), each element's stress derivative
        dP/dF projected by `project_hessian_to_psd` (NONE, CLAMP or ABS; in closed form from its
        eigensystem) before it is mapped to the element's 12 dof and assembled."""
    def parameter_gradient(self, mesh: Any, x: Any) -> Any:
        """$(\\partial\\Psi/\\partial E, \\partial\\Psi/\\partial\\nu)$: two arrays of length 1 (global
        parameters) or one entry per element (J/Pa and J)."""
    def gradient_parameter_jacobian(self, mesh: Any, x: Any) -> Any:
        """$(\\partial\\nabla\\Psi/\\partial E, \\partial\\nabla\\Psi/\\partial\\nu)$: two scipy.sparse
        csc_matrix of shape (3N, P), P = 1 for global parameters or the number of elements."""
    @property
    def mu(self) -> Any:
        """The Lamé shear modulus $\\mu_L = E / (2(1 + \\nu))$ (Pa)."""
    @property
    def E(self) -> Any:
        """torch-diffsim's name for `youngs_modulus`."""
    @property
    def model_parameters(self) -> Any:
        """The parameters $(\\mu, \\lambda)$ the energy density is written in (Pa): the Lamé ones,
        or for StableNeoHookean $(\\frac43\\mu_L, \\lambda_L + \\frac56\\mu_L)$."""
    @property
    def model_name(self) -> Any:
        """The energy density's name: "NeoHookean", "StableNeoHookean" or "FixedCorotated"."""
    @property
    def derivatives(self) -> Any:
        """How derivatives are computed (HANDWRITTEN or AUTODIFF)."""
    @property
    def poissons_ratio(self) -> Any:
        """Poisson's ratio $\\nu$: a float, or an array of one per element."""
    @property
    def youngs_modulus(self) -> Any:
        """Young's modulus $E$ (Pa): a float, or an array of one per element."""
    @property
    def lam(self) -> Any:
        """Lamé's first parameter $\\lambda_L = E\\nu / ((1 + \\nu)(1 - 2\\nu))$ (Pa)."""
    @property
    def nu(self) -> Any:
        """torch-diffsim's name for `poissons_ratio`."""

class FixedCorotated(Material):
    """Fixed corotated (Stomakhin et al. 2012): $\\Psi = \\mu\\|F - R\\|_F^2 + \\frac{\\lambda}{2}(J - 1)^2$, $R$ the rotation of the polar decomposition, with the Lamé parameters.
    
    Arguments: `youngs_modulus` (Pa, default 1e6) and `poissons_ratio` (default 0.45), each a number or one per element, and `derivatives`. Everything else is inherited from `Material`."""

class NeoHookean(Material):
    """Compressible Neo-Hookean: $\\Psi = \\frac{\\mu}{2}(I_C - 3) - \\mu \\ln J + \\frac{\\lambda}{2}(\\ln J)^2$ with the Lamé parameters; infinite for $J \\le 0$.
    
    Arguments: `youngs_modulus` (Pa, default 1e6) and `poissons_ratio` (default 0.45), each a number or one per element, and `derivatives`. Everything else is inherited from `Material`."""

class StableNeoHookean(Material):
    """Stable Neo-Hookean (Smith, de Goes and Kim 2018): $\\Psi = \\frac{\\mu}{2}(I_C - 3) + \\frac{\\lambda}{2}(J - 1)^2 - \\frac{3\\mu}{4}(J - 1) - \\frac{\\mu}{2}\\ln\\frac{I_C + 1}{4}$, $\\mu = \\frac43\\mu_L$, $\\lambda = \\lambda_L + \\frac56\\mu_L$; finite and smooth for inverted elements (torch-diffsim's class of this name is a different, Neo-Hookean-like energy).
    
    Arguments: `youngs_modulus` (Pa, default 1e6) and `poissons_ratio` (default 0.45), each a number or one per element, and `derivatives`. Everything else is inherited from `Material`."""

class TetrahedralMesh:
    """A tetrahedral mesh with its rest geometry (torch-diffsim's `TetrahedralMesh`, with
    validated input): `vertices` (N, 3) rest positions and `tetrahedra` (T, 4) vertex indices
    (int32 or int64), each tetrahedron positively oriented,
    $\\det D_m > 0$ with $D_m = [X_1 - X_0, X_2 - X_0, X_3 - X_0]$.
    
    An inverted, degenerate or repeated-vertex tetrahedron, an index out of range or a NaN
    raises ValueError naming it; nothing invalid is simulated. The boundary surface (faces used
    by one tetrahedron, oriented outward) is computed once and gives `collision_mesh()`."""
    def __repr__(self) -> Any:
        """Return repr(self)."""
    def __eq__(self, value: Any) -> Any:
        """Return self==value."""
    def __reduce__(self) -> Any:
        """Pickles as the constructor call on the rest positions and tetrahedra."""
    @staticmethod
    def create_cube(*args: Any, **kwargs: Any) -> Any:
        """staticmethod(function) -> method
        
        Convert a function to be a static method.
        
        A static method does not receive an implicit first argument.
        To declare a static method, use this idiom:
        
             class C:
                 @staticmethod
                 def f(arg1, arg2, argN):
                     ...
        
        It can be called either on the class (e.g. C.f()) or on an instance
        (e.g. C().f()). Both the class and the instance are ignored, and
        neither is passed implicitly as the first argument to the method.
        
        Static methods in Python are similar to those found in Java or C++.
        For a more advanced concept, see the classmethod builtin."""
    @staticmethod
    def create_box(*args: Any, **kwargs: Any) -> Any:
        """staticmethod(function) -> method
        
        Convert a function to be a static method.
        
        A static method does not receive an implicit first argument.
        To declare a static method, use this idiom:
        
             class C:
                 @staticmethod
                 def f(arg1, arg2, argN):
                     ...
        
        It can be called either on the class (e.g. C.f()) or on an instance
        (e.g. C().f()). Both the class and the instance are ignored, and
        neither is passed implicitly as the first argument to the method.
        
        Static methods in Python are similar to those found in Java or C++.
        For a more advanced concept, see the classmethod builtin."""
    @staticmethod
    def create_beam(*args: Any, **kwargs: Any) -> Any:
        """staticmethod(function) -> method
        
        Convert a function to be a static method.
        
        A static method does not receive an implicit first argument.
        To declare a static method, use this idiom:
        
             class C:
                 @staticmethod
                 def f(arg1, arg2, argN):
                     ...
        
        It can be called either on the class (e.g. C.f()) or on an instance
        (e.g. C().f()). Both the class and the instance are ignored, and
        neither is passed implicitly as the first argument to the method.
        
        Static methods in Python are similar to those found in Java or C++.
        For a more advanced concept, see the classmethod builtin."""
    @staticmethod
    def from_surface(vertices: ArrayLike, faces: ArrayLike, resolution: int) -> TetrahedralMesh:
        """The inside of a closed (or nearly closed) triangle surface, `vertices` (V, 3) and
        outward `faces` (F, 3), as a voxel mesh: `resolution` cubic cells along the longest side
        of the bounding box, the cells whose centres have generalized winding number > 1/2 kept
        (largest face-connected set, closed 2-manifold boundary), 6 tetrahedra each. ValueError
        on malformed arrays, resolution < 1, or when no cell centre is inside."""
    @staticmethod
    def from_msh(*args: Any, **kwargs: Any) -> Any:
        """staticmethod(function) -> method
        
        Convert a function to be a static method.
        
        A static method does not receive an implicit first argument.
        To declare a static method, use this idiom:
        
             class C:
                 @staticmethod
                 def f(arg1, arg2, argN):
                     ...
        
        It can be called either on the class (e.g. C.f()) or on an instance
        (e.g. C().f()). Both the class and the instance are ignored, and
        neither is passed implicitly as the first argument to the method.
        
        Static methods in Python are similar to those found in Java or C++.
        For a more advanced concept, see the classmethod builtin."""
    @staticmethod
    def read_msh(*args: Any, **kwargs: Any) -> Any:
        """staticmethod(function) -> method
        
        Convert a function to be a static method.
        
        A static method does not receive an implicit first argument.
        To declare a static method, use this idiom:
        
             class C:
                 @staticmethod
                 def f(arg1, arg2, argN):
                     ...
        
        It can be called either on the class (e.g. C.f()) or on an instance
        (e.g. C().f()). Both the class and the instance are ignored, and
        neither is passed implicitly as the first argument to the method.
        
        Static methods in Python are similar to those found in Java or C++.
        For a more advanced concept, see the classmethod builtin."""
    def write_msh(self, path: Any, version: Any = ...) -> Any:
        """Writes the mesh as an ASCII Gmsh file of `version` "4.1" (default) or "2.2"."""
    def to_msh_string(self, version: Any = ...) -> Any:
        """The text of an ASCII Gmsh file of `version` "4.1" (default) or "2.2"."""
    @staticmethod
    def from_meshio(*args: Any, **kwargs: Any) -> Any:
        """staticmethod(function) -> method
        
        Convert a function to be a static method.
        
        A static method does not receive an implicit first argument.
        To declare a static method, use this idiom:
        
             class C:
                 @staticmethod
                 def f(arg1, arg2, argN):
                     ...
        
        It can be called either on the class (e.g. C.f()) or on an instance
        (e.g. C().f()). Both the class and the instance are ignored, and
        neither is passed implicitly as the first argument to the method.
        
        Static methods in Python are similar to those found in Java or C++.
        For a more advanced concept, see the classmethod builtin."""
    @staticmethod
    def from_file(*args: Any, **kwargs: Any) -> Any:
        """staticmethod(function) -> method
        
        Convert a function to be a static method.
        
        A static method does not receive an implicit first argument.
        To declare a static method, use this idiom:
        
             class C:
                 @staticmethod
                 def f(arg1, arg2, argN):
                     ...
        
        It can be called either on the class (e.g. C.f()) or on an instance
        (e.g. C().f()). Both the class and the instance are ignored, and
        neither is passed implicitly as the first argument to the method.
        
        Static methods in Python are similar to those found in Java or C++.
        For a more advanced concept, see the classmethod builtin."""
    def to_meshio(self) -> Any:
        """The mesh as a `meshio.Mesh` with one "tetra" cell block."""
    def lumped_masses(self, density: Any) -> Any:
        """Lumped vertex masses, (N,): each tetrahedron's mass $\\rho V_e$ split equally among its 4
        vertices. `density` (kg/m^3 for kg masses with lengths in m) is one positive number or
        one per tetrahedron."""
    def compute_deformation_gradient(self, current_vertices: Any) -> Any:
        """The deformation gradients $F_e = D_s D_m^{-1}$, $D_s = [x_1 - x_0, x_2 - x_0, x_3 - x_0]$,
        at `current_vertices` (N, 3): (T, 3, 3)."""
    def collision_mesh(self) -> Any:
        """The `CollisionMesh` of the boundary surface: its vertices are `boundary_vertices`,
        `collision_mesh().vertices(x)` maps (N, 3) mesh positions onto it."""
    @property
    def num_vertices(self) -> Any:
        """N, the number of vertices."""
    @property
    def rest_shape_matrices(self) -> Any:
        """Rest shape matrices $D_m = [X_1 - X_0, X_2 - X_0, X_3 - X_0]$ (columns), (T, 3, 3)."""
    @property
    def surface_faces(self) -> Any:
        """Boundary triangles in surface vertex ids (indices into `boundary_vertices`)."""
    @property
    def rest_shape_inverses(self) -> Any:
        """$D_m^{-1}$ of every tetrahedron, (T, 3, 3)."""
    @property
    def Dm_inv(self) -> Any:
        """torch-diffsim's name for `rest_shape_inverses`."""
    @property
    def boundary_faces(self) -> Any:
        """Boundary triangles (F, 3) in mesh vertex ids, oriented so
        $(f_1 - f_0) \\times (f_2 - f_0)$ points outward."""
    @property
    def boundary_vertices(self) -> Any:
        """Mesh ids of the boundary vertices, increasing (S,): surface vertex i is mesh vertex
        `boundary_vertices[i]`, the numbering of `collision_mesh()`."""
    @property
    def rest_positions(self) -> Any:
        """Rest positions, (N, 3) (same as `vertices`)."""
    @property
    def rest_volumes(self) -> Any:
        """Rest volumes $V_e = \\det(D_m)/6 > 0$ (length^3), (T,)."""
    @property
    def surface_edges(self) -> Any:
        """Boundary edges in surface vertex ids (indices into `boundary_vertices`)."""
    @property
    def tetrahedra(self) -> Any:
        """Tetrahedra, (T, 4) int64 vertex indices, positively oriented."""
    @property
    def surface_vertex_ids(self) -> Any:
        """For every mesh vertex its surface index (position in `boundary_vertices`), -1 for an
        interior vertex, (N,)."""
    @property
    def num_elements(self) -> Any:
        """T, the number of tetrahedra."""
    @property
    def vertices(self) -> Any:
        """Rest positions, (N, 3)."""
    @property
    def Dm(self) -> Any:
        """torch-diffsim's name for `rest_shape_matrices`."""
    @property
    def total_rest_volume(self) -> Any:
        """$\\sum_e V_e$."""
    @property
    def ndof(self) -> Any:
        """3 N, the length of flat position and gradient vectors."""
    @property
    def boundary_edges(self) -> Any:
        """Edges of the boundary triangles (E, 2) in mesh vertex ids."""
    @property
    def rest_volume(self) -> Any:
        """torch-diffsim's name for `rest_volumes`."""

class VertexRepulsion:
    """Penalty repulsion between surface vertices of a `TetrahedralMesh` that share no
    tetrahedron: $E = \\sum \\frac{k}{2}(d_0 - d_{ij})^2$ over pairs closer than $d_0$
    (`collision_distance`), $k$ = `stiffness`, found through a spatial hash, the closest
    `max_pairs` kept (ties by vertex ids: deterministic). Forces $f = -\\nabla E$ with the
    pair set held fixed."""
    def __repr__(self) -> Any:
        """Return repr(self)."""
    def __eq__(self, value: Any) -> Any:
        """Return self==value."""
    def __reduce__(self) -> Any:
        """Pickles as the constructor call on its three settings."""
    def pairs(self, mesh: Any, positions: Any) -> Any:
        """The pairs at `positions` (N, 3), closest first: ((K, 2) int64 mesh vertex ids with
        i < j, (K,) distances)."""
    def energy(self, mesh: Any, positions: Any) -> Any:
        """$E$ at `positions` (N, 3)."""
    def forces(self, mesh: Any, positions: Any) -> Any:
        """The forces $-\\nabla E$ at `positions` (N, 3): (N, 3)."""
    @property
    def stiffness(self) -> Any:
        """$k$."""
    @property
    def max_pairs(self) -> Any:
        """The cap on pairs per call."""
    @property
    def collision_distance(self) -> Any:
        """$d_0$."""

def point_triangle_distances(p: Any, v0: Any, v1: Any, v2: Any) -> Any:
    """Squared distances and nearest points between every point `p` (N, 3) and every triangle
    (`v0`, `v1`, `v2`, each (M, 3)): returns (N, M) squared distances (the full point-triangle
    distance: to the face, an edge or a vertex, whichever is nearest) and (N, M, 3) nearest
    points on the triangles."""


# The implicit-Euler IPC simulator (issue 8).

class IPCImplicitEulerSolver:
    """The settings of the implicit-Euler IPC solver: each step minimises
    ``1/2 (x - x_hat)^T M (x - x_hat) + h^2 Psi(x) + kappa B(x) + h D`` by Newton's method with
    PSD-projected Hessians and a CCD-filtered line search, so no iterate penetrates.

    ``dt`` the time step (s, > 0); ``gravity`` a number (along y, the up axis) or 3 components
    (m/s^2); ``dhat`` the barrier's activation distance (m, > 0); ``barrier_stiffness`` None for
    the adaptive kappa or a fixed positive value; ``friction_mu`` (>= 0) and ``epsv`` (m/s, > 0)
    the lagged friction; ``ground_height`` a ground plane y = height or None;
    ``newton_tolerance`` (> 0, relative to the bounding-box diagonal per second);
    ``max_newton_iterations``, ``max_line_search_steps`` (>= 1) the limits beyond which a step
    fails with RuntimeError; ``dmin`` (>= 0) the thickness; ``lagged_iterations`` (>= 1);
    ``derivatives`` "handwritten" or "autodiff" (or a :class:`Derivatives`); ``planes`` more
    half-spaces as (origin, normal) pairs, the normal pointing to the free side;
    ``polish_steps`` (>= 0) Newton steps with the exact Hessian after each solve converged
    (projected Newton converges only linearly; these make the solution accurate to rounding,
    for finite-difference checks of rollout gradients). A value out of range raises ValueError
    naming it."""
    def __init__(self, dt: float = 0.01, gravity: float | ArrayLike = -9.8, dhat: float = 1e-3,
                 barrier_stiffness: float | None = None, friction_mu: float = 0.0, epsv: float = 1e-3,
                 ground_height: float | None = None, newton_tolerance: float = 1e-5,
                 max_newton_iterations: int = 100, dmin: float = 0.0, lagged_iterations: int = 1,
                 derivatives: str | Derivatives = "handwritten",
                 planes: Sequence[tuple[ArrayLike, ArrayLike]] | None = None,
                 broad_phase_method: BroadPhaseMethod = ..., max_line_search_steps: int = 40,
                 polish_steps: int = 0) -> None: ...
    def __eq__(self, value: object, /) -> bool:
        """Equal settings."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as the constructor call with every setting."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def dt(self) -> float:
        """The time step (s)."""
    @property
    def gravity(self) -> float | tuple[float, float, float]:
        """The gravitational acceleration: its y component when it is along y, else 3 components."""
    @property
    def gravity_vector(self) -> tuple[float, float, float]:
        """The gravitational acceleration's 3 components (m/s^2)."""
    @property
    def dhat(self) -> float:
        """The barrier's activation distance (m)."""
    @property
    def barrier_stiffness(self) -> float | None:
        """The fixed barrier stiffness, or None for the adaptive one."""
    @property
    def friction_mu(self) -> float:
        """The friction coefficient."""
    @property
    def epsv(self) -> float:
        """The friction's static velocity threshold (m/s)."""
    @property
    def ground_height(self) -> float | None:
        """The ground plane's height, or None."""
    @property
    def newton_tolerance(self) -> float:
        """Newton's tolerance."""
    @property
    def max_newton_iterations(self) -> int:
        """Newton iterations per solve before a step fails."""
    @property
    def max_line_search_steps(self) -> int:
        """Line-search halvings before a step fails."""
    @property
    def dmin(self) -> float:
        """The thickness (m)."""
    @property
    def lagged_iterations(self) -> int:
        """Friction lagging iterations per step."""
    @property
    def derivatives(self) -> str:
        """"handwritten" or "autodiff"."""
    @property
    def planes(self) -> list[tuple[list[float], list[float]]]:
        """The half-spaces besides the ground: (origin, unit normal) pairs."""
    @property
    def broad_phase_method(self) -> BroadPhaseMethod:
        """The broad phase of collisions and CCD."""
    @property
    def polish_steps(self) -> int:
        """Exact-Hessian Newton steps after each converged solve."""

class Rollout:
    """A rollout of :meth:`Simulator.rollout`: ``positions`` and ``velocities``
    (num_steps + 1, N, 3), entry 0 the state before the first step, ``external_forces``
    (num_steps, N, 3), ``diagnostics`` (one dict per step); ``rollout["positions"]`` etc. read
    them too. :meth:`backward` differentiates a loss over the trajectory by the adjoint of each
    step's optimality condition (implicit function theorem, exact Hessian at each solution),
    holding each step's barrier stiffness and every state's contact set fixed; the lagged
    friction's normal forces and tangent bases are differentiated through their lagging point."""
    def backward(self, dloss_dpositions: ArrayLike | None = None,
                 dloss_dvelocities: ArrayLike | None = None) -> dict[str, Any]:
        """The gradient of a loss L given dL/dx_t and dL/dv_t (arrays shaped like ``positions``;
        None: L does not depend on them): a dict of ``initial_positions``,
        ``initial_velocities`` (N, 3), ``external_forces`` (num_steps, N, 3), ``youngs_modulus``
        and ``poissons_ratio`` (floats for a global material, one per tetrahedron otherwise),
        ``density`` and ``friction_mu``. ValueError on malformed arrays, RuntimeError if a step's
        exact Hessian is singular."""
    def __getitem__(self, key: str) -> Any:
        """"positions", "velocities", "external_forces" or "diagnostics"."""
    @staticmethod
    def _from_parts(mesh: TetrahedralMesh, material: Material, solver: IPCImplicitEulerSolver, density: float,
                    fixed_vertices: Sequence[int], positions: ArrayLike, velocities: ArrayLike,
                    external_forces: ArrayLike, diagnostics: list[dict[str, Any]],
                    records: Sequence[tuple[float, float, ArrayLike | None]]) -> Rollout:
        """The rollout pickled parts describe (each checked)."""
    def __eq__(self, value: object, /) -> bool:
        """Equal simulations, states, forces, diagnostics and records."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as ``Rollout._from_parts(...)``."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def positions(self) -> NDArray[np.float64]:
        """The positions (num_steps + 1, N, 3) (m)."""
    @property
    def velocities(self) -> NDArray[np.float64]:
        """The velocities (num_steps + 1, N, 3) (m/s)."""
    @property
    def external_forces(self) -> NDArray[np.float64]:
        """The external forces of every step (num_steps, N, 3) (N)."""
    @property
    def diagnostics(self) -> list[dict[str, Any]]:
        """One ``step()`` dict per step."""
    @property
    def num_steps(self) -> int:
        """The number of steps."""

class Simulator:
    """An implicit-Euler IPC simulation: ``mesh`` a :class:`TetrahedralMesh`, ``material`` a
    ``diffipc.material`` class (global or per-element parameters), ``solver`` an
    :class:`IPCImplicitEulerSolver`, ``density`` (kg/m^3, > 0). Starts at rest in the rest
    positions; an intersecting start, a vertex not above the ground or a plane, or a bad setting
    raises ValueError before any step. Steps release the GIL; a step that does not converge
    raises RuntimeError and leaves the state as it was."""
    def __init__(self, mesh: TetrahedralMesh, material: Material, solver: IPCImplicitEulerSolver,
                 density: float = 1000.0) -> None: ...
    def step(self) -> dict[str, Any]:
        """One time step; its diagnostics: newton_iterations, line_search_steps, min_distance
        (inf when nothing is within dhat + dmin), energy, barrier_stiffness, num_collisions,
        symbolic_factorizations, time (s, after the step), seconds (wall clock)."""
    def rollout(self, num_steps: int, forces: ArrayLike | None = None, progress: bool | None = None,
                frames: str | None = None) -> Rollout:
        """``num_steps`` steps: a :class:`Rollout` of ``positions`` and ``velocities``
        (num_steps + 1, N, 3) (entry 0 the state before), ``diagnostics`` (a list of ``step()``
        dicts) and ``backward``. ``forces`` None (the held external forces) or per-step external
        forces (num_steps, N, 3), the held ones unchanged after. ``progress``
        shows a tqdm bar if tqdm is installed (None: when num_steps >= 100 and stderr is a
        terminal); ``frames`` a format string such as "out/frame_{:04d}.ply" (or .obj): the
        boundary surface of every state is written there."""
    def set_state(self, positions: ArrayLike, velocities: ArrayLike) -> None:
        """Sets positions and velocities (N, 3); ValueError, changing nothing, if they are
        malformed, not finite, inverted, intersecting or below a plane."""
    def fix_vertices(self, indices: Sequence[int]) -> None:
        """Fixes these vertices where they are now (zero velocity from now on)."""
    def mechanical_energy(self) -> float:
        """Kinetic + elastic + gravitational potential energy (relative to the origin) (J)."""
    @staticmethod
    def _from_state(mesh: TetrahedralMesh, material: Material, solver: IPCImplicitEulerSolver, density: float,
                    state: dict[str, Any]) -> Simulator:
        """The simulation a pickled state describes (checked as the setters check)."""
    def __eq__(self, value: object, /) -> bool:
        """Equal mesh, material, solver, density and state."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickles as ``Simulator._from_state(mesh, material, solver, density, state)``."""
    def __repr__(self, /) -> str:
        """Return repr(self)."""
    @property
    def positions(self) -> NDArray[np.float64]:
        """The positions (N, 3); settable (checked)."""
    @positions.setter
    def positions(self, value: ArrayLike) -> None: ...
    @property
    def velocities(self) -> NDArray[np.float64]:
        """The velocities (N, 3); settable (checked)."""
    @velocities.setter
    def velocities(self, value: ArrayLike) -> None: ...
    @property
    def external_forces(self) -> NDArray[np.float64]:
        """The external force per vertex (N, 3) (N), held over the next steps; settable."""
    @external_forces.setter
    def external_forces(self, value: ArrayLike) -> None: ...
    @property
    def fixed_vertices(self) -> NDArray[np.int64]:
        """The fixed vertices, increasing."""
    @property
    def time(self) -> float:
        """The simulated time (s)."""
    @property
    def num_steps(self) -> int:
        """The number of steps taken."""
    @property
    def barrier_stiffness(self) -> float | None:
        """The barrier stiffness of the last step (None before the first adaptive step)."""
    @property
    def masses(self) -> NDArray[np.float64]:
        """The lumped vertex masses (N,) (kg)."""
    @property
    def density(self) -> float:
        """The density (kg/m^3)."""
    @property
    def mesh(self) -> TetrahedralMesh:
        """The tetrahedral mesh."""
    @property
    def material(self) -> Material:
        """The material."""
    @property
    def solver(self) -> IPCImplicitEulerSolver:
        """The solver settings."""
