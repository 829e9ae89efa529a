//! Surfaces by name, and the faces of an element surface (`*SURFACE, TYPE=ELEMENT`, the
//! default type): each data line names an element or an element set and a face label, as
//! Abaqus writes them:
//!
//! - `S1` … `S6`, a face of a solid element, numbered as Abaqus and CalculiX number them
//!   ([`crate::element::solid::faces`]);
//! - `SPOS`, `SNEG`, a side of a shell (S3, S4, S4R, S6, S8, S8R): its reference surface,
//!   the element's own nodes and interpolation (a tie or a coupling uses the nodes and the
//!   shape functions, which are the same for both sides);
//! - `E1` … `E4` (`E1` … `E3` on a triangle), an edge of a shell, Abaqus's edge-based shell
//!   surface: edge k runs from corner k to corner k + 1 (the last one back to corner 1), with
//!   its midside node on the quadratic shells; linear (2 nodes) or quadratic (3 nodes) along
//!   the edge.

use std::collections::{HashMap, HashSet};

use super::super::deck::{Deck, RawSurface};
use super::super::lexer::{Field, squash};
use super::{err, target_nodes};
use crate::element::solid::faces::{FaceShape, FaceShapeValues, face, faces};
use crate::model::{ElemIdx, ElementType, Model, ModelError, NodeIdx};

/// The interpolation of a face of an element surface: a face (solid face or shell side) or a
/// shell edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Shape {
    Face(FaceShape),
    /// 2-node edge, ξ ∈ [−1, 1]: N = (1 − ξ)/2, (1 + ξ)/2.
    Line2,
    /// 3-node edge (end, end, middle), ξ ∈ [−1, 1]: N = ξ(ξ − 1)/2, ξ(ξ + 1)/2, 1 − ξ².
    Line3,
}

impl Shape {
    pub fn node_count(self) -> usize {
        match self {
            Shape::Face(f) => f.node_count(),
            Shape::Line2 => 2,
            Shape::Line3 => 3,
        }
    }

    /// Whether the natural domain is the triangle ξ, η ≥ 0, ξ + η ≤ 1.
    pub fn is_triangle(self) -> bool {
        matches!(self, Shape::Face(f) if f.is_triangle())
    }

    /// Whether the face is a line (natural coordinate ξ only; η is 0).
    pub fn is_line(self) -> bool {
        matches!(self, Shape::Line2 | Shape::Line3)
    }

    /// Shape functions and their natural derivatives at (ξ, η); a line's ∂/∂η are zero.
    pub fn eval(self, xi: f64, eta: f64) -> FaceShapeValues {
        let mut v = FaceShapeValues { n: [0.0; 8], dn: [[0.0; 2]; 8] };
        match self {
            Shape::Face(f) => return f.eval(xi, eta),
            Shape::Line2 => {
                v.n[0] = 0.5 * (1.0 - xi);
                v.n[1] = 0.5 * (1.0 + xi);
                v.dn[0][0] = -0.5;
                v.dn[1][0] = 0.5;
            }
            Shape::Line3 => {
                v.n[0] = 0.5 * xi * (xi - 1.0);
                v.n[1] = 0.5 * xi * (xi + 1.0);
                v.n[2] = 1.0 - xi * xi;
                v.dn[0][0] = xi - 0.5;
                v.dn[1][0] = xi + 0.5;
                v.dn[2][0] = -2.0 * xi;
            }
        }
        v
    }
}

/// One face of an element surface: its shape and its nodes in the face's order (corners, then
/// midsides; an edge's two ends, then its middle).
pub(super) struct Face {
    pub shape: Shape,
    pub nodes: Vec<NodeIdx>,
    /// Whether the face is a shell's side or edge (its nodes have rotations).
    pub shell: bool,
}

/// A face label of an element surface.
enum Label {
    /// `S1` … `S6`.
    Solid(u8),
    /// `SPOS` or `SNEG`.
    Side,
    /// `E1` … `E4`.
    Edge(usize),
}

/// The shell types, with their sides' shape and their edges' local nodes.
fn shell(kind: ElementType) -> Option<(FaceShape, &'static [&'static [usize]])> {
    const QUAD4: [&[usize]; 4] = [&[0, 1], &[1, 2], &[2, 3], &[3, 0]];
    const QUAD8: [&[usize]; 4] = [&[0, 1, 4], &[1, 2, 5], &[2, 3, 6], &[3, 0, 7]];
    const TRI3: [&[usize]; 3] = [&[0, 1], &[1, 2], &[2, 0]];
    const TRI6: [&[usize]; 3] = [&[0, 1, 3], &[1, 2, 4], &[2, 0, 5]];
    match kind {
        ElementType::S4 | ElementType::S4R => Some((FaceShape::Quad4, &QUAD4)),
        ElementType::S8 | ElementType::S8R => Some((FaceShape::Quad8, &QUAD8)),
        ElementType::S3 => Some((FaceShape::Tri3, &TRI3)),
        ElementType::S6 => Some((FaceShape::Tri6, &TRI6)),
        _ => None,
    }
}

/// The surfaces of a deck by name, looked up in constant time (a deck of thousands of ties
/// names thousands of surfaces).
pub(super) struct Surfaces<'a>(HashMap<&'a str, Vec<&'a RawSurface>>);

impl<'a> Surfaces<'a> {
    pub fn new(deck: &'a Deck) -> Self {
        let mut map: HashMap<&str, Vec<&RawSurface>> = HashMap::with_capacity(deck.surfaces.len());
        for s in &deck.surfaces {
            map.entry(s.name.as_str()).or_default().push(s);
        }
        Surfaces(map)
    }

    /// The surface `name` names (defined once), for `entity`'s messages.
    pub fn get(&self, name: &Field, entity: &str) -> Result<&'a RawSurface, ModelError> {
        let defs = self.0.get(name.text.as_str()).map_or(&[][..], Vec::as_slice);
        let surf = defs
            .first()
            .ok_or_else(|| err(&name.loc, entity, format!("surface {} is not defined", name.text)))?;
        if let Some(again) = defs.get(1) {
            return Err(err(
                &again.loc,
                format!("surface {}", name.text),
                format!("defined twice; first at {}", surf.loc),
            ));
        }
        Ok(surf)
    }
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
        let elements: Vec<ElemIdx> = super::target_elements(model, elem_map, &f.target, entity)?;
        let label = match (f.face, squash(&f.label).as_str()) {
            (Some(n), _) => Label::Solid(n),
            (None, "SPOS" | "SNEG") => Label::Side,
            (None, "E1") => Label::Edge(1),
            (None, "E2") => Label::Edge(2),
            (None, "E3") => Label::Edge(3),
            (None, "E4") => Label::Edge(4),
            (None, "") => {
                return Err(err(
                    &f.loc,
                    entity,
                    "missing face label: an element surface names each face (element or element set, then \
                     S1 ... S6 of a solid, SPOS, SNEG or E1 ... E4 of a shell)",
                ));
            }
            (None, _) => {
                return Err(err(
                    &f.loc,
                    entity,
                    format!(
                        "face label '{}' is not one of S1 ... S6 (the faces of solid elements), SPOS, SNEG (the \
                         sides of shells) or E1 ... E4 (the edges of shells)",
                        f.label
                    ),
                ));
            }
        };
        for e in elements {
            let el = &model.elements[e];
            let name = model.element_name(el.id);
            let (key, item) = match (&label, shell(el.kind)) {
                (Label::Solid(number), None) => {
                    let Some((local, shape)) = face(el.kind, usize::from(*number)) else {
                        let msg = match faces(el.kind) {
                            Some(all) => format!(
                                "{name} ({}) has no face S{}: it has S1 ... S{}",
                                el.kind.name(),
                                number,
                                all.len()
                            ),
                            None => format!(
                                "{name} is a {} element: element surfaces are read on the faces S1 ... S6 of \
                                 solid elements and the sides and edges of shells only",
                                el.kind.name()
                            ),
                        };
                        return Err(err(&f.loc, entity, msg));
                    };
                    let nodes = local.iter().map(|&i| el.nodes[i]).collect();
                    (usize::from(*number), Face { shape: Shape::Face(shape), nodes, shell: false })
                }
                (Label::Side, Some((shape, _))) => {
                    (0, Face { shape: Shape::Face(shape), nodes: el.nodes.clone(), shell: true })
                }
                (Label::Edge(k), Some((_, edges))) => {
                    let Some(local) = edges.get(k - 1) else {
                        return Err(err(
                            &f.loc,
                            entity,
                            format!(
                                "{name} ({}) has no edge E{k}: it has E1 ... E{}",
                                el.kind.name(),
                                edges.len()
                            ),
                        ));
                    };
                    let shape = if local.len() == 2 { Shape::Line2 } else { Shape::Line3 };
                    let nodes = local.iter().map(|&i| el.nodes[i]).collect();
                    (10 + k, Face { shape, nodes, shell: true })
                }
                (Label::Solid(_), Some(_)) => {
                    return Err(err(
                        &f.loc,
                        entity,
                        format!(
                            "{name} is a {} shell: its faces are SPOS and SNEG (its sides) and E1 ... E{} (its \
                             edges), not {}",
                            el.kind.name(),
                            if el.kind == ElementType::S3 || el.kind == ElementType::S6 { 3 } else { 4 },
                            f.label
                        ),
                    ));
                }
                (Label::Side | Label::Edge(_), None) => {
                    return Err(err(
                        &f.loc,
                        entity,
                        format!(
                            "{name} is a {} element, not a shell (S3, S4, S4R, S6, S8, S8R): {} names a side or an \
                             edge of a shell",
                            el.kind.name(),
                            f.label
                        ),
                    ));
                }
            };
            // SPOS and SNEG are the same reference surface: a surface naming both holds it once.
            if seen.insert((e, key)) {
                out.push(item);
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
