//! `*TRANSFORM, NSET=, TYPE=R|C`: local axes at nodes, as CalculiX defines them
//! (`transformatrix.f`). The data line gives two points a and b:
//! - `TYPE=R` (the default): local x along a, local y in the plane of a and b (b minus its
//!   part along a), local z = x × y;
//! - `TYPE=C`: a and b lie on the cylinder's axis; at a node p, local z (3, axial) points
//!   from a to b, local x (1, radial) is p − a without its axial part, local y (2,
//!   tangential) = z × x.
//!
//! The local axes act on the translations and on the rotations of the node. Everything
//! DOF-based that the reader reads on such a node is turned into global terms here, exactly:
//! `*BOUNDARY` (each supported local direction is a homogeneous linear constraint on the
//! node's three global DOFs, put in reduced row-echelon form: a row with one term is a plain
//! support, the others are [`Equation`]s eliminated like `*EQUATION`), `*EQUATION` terms,
//! the preload's `*CLOAD` and non-zero `*BOUNDARY` values. The model keeps global axes
//! everywhere (outputs too). A constraint or spring that would read the node's DOFs in
//! other axes (`*MPC`, `*RIGID BODY`, couplings, ties, SPRING1/SPRING2) is refused.

use super::vec3::{cross, dot, norm, sub};
use std::collections::{BTreeMap, HashMap};

use super::super::deck::{Deck, RawTransform};
use super::super::lexer::squash;
use super::super::values::{at_most, err_at, real};
use super::err;
use crate::model::{Diagnostic, Dof, ElementType, Equation, LoadCase, Model, ModelError, SourceLoc, Support};

/// Components of a unit axis at or below this magnitude are set to zero exactly, so that a
/// local axis along a global one (cos 90° = 6e-17) gives a plain support on that global DOF.
/// It changes the axis by at most 1e-12 rad, far below any result's precision.
const SNAP: f64 = 1e-12;

/// The local axes of a node: `e[i]` is local axis i + 1 in global components (unit).
#[derive(Debug, Clone)]
pub(super) struct Axes {
    pub e: [[f64; 3]; 3],
    /// The `*TRANSFORM` line.
    pub loc: SourceLoc,
}

/// The local axes of every transformed node, by node index.
pub(super) type Frames = HashMap<usize, Axes>;

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn snap(a: [f64; 3]) -> [f64; 3] {
    a.map(|c| if c.abs() <= SNAP { 0.0 } else { c })
}

/// x along `a`, y in the plane of `a` and `b`; `None` when they do not span a plane.
fn rectangular(a: [f64; 3], b: [f64; 3]) -> Option<[[f64; 3]; 3]> {
    let la = norm(a);
    if la == 0.0 {
        return None;
    }
    let x = scale(a, 1.0 / la);
    let y = sub(b, scale(x, dot(b, x)));
    let ly = norm(y);
    if ly <= 1e-10 * norm(b).max(f64::MIN_POSITIVE) {
        return None;
    }
    let y = scale(y, 1.0 / ly);
    Some([snap(x), snap(y), snap(cross(x, y))])
}

/// Radial, tangential, axial at `p`; `None` when `p` lies on the axis.
fn cylindrical(a: [f64; 3], b: [f64; 3], p: [f64; 3], size: f64) -> Option<[[f64; 3]; 3]> {
    let l = norm(sub(b, a));
    let z = scale(sub(b, a), 1.0 / l);
    let r = sub(p, a);
    let x = sub(r, scale(z, dot(r, z)));
    let lx = norm(x);
    if lx <= 1e-10 * size {
        return None;
    }
    let x = scale(x, 1.0 / lx);
    Some([snap(x), snap(cross(z, x)), snap(z)])
}

/// Reads the `*TRANSFORM`s: the local axes of their nodes. A node given two transforms, a
/// degenerate data line, a node on a cylinder's axis: errors.
pub(super) fn frames(deck: &Deck, model: &mut Model) -> Result<Frames, ModelError> {
    let mut frames = Frames::new();
    let size = model.size().max(f64::MIN_POSITIVE);
    for RawTransform { kw, lines } in &deck.transforms {
        let entity = kw.entity();
        let nset = kw.required("NSET")?;
        let cylindrical_type = match kw.optional("TYPE") {
            None => false,
            Some(t) => match squash(&t.text).as_str() {
                "R" => false,
                "C" => true,
                _ => {
                    return Err(err_at(
                        t,
                        &entity,
                        format!("TYPE={} is not supported (read: R, rectangular; C, cylindrical)", t.text),
                    ));
                }
            },
        };
        let Some(line) = lines.first() else {
            return Err(ModelError::new(
                Some(&kw.loc),
                Some(entity),
                "missing data line (the coordinates of the points a and b)",
            ));
        };
        if let Some(extra) = lines.get(1) {
            return Err(ModelError::new(
                Some(&extra.loc),
                Some(entity),
                "unexpected data line: *TRANSFORM takes 1 data line",
            ));
        }
        at_most(line, 6, &entity, "the coordinates of the points a and b")?;
        let mut v = [0.0; 6];
        for (k, x) in v.iter_mut().enumerate() {
            let Some(f) = line.fields.get(k).filter(|f| !f.text.is_empty()) else {
                return Err(ModelError::new(
                    Some(&line.loc),
                    Some(entity),
                    format!("the data line gives {k} of the 6 coordinates of the points a and b"),
                ));
            };
            *x = real(f, &entity, "coordinate")?;
        }
        let (a, b) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
        let key = super::super::lexer::normalise(&nset.text);
        let nodes = model
            .nsets
            .get(&key)
            .cloned()
            .ok_or_else(|| err_at(nset, &entity, format!("node set {key} is not defined")))?;
        let fixed = if cylindrical_type {
            if norm(sub(b, a)) <= super::COINCIDENT_REL_TOL * size {
                return Err(err(
                    &line.loc,
                    entity,
                    "TYPE=C: the points a and b coincide, so they do not define the cylinder's axis",
                ));
            }
            None
        } else {
            Some(rectangular(a, b).ok_or_else(|| {
                err(
                    &line.loc,
                    entity.clone(),
                    "the point a is the origin, or b lies on the line through the origin and a: they do \
                     not define a local x axis and an x-y plane",
                )
            })?)
        };
        let described = format!(
            "*TRANSFORM, NSET={key}, TYPE={} at {}",
            if cylindrical_type { "C" } else { "R" },
            kw.loc
        );
        for n in nodes {
            model.local_axes.insert(n, described.clone());
            let e = match fixed {
                Some(e) => e,
                None => cylindrical(a, b, model.nodes[n].xyz, size).ok_or_else(|| {
                    err(
                        &line.loc,
                        model.node_name(model.nodes[n].id),
                        "lies on the axis of the cylindrical *TRANSFORM: its radial direction is not \
                         defined (take it out of the set, or give it a rectangular *TRANSFORM)",
                    )
                })?,
            };
            if let Some(first) = frames.insert(n, Axes { e, loc: kw.loc.clone() }) {
                return Err(err(
                    &kw.loc,
                    model.node_name(model.nodes[n].id),
                    format!("has a second *TRANSFORM (the first at {}); give each node one", first.loc),
                ));
            }
        }
        let count = model.nsets.get(&key).map_or(0, Vec::len);
        model.warnings.push(Diagnostic::warning(
            Some(&kw.loc),
            Some(entity),
            format!(
                "node set {key} ({count} node{}) has local axes: its supports, equations and loads are \
                 read in them; every output (displacements, a project's `dof = \"ux\"` on these nodes) is \
                 in global axes",
                if count == 1 { "" } else { "s" }
            ),
        ));
    }
    Ok(frames)
}

/// The supports written in local axes, turned into global plain supports and equations.
/// For each of a node's two groups (translations, rotations) the supported local axes are
/// the rows of a k × 3 system C u = 0, reduced to row-echelon form with the largest
/// remaining entry as pivot: pivot DOF p of each row is eliminated,
/// u_p = −Σ_free c u_free. A row without free terms is a plain support of u_p.
pub(super) fn supports(local: &BTreeMap<usize, (Vec<Dof>, SourceLoc)>, frames: &Frames, model: &mut Model) {
    for (&node, (dofs, loc)) in local {
        let e = &frames[&node].e;
        let mut plain = Vec::new();
        for group in 0..2 {
            let mut rows: Vec<[f64; 3]> =
                dofs.iter().filter(|d| d.index() / 3 == group).map(|d| e[d.index() % 3]).collect();
            let mut pivots: Vec<usize> = Vec::new();
            for r in 0..rows.len() {
                // The largest entry of row r among the columns not yet pivots.
                let Some(p) = (0..3)
                    .filter(|c| !pivots.contains(c))
                    .max_by(|&i, &j| rows[r][i].abs().total_cmp(&rows[r][j].abs()))
                else {
                    break;
                };
                let pv = rows[r][p];
                rows[r] = snap(scale(rows[r], 1.0 / pv));
                for q in 0..rows.len() {
                    if q != r && rows[q][p] != 0.0 {
                        let f = rows[q][p];
                        let pr = rows[r];
                        rows[q] =
                            snap([rows[q][0] - f * pr[0], rows[q][1] - f * pr[1], rows[q][2] - f * pr[2]]);
                        rows[q][p] = 0.0;
                    }
                }
                pivots.push(p);
            }
            for (row, &p) in rows.iter().zip(&pivots) {
                let dof = Dof::ALL[group * 3 + p];
                let others: Vec<(usize, Dof, f64)> = (0..3)
                    .filter(|&c| c != p && row[c] != 0.0)
                    .map(|c| (node, Dof::ALL[group * 3 + c], row[c]))
                    .collect();
                if others.is_empty() {
                    plain.push(dof);
                } else {
                    let mut terms = vec![(node, dof, 1.0)];
                    terms.extend(others);
                    model.equations.push(Equation { terms, keyword: "*BOUNDARY".into(), loc: loc.clone() });
                }
            }
        }
        if !plain.is_empty() {
            plain.sort();
            model.supports.push(Support { node, dofs: plain, loc: loc.clone() });
        }
    }
}

/// The global components of local DOF `d` of a node with axes `e`.
fn global_terms(e: &[[f64; 3]; 3], d: Dof) -> impl Iterator<Item = (Dof, f64)> + '_ {
    let (group, i) = (d.index() / 3, d.index() % 3);
    (0..3).filter(move |&j| e[i][j] != 0.0).map(move |j| (Dof::ALL[group * 3 + j], e[i][j]))
}

/// The `*EQUATION`s from index `start` on: terms on transformed nodes expanded into global
/// DOFs (terms on one node and DOF summed). The dependent is the first term's node, at its
/// global DOF of largest coefficient.
pub(super) fn equations(model: &mut Model, start: usize, frames: &Frames) -> Result<(), ModelError> {
    if frames.is_empty() {
        return Ok(());
    }
    for k in start..model.equations.len() {
        let eq = &model.equations[k];
        if !eq.terms.iter().any(|t| frames.contains_key(&t.0)) {
            continue;
        }
        let mut terms: Vec<(usize, Dof, f64)> = Vec::new();
        let mut add = |n: usize, d: Dof, c: f64| match terms.iter_mut().find(|t| t.0 == n && t.1 == d) {
            Some(t) => t.2 += c,
            None => terms.push((n, d, c)),
        };
        for &(n, d, c) in &eq.terms {
            match frames.get(&n) {
                Some(axes) => global_terms(&axes.e, d).for_each(|(g, w)| add(n, g, c * w)),
                None => add(n, d, c),
            }
        }
        let first = eq.terms[0].0;
        let scale_of = terms.iter().map(|t| t.2.abs()).fold(0.0, f64::max);
        terms.retain(|t| t.2.abs() > SNAP * scale_of);
        let dependent = terms
            .iter()
            .enumerate()
            .filter(|(_, t)| t.0 == first)
            .max_by(|a, b| a.1.2.abs().total_cmp(&b.1.2.abs()))
            .map(|(i, _)| i);
        let Some(dependent) = dependent else {
            return Err(err(
                &eq.loc,
                "*EQUATION",
                format!(
                    "the terms of the first node ({}) cancel in global axes: it has no DOF left to \
                     eliminate",
                    model.node_name(model.nodes[first].id)
                ),
            ));
        };
        terms.swap(0, dependent);
        model.equations[k].terms = terms;
    }
    Ok(())
}

/// The preload's `*CLOAD`s on transformed nodes turned into their global components; a
/// non-zero `*BOUNDARY` value in a local direction along a global axis turned into that
/// DOF's value. A local direction along no global axis is refused (the prescribed value
/// would need an inhomogeneous constraint).
pub(super) fn preload(case: &mut LoadCase, frames: &Frames, model: &Model) -> Result<(), ModelError> {
    if frames.is_empty() {
        return Ok(());
    }
    let mut nodal = Vec::with_capacity(case.nodal.len());
    for l in case.nodal.drain(..) {
        match frames.get(&l.node) {
            None => nodal.push(l),
            Some(axes) => {
                for (dof, w) in global_terms(&axes.e, l.dof) {
                    nodal.push(crate::model::NodalLoad { dof, value: l.value * w, ..l.clone() });
                }
            }
        }
    }
    case.nodal = nodal;
    for p in &mut case.prescribed {
        let Some(axes) = frames.get(&p.node) else { continue };
        let terms: Vec<(Dof, f64)> = global_terms(&axes.e, p.dof).collect();
        let &[(dof, w)] = terms.as_slice() else {
            let loc = p.loc.clone().unwrap_or_else(|| axes.loc.clone());
            return Err(err(
                &loc,
                "*BOUNDARY",
                format!(
                    "{}: a non-zero prescribed value in local direction {} of its *TRANSFORM (at {}) is \
                     not supported: that direction is along no global axis, and deckspec's prescribed \
                     displacements hold one global DOF; write the value in global axes or give the node \
                     axes along this direction",
                    model.node_name(model.nodes[p.node].id),
                    p.dof.index() + 1,
                    axes.loc
                ),
            ));
        };
        p.dof = dof;
        p.value *= w;
    }
    Ok(())
}

/// Refuses a transformed node in a constraint or spring that reads its DOFs in other axes:
/// the rigid links and joints, and the equations from index `start` on (couplings, ties).
pub(super) fn refuse_other_readers(model: &Model, start: usize, frames: &Frames) -> Result<(), ModelError> {
    if frames.is_empty() {
        return Ok(());
    }
    let refuse = |node: usize, entity: &str, what: &str, loc: &SourceLoc| -> ModelError {
        err(
            loc,
            entity,
            format!(
                "{} has local axes (*TRANSFORM at {}), which {what} does not read in deckspec; only \
                 *BOUNDARY, *EQUATION and the preload's *CLOAD and *BOUNDARY act in local axes",
                model.node_name(model.nodes[node].id),
                frames[&node].loc
            ),
        )
    };
    for l in &model.links {
        let nodes = std::iter::once(l.master).chain(l.rot_node).chain(l.dependents.iter().copied());
        for n in nodes {
            if frames.contains_key(&n) {
                return Err(refuse(n, &l.keyword, &l.keyword, &l.loc));
            }
        }
    }
    for eq in &model.equations[start..] {
        if let Some(t) = eq.terms.iter().find(|t| frames.contains_key(&t.0)) {
            return Err(refuse(t.0, &eq.keyword, &eq.keyword, &eq.loc));
        }
    }
    for el in &model.elements {
        if matches!(el.kind, ElementType::Spring1 | ElementType::Spring2) {
            if let Some(&n) = el.nodes.iter().find(|n| frames.contains_key(n)) {
                let what = format!("a {} element (a spring on given DOFs)", el.kind.name());
                return Err(refuse(n, &model.element_name(el.id), &what, &el.loc));
            }
        }
    }
    Ok(())
}
