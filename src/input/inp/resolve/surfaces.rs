//! Surfaces by name, and the faces of an element surface (`*SURFACE, TYPE=ELEMENT`, the
//! default type): each data line names an element or an element set and a face `S1` … `S6`
//! of a solid element, numbered as Abaqus and CalculiX number them
//! ([`crate::element::solid::faces`]).

use std::collections::{HashMap, HashSet};

use super::super::deck::{Deck, RawSurface, Target};
use super::super::lexer::{Field, squash};
use super::{err, target_nodes};
use crate::element::solid::faces::{FaceShape, face, faces};
use crate::model::{ElemIdx, Model, ModelError, NodeIdx};

/// One face of an element surface: the face's shape and its nodes in the face's order
/// (corners, then midsides).
pub(super) struct Face {
    pub shape: FaceShape,
    pub nodes: Vec<NodeIdx>,
}

/// The surface `name` names (defined once), for `entity`'s messages.
pub(super) fn surface<'a>(deck: &'a Deck, name: &Field, entity: &str) -> Result<&'a RawSurface, ModelError> {
    let mut defs = deck.surfaces.iter().filter(|s| s.name == name.text);
    let surf =
        defs.next().ok_or_else(|| err(&name.loc, entity, format!("surface {} is not defined", name.text)))?;
    if let Some(again) = defs.next() {
        return Err(err(
            &again.loc,
            format!("surface {}", name.text),
            format!("defined twice; first at {}", surf.loc),
        ));
    }
    Ok(surf)
}

/// The faces of an element surface, each once, in the order written.
pub(super) fn element_faces(
    surf: &RawSurface,
    elem_map: &HashMap<u64, usize>,
    model: &Model,
) -> Result<Vec<Face>, ModelError> {
    let entity = "*SURFACE";
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    for f in &surf.faces {
        let elements: Vec<ElemIdx> = match &f.target {
            Target::Id(id, loc) => {
                vec![
                    *elem_map
                        .get(id)
                        .ok_or_else(|| err(loc, entity, format!("element {id} is not defined")))?,
                ]
            }
            Target::Set(name, loc) => model
                .elsets
                .get(name)
                .cloned()
                .ok_or_else(|| err(loc, entity, format!("element set {name} is not defined")))?,
        };
        let Some(number) = f.face else {
            let msg = match f.label.as_str() {
                "" => {
                    "missing face label: an element surface names each face (element or element set, then S1 \
                       ... S6)"
                        .to_string()
                }
                l if matches!(squash(l).as_str(), "SPOS" | "SNEG") => format!(
                    "face {l} of a shell is not supported yet (read: the faces S1 ... S6 of solid elements)"
                ),
                l => format!("face label '{l}' is not one of S1 ... S6 (the faces of solid elements)"),
            };
            return Err(err(&f.loc, entity, msg));
        };
        for e in elements {
            let el = &model.elements[e];
            let name = model.element_name(el.id);
            let Some((local, shape)) = face(el.kind, usize::from(number)) else {
                let msg = match faces(el.kind) {
                    Some(all) => format!(
                        "{name} ({}) has no face S{}: it has S1 ... S{}",
                        el.kind.name(),
                        number,
                        all.len()
                    ),
                    None => format!(
                        "{name} is a {} element: element surfaces are read on the faces S1 ... S6 of solid \
                         elements only",
                        el.kind.name()
                    ),
                };
                return Err(err(&f.loc, entity, msg));
            };
            if seen.insert((e, number)) {
                out.push(Face { shape, nodes: local.iter().map(|&i| el.nodes[i]).collect() });
            }
        }
    }
    Ok(out)
}

/// The nodes of a surface, each once, in the order written: a node surface's nodes, or the
/// nodes of an element surface's faces (midside nodes included).
pub(super) fn surface_nodes(
    surf: &RawSurface,
    node_map: &HashMap<u64, usize>,
    elem_map: &HashMap<u64, usize>,
    model: &Model,
) -> Result<Vec<NodeIdx>, ModelError> {
    let mut seen = HashSet::new();
    let mut nodes = Vec::new();
    match &surf.nodes {
        Some(targets) => {
            for t in targets {
                for n in target_nodes(model, node_map, t, "*SURFACE")? {
                    if seen.insert(n) {
                        nodes.push(n);
                    }
                }
            }
        }
        None => {
            for f in element_faces(surf, elem_map, model)? {
                for n in f.nodes {
                    if seen.insert(n) {
                        nodes.push(n);
                    }
                }
            }
        }
    }
    Ok(nodes)
}
