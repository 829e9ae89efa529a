//! Consistent nodal forces of a uniform pressure (issue #19): f_a = p ∫ N_a (x_ξ × x_η) dξ dη
//! over the loaded surface, N_a the surface's shape functions (`solid::faces`: Tri3, Tri6,
//! Quad4, Quad8, the shells' own node orders), in global axes. The loads do not follow the
//! deformation (no load stiffness).
//!
//! Directions, as CalculiX 2.20 applies them (measured: a C3D8 cube with `P2` on its top face
//! moves down, an S4 and an S8R with `P` > 0 and nodes counter-clockwise seen from +z move
//! up, `ccx -i`):
//! - a solid face `Pn`: face `Sn` of `solid::faces`, whose right-hand normal x_ξ × x_η points
//!   into the element; a positive pressure pushes into the element;
//! - a shell `P`: the element's surface through its nodes, the right-hand normal of the node
//!   order; a positive pressure pushes along that normal.
//!
//! Both are f_a = p ∫ N_a (x_ξ × x_η) dξ dη with the surface's own parametrisation. Rules:
//! 3 × 3 Gauss on quadrilaterals, Dunavant's 6-point rule (degree 4) on triangles: exact for
//! flat faces (N_a times a constant normal), and for curved quadratic faces of degree ≤ 5 in
//! each direction.

use crate::element::solid::faces::{self, FaceShape};
use crate::model::{ElementType, LoadFace, Model, ModelError, NodeIdx, PressureLoad};

const G3: f64 = 0.774_596_669_241_483_4; // √(3/5)

fn rule(shape: FaceShape) -> Vec<(f64, f64, f64)> {
    if shape.is_triangle() {
        faces::TRI_RULE_6.to_vec()
    } else {
        let p = [(-G3, 5.0 / 9.0), (0.0, 8.0 / 9.0), (G3, 5.0 / 9.0)];
        (0..9).map(|k| (p[k % 3].0, p[k / 3].0, p[k % 3].1 * p[k / 3].1)).collect()
    }
}

/// The nodal forces (N, global) of the pressure `p`: (node, force) for each node of the
/// loaded surface.
pub(super) fn nodal_forces(model: &Model, p: &PressureLoad) -> Result<Vec<(NodeIdx, [f64; 3])>, ModelError> {
    let el = model.elements.get(p.element).ok_or_else(|| {
        ModelError::new(p.loc.as_ref(), None, format!("element index {} is out of range", p.element))
    })?;
    let refuse = |what: String| ModelError::new(p.loc.as_ref(), Some(el.id.to_string()), what);
    let (local, shape): (Vec<usize>, FaceShape) = match p.face {
        LoadFace::Shell => {
            let shape = match el.kind {
                ElementType::S3 => FaceShape::Tri3,
                ElementType::S4 | ElementType::S4R => FaceShape::Quad4,
                ElementType::S6 => FaceShape::Tri6,
                ElementType::S8 | ElementType::S8R => FaceShape::Quad8,
                kind => {
                    return Err(refuse(format!(
                        "a shell pressure on a {}, which is not a shell",
                        kind.name()
                    )));
                }
            };
            ((0..shape.node_count()).collect(), shape)
        }
        LoadFace::Solid(n) => {
            let Some((nodes, shape)) = faces::face(el.kind, usize::from(n)) else {
                return Err(refuse(format!("a {} has no face {n}", el.kind.name())));
            };
            (nodes.to_vec(), shape)
        }
    };
    if !p.pressure.is_finite() {
        return Err(refuse(format!("the pressure {} must be finite", p.pressure)));
    }
    let nodes: Vec<NodeIdx> = local
        .iter()
        .map(|&a| {
            el.nodes.get(a).copied().ok_or_else(|| refuse(format!("has no node {} for its face", a + 1)))
        })
        .collect::<Result<_, _>>()?;
    let xyz: Vec<[f64; 3]> = nodes.iter().map(|&n| model.nodes[n].xyz).collect();
    let mut f = vec![[0.0; 3]; nodes.len()];
    for (xi, eta, w) in rule(shape) {
        let s = shape.eval(xi, eta);
        let mut d = [[0.0; 3]; 2];
        for (a, x) in xyz.iter().enumerate() {
            for k in 0..3 {
                d[0][k] += s.dn[a][0] * x[k];
                d[1][k] += s.dn[a][1] * x[k];
            }
        }
        let n = [
            d[0][1] * d[1][2] - d[0][2] * d[1][1],
            d[0][2] * d[1][0] - d[0][0] * d[1][2],
            d[0][0] * d[1][1] - d[0][1] * d[1][0],
        ];
        for (a, fa) in f.iter_mut().enumerate() {
            for k in 0..3 {
                fa[k] += p.pressure * w * s.n[a] * n[k];
            }
        }
    }
    Ok(nodes.into_iter().zip(f).collect())
}
