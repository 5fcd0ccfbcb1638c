//! The boundary surface of a tetrahedral mesh.

use std::collections::HashMap;

use crate::error::{Error, Result};

use super::points::{check_indices, check_positions, point};

/// The faces used by exactly one tetrahedron, each oriented so its normal
/// `(f1 - f0) × (f2 - f0)` points out of that tetrahedron.
///
/// For a tetrahedron `[a, b, c, d]` with positive volume `(b - a) · ((c - a) × (d - a)) > 0`,
/// the outward faces are `[b, c, d]`, `[a, d, c]`, `[a, b, d]`, `[a, c, b]`; faces of a
/// negatively oriented tetrahedron are flipped. The faces come in the order of their
/// tetrahedron, then of the vertex they are opposite. `positions` is flat row-major 3D.
pub fn tetrahedra_boundary_faces(positions: &[f64], tetrahedra: &[[usize; 4]]) -> Result<Vec<[usize; 3]>> {
    let num_vertices = check_positions("positions", positions, 3, None)?;
    check_indices("tetrahedra", tetrahedra, num_vertices)?;
    if let Some(index) = tetrahedra.iter().position(|t| (1..4).any(|i| t[..i].contains(&t[i]))) {
        return Err(Error::OutOfRange {
            name: "tetrahedra".into(),
            reason: format!(
                "row {index} {:?} repeats a vertex; a tetrahedron needs 4 distinct vertices",
                tetrahedra[index]
            ),
        });
    }
    let mut oriented = Vec::with_capacity(4 * tetrahedra.len());
    for &[a, b, c, d] in tetrahedra {
        let (pa, pb, pc, pd) =
            (point::<3>(positions, a), point::<3>(positions, b), point::<3>(positions, c), point::<3>(positions, d));
        let volume6 = (pb - pa).dot(&(pc - pa).cross(&(pd - pa)));
        let faces = [[b, c, d], [a, d, c], [a, b, d], [a, c, b]];
        oriented.extend(faces.map(|f| if volume6 < 0.0 { [f[0], f[2], f[1]] } else { f }));
    }
    let key = |f: &[usize; 3]| {
        let mut k = *f;
        k.sort_unstable();
        k
    };
    // A face inside the volume belongs to two tetrahedra; more (such as a tetrahedron listed
    // twice, whose faces would all vanish from the boundary) means overlapping elements.
    let mut uses: HashMap<[usize; 3], (u32, usize)> = HashMap::with_capacity(oriented.len());
    for (k, face) in oriented.iter().enumerate() {
        let (count, first) = uses.entry(key(face)).or_insert((0, k / 4));
        *count += 1;
        let rotations = |f: &[usize; 3]| [*f, [f[1], f[2], f[0]], [f[2], f[0], f[1]]];
        let same_side = || oriented[4 * *first..4 * *first + 4].iter().any(|f| rotations(f).contains(face));
        if *count > 2 || (*count == 2 && same_side()) {
            let (row, other) = (k / 4, *first);
            return Err(Error::OutOfRange {
                name: "tetrahedra".into(),
                reason: format!(
                    "rows {other} {:?} and {row} {:?} overlap: they share the face {:?} on the same side \
                     (a repeated or overlapping tetrahedron)",
                    tetrahedra[other],
                    tetrahedra[row],
                    key(face)
                ),
            });
        }
    }
    Ok(oriented.into_iter().filter(|f| uses[&key(f)].0 == 1).collect())
}
