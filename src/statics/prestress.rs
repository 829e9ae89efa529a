//! The prestressed system: the element matrices K_e + K_σ,e of a static state, the stability
//! check of K + K_σ and the buckling factor estimate (see the parent module's docs).

use super::{StaticState, StaticsError, initial_elements, solve_static_with};
use crate::assembly::{SystemMatrices, Topology};
use crate::eigen::{self, EigenError, Symbolic};
use crate::element::{self, ElementMatrices, ElementStress};
use crate::model::{LoadCase, Model, ModelError};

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
        && m.stats.sturm_made
        && m.stats.ordering.is_some()
        && m.stats.band.is_none_or(|b| b.below == 0)
        && m.rigid == 0
        && m.lambda.first().is_some_and(|&l| l > 0.0)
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
