//! Linear statics and the prestressed system (issue #19): the static state of a
//! [`LoadCase`] and the stress (geometric) stiffness it gives, so that the modes are taken
//! about the loaded state.
//!
//! **Static solve.** K u = f on the free DOFs of the model, with the same DOF numbering,
//! rigid-link elimination (u = T u_independent) and supports as the modal system
//! ([`Topology`]), K the elastic stiffness (the initial stress of `*INITIAL CONDITIONS,
//! TYPE=STRESS` does not enter it), factorised by faer's sparse Cholesky on the same
//! compressed pattern and ordering as the modal factor ([`crate::eigen::solve_linear`]).
//! Loads: nodal forces and moments, gravity (the consistent f = M r_g of the element mass
//! matrices, point masses included), pressures on shells and solid faces (their consistent
//! nodal forces, `statics::pressure`) and prescribed displacements of supported DOFs
//! (f_free −= K_free,held u_held). A DOF that has no elastic stiffness but is free in the
//! prestressed system (the lateral translation of a node held only by cables, which only
//! their tension holds) is kept at zero in the static solve; a load on it is an error. A
//! singular K (a mechanism in linear statics, an unsupported model) is an error.
//!
//! **Reactions** at the supported DOFs: R = Σ_e T_eᵀ (K_e u_e − f_e) − f_nodal there, so that
//! Σ R + Σ f = 0 (equilibrium; the tests check it).
//!
//! **Stress stiffness.** Each element's stress state is recovered from its static
//! displacements ([`element::static_stress`]) and its K_σ ([`element::stress_stiffness`])
//! is added to its stiffness, which already holds the initial stress's (K_σ is linear in
//! the stress, so K_σ(σ₀ + σ_static) = K_σ(σ₀) + K_σ(σ_static)). A cable (`*NO
//! COMPRESSION`) must end with a total tension T > 0; one that does not is an error naming it
//! and its force.
//!
//! **Stability.** K + K_σ must be positive definite on the free DOFs of the modal system:
//! the eigen solve of K + K_σ with M proves it where it can ([`proves_definite`], its Sturm
//! count), else an LDLᵀ inertia count of K + K_σ decides ([`Prestress::check_stability`]).
//! When it is not, the run stops with the lowest buckling factor
//! estimate λ_cr, the load factor at which K₀ + λ K_σ first becomes singular (bisection on
//! the inertia; the set of λ where it is positive definite is an interval, the positive
//! definite matrices being convex), λ_cr < 1.

use rayon::prelude::*;

use crate::assembly::{Topology, dof_name, sym_upper_diagonal};
use crate::eigen::{self, EigenError, Symbolic};
use crate::element::{self, ElementMatrices, ElementStress};
use crate::model::{Dof, LoadCase, LoadKey, Model, ModelError, NodalLoad, NodeIdx};

mod pressure;
mod prestress;

pub use prestress::{Prestress, held_by_tension, prestress, prestress_unchecked, proves_definite};

/// What can stop a static solve or the prestressed system.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StaticsError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Eigen(#[from] EigenError),
    #[error(
        "load case `{case}`: the elastic stiffness K of the static solve is singular or not positive \
         definite (a mechanism in linear statics: add supports or bracing; an unsupported model cannot \
         carry loads; so is a chain of several trusses or cables off the global axes, whose inner nodes \
         only a tension holds sideways: give such ropes their tension by *INITIAL CONDITIONS, TYPE=STRESS)"
    )]
    Singular { case: String },
    #[error(
        "load case `{case}`: K + K_σ is not positive definite, the preload is beyond a buckling load: \
         lowest buckling factor estimate {factor:.4} (the loads times {factor:.4} make K + K_σ singular); \
         no modes are computed about an unstable state"
    )]
    Buckling { case: String, factor: f64 },
}

/// A reaction force (N) or moment (N·m) at a supported DOF, global axes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Reaction {
    pub node: NodeIdx,
    pub dof: Dof,
    pub value: f64,
}

/// The linear static state of a load case.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticState {
    /// The load case's name (for messages and tables).
    pub case: String,
    /// The load case's content hash.
    pub key: LoadKey,
    /// Displacements per node (ux uy uz in m, rx ry rz in rad; global axes).
    pub displacements: Vec<[f64; 6]>,
    /// Reactions at the supported DOFs, in the order of `model.supports`.
    pub reactions: Vec<Reaction>,
    /// The static stress state of each element (the initial stress not included).
    pub element_stress: Vec<ElementStress>,
}

/// The static state of a prestressed run in a few numbers (issue #19): what `deckspec modes`
/// prints, `deckspec run --format json` reports as `model.static_state` and the workbench's
/// Model screen shows.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StaticSummary {
    /// The load case's name.
    pub load_case: String,
    /// The largest translation |u| (m) of any node, and that node's id.
    pub max_displacement_m: f64,
    pub max_displacement_node: Option<u64>,
    /// The sums of the reaction forces (N) over the supported DOFs, global x y z: minus the
    /// sum of the applied loads (gravity included) at equilibrium.
    pub reaction_force_sum_n: [f64; 3],
}

impl StaticState {
    /// The summary of this state of `model` (the first node of the largest |u| when several
    /// share it; no node when nothing moves).
    pub fn summary(&self, model: &Model) -> StaticSummary {
        let mut max = (0.0_f64, None);
        for (node, u) in self.displacements.iter().enumerate() {
            let norm = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
            if norm > max.0 {
                max = (norm, Some(model.nodes[node].id.0));
            }
        }
        let mut sum = [0.0; 3];
        for r in &self.reactions {
            if r.dof.index() < 3 {
                sum[r.dof.index()] += r.value;
            }
        }
        StaticSummary {
            load_case: self.case.clone(),
            max_displacement_m: max.0,
            max_displacement_node: max.1,
            reaction_force_sum_n: sum,
        }
    }
}

/// Element matrices as [`crate::modes::analyse`] uses them, but with cables not required to
/// carry an initial tension (their tension may come from the static state).
fn initial_elements(model: &Model, size: f64) -> Result<Vec<ElementMatrices>, ModelError> {
    (0..model.elements.len())
        .into_par_iter()
        .map(|e| element::element_matrices_preloaded(model, e, size))
        .collect()
}

/// The element's displacements from the per-node table: 6 per node, 3 (the translations)
/// for solids.
fn element_dofs(model: &Model, e: usize, u: &[[f64; 6]]) -> Vec<f64> {
    let el = &model.elements[e];
    let dofs = if el.kind.is_solid() { 3 } else { 6 };
    el.nodes.iter().flat_map(|&n| u[n][..dofs].iter().copied()).collect()
}

/// The gravity load vector of element `e` (6n, global; 3n for solids): M_e r_g, the sum
/// over the load case's gravity loads that act on `e`.
fn gravity_vector(
    model: &Model,
    case: &LoadCase,
    e: usize,
    m: &nalgebra::DMatrix<f64>,
) -> Option<nalgebra::DVector<f64>> {
    let n = m.nrows();
    let dofs = if model.elements[e].kind.is_solid() { 3 } else { 6 };
    let mut r = nalgebra::DVector::zeros(n);
    let mut any = false;
    for g in &case.gravity {
        if g.elements.as_ref().is_none_or(|list| list.contains(&e)) {
            any = true;
            for node in 0..n / dofs {
                for k in 0..3 {
                    r[dofs * node + k] += g.acceleration[k];
                }
            }
        }
    }
    any.then(|| m * r)
}

/// Solves the linear static problem of `case` (see the module docs). `size` is
/// [`Model::size`].
pub fn solve_static(model: &Model, case: &LoadCase, size: f64) -> Result<StaticState, StaticsError> {
    let initial = initial_elements(model, size)?;
    Ok(solve_static_with(model, case, size, &initial)?.0)
}

/// [`solve_static`] on the element matrices `initial` ([`initial_elements`]), with the
/// symbolic analysis its Cholesky used: that of the static system's DOF numbering and of the
/// union of the nonzeros of K, of the trusses' lateral stand-in stiffness and of M, which the
/// prestressed system of the same numbering can share ([`eigen::Symbolic::serves`] decides).
fn solve_static_with(
    model: &Model,
    case: &LoadCase,
    size: f64,
    initial: &[ElementMatrices],
) -> Result<(StaticState, Symbolic), StaticsError> {
    let nn = model.nodes.len();
    // pressures as their consistent nodal forces, with the nodal loads
    let mut nodal = case.nodal.clone();
    for p in &case.pressure {
        for (node, force) in pressure::nodal_forces(model, p)? {
            for (k, dof) in [Dof::Ux, Dof::Uy, Dof::Uz].into_iter().enumerate() {
                if force[k] != 0.0 {
                    nodal.push(NodalLoad { node, dof, value: force[k], loc: p.loc.clone() });
                }
            }
        }
    }
    // Elastic element stiffness: the initial-stress part taken out again (K_σ is linear).
    let mut elastic = Vec::with_capacity(initial.len());
    for (e, em) in initial.iter().enumerate() {
        let s0 = element::initial_stress(model, e, size)?;
        let mut em = em.clone();
        if s0 != ElementStress::None {
            em.k -= element::stress_stiffness(model, e, &s0, size)?;
        }
        elastic.push(em);
    }
    // The DOF numbering of the prestressed system: a truss's lateral DOFs count as stiff (a
    // unit-strain tension stands in for the one the static state will give it).
    let pattern: Vec<ElementMatrices> = elastic
        .iter()
        .enumerate()
        .map(|(e, em)| {
            let mut em = em.clone();
            if model.elements[e].kind == crate::model::ElementType::T3D2 {
                let scale = em.k.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                let axis = crate::element::transform::element_axis_in(model, e, size)?;
                let g = element::truss::truss_geometric(&axis.t, axis.length, scale.max(1.0) * axis.length);
                em.k += nalgebra::DMatrix::from_column_slice(12, 12, g.as_slice());
            }
            Ok(em)
        })
        .collect::<Result<_, ModelError>>()?;
    let (topology, _) = Topology::new(model, &pattern)?;
    let mut sys = topology.assemble_values(&elastic)?;
    let n = sys.n();
    let deps = topology.dofs.dependencies();

    // prescribed values of supported DOFs
    let mut held = vec![[None::<f64>; 6]; nn];
    for s in &model.supports {
        for d in &s.dofs {
            held[s.node][d.index()] = Some(0.0);
        }
    }
    for p in &case.prescribed {
        let node = &model.nodes[p.node];
        if held[p.node][p.dof.index()].is_none() || deps.terms(p.node, p.dof).is_some() {
            return Err(ModelError::new(
                p.loc.as_ref().or(Some(&node.loc)),
                Some(node.id.to_string()),
                format!(
                    "load case `{}`: a prescribed {} = {} needs a supported DOF (*BOUNDARY), and {} {} is not one",
                    case.name,
                    dof_name(p.dof),
                    p.value,
                    node.id,
                    dof_name(p.dof)
                ),
            )
            .into());
        }
        held[p.node][p.dof.index()] = Some(p.value);
    }

    // the load vector on the free DOFs
    let mut f = vec![0.0; n];
    for l in &nodal {
        if !l.value.is_finite() {
            return Err(ModelError::new(
                l.loc.as_ref(),
                Some(model.nodes[l.node].id.to_string()),
                format!(
                    "load case `{}`: the load {} = {} must be finite",
                    case.name,
                    dof_name(l.dof),
                    l.value
                ),
            )
            .into());
        }
        if !topology.dofs.has_dof(l.node, l.dof) {
            let node = &model.nodes[l.node];
            return Err(ModelError::new(
                l.loc.as_ref().or(Some(&node.loc)),
                Some(node.id.to_string()),
                format!(
                    "load case `{}`: the load {} = {} acts on a DOF {} does not have (only solid elements \
                     reach it, and they carry no rotations)",
                    case.name,
                    dof_name(l.dof),
                    l.value,
                    node.id
                ),
            )
            .into());
        }
        for (i, c) in topology.combination(l.node, l.dof) {
            f[i] += c * l.value;
        }
    }
    let mut grav = Vec::with_capacity(elastic.len());
    for (e, em) in elastic.iter().enumerate() {
        let red = topology.element_reduction(e);
        let mut fe =
            gravity_vector(model, case, e, &em.m).unwrap_or_else(|| nalgebra::DVector::zeros(em.m.nrows()));
        // prescribed displacements of the element's held DOFs: f −= K u_held
        let cols: Vec<f64> = red
            .cols
            .iter()
            .map(
                |&(node, d)| {
                    if deps.terms(node, d).is_none() { held[node][d.index()].unwrap_or(0.0) } else { 0.0 }
                },
            )
            .collect();
        if cols.iter().any(|v| *v != 0.0) {
            let uc = nalgebra::DVector::from_vec(cols);
            let ul = match red.t {
                Some(t) => t * uc,
                None => uc,
            };
            fe -= &em.k * ul;
        }
        let fc = match red.t {
            Some(t) => t.transpose() * &fe,
            None => fe.clone(),
        };
        for (a, i) in red.free.iter().enumerate() {
            if let Some(i) = i {
                f[*i] += fc[a];
            }
        }
        grav.push(gravity_vector(model, case, e, &em.m));
    }

    // DOFs without elastic stiffness stay at zero (and must carry no load)
    let diag = sym_upper_diagonal(&sys.k);
    let owners = &topology.dofs.owners;
    let scale = |rot: bool| {
        diag.iter()
            .zip(owners)
            .filter(|(_, o)| (o.dof.index() >= 3) == rot)
            .fold(0.0_f64, |a, (v, _)| a.max(v.abs()))
    };
    let (st, sr) = (scale(false), scale(true));
    let soft: Vec<bool> = diag
        .iter()
        .zip(owners)
        .map(|(v, o)| v.abs() <= 1e-12 * if o.dof.index() >= 3 { sr } else { st })
        .collect();
    for (i, _) in soft.iter().enumerate().filter(|(_, s)| **s) {
        if f[i] != 0.0 {
            let o = owners[i];
            let node = &model.nodes[o.node];
            return Err(ModelError::new(
                Some(&node.loc),
                Some(node.id.to_string()),
                format!(
                    "load case `{}`: {} {} carries a load ({:e}) but has no elastic stiffness (only the \
                     tension of trusses or cables holds it); linear statics cannot carry it: add bracing \
                     or move the load",
                    case.name,
                    node.id,
                    dof_name(o.dof),
                    f[i]
                ),
            )
            .into());
        }
    }
    if soft.iter().any(|s| *s) {
        let (col_ptr, row_idx) = (sys.k.symbolic().col_ptr().to_vec(), sys.k.symbolic().row_idx().to_vec());
        let val = sys.k.val_mut();
        for j in 0..n {
            for p in col_ptr[j]..col_ptr[j + 1] {
                let i = row_idx[p];
                if soft[i] || soft[j] {
                    val[p] = if i == j { 1.0 } else { 0.0 };
                }
            }
        }
    }
    let mut rhs = faer::Mat::<f64>::zeros(n, 1);
    for (i, v) in f.iter().enumerate() {
        rhs[(i, 0)] = *v;
    }
    // The symbolic analysis of the pattern's values (the trusses' lateral stand-in included,
    // which K_σ fills), so that the eigen solve of K + K_σ can reuse it; where the stand-in
    // leaves no trace it is the analysis of K itself.
    let symbolic = if model.elements.iter().any(|el| el.kind == crate::model::ElementType::T3D2) {
        Symbolic::new(&topology.assemble_values(&pattern)?)?
    } else {
        Symbolic::new(&sys)?
    };
    let symbolic = if symbolic.serves(&sys) { symbolic } else { Symbolic::new(&sys)? };
    match eigen::solve_linear_with(&sys, &symbolic, &mut rhs) {
        Ok(()) => {}
        Err(EigenError::NotPositiveDefinite { .. }) => {
            return Err(StaticsError::Singular { case: case.name.clone() });
        }
        Err(e) => return Err(e.into()),
    }
    let x: Vec<f64> = (0..n).map(|i| rhs[(i, 0)]).collect();

    // displacements of every node: free, dependent (through the links), held (prescribed)
    let mut u = vec![[0.0; 6]; nn];
    for (node, row) in u.iter_mut().enumerate() {
        for d in Dof::ALL {
            row[d.index()] = match held[node][d.index()] {
                Some(v) if deps.terms(node, d).is_none() => v,
                _ => topology.dofs.value(node, d, &x),
            };
        }
    }

    // reactions: element end forces reduced onto the independent DOFs, minus the loads
    let mut force = vec![[0.0; 6]; nn];
    for (e, em) in elastic.iter().enumerate() {
        let ue = nalgebra::DVector::from_vec(element_dofs(model, e, &u));
        let mut fe = &em.k * ue;
        if let Some(g) = &grav[e] {
            fe -= g;
        }
        let red = topology.element_reduction(e);
        let fc = match red.t {
            Some(t) => t.transpose() * &fe,
            None => fe,
        };
        for (a, &(node, d)) in red.cols.iter().enumerate() {
            force[node][d.index()] += fc[a];
        }
    }
    for l in &nodal {
        match deps.terms(l.node, l.dof) {
            None => force[l.node][l.dof.index()] -= l.value,
            Some(terms) => {
                for &(mn, md, c) in terms {
                    force[mn][md.index()] -= c * l.value;
                }
            }
        }
    }
    let mut reactions = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for s in &model.supports {
        for &d in &s.dofs {
            if deps.terms(s.node, d).is_none() && seen.insert((s.node, d.index())) {
                reactions.push(Reaction { node: s.node, dof: d, value: force[s.node][d.index()] });
            }
        }
    }

    let element_stress = (0..model.elements.len())
        .map(|e| element::static_stress(model, e, &element_dofs(model, e, &u), size))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((
        StaticState { case: case.name.clone(), key: case.key(), displacements: u, reactions, element_stress },
        symbolic,
    ))
}
