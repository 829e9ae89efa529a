//! A nested-dissection ordering from the sparsity graph alone: automatic nested dissection
//! with level-structure separators (George 1973, "Nested dissection of a regular finite
//! element mesh", SIAM J. Numer. Anal. 10; George & Liu 1981, *Computer Solution of Large
//! Sparse Positive Definite Systems*, ch. 8).
//!
//! A set of vertices is split by the middle level of a breadth-first level structure rooted
//! at a pseudo-peripheral vertex (the far end of two BFS sweeps); the level's vertices with
//! no neighbour in the next level go back to the lower half (a thinner separator). Both
//! halves are dissected in turn and ordered first, the separator last; sets of at most
//! [`LEAF`] vertices, and sets whose level structure has fewer than three levels, keep the
//! order they come in (their BFS order). Disconnected sets are split into their components.
//!
//! It is one candidate of [`super::factor::Symbolic::new`], which keeps whichever ordering
//! gives the smallest factor: on 3-D solid meshes it beats AMD by a wide margin (AMD's
//! minimum-degree choices make wide fronts in 3-D), on the banded masts and the shell
//! models the other two may win.

/// Sets at most this large are not dissected further.
pub const LEAF: usize = 64;

/// The separating level leaves at least this fraction of its set on either side.
const BALANCE: f64 = 0.3;

/// The symmetric adjacency (without the diagonal) of an upper-triangular CSC pattern.
fn adjacency(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> (Vec<usize>, Vec<usize>) {
    let mut degree = vec![0usize; n + 1];
    for j in 0..n {
        for &i in &row_idx[col_ptr[j]..col_ptr[j + 1]] {
            if i != j {
                degree[i + 1] += 1;
                degree[j + 1] += 1;
            }
        }
    }
    for v in 0..n {
        degree[v + 1] += degree[v];
    }
    let ptr = degree;
    let mut next = ptr.clone();
    let mut adj = vec![0usize; ptr[n]];
    for j in 0..n {
        for &i in &row_idx[col_ptr[j]..col_ptr[j + 1]] {
            if i != j {
                adj[next[i]] = j;
                next[i] += 1;
                adj[next[j]] = i;
                next[j] += 1;
            }
        }
    }
    (ptr, adj)
}

struct Graph {
    ptr: Vec<usize>,
    adj: Vec<usize>,
    /// The set a vertex belongs to now (sets get fresh ids as they are split).
    member: Vec<u32>,
    /// BFS level of a vertex in the current level structure (`u32::MAX` = unreached).
    level: Vec<u32>,
    next_id: u32,
}

impl Graph {
    fn neighbours(&self, v: usize) -> &[usize] {
        &self.adj[self.ptr[v]..self.ptr[v + 1]]
    }

    /// BFS from `root` within set `id`: the vertices reached in BFS order (levels set).
    fn bfs(&mut self, root: usize, id: u32, set: &[usize]) -> Vec<usize> {
        for &v in set {
            self.level[v] = u32::MAX;
        }
        let mut order = Vec::with_capacity(set.len());
        self.level[root] = 0;
        order.push(root);
        let mut head = 0;
        while head < order.len() {
            let v = order[head];
            head += 1;
            let lv = self.level[v];
            for k in self.ptr[v]..self.ptr[v + 1] {
                let w = self.adj[k];
                if self.member[w] == id && self.level[w] == u32::MAX {
                    self.level[w] = lv + 1;
                    order.push(w);
                }
            }
        }
        order
    }

    /// Gives the vertices of `set` a fresh set id.
    fn claim(&mut self, set: &[usize]) -> u32 {
        self.next_id += 1;
        for &v in set {
            self.member[v] = self.next_id;
        }
        self.next_id
    }

    fn dissect(&mut self, set: Vec<usize>, out: &mut Vec<usize>) {
        if set.len() <= LEAF {
            out.extend(set);
            return;
        }
        let id = self.claim(&set);
        let first = self.bfs(set[0], id, &set);
        if first.len() < set.len() {
            // disconnected: the component reached, then the rest
            let rest: Vec<usize> = set.iter().copied().filter(|&v| self.level[v] == u32::MAX).collect();
            self.dissect(first, out);
            self.dissect(rest, out);
            return;
        }
        // two sweeps to a pseudo-peripheral root
        let far = *first.last().unwrap_or(&set[0]);
        let second = self.bfs(far, id, &set);
        let root = *second.last().unwrap_or(&far);
        let order = self.bfs(root, id, &set);
        let depth = self.level[*order.last().unwrap_or(&root)] as usize + 1;
        if depth < 3 {
            out.extend(order);
            return;
        }
        let mut count = vec![0usize; depth];
        for &v in &order {
            count[self.level[v] as usize] += 1;
        }
        // the separating level: the smallest among those that leave between BALANCE and
        // 1 − BALANCE of the set below them (the middle one if none), strictly inside so
        // that both halves are non-empty
        let total = set.len() as f64;
        let mut below = 0usize;
        let mut mid = None::<(usize, usize)>;
        let mut middle = 1;
        for (l, &c) in count.iter().enumerate() {
            let frac = below as f64 / total;
            if (1..depth - 1).contains(&l) {
                if (BALANCE..=1.0 - BALANCE).contains(&frac) && mid.is_none_or(|(_, best)| c < best) {
                    mid = Some((l, c));
                }
                if 2 * below < set.len() {
                    middle = l;
                }
            }
            below += c;
        }
        let mid = mid.map_or(middle, |(l, _)| l) as u32;
        let (mut lower, mut upper, mut separator) = (Vec::new(), Vec::new(), Vec::new());
        for &v in &order {
            let l = self.level[v];
            if l < mid {
                lower.push(v);
            } else if l > mid {
                upper.push(v);
            } else if self.neighbours(v).iter().any(|&w| self.member[w] == id && self.level[w] == mid + 1) {
                separator.push(v);
            } else {
                lower.push(v);
            }
        }
        self.dissect(lower, out);
        self.dissect(upper, out);
        out.extend(separator);
    }
}

/// The nested-dissection elimination order of the symmetric pattern given by its upper
/// triangle (CSC, n × n): `order[k]` is the original index eliminated k-th.
pub fn nested_dissection(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Vec<usize> {
    let (ptr, adj) = adjacency(n, col_ptr, row_idx);
    let mut g = Graph { ptr, adj, member: vec![0; n], level: vec![u32::MAX; n], next_id: 0 };
    let mut out = Vec::with_capacity(n);
    g.dissect((0..n).collect(), &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The upper pattern of an m × m × m grid graph: the 7-point Laplacian (`full` false:
    /// face neighbours) or the 27-point one (`full`: every vertex of the surrounding cube, the
    /// node graph of a hexahedral mesh).
    fn grid(m: usize, full: bool) -> (usize, Vec<usize>, Vec<usize>) {
        let id = |i: usize, j: usize, k: usize| i + m * (j + m * k);
        let n = m * m * m;
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); n];
        for k in 0..m {
            for j in 0..m {
                for i in 0..m {
                    let c = id(i, j, k);
                    for dk in 0..=1 {
                        for dj in 0..=2 {
                            for di in 0..=2 {
                                let (ni, nj, nk) =
                                    ((i + di).wrapping_sub(1), (j + dj).wrapping_sub(1), k + dk);
                                let face = (di != 1) as u8 + (dj != 1) as u8 + (dk == 0) as u8 <= 1;
                                if ni >= m || nj >= m || nk < 1 || nk > m || !(full || face) {
                                    continue;
                                }
                                let other = id(ni, nj, nk - 1);
                                if other <= c {
                                    cols[c].push(other);
                                }
                            }
                        }
                    }
                }
            }
        }
        let mut ptr = vec![0];
        let mut rows = Vec::new();
        for mut c in cols {
            c.sort_unstable();
            c.dedup();
            rows.extend(c);
            ptr.push(rows.len());
        }
        (n, ptr, rows)
    }

    /// Checks that `order` is a permutation of 0..n and returns the factor entries (faer's
    /// symbolic Cholesky, supernode blocks included) of nested dissection, AMD and the
    /// natural order.
    fn fills(n: usize, ptr: Vec<usize>, rows: Vec<usize>, order: &[usize]) -> [usize; 3] {
        use faer::sparse::SymbolicSparseColMat;
        use faer::sparse::linalg::cholesky::{
            CholeskySymbolicParams, SymmetricOrdering, factorize_symbolic_cholesky,
        };
        assert_eq!(order.len(), n);
        let mut inv = vec![usize::MAX; n];
        for (k, &v) in order.iter().enumerate() {
            assert!(v < n && inv[v] == usize::MAX, "vertex {v} out of range or twice");
            inv[v] = k;
        }
        let pattern = SymbolicSparseColMat::new_checked(n, n, ptr, None, rows);
        let fill = |ord| {
            factorize_symbolic_cholesky(
                pattern.as_ref(),
                faer::Side::Upper,
                ord,
                CholeskySymbolicParams::default(),
            )
            .expect("symbolic")
            .len_val()
        };
        [
            fill(SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(order, &inv, n))),
            fill(SymmetricOrdering::Amd),
            fill(SymmetricOrdering::Identity),
        ]
    }

    #[test]
    fn the_order_is_a_permutation_and_dissects_a_3d_grid_with_less_fill_than_amd() {
        // Factor entry counts are deterministic (no timing, no threads). Measured (faer 0.22
        // AMD) on the 16³ 7-point grid: nested dissection 380,332, AMD 394,709, natural
        // 1,208,999, so "below AMD" holds by 3.6 %, not by a tie.
        let (n, ptr, rows) = grid(16, false);
        let order = nested_dissection(n, &ptr, &rows);
        let [nd, amd, natural] = fills(n, ptr, rows, &order);
        assert!(nd < amd && 3 * nd < natural, "nested dissection {nd}, AMD {amd}, natural {natural}");
    }

    #[test]
    fn on_the_27_point_grid_level_separators_lose_a_little_to_amd() {
        // The known limit, kept measured: on the 16³ 27-point grid (a hexahedral mesh's node
        // graph) BFS levels from a corner are cube shells (Chebyshev distance), wider than a
        // plane: nested dissection 947,950, AMD 924,437 (+2.5 %), natural 1,276,329. This is
        // why the ordering is a candidate beside AMD and not a replacement: `Symbolic::new`
        // keeps AMD here. The bound guards against the separators getting worse.
        let (n, ptr, rows) = grid(16, true);
        let order = nested_dissection(n, &ptr, &rows);
        let [nd, amd, natural] = fills(n, ptr, rows, &order);
        assert!(nd < natural && 100 * nd < 105 * amd, "nested dissection {nd}, AMD {amd}, natural {natural}");
    }

    #[test]
    fn on_a_tetrahedral_solid_mesh_nested_dissection_beats_amd() {
        // A C3D10 column, 16 × 6 × 6 cells (16,224 DOFs, its full assembled pattern): the
        // case the ordering is for. Measured: nested dissection 8,203,297 factor entries, AMD
        // 9,861,255 (−17 %), natural 41,038,785.
        let sys = crate::eigen::c3d10_column([1.6, 0.6, 0.6], [16, 6, 6]);
        let n = sys.n();
        // and the analysis the eigensolver uses keeps it (on the compressed pattern)
        let symbolic = crate::eigen::Symbolic::new(&sys).expect("symbolic");
        assert_eq!(symbolic.ordering(), crate::eigen::Ordering::NestedDissection);
        let (ptr, rows) = (sys.k.symbolic().col_ptr().to_vec(), sys.k.symbolic().row_idx().to_vec());
        let order = nested_dissection(n, &ptr, &rows);
        let [nd, amd, natural] = fills(n, ptr, rows, &order);
        assert!(10 * nd < 9 * amd && nd < natural, "nested dissection {nd}, AMD {amd}, natural {natural}");
    }

    #[test]
    fn disconnected_and_tiny_sets_are_ordered_whole() {
        // two separate edges and an isolated vertex: (0, 1), (2, 3), 4
        let ptr = vec![0, 1, 3, 4, 6, 7];
        let rows = vec![0, 0, 1, 2, 2, 3, 4];
        let mut order = nested_dissection(5, &ptr, &rows);
        order.sort_unstable();
        assert_eq!(order, [0, 1, 2, 3, 4]);
    }
}
