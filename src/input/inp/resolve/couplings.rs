//! `*COUPLING` on a node surface (`*SURFACE, TYPE=NODE`), or for `*KINEMATIC` on an element
//! surface (every node of its faces), as exact constraint equations
//! ([`Equation`], eliminated by `crate::assembly`; no penalty stiffness):
//!
//! - `*KINEMATIC`: every surface node follows the reference node r rigidly on the DOFs
//!   selected: u_s = u_r + θ_r × (x_s − x_r), θ_s = θ_r (the surface nodes' DOFs dependent).
//! - `*DISTRIBUTING` (uniform weights): the reference node follows the weighted least-squares
//!   rigid motion of the surface nodes' translations, the formulation of Nastran's RBE3 with
//!   the independent grids' components 123: with S the rows [e_k, (x_i − x_r) × e_k] of each
//!   node i and direction k and W the weights, [u_r; θ_r] = (SᵀWS)⁻¹ SᵀW u (the reference
//!   node's selected DOFs dependent). It adds no stiffness: the reference node's loads and
//!   inertia are spread to the surface nodes with forces and moments in equilibrium.

use std::collections::HashMap;

use nalgebra::{DMatrix, Vector3};

use super::super::deck::{CouplingKind, Deck};
use super::err;
use crate::model::{Dof, Equation, Model, ModelError, NodeIdx};

type Term = (NodeIdx, Dof, f64);

/// Adds the equations of every `*COUPLING` of `deck` to `model`.
pub(super) fn couplings(
    deck: &Deck,
    node_map: &HashMap<u64, usize>,
    elem_map: &HashMap<u64, usize>,
    model: &mut Model,
) -> Result<(), ModelError> {
    let entity = "*COUPLING";
    let surfaces = super::surfaces::Surfaces::new(deck);
    for c in &deck.couplings {
        let rid = super::super::values::id(&c.ref_node, entity, "REF NODE")?;
        let r = *node_map
            .get(&rid)
            .ok_or_else(|| err(&c.ref_node.loc, entity, format!("REF NODE {rid} is not defined")))?;
        let name = &c.surface.text;
        let surf = surfaces.get(&c.surface, entity)?;
        if surf.nodes.is_none() && c.kind == CouplingKind::Distributing {
            return Err(err(
                &c.surface.loc,
                entity,
                format!(
                    "surface {name} (at {}) is an element surface (TYPE=ELEMENT, the default): a *DISTRIBUTING \
                     coupling on element faces is not supported yet (its weights on faces are not implemented); \
                     give its nodes as a *SURFACE, TYPE=NODE for uniform weights",
                    surf.loc
                ),
            ));
        }
        // A node surface's nodes, or every node of an element surface's faces (a kinematic
        // coupling moves them all rigidly, whatever their weights).
        let nodes = super::surfaces::surface_nodes(surf, node_map, elem_map, model)?;
        if nodes.is_empty() {
            return Err(err(&c.surface.loc, entity, format!("surface {name} has no nodes")));
        }
        if nodes.contains(&r) {
            return Err(err(
                &c.ref_node.loc,
                entity,
                format!(
                    "REF NODE {rid} is one of the nodes of surface {name}: it cannot be coupled to itself"
                ),
            ));
        }
        let keyword = match c.kind {
            CouplingKind::Kinematic => format!("*KINEMATIC coupling of surface {name}"),
            CouplingKind::Distributing => format!("*DISTRIBUTING coupling of surface {name}"),
        };
        let rows = match c.kind {
            CouplingKind::Kinematic => kinematic(model, r, &nodes, c.dofs),
            CouplingKind::Distributing => distributing(model, r, &nodes, c.dofs).ok_or_else(|| {
                err(
                    &c.surface.loc,
                    entity,
                    format!(
                        "the {} nodes of surface {name} do not determine the reference node's rotation \
                         (fewer than three, or all on one line)",
                        nodes.len()
                    ),
                )
            })?,
        };
        for terms in rows {
            model.equations.push(Equation { terms, keyword: keyword.clone(), loc: c.loc.clone() });
        }
    }
    Ok(())
}

fn xyz(model: &Model, n: NodeIdx) -> Vector3<f64> {
    Vector3::from(model.nodes[n].xyz)
}

/// u_s,k − u_r,k − (θ_r × d)_k = 0 (d = x_s − x_r) and θ_s,k − θ_r,k = 0 on the DOFs `dofs`.
fn kinematic(model: &Model, r: NodeIdx, nodes: &[NodeIdx], dofs: u8) -> Vec<Vec<Term>> {
    let xr = xyz(model, r);
    let mut out = Vec::new();
    for &s in nodes {
        let d = xyz(model, s) - xr;
        for k in 0..6 {
            if dofs & (1 << k) == 0 {
                continue;
            }
            let mut terms = vec![(s, Dof::ALL[k], 1.0), (r, Dof::ALL[k], -1.0)];
            if k < 3 {
                // (θ × d)_k = Σ_q θ_q (e_q × d)_k: the coefficient of θ_q is (e_q × d)·e_k
                for q in 0..3 {
                    let mut e = Vector3::zeros();
                    e[q] = 1.0;
                    let c = e.cross(&d)[k];
                    if c != 0.0 {
                        terms.push((r, Dof::ALL[3 + q], -c));
                    }
                }
            }
            out.push(terms);
        }
    }
    out
}

/// u_r,k − Σ G_ki u_i = 0 on the reference node's DOFs `dofs`, G = (SᵀWS)⁻¹ SᵀW over the
/// surface nodes' translations, uniform weights. `None` when SᵀWS is singular.
fn distributing(model: &Model, r: NodeIdx, nodes: &[NodeIdx], dofs: u8) -> Option<Vec<Vec<Term>>> {
    let xr = xyz(model, r);
    let m = 3 * nodes.len();
    let mut s = DMatrix::zeros(m, 6);
    for (i, &n) in nodes.iter().enumerate() {
        let x = xyz(model, n) - xr;
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = 1.0;
            let xe = x.cross(&e);
            let row = 3 * i + k;
            s[(row, k)] = 1.0;
            for q in 0..3 {
                s[(row, 3 + q)] = xe[q];
            }
        }
    }
    // uniform weights: W = I
    let st = s.transpose();
    let a = &st * &s;
    let scale = a.diagonal().iter().fold(0.0f64, |x, v| x.max(v.abs()));
    let chol = nalgebra::Cholesky::new(a)?;
    if !chol.l().diagonal().iter().all(|d| *d > 1e-7 * scale.sqrt()) {
        return None;
    }
    let g = chol.solve(&st); // 6 × m
    let mut out = Vec::new();
    for k in 0..6 {
        if dofs & (1 << k) == 0 {
            continue;
        }
        let mut terms = vec![(r, Dof::ALL[k], 1.0)];
        for (i, &n) in nodes.iter().enumerate() {
            for q in 0..3 {
                let c = g[(k, 3 * i + q)];
                if c != 0.0 {
                    terms.push((n, Dof::ALL[q], -c));
                }
            }
        }
        out.push(terms);
    }
    Some(out)
}
