//! `[[output]]` tables: nodal quantities, reactions, base forces, section forces, beam and
//! shell stresses, each checked as written (the model checks come in the parse stage).

use serde::Deserialize;
use toml::Spanned;

use super::ctx::{Ctx, finite_positive};
use super::spec::{Loc, OutputQuantity, OutputSpec, OutputTarget, SectionComponent};
use crate::model::Dof;
use crate::project::ProjectError;

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
pub(super) enum DofName {
    Ux,
    Uy,
    Uz,
    Rx,
    Ry,
    Rz,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOutput {
    name: String,
    node: Option<u64>,
    nset: Option<String>,
    element: Option<u64>,
    elset: Option<String>,
    quantity: OutputQuantity,
    dof: Option<DofName>,
    /// 1 | 2, or "mid" (section forces of a B32/B32R): read as a value so that a wrong one
    /// gets deckspec's message rather than serde's.
    end: Option<toml::Value>,
    component: Option<SectionComponent>,
    point: Option<Vec<f64>>,
    limit: Option<f64>,
}

pub(super) fn output(cx: &Ctx, o: &Spanned<RawOutput>) -> Result<OutputSpec, ProjectError> {
    let span = o.span();
    let r = o.get_ref();
    let err = |msg: &str| cx.err_at(&span, format!("[[output]] \"{}\": {msg}", r.name));
    if let Some(l) = r.limit {
        if !finite_positive(l) {
            return Err(err(&format!("limit = {l} must be finite and > 0 (in the output's SI unit)")));
        }
    }
    if r.point.is_some() && r.quantity != OutputQuantity::BeamStress {
        return Err(err("point applies to quantity = \"beam_stress\" only"));
    }
    if r.quantity == OutputQuantity::SectionForce {
        return section_force_output(r, err, cx.loc(&span));
    }
    if r.quantity == OutputQuantity::ShellStress {
        return shell_stress_output(r, err, cx.loc(&span));
    }
    if r.quantity == OutputQuantity::BeamStress {
        return beam_stress_output(r, err, cx.loc(&span));
    }
    if r.element.is_some() || r.elset.is_some() || r.end.is_some() || r.component.is_some() {
        return Err(err(
            "element and elset apply to quantity = \"section_force\", \"shell_stress\" or \"beam_stress\" \
             only; end to \"section_force\" and \"beam_stress\"; component to \"section_force\" only",
        ));
    }
    let target = match (r.node, &r.nset, r.quantity) {
        (None, None, OutputQuantity::BaseForce) => OutputTarget::Base,
        (_, _, OutputQuantity::BaseForce) => return Err(err("base_force takes neither node nor nset")),
        (Some(n), None, _) => OutputTarget::Node(n),
        (None, Some(s), _) => OutputTarget::Nset(s.clone()),
        _ => return Err(err("give exactly one of node (id) and nset")),
    };
    let dofs = match (r.dof, r.quantity) {
        (Some(d), OutputQuantity::Displacement) if (d as usize) >= 3 => {
            return Err(err("displacement takes dof ux, uy or uz (rotations: quantity = \"rotation\")"));
        }
        (Some(d), OutputQuantity::Rotation) if (d as usize) < 3 => {
            return Err(err("rotation takes dof rx, ry or rz"));
        }
        (Some(d), _) => vec![Dof::ALL[d as usize]],
        (None, OutputQuantity::Rotation) => Dof::ALL[3..].to_vec(),
        (None, OutputQuantity::BaseForce) => Dof::ALL.to_vec(),
        (None, _) => Dof::ALL[..3].to_vec(),
    };
    let rotations = dofs.iter().filter(|d| d.index() >= 3).count();
    if r.limit.is_some() && rotations > 0 && rotations < dofs.len() {
        return Err(err(
            "limit: the components of this output have different units (forces and moments); choose one \
             with dof = …, or give one [[output]] per unit",
        ));
    }
    Ok(OutputSpec {
        name: r.name.clone(),
        target,
        quantity: r.quantity,
        dofs,
        ends: Vec::new(),
        mid: false,
        components: Vec::new(),
        components_given: false,
        point_m: None,
        limit: r.limit,
        loc: cx.loc(&span),
    })
}

/// `quantity = "shell_stress"`: element or elset; all nine components (σxx, σyy, τxy at the
/// bottom, mid and top surfaces), one unit (Pa), so a limit applies to each.
fn shell_stress_output(
    r: &RawOutput,
    err: impl Fn(&str) -> ProjectError,
    loc: Loc,
) -> Result<OutputSpec, ProjectError> {
    if r.node.is_some() || r.nset.is_some() || r.dof.is_some() || r.end.is_some() || r.component.is_some() {
        return Err(err(
            "shell_stress takes element or elset only (not node, nset, dof, end or component): it gives \
             sxx, syy, txy at the bottom, mid and top surfaces",
        ));
    }
    let target = match (r.element, &r.elset) {
        (Some(e), None) => OutputTarget::Element(e),
        (None, Some(s)) => OutputTarget::Elset(s.clone()),
        _ => return Err(err("shell_stress: give exactly one of element (id) and elset")),
    };
    Ok(OutputSpec {
        name: r.name.clone(),
        target,
        quantity: OutputQuantity::ShellStress,
        dofs: Vec::new(),
        ends: Vec::new(),
        mid: false,
        components: Vec::new(),
        components_given: false,
        point_m: None,
        limit: r.limit,
        loc,
    })
}

/// `quantity = "beam_stress"`: element or elset, the section point `point = [y, z]` (m,
/// required), optional end (1 | 2, default both). One unit (Pa), so a limit applies to each.
fn beam_stress_output(
    r: &RawOutput,
    err: impl Fn(&str) -> ProjectError,
    loc: Loc,
) -> Result<OutputSpec, ProjectError> {
    if r.node.is_some() || r.nset.is_some() || r.dof.is_some() || r.component.is_some() {
        return Err(err(
            "beam_stress takes element or elset, point and end (not node, nset, dof or component): it gives \
             the nominal axial stress at the section point",
        ));
    }
    let target = match (r.element, &r.elset) {
        (Some(e), None) => OutputTarget::Element(e),
        (None, Some(s)) => OutputTarget::Elset(s.clone()),
        _ => return Err(err("beam_stress: give exactly one of element (id) and elset")),
    };
    let point = match r.point.as_deref() {
        None => {
            return Err(err(
                "beam_stress: give point = [y, z], the section point (m) along the section axes n1, n2 from \
                 the beam's node line",
            ));
        }
        Some(&[y, z]) if y.is_finite() && z.is_finite() => [y, z],
        Some(p) => {
            return Err(err(&format!(
                "point = {p:?}: expected two finite numbers [y, z] (m) along the section axes n1, n2"
            )));
        }
    };
    let ends = match r.end.as_ref().map(end_number) {
        None => vec![1, 2],
        Some(Some(e)) => vec![e],
        Some(None) => return Err(err(&format!("end = {}: an element end is 1 or 2", r.end_text()))),
    };
    Ok(OutputSpec {
        name: r.name.clone(),
        target,
        quantity: OutputQuantity::BeamStress,
        dofs: Vec::new(),
        ends,
        mid: false,
        components: Vec::new(),
        components_given: false,
        point_m: Some(point),
        limit: r.limit,
        loc,
    })
}

/// `quantity = "section_force"`: element or elset, optional end (1 | 2, default both; "mid":
/// the middle node of a B32/B32R, checked against the element types in the parse stage) and
/// component (default all six).
fn section_force_output(
    r: &RawOutput,
    err: impl Fn(&str) -> ProjectError,
    loc: Loc,
) -> Result<OutputSpec, ProjectError> {
    if r.node.is_some() || r.nset.is_some() || r.dof.is_some() {
        return Err(err(
            "section_force takes element or elset (not node, nset or dof); choose the component with \
             component = \"n\" | \"vy\" | \"vz\" | \"t\" | \"my\" | \"mz\"",
        ));
    }
    let target = match (r.element, &r.elset) {
        (Some(e), None) => OutputTarget::Element(e),
        (None, Some(s)) => OutputTarget::Elset(s.clone()),
        _ => return Err(err("section_force: give exactly one of element (id) and elset")),
    };
    let (ends, mid) = match r.end.as_ref() {
        None => (vec![1, 2], false),
        Some(toml::Value::String(m)) if m == "mid" => (Vec::new(), true),
        Some(e) => match end_number(e) {
            Some(e) => (vec![e], false),
            None => {
                return Err(err(&format!(
                    "end = {}: an element end is 1 or 2; the middle node of a B32/B32R is end = \"mid\"",
                    r.end_text()
                )));
            }
        },
    };
    let components = r.component.map_or_else(|| SectionComponent::ALL.to_vec(), |c| vec![c]);
    if r.limit.is_some() && r.component.is_none() {
        return Err(err(
            "limit: the six section components have different units (N and N·m); choose one with \
             component = …",
        ));
    }
    Ok(OutputSpec {
        name: r.name.clone(),
        target,
        quantity: OutputQuantity::SectionForce,
        dofs: Vec::new(),
        ends,
        mid,
        components,
        components_given: r.component.is_some(),
        point_m: None,
        limit: r.limit,
        loc,
    })
}

/// An element end 1 or 2 as written (`None` for anything else).
fn end_number(v: &toml::Value) -> Option<u8> {
    match v {
        toml::Value::Integer(e @ (1 | 2)) => u8::try_from(*e).ok(),
        _ => None,
    }
}

impl RawOutput {
    /// The `end` value as written in the file (a string quoted), for messages.
    fn end_text(&self) -> String {
        self.end.as_ref().map(ToString::to_string).unwrap_or_default()
    }
}
