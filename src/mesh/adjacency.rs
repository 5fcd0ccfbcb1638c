//! Compressed adjacency lists (one sorted, duplicate-free neighbour list per element).

/// For each element `i` (a vertex or an edge), the sorted list of ids adjacent to it, stored
/// compressed (offsets into one array) so a 40k-vertex mesh costs two allocations.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Adjacency {
    offsets: Vec<usize>,
    neighbors: Vec<usize>,
}

impl Default for Adjacency {
    fn default() -> Self {
        Self { offsets: vec![0], neighbors: Vec::new() }
    }
}

impl Adjacency {
    /// Builds the lists of `num_elements` elements from `(element, neighbor)` pairs; each
    /// list comes out sorted with duplicates removed. Every `element` must be `< num_elements`.
    pub fn from_pairs(num_elements: usize, pairs: impl Iterator<Item = (usize, usize)> + Clone) -> Self {
        let mut counts = vec![0usize; num_elements + 1];
        for (element, _) in pairs.clone() {
            counts[element + 1] += 1;
        }
        for i in 0..num_elements {
            counts[i + 1] += counts[i];
        }
        let mut fill = counts.clone();
        let mut neighbors = vec![0usize; counts[num_elements]];
        for (element, neighbor) in pairs {
            neighbors[fill[element]] = neighbor;
            fill[element] += 1;
        }
        // Sort and deduplicate each list in place, compacting the array as we go.
        let mut offsets = Vec::with_capacity(num_elements + 1);
        offsets.push(0);
        let mut write = 0;
        for i in 0..num_elements {
            let list = &mut neighbors[counts[i]..counts[i + 1]];
            list.sort_unstable();
            let mut previous = None;
            for read in counts[i]..counts[i + 1] {
                let value = neighbors[read];
                if previous != Some(value) {
                    neighbors[write] = value;
                    write += 1;
                    previous = Some(value);
                }
            }
            offsets.push(write);
        }
        neighbors.truncate(write);
        Self { offsets, neighbors }
    }

    /// The sorted ids adjacent to element `i`.
    #[inline]
    pub fn neighbors(&self, i: usize) -> &[usize] {
        &self.neighbors[self.offsets[i]..self.offsets[i + 1]]
    }

    /// The number of elements (lists).
    #[inline]
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Whether there are no elements.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether `j` is adjacent to `i` (binary search in `i`'s list).
    #[inline]
    pub fn contains(&self, i: usize, j: usize) -> bool {
        self.neighbors(i).binary_search(&j).is_ok()
    }

    /// Every list, in element order, as a vector of vectors (for bindings and tests).
    pub fn to_vecs(&self) -> Vec<Vec<usize>> {
        (0..self.len()).map(|i| self.neighbors(i).to_vec()).collect()
    }
}
