"""The reference IPC implicit-Euler loop for issue 8's benchmark: numpy + scipy + ipctk 1.6.1.

It follows the formulation both implementations share (the helper notes' SIM_SPEC): one time
step h minimises the incremental potential

    E(x) = 1/2 sum_i m_i |x_i - xhat_i|^2 + h^2 Psi(x) + kappa B(x) + h D((x - x_t) / h),
    xhat = x_t + h v_t + h^2 g + h^2 f_ext / m,

with Psi the Neo-Hookean energy, B ipctk's BarrierPotential (stiffness 1) over the boundary
surface plus the ground plane y = ground_height, and D ipctk's FrictionPotential on lagged
tangential collisions, by projected Newton with a CCD-filtered backtracking line search.

It is the comparison baseline, so it is written to be reasonably fast, not deliberately slow:
the elasticity (energy, gradient, per-element 12x12 Hessians, their PSD projection with a
batched ``np.linalg.eigh``) is vectorised over all tetrahedra with numpy, the sparse pattern
of the assembly is precomputed once, contact, friction, CCD and the barrier stiffness come
from ipctk (C++), and the linear solve is SuperLU on the free degrees of freedom.

Ground contact uses ipctk's own plane-vertex collisions (``CollisionMesh.planes``): the
candidates are built with inflation radius dhat + dmin because ipctk only keeps a
plane-vertex candidate when the vertex is within the inflation radius of the plane. Friction
against the ground therefore also comes from ipctk (its tangential collisions include the
plane-vertex ones). The ground CCD is the spec's, in numpy: alpha <= 0.9 gap / (-dy).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import ipctk

# Faces of tetrahedron (0, 1, 2, 3) with outward normals when det[x1-x0, x2-x0, x3-x0] > 0.
_TET_FACES = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])
_CLAMP = ipctk.PSDProjectionMethod.CLAMP


def boundary_faces(tetrahedra: np.ndarray) -> np.ndarray:
    """The faces (F, 3) that belong to exactly one tetrahedron, oriented outward (for
    positively oriented tetrahedra)."""
    faces = tetrahedra[:, _TET_FACES].reshape(-1, 3)
    _, inverse, counts = np.unique(np.sort(faces, axis=1), axis=0, return_inverse=True, return_counts=True)
    return faces[counts[inverse.ravel()] == 1]


def cube_mesh(resolution: int, size: float = 1.0):
    """The cube [-s/2, s/2]^3 on resolution^3 cells of 6 tetrahedra (Kuhn split along the main
    diagonal of each cell), positively oriented: ((r+1)^3, 3) vertices, (6 r^3, 4) tetrahedra.
    Vertex (i, j, k) is index i + (r+1)(j + (r+1) k)."""
    r = int(resolution)
    if r < 1:
        raise ValueError("resolution: expected at least 1")
    g = np.linspace(-size / 2, size / 2, r + 1)
    zz, yy, xx = np.meshgrid(g, g, g, indexing="ij")
    vertices = np.stack([xx.ravel(), yy.ravel(), zz.ravel()], axis=1)
    i, j, k = (a.ravel() for a in np.meshgrid(np.arange(r), np.arange(r), np.arange(r), indexing="ij"))
    corner = lambda di, dj, dk: (i + di) + (r + 1) * ((j + dj) + (r + 1) * (k + dk))  # noqa: E731
    # The six monotone lattice paths from corner (0,0,0) to (1,1,1), one tetrahedron each.
    tets = []
    for axes in ([0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]):
        step = [0, 0, 0]
        path = [corner(0, 0, 0)]
        for a in axes:
            step[a] = 1
            path.append(corner(*step))
        tets.append(np.stack(path, axis=1))
    tets = np.concatenate(tets)
    xe = vertices[tets]
    det = np.linalg.det(np.stack([xe[:, 1] - xe[:, 0], xe[:, 2] - xe[:, 0], xe[:, 3] - xe[:, 0]], axis=2))
    flip = det < 0
    tets[flip] = tets[flip][:, [0, 2, 1, 3]]
    return vertices, tets


def psd_clamp(matrices: np.ndarray) -> np.ndarray:
    """Each symmetric matrix of the batch (..., n, n) with its negative eigenvalues set to 0."""
    w, q = np.linalg.eigh(matrices)
    np.maximum(w, 0.0, out=w)
    return np.einsum("...ij,...j,...kj->...ik", q, w, q, optimize=True)


class ReferenceSimulator:
    """Implicit-Euler IPC simulation of one tetrahedral body (SI units, y up).

    ``vertices`` (N, 3) and ``tetrahedra`` (T, 4) are the rest mesh (also the initial state,
    at rest). ``barrier_stiffness=None`` selects ipctk's adaptive stiffness; ``ground_height``
    None means no ground. ``fixed_vertices``: indices whose positions never change.
    """

    def __init__(
        self,
        vertices,
        tetrahedra,
        density=1000.0,
        youngs_modulus=1e5,
        poissons_ratio=0.4,
        dt=0.01,
        gravity=-9.8,
        dhat=1e-3,
        barrier_stiffness=None,
        friction_mu=0.0,
        epsv=1e-3,
        ground_height=None,
        newton_tolerance=1e-5,
        max_newton_iterations=100,
        fixed_vertices=None,
        lagged_iterations=1,
        dmin=0.0,
        external_forces=None,
    ):
        rest = np.array(vertices, dtype=np.float64, order="C")
        tets = np.array(tetrahedra, dtype=np.int64, order="C")
        if rest.ndim != 2 or rest.shape[1] != 3:
            raise ValueError(f"vertices: expected shape (N, 3), got {rest.shape}")
        if tets.ndim != 2 or tets.shape[1] != 4:
            raise ValueError(f"tetrahedra: expected shape (T, 4), got {tets.shape}")
        if tets.size and (tets.min() < 0 or tets.max() >= len(rest)):
            raise ValueError("tetrahedra: vertex index out of range")
        if dt <= 0 or dhat <= 0 or density <= 0 or youngs_modulus <= 0:
            raise ValueError("dt, dhat, density and youngs_modulus must be positive")
        if not -1.0 < poissons_ratio < 0.5:
            raise ValueError("poissons_ratio: expected a value in (-1, 0.5)")
        n = len(rest)
        self.rest = rest
        self.tets = tets
        self.dt = float(dt)
        self.dhat = float(dhat)
        self.dmin = float(dmin)
        self.gravity = np.array([0.0, float(gravity), 0.0])
        self.mu_friction = float(friction_mu)
        self.epsv = float(epsv)
        self.ground_height = None if ground_height is None else float(ground_height)
        self.newton_tolerance = float(newton_tolerance)
        self.max_newton_iterations = int(max_newton_iterations)
        self.lagged_iterations = max(1, int(lagged_iterations))
        self.fixed_kappa = None if barrier_stiffness is None else float(barrier_stiffness)
        self.kappa = self.fixed_kappa if self.fixed_kappa is not None else 0.0
        self.lame_mu = youngs_modulus / (2.0 * (1.0 + poissons_ratio))
        self.lame_lambda = youngs_modulus * poissons_ratio / ((1.0 + poissons_ratio) * (1.0 - 2.0 * poissons_ratio))

        # Rest geometry: Dm = [X1-X0, X2-X0, X3-X0], V = det(Dm)/6, B (T, 4, 3) = dF/dx_a rows.
        xe = rest[tets]
        dm = np.stack([xe[:, 1] - xe[:, 0], xe[:, 2] - xe[:, 0], xe[:, 3] - xe[:, 0]], axis=2)
        det = np.linalg.det(dm)
        if np.any(det <= 0):
            raise ValueError("tetrahedra: every tetrahedron needs a positive rest volume (det Dm > 0)")
        self.volumes = det / 6.0
        self.dm_inv = np.linalg.inv(dm)
        self.shape_grads = np.concatenate([-self.dm_inv.sum(axis=1, keepdims=True), self.dm_inv], axis=1)
        masses = np.zeros(n)
        np.add.at(masses, tets.ravel(), np.repeat(density * self.volumes / 4.0, 4))
        if np.any(masses <= 0):
            raise ValueError("vertices: every vertex must belong to a tetrahedron (zero lumped mass)")
        self.masses = masses
        self.mass_dof = np.repeat(masses, 3)
        self.f_ext = np.zeros((n, 3)) if external_forces is None else np.array(external_forces, dtype=np.float64)

        # Sparse pattern of the element Hessians (T*144 entries) plus the lumped mass diagonal.
        dofs = (3 * tets[:, :, None] + np.arange(3)).reshape(-1, 12)
        self.elem_dofs = dofs
        self.h_rows = np.concatenate([np.repeat(dofs, 12, axis=1).ravel(), np.arange(3 * n)])
        self.h_cols = np.concatenate([np.tile(dofs, (1, 12)).ravel(), np.arange(3 * n)])

        fixed = np.zeros(n, dtype=bool)
        if fixed_vertices is not None:
            idx = np.asarray(fixed_vertices, dtype=np.int64).ravel()
            if idx.size and (idx.min() < 0 or idx.max() >= n):
                raise ValueError("fixed_vertices: vertex index out of range")
            fixed[idx] = True
        self.fixed = fixed
        self.free_dofs = np.flatnonzero(~np.repeat(fixed, 3))

        # Collision mesh: the outward boundary surface. `mesh` carries the ground plane (for
        # collisions, barrier and friction); `mesh_ccd` does not (self-contact CCD only: the
        # ground CCD is the spec's rule, in numpy).
        faces = boundary_faces(tets).astype(np.int32)
        edges = ipctk.edges(faces)
        self.faces = faces
        self.mesh_ccd = ipctk.CollisionMesh.build_from_full_mesh(rest, edges, faces)
        self.mesh = ipctk.CollisionMesh.build_from_full_mesh(rest, edges, faces)
        if self.ground_height is not None:
            self.mesh.planes = [ipctk.Hyperplane(np.array([0.0, 1.0, 0.0]), np.array([0.0, self.ground_height, 0.0]))]
        self.surface = np.array([self.mesh.to_full_vertex_id(i) for i in range(self.mesh.num_vertices)], dtype=np.int64)
        self.surface_dofs = (3 * self.surface[:, None] + np.arange(3)).ravel()
        self.barrier = ipctk.BarrierPotential(self.dhat, 1.0)
        self.friction = ipctk.FrictionPotential(self.epsv)

        self.x = rest.copy()
        self.v = np.zeros_like(rest)
        self.time = 0.0

    # ----------------------------------------------------------------------------- elasticity
    def _deformation(self, x):
        xe = x[self.tets]
        ds = np.stack([xe[:, 1] - xe[:, 0], xe[:, 2] - xe[:, 0], xe[:, 3] - xe[:, 0]], axis=2)
        return ds @ self.dm_inv

    def elastic_energy(self, x) -> float:
        """Psi(x) = sum_e V_e psi(F_e); +inf when a tetrahedron is inverted (J <= 0)."""
        f = self._deformation(x)
        j = np.linalg.det(f)
        if np.any(j <= 0):
            return np.inf
        log_j = np.log(j)
        psi = 0.5 * self.lame_mu * (np.einsum("eij,eij->e", f, f) - 3.0) - self.lame_mu * log_j
        psi += 0.5 * self.lame_lambda * log_j**2
        return float(self.volumes @ psi)

    def elastic_derivatives(self, x, hessian=True):
        """(Psi, dPsi/dx (N, 3), PSD-clamped element Hessians (T, 12, 12) or None)."""
        mu, lam = self.lame_mu, self.lame_lambda
        f = self._deformation(x)
        j = np.linalg.det(f)
        if np.any(j <= 0):
            raise ValueError("an inverted tetrahedron at a Newton iterate (J <= 0)")
        log_j = np.log(j)
        f_inv = np.linalg.inv(f)
        f_inv_t = f_inv.transpose(0, 2, 1)
        psi = 0.5 * mu * (np.einsum("eij,eij->e", f, f) - 3.0) - mu * log_j + 0.5 * lam * log_j**2
        # P = mu (F - F^-T) + lam ln J F^-T; dPsi/dx_a = V_e P B_a.
        p = mu * (f - f_inv_t) + (lam * log_j)[:, None, None] * f_inv_t
        g_elem = self.volumes[:, None, None] * np.einsum("eij,eaj->eai", p, self.shape_grads)
        grad = np.bincount(self.elem_dofs.ravel(), weights=g_elem.ravel(), minlength=x.size).reshape(-1, 3)
        if not hessian:
            return float(self.volumes @ psi), grad, None
        # d2psi/dF_ij dF_kl = mu d_ik d_jl + (mu - lam ln J) Finv_jk Finv_li + lam Finv_ji Finv_lk.
        t = len(self.tets)
        d2 = np.einsum("ejk,eli->eijkl", f_inv, f_inv) * (mu - lam * log_j)[:, None, None, None, None]
        d2 += lam * np.einsum("eji,elk->eijkl", f_inv, f_inv)
        d2 += mu * np.einsum("ik,jl->ijkl", np.eye(3), np.eye(3))[None]
        # K[a m, b n] = V sum_{j,l} d2[m j n l] B[a j] B[b l].
        k = np.einsum("emjnl,eaj,ebl->eambn", d2, self.shape_grads, self.shape_grads, optimize=True)
        k = k.reshape(t, 12, 12) * self.volumes[:, None, None]
        k = 0.5 * (k + k.transpose(0, 2, 1))
        return float(self.volumes @ psi), grad, psd_clamp(k)

    # ------------------------------------------------------------------------------- contact
    def _collisions(self, x):
        """ipctk's normal collisions at x (self-contact + ground), built from candidates with
        inflation radius dhat + dmin so that plane-vertex pairs within dhat are kept."""
        xs = x[self.surface]
        candidates = ipctk.Candidates()
        candidates.build(self.mesh, xs, self.dhat + self.dmin)
        collisions = ipctk.NormalCollisions()
        collisions.build(candidates, self.mesh, xs, self.dhat, self.dmin)
        return collisions

    def _min_distance(self, collisions, x):
        """ipctk's compute_minimum_distance over the active collisions: a SQUARED distance (m^2),
        inf when none is active; passed as is to update_barrier_stiffness, as ipctk's own
        simulation tutorial does."""
        if collisions.empty():
            return np.inf
        return float(collisions.compute_minimum_distance(self.mesh, x[self.surface]))

    @staticmethod
    def _solve(hess, rhs):
        """SuperLU on the symmetric positive definite system: symmetric mode, minimum-degree
        ordering of A^T + A, no pivoting (the fastest of scipy's SuperLU settings here)."""
        lu = spla.splu(hess, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options=dict(SymmetricMode=True))
        return lu.solve(rhs)

    def _to_full(self, g_surface):
        out = np.zeros(self.x.size)
        out[self.surface_dofs] = g_surface
        return out

    def _surface_matrix_to_full(self, h):
        h = h.tocoo()
        return self.surface_dofs[h.row], self.surface_dofs[h.col], h.data

    # -------------------------------------------------------------------------------- energy
    def _energy(self, x, x_hat, kappa, collisions, friction):
        """E(x) with the given (rebuilt at x) normal collisions and the lagged friction set."""
        psi = self.elastic_energy(x)
        if not np.isfinite(psi):
            return np.inf
        d = x - x_hat
        e = 0.5 * float(np.einsum("i,ij,ij->", self.masses, d, d)) + self.dt**2 * psi
        if not collisions.empty():
            e += kappa * self.barrier(collisions, self.mesh, x[self.surface])
        if friction is not None:
            vel = (x[self.surface] - self.x_t[self.surface]) / self.dt
            e += self.dt * self.friction(friction, self.mesh, vel)
        return e

    def _ground_stepsize(self, x, dx):
        if self.ground_height is None:
            return 1.0
        gap = x[self.surface, 1] - self.ground_height - self.dmin
        dy = dx[self.surface, 1]
        down = dy < 0
        if not np.any(down):
            return 1.0
        return float(min(1.0, 0.9 * np.min(gap[down] / -dy[down])))

    def _build_friction(self, x, kappa):
        if self.mu_friction <= 0:
            return None
        collisions = self._collisions(x)
        friction = ipctk.TangentialCollisions()
        if not collisions.empty():
            friction.build(
                self.mesh, x[self.surface], collisions, ipctk.BarrierPotential(self.dhat, kappa), self.mu_friction
            )
        return friction if not friction.empty() else None

    # ---------------------------------------------------------------------------------- step
    def step(self) -> dict:
        """One implicit-Euler step; returns newton_iterations (linear solves, the converged
        one included, summed over friction lagging), line_search_steps (energy halvings),
        min_distance (smallest active contact distance at the end in m, not squared; inf if none), energy (E at
        the solution, with the final kappa), kappa, and energy_history: per Newton iteration
        (E before, E after) at the same kappa."""
        h = self.dt
        n = len(self.x)
        x_t = self.x.copy()
        self.x_t = x_t
        x_hat = x_t + h * self.v + h**2 * self.gravity + h**2 * self.f_ext / self.masses[:, None]
        bbox = float(ipctk.world_bbox_diagonal_length(x_t))
        collisions = self._collisions(x_t)

        kappa_max = np.inf
        if self.fixed_kappa is None:
            _, g_el, _ = self.elastic_derivatives(x_t, hessian=False)
            grad_energy = (self.masses[:, None] * (x_t - x_hat) + h**2 * g_el).ravel()
            if collisions.empty():
                grad_barrier = np.zeros(3 * n)
            else:
                grad_barrier = self._to_full(self.barrier.gradient(collisions, self.mesh, x_t[self.surface]))
            kappa0, kappa_max = ipctk.initial_barrier_stiffness(
                bbox, self.barrier.barrier, self.dhat, float(np.mean(self.masses)), grad_energy, grad_barrier,
                dmin=self.dmin,
            )
            self.kappa = max(self.kappa, kappa0)
        kappa = self.kappa

        x = x_t.copy()
        iterations = 0
        halvings = 0
        history = []
        prev_min_dist = self._min_distance(collisions, x)
        converged = False
        # Without friction there is nothing to re-linearise: one Newton solve.
        for _lag in range(self.lagged_iterations if self.mu_friction > 0 else 1):
            friction = self._build_friction(x, kappa)
            converged = False
            for _ in range(self.max_newton_iterations):
                # Gradient and projected Hessian of E at x.
                _, g_el, k_el = self.elastic_derivatives(x)
                grad = (self.masses[:, None] * (x - x_hat) + h**2 * g_el).ravel()
                rows, cols = [self.h_rows], [self.h_cols]
                data = [(h**2 * k_el).ravel(), self.mass_dof]
                xs = x[self.surface]
                if not collisions.empty():
                    grad += kappa * self._to_full(self.barrier.gradient(collisions, self.mesh, xs))
                    r, c, d = self._surface_matrix_to_full(self.barrier.hessian(collisions, self.mesh, xs, _CLAMP))
                    rows.append(r), cols.append(c), data.append(kappa * d)
                if friction is not None:
                    vel = (xs - x_t[self.surface]) / h
                    grad += self._to_full(self.friction.gradient(friction, self.mesh, vel))
                    r, c, d = self._surface_matrix_to_full(self.friction.hessian(friction, self.mesh, vel, _CLAMP))
                    rows.append(r), cols.append(c), data.append(d / h)
                hess = sp.coo_matrix(
                    (np.concatenate(data), (np.concatenate(rows), np.concatenate(cols))), shape=(3 * n, 3 * n)
                ).tocsc()
                free = self.free_dofs
                if len(free) < 3 * n:
                    hess = hess[free][:, free]
                dx = np.zeros(3 * n)
                dx[free] = self._solve(hess, -grad[free])
                dx = dx.reshape(n, 3)
                iterations += 1
                if np.max(np.abs(dx)) / h < self.newton_tolerance * bbox:
                    converged = True
                    break

                # Line search: CCD-feasible, then backtrack on the energy.
                e0 = self._energy(x, x_hat, kappa, collisions, friction)
                alpha = min(
                    1.0,
                    ipctk.compute_collision_free_stepsize(
                        self.mesh_ccd, x[self.surface], (x + dx)[self.surface], min_distance=self.dmin
                    ),
                    self._ground_stepsize(x, dx),
                )
                for _halving in range(31):
                    x_new = x + alpha * dx
                    collisions_new = self._collisions(x_new)
                    e1 = self._energy(x_new, x_hat, kappa, collisions_new, friction)
                    if e1 <= e0 or _halving == 30:
                        break
                    alpha *= 0.5
                    halvings += 1
                history.append((e0, e1))
                x, collisions = x_new, collisions_new

                if self.fixed_kappa is None:
                    min_dist = self._min_distance(collisions, x)
                    kappa = ipctk.update_barrier_stiffness(prev_min_dist, min_dist, kappa_max, kappa, bbox, dmin=self.dmin)
                    prev_min_dist = min_dist
        self.kappa = kappa
        energy = self._energy(x, x_hat, kappa, collisions, friction)
        self.v = (x - x_t) / h
        self.x = x
        self.time += h
        return {
            "newton_iterations": iterations,
            "line_search_steps": halvings,
            "min_distance": float(np.sqrt(self._min_distance(collisions, x))),
            "energy": energy,
            "kappa": kappa,
            "converged": converged,
            "energy_history": history,
        }

    def has_intersections(self) -> bool:
        """ipctk's self-intersection test on the boundary surface at the current x."""
        return bool(ipctk.has_intersections(self.mesh_ccd, self.x[self.surface]))
