//! The largest collision-free fraction of a linear step of a whole mesh, and whether a step
//! is collision free: broad phase on swept boxes, then the narrow phase in parallel.

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use super::NarrowPhaseCcd;
use super::narrow_phase::check_query;
use crate::broad_phase::BroadPhaseMethod;
use crate::candidates::Candidates;
use crate::error::{Error, Result};
use crate::intersections::has_intersections;
use crate::mesh::CollisionMesh;

/// Checks what every step-size call needs: both arrays fit `mesh` (shape, finite values),
/// `min_distance` is finite and at least 0, and the narrow phase's settings are valid.
fn check_step<N: NarrowPhaseCcd>(
    mesh: &CollisionMesh,
    vertices_t0: &[f64],
    vertices_t1: &[f64],
    min_distance: f64,
    narrow_phase: &N,
) -> Result<()> {
    mesh.check_vertices("vertices_t0", vertices_t0)?;
    mesh.check_vertices("vertices_t1", vertices_t1)?;
    check_query(min_distance, 1.0)?;
    narrow_phase.validate()
}

/// Half the separation, so two boxes overlap whenever their elements may come within
/// `min_distance` (each box is rounded outwards as well).
fn inflation_radius(min_distance: f64) -> f64 {
    0.5 * min_distance
}

/// The candidates of the step: every pair whose boxes, swept from t0 to t1 and inflated by
/// half of `min_distance`, overlap.
fn swept_candidates(
    mesh: &CollisionMesh,
    vertices_t0: &[f64],
    vertices_t1: &[f64],
    min_distance: f64,
    method: BroadPhaseMethod,
) -> Result<Candidates> {
    Candidates::build(mesh, vertices_t0, Some(vertices_t1), inflation_radius(min_distance), method)
}

/// The earliest time of impact over the pairs of the swept broad phase (1 if none), on
/// arrays already checked: with the hash grid on a 3D surface mesh (no codimensional
/// vertices or edges) straight from the grid's cells ([`super::swept_grid`]), otherwise
/// through the candidate lists.
fn earliest_impact<N: NarrowPhaseCcd>(
    mesh: &CollisionMesh,
    vertices_t0: &[f64],
    vertices_t1: &[f64],
    method: BroadPhaseMethod,
    min_distance: f64,
    narrow_phase: &N,
) -> Result<f64> {
    if method == BroadPhaseMethod::HashGrid
        && mesh.dim() == 3
        && mesh.codim_vertices().is_empty()
        && mesh.codim_edges().is_empty()
        && let Some(step) = super::swept_grid::stepsize(
            mesh,
            vertices_t0,
            vertices_t1,
            inflation_radius(min_distance),
            min_distance,
            narrow_phase,
        )?
    {
        return Ok(step);
    }
    swept_candidates(mesh, vertices_t0, vertices_t1, min_distance, method)?.compute_collision_free_stepsize(
        mesh,
        vertices_t0,
        vertices_t1,
        min_distance,
        narrow_phase,
    )
}

/// The largest fraction $\alpha \in [0, 1]$ of the step from `vertices_t0` to `vertices_t1`
/// (flat row-major, the mesh's dimension) such that on the linear trajectory up to $\alpha$
/// no two elements of `mesh` come within `min_distance` (a distance), as far as the
/// conservative `narrow_phase` can prove: the earliest time of impact over the candidates of
/// the broad phase (`method`) run on swept boxes inflated by `min_distance / 2`. 1 when
/// nothing can collide.
///
/// **A start state that already touches or intersects** gives 0: no step is collision free.
/// Touching (two non-adjacent elements within `min_distance` at t0) is IPC Toolkit's
/// documented `toi = 0`; an intersection without such a pair (an edge through a triangle,
/// which CCD alone cannot see) is found by [`crate::intersections::has_intersections`] on the
/// start state, run beside the broad phase. It is not an error, so a line search simply
/// refuses the step.
///
/// Fails on arrays that do not fit the mesh, a non-finite coordinate, a negative or
/// non-finite `min_distance`, or narrow-phase settings out of range.
pub fn compute_collision_free_stepsize<N: NarrowPhaseCcd>(
    mesh: &CollisionMesh,
    vertices_t0: &[f64],
    vertices_t1: &[f64],
    method: BroadPhaseMethod,
    min_distance: f64,
    narrow_phase: &N,
) -> Result<f64> {
    check_step(mesh, vertices_t0, vertices_t1, min_distance, narrow_phase)?;
    let (step, intersecting) = rayon::join(
        || earliest_impact(mesh, vertices_t0, vertices_t1, method, min_distance, narrow_phase),
        || has_intersections(mesh, vertices_t0, method),
    );
    if intersecting? {
        return Ok(0.0);
    }
    step
}

/// [`compute_collision_free_stepsize`] without the intersection test of the start state
/// (IPC Toolkit's behaviour, which assumes `vertices_t0` is intersection free): a start state
/// that interpenetrates without any pair within `min_distance` is not noticed. Saves the
/// broad phase of that test (about as long as the swept one on large meshes).
pub fn compute_collision_free_stepsize_assuming_intersection_free<N: NarrowPhaseCcd>(
    mesh: &CollisionMesh,
    vertices_t0: &[f64],
    vertices_t1: &[f64],
    method: BroadPhaseMethod,
    min_distance: f64,
    narrow_phase: &N,
) -> Result<f64> {
    check_step(mesh, vertices_t0, vertices_t1, min_distance, narrow_phase)?;
    earliest_impact(mesh, vertices_t0, vertices_t1, method, min_distance, narrow_phase)
}

/// Whether the whole step from `vertices_t0` to `vertices_t1` keeps every pair of elements
/// farther than `min_distance` apart, as far as the conservative `narrow_phase` can prove
/// (false when it finds any possible impact in `[0, 1]`; a start state that intersects or is
/// within `min_distance` is not collision free). Errors as [`compute_collision_free_stepsize`].
pub fn is_step_collision_free<N: NarrowPhaseCcd>(
    mesh: &CollisionMesh,
    vertices_t0: &[f64],
    vertices_t1: &[f64],
    method: BroadPhaseMethod,
    min_distance: f64,
    narrow_phase: &N,
) -> Result<bool> {
    check_step(mesh, vertices_t0, vertices_t1, min_distance, narrow_phase)?;
    let (candidates, intersecting) = rayon::join(
        || swept_candidates(mesh, vertices_t0, vertices_t1, min_distance, method),
        || has_intersections(mesh, vertices_t0, method),
    );
    if intersecting? {
        return Ok(false);
    }
    candidates?.is_step_collision_free(mesh, vertices_t0, vertices_t1, min_distance, narrow_phase)
}

/// One candidate's CCD by its index in the concatenation vv, ev, ee, fv.
#[allow(clippy::too_many_arguments)]
fn candidate_ccd<N: NarrowPhaseCcd>(
    candidates: &Candidates,
    i: usize,
    mesh: &CollisionMesh,
    vertices_t0: &[f64],
    vertices_t1: &[f64],
    min_distance: f64,
    tmax: f64,
    narrow_phase: &N,
) -> Result<Option<f64>> {
    let (dim, edges, faces) = (mesh.dim(), mesh.edges(), mesh.faces());
    let args = (vertices_t0, vertices_t1, dim, edges, faces, min_distance, tmax);
    let mut j = i;
    if j < candidates.vv.len() {
        return candidates.vv[j].ccd(args.0, args.1, args.2, args.3, args.4, args.5, args.6, narrow_phase);
    }
    j -= candidates.vv.len();
    if j < candidates.ev.len() {
        return candidates.ev[j].ccd(args.0, args.1, args.2, args.3, args.4, args.5, args.6, narrow_phase);
    }
    j -= candidates.ev.len();
    if j < candidates.ee.len() {
        return candidates.ee[j].ccd(args.0, args.1, args.2, args.3, args.4, args.5, args.6, narrow_phase);
    }
    j -= candidates.ee.len();
    match candidates.fv.get(j) {
        Some(c) => c.ccd(args.0, args.1, args.2, args.3, args.4, args.5, args.6, narrow_phase),
        None => Err(Error::OutOfRange { name: "candidate".into(), reason: format!("no candidate {i}") }),
    }
}

impl Candidates {
    /// [`compute_collision_free_stepsize`] on these candidates (built by the caller, e.g.
    /// with [`Candidates::build`] on swept boxes inflated by at least `min_distance / 2`):
    /// the earliest time of impact over them, 1 if there is none. The start state is not
    /// checked for intersections here (candidates hold no edge-face pairs), as in IPC Toolkit.
    ///
    /// The narrow phase runs in parallel; each candidate is searched only up to the earliest
    /// impact found so far (passed as its `tmax`), so one whose earliest possible impact is
    /// later costs little, and once an impact at 0 is found the rest are skipped.
    pub fn compute_collision_free_stepsize<N: NarrowPhaseCcd>(
        &self,
        mesh: &CollisionMesh,
        vertices_t0: &[f64],
        vertices_t1: &[f64],
        min_distance: f64,
        narrow_phase: &N,
    ) -> Result<f64> {
        check_step(mesh, vertices_t0, vertices_t1, min_distance, narrow_phase)?;
        // Non-negative f64 order equals the order of their bit patterns as u64, so the
        // earliest time is kept with an atomic fetch_min on the bits.
        let earliest = AtomicU64::new(1.0_f64.to_bits());
        (0..self.len()).into_par_iter().with_min_len(64).try_for_each(|i| {
            let tmax = f64::from_bits(earliest.load(Ordering::Relaxed));
            if tmax == 0.0 {
                return Ok(());
            }
            if let Some(toi) = candidate_ccd(self, i, mesh, vertices_t0, vertices_t1, min_distance, tmax, narrow_phase)?
            {
                earliest.fetch_min(toi.max(0.0).to_bits(), Ordering::Relaxed);
            }
            Ok::<(), Error>(())
        })?;
        Ok(f64::from_bits(earliest.load(Ordering::Relaxed)))
    }

    /// [`is_step_collision_free`] on these candidates: true when no candidate may come
    /// within `min_distance` on `[0, 1]`.
    pub fn is_step_collision_free<N: NarrowPhaseCcd>(
        &self,
        mesh: &CollisionMesh,
        vertices_t0: &[f64],
        vertices_t1: &[f64],
        min_distance: f64,
        narrow_phase: &N,
    ) -> Result<bool> {
        check_step(mesh, vertices_t0, vertices_t1, min_distance, narrow_phase)?;
        // `find_map_any` stops the other threads at the first impact (or error).
        let found = (0..self.len()).into_par_iter().with_min_len(64).find_map_any(|i| {
            match candidate_ccd(self, i, mesh, vertices_t0, vertices_t1, min_distance, 1.0, narrow_phase) {
                Ok(None) => None,
                Ok(Some(_)) => Some(Ok(())),
                Err(error) => Some(Err(error)),
            }
        });
        match found {
            None => Ok(true),
            Some(Ok(())) => Ok(false),
            Some(Err(error)) => Err(error),
        }
    }
}
