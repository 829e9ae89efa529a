//! The preload step's loads (issue #19): node, node set, element and element set names of
//! the raw `*CLOAD`, `*DLOAD` GRAV, `*DLOAD` P / P1 … P6 and non-zero `*BOUNDARY` records
//! resolved to indices, as a [`LoadCase`]; a pressure on an element that has no such face (P on
//! a beam or a solid, P5 on a tetrahedron, P1 on a shell) is an error at its type field.

use std::collections::HashMap;

use super::super::deck::{RawPreload, Target};
use super::{err, target_elements};
use crate::element::solid::faces;
use crate::model::{
    ElementType, GravityLoad, LoadCase, LoadFace, Model, ModelError, NodalLoad, PrescribedDisplacement,
    PressureLoad, SourceLoc,
};

/// The shells a `P` pressure acts on.
const SHELLS: [ElementType; 6] =
    [ElementType::S3, ElementType::S4, ElementType::S4R, ElementType::S6, ElementType::S8, ElementType::S8R];

/// The face a pressure of type `label` (`P`: `face` None; `Pn`: Some(n)) takes on element `e`,
/// or why it cannot.
fn pressure_face(model: &Model, e: usize, face: Option<u8>, label: &str) -> Result<LoadFace, String> {
    let el = &model.elements[e];
    let kind = el.kind;
    match face {
        None if SHELLS.contains(&kind) => Ok(LoadFace::Shell),
        None => Err(format!(
            "load type P is the pressure on a shell (S3, S4, S4R, S6, S8, S8R), and {} is a {}{}",
            el.id,
            kind.name(),
            if kind.is_solid() { " (the faces of a solid take P1 … P6)" } else { "" }
        )),
        Some(n) if kind.is_solid() => match faces::face(kind, usize::from(n)) {
            Some(_) => Ok(LoadFace::Solid(n)),
            None => Err(format!(
                "{} is a {} and has no face {n} (load type {label}): its faces are 1 … {}",
                el.id,
                kind.name(),
                faces::faces(kind).map_or(0, |f| f.len())
            )),
        },
        Some(_) => Err(format!(
            "load type {label} is a pressure on a face of a solid element, and {} is a {}{}",
            el.id,
            kind.name(),
            if SHELLS.contains(&kind) { " (a shell's pressure is P)" } else { "" }
        )),
    }
}

fn nodes_of(
    t: &Target,
    entity: &str,
    node_map: &HashMap<u64, usize>,
    model: &Model,
) -> Result<Vec<usize>, ModelError> {
    Ok(match t {
        Target::Id(id, loc) => {
            vec![*node_map.get(id).ok_or_else(|| err(loc, entity, format!("node {id} is not defined")))?]
        }
        Target::Set(name, loc) => model
            .nsets
            .get(name)
            .ok_or_else(|| err(loc, entity, format!("node set {name} is not defined")))?
            .clone(),
    })
}

/// The load case of the preload step (named by its NAME=, else by its `*STEP` line).
pub(super) fn load_case(
    p: &RawPreload,
    node_map: &HashMap<u64, usize>,
    elem_map: &HashMap<u64, usize>,
    model: &Model,
) -> Result<LoadCase, ModelError> {
    let mut case = LoadCase::new(p.name.clone().unwrap_or_else(|| format!("step at {}", p.step)));
    let mut seen: HashMap<(usize, usize), SourceLoc> = HashMap::new();
    for c in &p.cloads {
        for node in nodes_of(&c.target, "*CLOAD", node_map, model)? {
            if let Some(first) = seen.insert((node, c.dof.index()), c.loc.clone()) {
                return Err(err(
                    &c.loc,
                    "*CLOAD",
                    format!(
                        "{} DOF {} is loaded twice in the preload step (first at {first}); give one \
                         load per node and DOF",
                        model.nodes[node].id,
                        c.dof.index() + 1
                    ),
                ));
            }
            case.nodal.push(NodalLoad { node, dof: c.dof, value: c.value, loc: Some(c.loc.clone()) });
        }
    }
    for g in &p.gravity {
        let elements = match &g.target {
            None => None,
            Some(t) => Some(target_elements(model, elem_map, t, "*DLOAD")?),
        };
        case.gravity.push(GravityLoad { acceleration: g.acceleration, elements, loc: Some(g.loc.clone()) });
    }
    for r in &p.pressure {
        let elements = target_elements(model, elem_map, &r.target, "*DLOAD")?;
        for e in elements {
            let face = pressure_face(model, e, r.face, &r.label).map_err(|msg| err(&r.loc, "*DLOAD", msg))?;
            case.pressure.push(PressureLoad {
                element: e,
                face,
                pressure: r.value,
                loc: Some(r.loc.clone()),
            });
        }
    }
    for b in &p.prescribed {
        for node in nodes_of(&b.target, "*BOUNDARY", node_map, model)? {
            for &dof in &b.dofs {
                case.prescribed.push(PrescribedDisplacement {
                    node,
                    dof,
                    value: b.value,
                    loc: Some(b.loc.clone()),
                });
            }
        }
    }
    Ok(case)
}
