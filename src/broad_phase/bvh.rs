//! Bounding volume hierarchy: a binary tree over the boxes sorted by the Morton code of their
//! centres (a linear BVH, Lauterbach et al. 2009, Karras 2012), built top-down in parallel and
//! traversed in parallel, one query box per task.

use rayon::prelude::*;

use super::pairs::collect_pairs_with;
use super::{Aabb, BoxPairs, BroadPhase};

/// A linear BVH over Morton codes; the second set (or the only set) is the tree.
#[derive(Clone, Copy, Debug, Default)]
pub struct Bvh;

/// A tree node in depth-first order: an inner node's left child follows it directly and its
/// right child is `right_or_box` places later; a leaf holds one box, whose index is `right_or_box`.
#[derive(Clone, Copy, Debug)]
struct Node<const DIM: usize> {
    aabb: Aabb<DIM>,
    right_or_box: usize,
    is_leaf: bool,
}

/// Interleaves the bits of quantised coordinates (63 / DIM bits each) into one code.
fn morton_code<const DIM: usize>(cell: [u64; DIM]) -> u64 {
    let bits = 63 / DIM as u32;
    let mut code = 0_u64;
    for bit in (0..bits).rev() {
        for coordinate in cell {
            code = (code << 1) | ((coordinate >> bit) & 1);
        }
    }
    code
}

/// The Morton-sorted (code, box index) list of the boxes' centres.
fn sorted_codes<const DIM: usize>(boxes: &[Aabb<DIM>]) -> Vec<(u64, usize)> {
    let centers = boxes.par_iter().map(Aabb::center).collect::<Vec<_>>();
    let bounds = centers
        .par_iter()
        .map(|&c| Aabb::from_point(c))
        .reduce_with(|a, b| a.union(&b))
        .unwrap_or(Aabb::from_point([0.0; DIM]));
    let scale = ((1_u64 << (63 / DIM)) - 1) as f64;
    let mut codes: Vec<(u64, usize)> = centers
        .par_iter()
        .enumerate()
        .map(|(id, center)| {
            let cell: [u64; DIM] = std::array::from_fn(|axis| {
                let extent = bounds.max[axis] - bounds.min[axis];
                let t = if extent > 0.0 { (center[axis] - bounds.min[axis]) / extent } else { 0.0 };
                (t.clamp(0.0, 1.0) * scale) as u64
            });
            (morton_code(cell), id)
        })
        .collect();
    codes.par_sort_unstable();
    codes
}

/// Builds the subtree of `codes` into `nodes` (exactly `2 codes.len() - 1` slots) and returns
/// its box. The split is where the highest differing Morton bit flips, or the middle when all
/// codes are equal.
fn build<const DIM: usize>(nodes: &mut [Node<DIM>], codes: &[(u64, usize)], boxes: &[Aabb<DIM>]) -> Aabb<DIM> {
    if codes.len() == 1 {
        let aabb = boxes[codes[0].1];
        nodes[0] = Node { aabb, right_or_box: codes[0].1, is_leaf: true };
        return aabb;
    }
    let (first, last) = (codes[0].0, codes[codes.len() - 1].0);
    let split = if first == last {
        codes.len() / 2
    } else {
        let bit = 63 - (first ^ last).leading_zeros();
        codes.partition_point(|&(code, _)| code & (1 << bit) == 0)
    };
    let (head, children) = nodes.split_at_mut(1);
    let (left_nodes, right_nodes) = children.split_at_mut(2 * split - 1);
    let (left_codes, right_codes) = codes.split_at(split);
    let (left, right) = if codes.len() > 4096 {
        rayon::join(|| build(left_nodes, left_codes, boxes), || build(right_nodes, right_codes, boxes))
    } else {
        (build(left_nodes, left_codes, boxes), build(right_nodes, right_codes, boxes))
    };
    let aabb = left.union(&right);
    head[0] = Node { aabb, right_or_box: 2 * split, is_leaf: false };
    aabb
}

/// The tree over `boxes` (not empty), in depth-first order.
fn build_tree<const DIM: usize>(boxes: &[Aabb<DIM>]) -> Vec<Node<DIM>> {
    let codes = sorted_codes(boxes);
    let placeholder = Node { aabb: boxes[0], right_or_box: 0, is_leaf: true };
    let mut nodes = vec![placeholder; 2 * boxes.len() - 1];
    build(&mut nodes, &codes, boxes);
    nodes
}

impl BroadPhase for Bvh {
    fn overlapping_pairs<const DIM: usize, F>(&self, pairs: BoxPairs<'_, DIM>, keep: &F) -> Vec<[usize; 2]>
    where
        F: Fn(usize, usize) -> bool + Sync,
    {
        let (queries, targets, within) = match pairs {
            BoxPairs::Within(boxes) => (boxes, boxes, true),
            BoxPairs::Between(first, second) => (first, second, false),
        };
        if queries.is_empty() || targets.is_empty() {
            return Vec::new();
        }
        let nodes = build_tree(targets);
        collect_pairs_with(
            queries.len(),
            64,
            || Vec::with_capacity(64),
            |i, stack: &mut Vec<usize>, out| {
                let query = &queries[i];
                stack.clear();
                stack.push(0);
                while let Some(index) = stack.pop() {
                    let node = &nodes[index];
                    if !node.aabb.overlaps(query) {
                        continue;
                    }
                    if node.is_leaf {
                        let j = node.right_or_box;
                        if (!within || j > i) && keep(i, j) {
                            out.push([i, j]);
                        }
                    } else {
                        stack.push(index + node.right_or_box);
                        stack.push(index + 1);
                    }
                }
            },
        )
    }
}
