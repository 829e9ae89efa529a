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

use crate::assembly::{SystemMatrices, Topology, dof_name, sym_upper_diagonal};
use crate::eigen::{self, EigenError, Symbolic};
use crate::element::{self, ElementMatrices, ElementStress};
use crate::model::{Dof, LoadCase, LoadKey, Model, ModelError, NodalLoad, NodeIdx};

mod pressure;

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

/// The static state of `case` and the element matrices of the prestressed system (K_e +
/// K_σ,e with M_e, `elems[i]` for `model.elements[i]`), checked for cables in compression
/// and for stability (see the module docs). `size` is [`Model::size`].
pub fn prestress(
    model: &Model,
    case: &LoadCase,
    size: f64,
) -> Result<(StaticState, Vec<ElementMatrices>), StaticsError> {
    let p = prestress_unchecked(model, case, size)?;
    p.check_stability(model)?;
    Ok((p.state, p.elems))
}

/// The prestressed system before its stability check: what [`prestress`] computes, with the
/// parts that the eigen solve can share and that the check needs. The modal analysis
/// (`crate::modes::analyse_prestressed`) solves the modes of `elems` first, with
/// [`Self::symbolic`], and makes the explicit check ([`Self::check_stability`]) only where
/// the solve does not prove K + K_σ positive definite ([`proves_definite`]).
pub struct Prestress {
    pub state: StaticState,
    /// K_e + K_σ,e with M_e per element.
    pub elems: Vec<ElementMatrices>,
    /// The symbolic analysis of the static solve ([`solve_static_with`]): the eigen solve of
    /// `elems` reuses it (takes it) where it serves their assembled matrices.
    pub symbolic: Option<Symbolic>,
    initial: Vec<ElementMatrices>,
    geometric: Vec<nalgebra::DMatrix<f64>>,
}

impl Prestress {
    /// Whether the static state (with the initial stress) stiffens or softens anything: K_σ
    /// is not zero. Without it there is nothing to check.
    pub fn has_stress(&self) -> bool {
        self.geometric.iter().any(|g| g.iter().any(|v| *v != 0.0))
    }

    /// Refuses a K₀ + K_σ that is not positive definite, with the lowest buckling factor
    /// estimate (see the module docs): its own DOF numbering (that of `model` and
    /// [`Self::elems`], as the modal analysis numbers them), assembly, symbolic analysis and
    /// LDLᵀ inertia counts. Where the model's own checks fail (a mechanism), the modal
    /// analysis reports them: this check then passes.
    pub fn check_stability(&self, model: &Model) -> Result<(), StaticsError> {
        if !self.has_stress() {
            return Ok(());
        }
        let Ok((topology, _)) = Topology::new(model, &self.elems) else { return Ok(()) };
        check_stability(&self.state.case, &topology, &self.initial, &self.geometric)
    }
}

/// Whether a solve of the modes of K + K_σ with M proves K + K_σ positive definite, so that
/// [`Prestress::check_stability`] need not factorise it again. It does when the sparse solve
/// (its factor has an ordering) returned its pairs from the lowest (no band left any below
/// them out), the lowest positive and not zero to the solve's accuracy
/// ([`crate::eigen::ModeSet::rigid`]), and its Sturm check was made: then the LDLᵀ count of
/// K − τM, τ just above the highest λ returned, is at most the number returned, all of which
/// lie in (0, τ), so that no eigenvalue of (K + K_σ, M) is ≤ 0 and, by Sylvester's law of
/// inertia (the count at τ = 0 is at most that at τ), K + K_σ has no negative pivot. A
/// negative stiffness on massless DOFs shows too: K − τM is then indefinite for every τ, and
/// the count at τ exceeds the modes returned (a missed-modes error). A dense solve, a band
/// from above the lowest mode, a Sturm check switched off or broken down, a zero or negative
/// lowest λ and any solver error prove nothing: the explicit check decides.
pub fn proves_definite(solved: &Result<eigen::ModeSet, EigenError>, opts: &eigen::EigenOptions) -> bool {
    let Ok(m) = solved else { return false };
    opts.sturm_check
        && m.stats.ordering.is_some()
        && m.stats.band.is_none_or(|b| b.below == 0)
        && m.rigid == 0
        && m.lambda.first().is_some_and(|&l| l > 0.0)
        // the notes of a Sturm check not made ("could not be made", "was switched off")
        && !m.notes.iter().any(|n| n.starts_with("the Sturm check of missed modes"))
}

/// [`prestress`] without the stability check (see [`Prestress`]).
pub fn prestress_unchecked(model: &Model, case: &LoadCase, size: f64) -> Result<Prestress, StaticsError> {
    let initial = initial_elements(model, size)?;
    let (state, symbolic) = solve_static_with(model, case, size, &initial)?;
    let mut geometric = Vec::with_capacity(initial.len());
    for (e, s) in state.element_stress.iter().enumerate() {
        if element::is_cable(model, e) {
            let s0 = element::initial_stress(model, e, size)?;
            let t0 = if let ElementStress::Axial(t) = s0 { t } else { 0.0 };
            let ts = if let ElementStress::Axial(t) = s { *t } else { 0.0 };
            if t0 + ts <= 0.0 {
                let el = &model.elements[e];
                return Err(ModelError::new(
                    Some(&el.loc),
                    Some(el.id.to_string()),
                    format!(
                        "cable (*NO COMPRESSION) in compression in load case `{}`: T = {:.6e} N (initial {:.6e} N, \
                         static {:.6e} N); a cable needs T > 0",
                        case.name,
                        t0 + ts,
                        t0,
                        ts
                    ),
                )
                .into());
            }
        }
        geometric.push(element::stress_stiffness(model, e, s, size)?);
    }
    let elems: Vec<ElementMatrices> = initial
        .iter()
        .zip(&geometric)
        .map(|(em, kg)| ElementMatrices { k: &em.k + kg, m: em.m.clone() })
        .collect();
    Ok(Prestress { state, elems, symbolic: Some(symbolic), initial, geometric })
}

/// `model` with every truss (T3D2) that the static state `state` tensions and that carries
/// no initial stress given its static axial stress N/A as [`crate::model::Element::prestress`],
/// for the modal analysis' rigid-body decision only (a pretensioned truss holds its nodes
/// across its axis: a hanging load is a pendulum, not a free body; `crate::modes::rigid`).
/// Never for element matrices: their K_σ would count the tension a second time.
pub fn held_by_tension(model: &Model, state: &StaticState) -> Model {
    let mut marked = model.clone();
    for (e, el) in marked.elements.iter_mut().enumerate() {
        let Some(ElementStress::Axial(n)) = state.element_stress.get(e) else { continue };
        if el.kind != crate::model::ElementType::T3D2 || el.prestress.is_some_and(|s| s != 0.0) || *n <= 0.0 {
            continue;
        }
        if let Some(crate::model::Property::Truss { area, .. }) =
            el.property.and_then(|i| model.properties.get(i))
        {
            el.prestress = Some(n / area);
        }
    }
    marked
}

/// Refuses a K₀ + K_σ that is not positive definite on `topology`, with the lowest buckling
/// factor estimate (see the module docs).
fn check_stability(
    case: &str,
    topology: &Topology,
    initial: &[ElementMatrices],
    geometric: &[nalgebra::DMatrix<f64>],
) -> Result<(), StaticsError> {
    let sys0 = topology.assemble_values(initial)?;
    let kg: Vec<ElementMatrices> = geometric
        .iter()
        .zip(initial)
        .map(|(g, em)| ElementMatrices { k: g.clone(), m: em.m.clone() })
        .collect();
    let sysg = topology.assemble_values(&kg)?;
    let at = |lambda: f64| -> SystemMatrices {
        let val: Vec<f64> = sys0.k.val().iter().zip(sysg.k.val()).map(|(a, b)| a + lambda * b).collect();
        let mut k = sys0.k.clone();
        k.val_mut().copy_from_slice(&val);
        SystemMatrices { k, m: sys0.m.clone() }
    };
    let full = at(1.0);
    let symbolic = Symbolic::new(&full)?;
    let definite = |lambda: f64| -> Result<bool, StaticsError> {
        Ok(eigen::negative_pivots(&at(lambda), &symbolic)? == Some(0))
    };
    if definite(1.0)? {
        return Ok(());
    }
    // a load factor inside the interval where K₀ + λK_σ is positive definite
    let mut lo = None;
    let mut lambda = 0.5;
    for _ in 0..30 {
        if definite(lambda)? {
            lo = Some(lambda);
            break;
        }
        lambda *= 0.5;
    }
    let factor = match lo {
        None => 0.0,
        Some(mut lo) => {
            let mut hi = 1.0;
            while hi - lo > 1e-7 * hi {
                let mid = 0.5 * (lo + hi);
                if definite(mid)? {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        }
    };
    Err(StaticsError::Buckling { case: case.to_string(), factor })
}
