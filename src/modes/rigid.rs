//! Which modes are rigid-body (or mechanism) modes, decided from the model.
//!
//! A zero-energy motion of a linear model is, first of all, a rigid-body motion of a part of
//! it that nothing holds. The **free parts** are the connected components of the model
//! (nodes joined by elements of two or more nodes, by links and by constraint equations); each can move as a rigid
//! body in the six ways u = t + θ × (x − c), restricted by what holds it:
//! - supported DOFs (`*BOUNDARY`) and grounded springs (SPRING1) of its nodes: that DOF's
//!   motion must vanish;
//! - a SPRING2: the relative motion of its two DOFs must vanish;
//! - a truss or cable with pretension: its geometric stiffness resists any relative motion
//!   across its axis (a hanging load is a pendulum, not a free body), which must vanish;
//! - a TIE or PIN link between distinct points: the rotation may not move one against the
//!   other;
//! - a constraint equation Σ c u = 0 (`*EQUATION`, a coupling, a `*TIE`): the motion must
//!   satisfy it (a rigid motion satisfies a tie or a coupling exactly).
//!
//! The admissible motions of a part are the null space of those conditions (an SVD, with
//! rotations scaled by the part's size so that every row is in metres). A mode's **rigid-body
//! content** is the M-norm² of its projection on them: a mode of a positive eigenvalue is
//! M-orthogonal to every zero-energy motion (content ≈ 0), a rigid-body mode lies in their
//! span (content ≈ 1). The decision (content ≥ ½) depends on no stiffness or mass scale, so a
//! stiff, light element anywhere cannot turn real modes into "rigid" ones. Mechanisms that are
//! not rigid motions of a part (a linkage of pin-jointed bars) are caught by the eigen
//! solver's per-mode test of a numerically zero eigenvalue (`crate::eigen::numerically_zero`),
//! and DOFs with mass but no stiffness are an error before any solve (`crate::assembly`).

use nalgebra::{DMatrix, SMatrix, SVector};

use crate::assembly::{SystemMatrices, Topology, sym_upper_mul};
use crate::eigen::ModeSet;
use crate::model::{Dof, ElementType, LinkKind, Model, NodeIdx, Property};

/// Singular values of the (metre-scaled) support conditions below this fraction of the
/// largest (or of 1) leave a motion admissible: supports collinear to 1e-8 of the part's
/// size hold no rotation about their line.
const ADMISSIBLE_TOL: f64 = 1e-8;

/// Content of a mode (M-norm² of its projection on the admissible rigid-body motions) from
/// which it is a rigid-body mode.
pub const RIGID_CONTENT: f64 = 0.5;

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

fn union(parent: &mut [usize], a: usize, b: usize) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        parent[ra.max(rb)] = ra.min(rb);
    }
}

/// One free part: its nodes' centroid and size, and its admissible motions (6 × k, in the
/// scaled coefficients [t (m), L·θ (m)]).
struct Part {
    centre: [f64; 3],
    size: f64,
    motions: DMatrix<f64>,
}

impl Part {
    /// Displacement of (`node`, `dof`) for the scaled coefficients `c`, or its row (unscaled
    /// DOF units: m, rad).
    fn row(&self, topology: &Topology, model: &Model, node: NodeIdx, dof: Dof) -> SVector<f64, 6> {
        let r = topology.rigid_body_influence_row(model, self.centre, node, dof);
        let l = self.size;
        SVector::<f64, 6>::from([r[0], r[1], r[2], r[3] / l, r[4] / l, r[5] / l])
    }
}

/// The rigid-body content of every mode of `modes` (see the module docs), in [0, 1].
pub fn rigid_content(
    model: &Model,
    topology: &Topology,
    system: &SystemMatrices,
    modes: &ModeSet,
) -> Vec<f64> {
    let nn = model.nodes.len();
    let n = system.n();
    let v = modes.len();
    let mut parent: Vec<usize> = (0..nn).collect();
    for e in &model.elements {
        for w in e.nodes.windows(2) {
            union(&mut parent, w[0], w[1]);
        }
    }
    for l in &model.links {
        for &d in l.dependents.iter().chain(l.rot_node.iter()) {
            union(&mut parent, l.master, d);
        }
    }
    // A constraint equation (`*EQUATION`, a coupling, a `*TIE`) joins its nodes too: two
    // meshes tied together are one part, whose rigid motions are the assembly's.
    for eq in &model.equations {
        for w in eq.terms.windows(2) {
            union(&mut parent, w[0].0, w[1].0);
        }
    }
    let comp: Vec<usize> = (0..nn).map(|i| find(&mut parent, i)).collect();
    // Parts that own free DOFs.
    let owners = &topology.dofs.owners;
    let mut part_of_root = vec![usize::MAX; nn];
    let mut roots = Vec::new();
    for o in owners {
        let r = comp[o.node];
        if part_of_root[r] == usize::MAX {
            part_of_root[r] = roots.len();
            roots.push(r);
        }
    }
    let np = roots.len();
    // Centroid and size of each part (all its nodes).
    let mut sum = vec![[0.0f64; 3]; np];
    let mut count = vec![0usize; np];
    let mut lo = vec![[f64::INFINITY; 3]; np];
    let mut hi = vec![[f64::NEG_INFINITY; 3]; np];
    for (i, node) in model.nodes.iter().enumerate() {
        let p = part_of_root[comp[i]];
        if p == usize::MAX {
            continue;
        }
        count[p] += 1;
        for k in 0..3 {
            sum[p][k] += node.xyz[k];
            lo[p][k] = lo[p][k].min(node.xyz[k]);
            hi[p][k] = hi[p][k].max(node.xyz[k]);
        }
    }
    let model_size = model.size().max(f64::MIN_POSITIVE);
    let mut parts: Vec<Part> = (0..np)
        .map(|p| {
            let centre = sum[p].map(|s| s / count[p].max(1) as f64);
            let size =
                (0..3).map(|k| hi[p][k] - lo[p][k]).fold(0.0, f64::max).max(1e-9 * model_size).max(1e-12);
            Part { centre, size, motions: DMatrix::identity(6, 6) }
        })
        .collect();
    // The conditions that hold each part, as rows in metres.
    let mut rows: Vec<Vec<SVector<f64, 6>>> = vec![Vec::new(); np];
    let part_at = |node: NodeIdx| {
        let p = part_of_root[comp[node]];
        (p != usize::MAX).then_some(p)
    };
    let scaled = |part: &Part, node: NodeIdx, dof: Dof| {
        let r = part.row(topology, model, node, dof);
        // a rotation (rad) as the motion of a point at the part's size
        if dof.index() >= 3 || (topology.dofs.dependencies().is_rot_node(node) && dof.index() < 3) {
            r * part.size
        } else {
            r
        }
    };
    for s in &model.supports {
        if let Some(p) = part_at(s.node) {
            for &d in &s.dofs {
                rows[p].push(scaled(&parts[p], s.node, d));
            }
        }
    }
    for e in &model.elements {
        let Some(p) = e.nodes.first().and_then(|&n| part_at(n)) else { continue };
        let prop = e.property.and_then(|i| model.properties.get(i));
        match (e.kind, prop) {
            (ElementType::Spring1, Some(Property::Spring { dof1, .. })) => {
                rows[p].push(scaled(&parts[p], e.nodes[0], *dof1));
            }
            (ElementType::Spring2, Some(Property::Spring { dof1, dof2, .. })) if e.nodes.len() == 2 => {
                let d2 = dof2.unwrap_or(*dof1);
                rows[p].push(scaled(&parts[p], e.nodes[0], *dof1) - scaled(&parts[p], e.nodes[1], d2));
            }
            (ElementType::T3D2, _) if e.prestress.is_some_and(|s| s != 0.0) && e.nodes.len() == 2 => {
                let (a, b) = (model.nodes[e.nodes[0]].xyz, model.nodes[e.nodes[1]].xyz);
                let axis = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                let len = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
                if len <= 0.0 {
                    continue;
                }
                let t = axis.map(|x| x / len);
                // two unit vectors across the axis
                let seed = if t[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
                let cross = |u: [f64; 3], w: [f64; 3]| {
                    [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
                };
                let p1 = cross(t, seed);
                let l1 = p1.iter().map(|x| x * x).sum::<f64>().sqrt();
                let p1 = p1.map(|x| x / l1);
                let p2 = cross(t, p1);
                for q in [p1, p2] {
                    let mut row = SVector::<f64, 6>::zeros();
                    for (k, dof) in [Dof::Ux, Dof::Uy, Dof::Uz].into_iter().enumerate() {
                        row += (parts[p].row(topology, model, e.nodes[1], dof)
                            - parts[p].row(topology, model, e.nodes[0], dof))
                            * q[k];
                    }
                    rows[p].push(row);
                }
            }
            _ => {}
        }
    }
    for l in &model.links {
        if !matches!(l.kind, LinkKind::Tie | LinkKind::Pin) {
            continue;
        }
        let Some(p) = part_at(l.master) else { continue };
        let m = model.nodes[l.master].xyz;
        for &d in &l.dependents {
            let x = model.nodes[d].xyz;
            let r = [x[0] - m[0], x[1] - m[1], x[2] - m[2]].map(|c| c / parts[p].size);
            // (θ × r) = 0 with θ = c_r / L: rows −[r]× on the rotation coefficients
            let skew = [[0.0, r[2], -r[1]], [-r[2], 0.0, r[0]], [r[1], -r[0], 0.0]];
            for row3 in skew {
                rows[p].push(SVector::<f64, 6>::from([0.0, 0.0, 0.0, row3[0], row3[1], row3[2]]));
            }
        }
    }
    // A constraint equation Σ c u = 0 holds the motions that do not satisfy it (a lever's
    // 1, −2); a rigid motion satisfies a tie's or a coupling's exactly (a zero row).
    for eq in &model.equations {
        let Some(p) = eq.terms.first().and_then(|t| part_at(t.0)) else { continue };
        let mut row = SVector::<f64, 6>::zeros();
        for &(n, d, c) in &eq.terms {
            row += scaled(&parts[p], n, d) * c;
        }
        rows[p].push(row);
    }
    for (p, part) in parts.iter_mut().enumerate() {
        part.motions = admissible(&rows[p]);
    }
    // Packed motions: column k holds the k-th admissible motion of every part (parts are
    // disjoint in DOFs, and M couples no two parts).
    let kmax = parts.iter().map(|p| p.motions.ncols()).max().unwrap_or(0);
    if kmax == 0 {
        return vec![0.0; v];
    }
    let free_part: Vec<usize> = owners.iter().map(|o| part_of_root[comp[o.node]]).collect();
    let mut z = vec![vec![0.0f64; n]; kmax];
    for (i, o) in owners.iter().enumerate() {
        let part = &parts[free_part[i]];
        let row = part.row(topology, model, o.node, o.dof);
        for k in 0..part.motions.ncols() {
            z[k][i] = row.dot(&part.motions.column(k));
        }
    }
    let mut mz = vec![vec![0.0f64; n]; kmax];
    for k in 0..kmax {
        sym_upper_mul(&system.m, &z[k], &mut mz[k]);
    }
    // Per part: Gram G = ZᵀMZ and, per mode, b = ZᵀMφ; content bᵀG⁺b.
    let mut content = vec![0.0f64; v];
    let mut dofs_of: Vec<Vec<usize>> = vec![Vec::new(); np];
    for (i, &p) in free_part.iter().enumerate() {
        dofs_of[p].push(i);
    }
    for (p, part) in parts.iter().enumerate() {
        let k = part.motions.ncols();
        if k == 0 {
            continue;
        }
        let g = DMatrix::from_fn(k, k, |a, b| dofs_of[p].iter().map(|&i| z[a][i] * mz[b][i]).sum::<f64>());
        let g = (&g + g.transpose()) * 0.5;
        let eig = nalgebra::SymmetricEigen::new(g);
        let top = eig.eigenvalues.iter().copied().fold(0.0f64, f64::max);
        for j in 0..v {
            let phi = modes.phi.col_as_slice(j);
            let b = DMatrix::from_fn(k, 1, |a, _| dofs_of[p].iter().map(|&i| mz[a][i] * phi[i]).sum::<f64>());
            let mut c = 0.0;
            for (q, &mu) in eig.eigenvalues.iter().enumerate() {
                if mu > 1e-12 * top && mu > 0.0 {
                    let proj = eig.eigenvectors.column(q).dot(&b.column(0));
                    c += proj * proj / mu;
                }
            }
            content[j] += c;
        }
    }
    content
}

/// The null space (6 × k) of the condition rows: the motions they leave free.
fn admissible(rows: &[SVector<f64, 6>]) -> DMatrix<f64> {
    if rows.is_empty() {
        return DMatrix::identity(6, 6);
    }
    let mut c = DMatrix::<f64>::zeros(rows.len().max(6), 6);
    for (i, r) in rows.iter().enumerate() {
        c.set_row(i, &r.transpose());
    }
    let svd = c.svd(false, true);
    let Some(vt) = svd.v_t else { return DMatrix::zeros(6, 0) };
    let top = svd.singular_values.iter().copied().fold(1.0f64, f64::max);
    let free: Vec<usize> =
        (0..6).filter(|&i| svd.singular_values.get(i).is_none_or(|&s| s <= ADMISSIBLE_TOL * top)).collect();
    let mut out = DMatrix::<f64>::zeros(6, free.len());
    for (col, &i) in free.iter().enumerate() {
        let row: SMatrix<f64, 1, 6> = SMatrix::from_fn(|_, j| vt[(i, j)]);
        out.set_column(col, &row.transpose());
    }
    out
}

/// The number of leading rigid-body modes of `modes`: zero to the accuracy of the solve
/// (`zero`, from [`crate::eigen::numerically_zero`]) or with a rigid-body content of at least
/// [`RIGID_CONTENT`].
pub fn count(zero: &[bool], content: &[f64]) -> usize {
    zero.iter().zip(content).take_while(|(z, c)| **z || **c >= RIGID_CONTENT).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows of "the translation of a point at `p` (about the origin, size 1) is zero".
    fn pinned(p: [f64; 3]) -> Vec<SVector<f64, 6>> {
        // u = t + θ × p: ux = tx + θy pz − θz py, …
        vec![
            SVector::from([1.0, 0.0, 0.0, 0.0, p[2], -p[1]]),
            SVector::from([0.0, 1.0, 0.0, -p[2], 0.0, p[0]]),
            SVector::from([0.0, 0.0, 1.0, p[1], -p[0], 0.0]),
        ]
    }

    #[test]
    fn pinned_points_leave_the_rotations_about_them() {
        assert_eq!(admissible(&[]).ncols(), 6, "nothing holds a free body");
        assert_eq!(admissible(&pinned([0.0, 0.0, 0.0])).ncols(), 3, "one pin: three rotations");
        let two: Vec<_> = [pinned([0.0, 0.0, 0.0]), pinned([1.0, 0.0, 0.0])].concat();
        let free = admissible(&two);
        assert_eq!(free.ncols(), 1, "two pins: the rotation about their line");
        // … which is the rotation about x (coefficient 4 of [t, θ]).
        assert!((free[(3, 0)].abs() - 1.0).abs() < 1e-12, "{free}");
        let three: Vec<_> =
            [pinned([0.0, 0.0, 0.0]), pinned([1.0, 0.0, 0.0]), pinned([0.0, 1.0, 0.0])].concat();
        assert_eq!(admissible(&three).ncols(), 0, "three pins not on a line hold the body");
        // Collinear to rounding (1e-14 of the size) still leaves the rotation about the line.
        let near: Vec<_> =
            [pinned([0.0, 0.0, 0.0]), pinned([1.0, 0.0, 0.0]), pinned([0.5, 1e-14, 0.0])].concat();
        assert_eq!(admissible(&near).ncols(), 1);
    }

    #[test]
    fn the_count_takes_the_leading_zero_or_rigid_modes() {
        assert_eq!(count(&[true, false, false], &[0.0, 0.9, 0.0]), 2);
        assert_eq!(count(&[false, false], &[1.0, 1e-12]), 1);
        assert_eq!(count(&[false, true], &[0.0, 0.0]), 0, "a zero mode after a flexible one is not leading");
    }
}
