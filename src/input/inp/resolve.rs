//! Second pass: turns the raw deck into a [`Model`]. Resolves ids and names to indices with
//! hash maps (so large decks stay linear), builds the sets in source order, assigns section
//! properties, and runs the load-time checks: duplicate ids (citing both lines), coincident
//! nodes (warning), zero-length elements, undefined references, elements without a section,
//! missing material constants, beam orientation parallel to the axis, cables without tension.

mod couplings;
mod mesh;
mod preload;
mod properties;
mod surfaces;
mod ties;
mod transform;
mod vec3;

use std::collections::{HashMap, HashSet};

use super::deck::{Deck, Target};
use super::lexer::Field;
use crate::model::{
    ElementType, Equation, LinkKind, Material, Model, ModelError, Property, RigidLink, SourceLoc, Support,
};
use mesh::{elements, nodes, sets};
use properties::{elset_members, masses_and_springs, section};

/// Relative tolerance (× model size) under which two points count as coincident.
pub const COINCIDENT_REL_TOL: f64 = 1e-9;

/// `element Mast-1.9` for an element copied from a part, else `element 9` (messages).
fn element_name(labels: &std::collections::BTreeMap<u64, String>, id: crate::model::ElementId) -> String {
    labels.get(&id.0).map_or_else(|| id.to_string(), |l| format!("element {l}"))
}

/// Likewise for nodes.
fn node_name(labels: &std::collections::BTreeMap<u64, String>, id: crate::model::NodeId) -> String {
    labels.get(&id.0).map_or_else(|| id.to_string(), |l| format!("node {l}"))
}

fn err(loc: &SourceLoc, entity: impl Into<String>, msg: impl Into<String>) -> ModelError {
    ModelError::new(Some(loc), Some(entity.into()), msg)
}

/// Builds the model from the deck.
pub(crate) fn resolve(mut deck: Deck, root: &str) -> Result<Model, ModelError> {
    let mut model = Model {
        warnings: std::mem::take(&mut deck.warnings),
        node_labels: std::mem::take(&mut deck.node_labels).into_iter().collect(),
        element_labels: std::mem::take(&mut deck.element_labels).into_iter().collect(),
        ..Model::default()
    };
    let node_map = nodes(&deck.nodes, &mut model)?;
    if deck.elements.is_empty() {
        let what = if deck.nodes.is_empty() {
            "the model has no nodes and no elements".to_string()
        } else {
            format!(
                "the model has {} node{} but no elements",
                deck.nodes.len(),
                if deck.nodes.len() == 1 { "" } else { "s" }
            )
        };
        return Err(ModelError::new(
            None,
            Some(root.to_string()),
            format!("{what}: there is nothing to analyse (is the file truncated?)"),
        ));
    }
    let elem_map = elements(&deck.elements, &node_map, &mut model)?;
    sets(&deck.set_ops, &node_map, &elem_map, &mut model)?;

    let mut mat_map: HashMap<String, usize> = HashMap::new();
    let mut no_compression = Vec::new();
    for m in &deck.materials {
        let key = super::lexer::normalise(&m.name);
        if let Some(&first) = mat_map.get(&key) {
            let first_loc = &model.materials[first].loc;
            let msg = format!("defined twice; first at {first_loc}");
            return Err(err(&m.loc, format!("material {}", m.name), msg));
        }
        mat_map.insert(key, model.materials.len());
        no_compression.push(m.no_compression);
        model.materials.push(Material {
            name: m.name.clone(),
            young: m.young.as_ref().map(|(e, _)| *e),
            poisson: m.poisson,
            density: m.density,
            loc: m.loc.clone(),
        });
    }

    // Which section gave each element its property (for the "assigned twice" message).
    let mut assigned_by: Vec<Option<SourceLoc>> = vec![None; model.elements.len()];
    for s in &deck.sections {
        section(s, &mat_map, &no_compression, &mut assigned_by, &mut model)?;
    }
    masses_and_springs(&deck, &mut assigned_by, &mut model)?;
    // `*NODAL THICKNESS`: a later line for the same node replaces an earlier one.
    for t in &deck.nodal_thickness {
        for n in target_nodes(&model, &node_map, &t.target, "*NODAL THICKNESS")? {
            model.nodal_thickness.insert(n, t.thickness);
        }
    }

    if let Some(e) = model.elements.iter().find(|e| e.property.is_none()) {
        return Err(err(
            &e.loc,
            element_name(&model.element_labels, e.id),
            format!("no section assigns properties to this {} element", e.kind.name()),
        ));
    }

    // Boundary conditions, merged per node; those on nodes with local axes in those axes.
    let frames = transform::frames(&deck, &mut model)?;
    let mut local_supports = std::collections::BTreeMap::new();
    let mut support_of: HashMap<usize, usize> = HashMap::new();
    for b in &deck.boundaries {
        let nodes: Vec<usize> = match &b.target {
            Target::Id(id, loc) => {
                vec![
                    *node_map
                        .get(id)
                        .ok_or_else(|| err(loc, "*BOUNDARY", format!("node {id} is not defined")))?,
                ]
            }
            Target::Set(name, loc) => model
                .nsets
                .get(name)
                .ok_or_else(|| err(loc, "*BOUNDARY", format!("node set {name} is not defined")))?
                .clone(),
        };
        for n in nodes {
            if frames.contains_key(&n) {
                let (dofs, _): &mut (Vec<_>, _) =
                    local_supports.entry(n).or_insert_with(|| (Vec::new(), b.loc.clone()));
                dofs.extend(&b.dofs);
                dofs.sort();
                dofs.dedup();
                continue;
            }
            let s = *support_of.entry(n).or_insert_with(|| {
                model.supports.push(Support { node: n, dofs: Vec::new(), loc: b.loc.clone() });
                model.supports.len() - 1
            });
            let dofs = &mut model.supports[s].dofs;
            dofs.extend(&b.dofs);
            dofs.sort();
            dofs.dedup();
        }
    }

    transform::supports(&local_supports, &frames, &mut model);

    model.preload = match deck.preload.take() {
        Some(p) => {
            let mut case = preload::load_case(&p, &node_map, &elem_map, &model)?;
            transform::preload(&mut case, &frames, &model)?;
            Some(case)
        }
        None => None,
    };

    // Initial axial stresses.
    for st in &deck.stresses {
        let elems = target_elements(&model, &elem_map, &st.target, "*INITIAL CONDITIONS")?;
        for e in elems {
            let el = &mut model.elements[e];
            if !matches!(el.kind, ElementType::T3D2 | ElementType::B31 | ElementType::B33) {
                return Err(err(
                    &st.loc,
                    element_name(&model.element_labels, el.id),
                    format!(
                        "initial stress is read only for truss and beam elements, not {}",
                        el.kind.name()
                    ),
                ));
            }
            el.prestress = Some(st.s11);
        }
    }

    // Cables must be in tension.
    for el in &model.elements {
        let Some(Property::Truss { cable: true, material, .. }) = el.property.map(|p| &model.properties[p])
        else {
            continue;
        };
        let mat = &model.materials[*material].name;
        match el.prestress {
            Some(s) if s > 0.0 => {}
            Some(s) => {
                return Err(err(
                    &el.loc,
                    element_name(&model.element_labels, el.id),
                    format!(
                        "cable (material {mat} has *NO COMPRESSION) has initial stress S11 = {s} <= 0; \
                         a cable must be in tension"
                    ),
                ));
            }
            // The static state of a preload may tension it: the deck's own (PERTURBATION) or
            // one the caller adds (a project's `[model] preload`). Its tension is known only
            // after the static solve, which refuses a cable that ends slack or compressed
            // (naming it and its force, `statics::prestress`); without any preload the modal
            // analysis refuses it (`cable without pretension`, the element matrices).
            None if deck.ignored_preload.is_none() => {}
            None => {
                // A step with loads before a frequency step without PERTURBATION is no preload:
                // the deck means one and does not say it, refused here.
                let why = deck.ignored_preload.as_ref().map_or_else(String::new, |at| {
                    format!(
                        " (the loads of the step at {at} do not tension it: they are no preload of a \
                         frequency step without PERTURBATION)"
                    )
                });
                return Err(err(
                    &el.loc,
                    element_name(&model.element_labels, el.id),
                    format!(
                        "cable (material {mat} has *NO COMPRESSION) needs a pretension: give \
                         *INITIAL CONDITIONS, TYPE=STRESS with S11 > 0{why}"
                    ),
                ));
            }
        }
    }

    links(&deck, &node_map, &mut model)?;
    let first_equation = model.equations.len();
    equations(&deck, &node_map, &mut model)?;
    transform::equations(&mut model, first_equation, &frames)?;
    let first_derived = model.equations.len();
    couplings::couplings(&deck, &node_map, &elem_map, &mut model)?;
    ties::ties(&deck, &node_map, &elem_map, &mut model)?;
    transform::refuse_other_readers(&model, first_derived, &frames)?;
    crate::assembly::dependencies(&model)?;

    model.modes_requested = deck.modes_requested.map(|(n, _)| n);
    model.frequency_band = deck.frequency_band;
    Ok(model)
}

/// An element id or a set of elements, for the keywords that name elements (`entity`).
fn target_elements(
    model: &Model,
    elem_map: &HashMap<u64, usize>,
    t: &Target,
    entity: &str,
) -> Result<Vec<usize>, ModelError> {
    match t {
        Target::Id(id, loc) => Ok(vec![
            *elem_map.get(id).ok_or_else(|| err(loc, entity, format!("element {id} is not defined")))?,
        ]),
        Target::Set(name, loc) => model
            .elsets
            .get(name)
            .cloned()
            .ok_or_else(|| err(loc, entity, format!("element set {name} is not defined"))),
    }
}

/// A node id or a set of nodes, for the links.
fn target_nodes(
    model: &Model,
    node_map: &HashMap<u64, usize>,
    t: &Target,
    entity: &str,
) -> Result<Vec<usize>, ModelError> {
    match t {
        Target::Id(id, loc) => {
            Ok(vec![*node_map.get(id).ok_or_else(|| err(loc, entity, format!("node {id} is not defined")))?])
        }
        Target::Set(name, loc) => model
            .nsets
            .get(name)
            .cloned()
            .ok_or_else(|| err(loc, entity, format!("node set {name} is not defined"))),
    }
}

/// `*RIGID BODY` and `*MPC` into [`RigidLink`]s (the rules are checked by
/// `crate::assembly::dependencies`, called after this).
fn links(deck: &Deck, node_map: &HashMap<u64, usize>, model: &mut Model) -> Result<(), ModelError> {
    let node_of = |f: &Field, entity: &str, what: &str| -> Result<usize, ModelError> {
        let id = super::values::id(f, entity, what)?;
        node_map.get(&id).copied().ok_or_else(|| err(&f.loc, entity, format!("{what} {id} is not defined")))
    };
    for rb in &deck.rigid_bodies {
        let kw = "*RIGID BODY";
        let master = node_of(&rb.ref_node, kw, "REF NODE")?;
        let rot_node = rb.rot_node.as_ref().map(|f| node_of(f, kw, "ROT NODE")).transpose()?;
        let members: Vec<usize> = if rb.node_set {
            model
                .nsets
                .get(&rb.set.text)
                .cloned()
                .ok_or_else(|| err(&rb.set.loc, kw, format!("node set {} is not defined", rb.set.text)))?
        } else {
            let elems = elset_members(model, kw, &rb.set)?;
            let mut seen = HashSet::new();
            elems
                .iter()
                .flat_map(|&e| model.elements[e].nodes.iter().copied())
                .filter(|n| seen.insert(*n))
                .collect()
        };
        // The reference node may be listed in its own set (CalculiX allows it): skip it.
        let dependents: Vec<usize> = members.into_iter().filter(|&n| n != master).collect();
        let set_kind = if rb.node_set { "node" } else { "element" };
        if dependents.is_empty() {
            return Err(err(
                &rb.set.loc,
                kw,
                format!("{set_kind} set {} has no node other than the REF NODE", rb.set.text),
            ));
        }
        model.links.push(RigidLink {
            kind: LinkKind::Rigid,
            master,
            rot_node,
            dependents,
            keyword: kw.to_string(),
            loc: rb.loc.clone(),
        });
    }
    for mpc in &deck.mpcs {
        let keyword = format!("*MPC {}", mpc.name);
        let dependents = target_nodes(model, node_map, &mpc.dependent, &keyword)?;
        let masters = target_nodes(model, node_map, &mpc.master, &keyword)?;
        let &[master] = masters.as_slice() else {
            let (Target::Id(_, loc) | Target::Set(_, loc)) = &mpc.master;
            return Err(err(
                loc,
                &keyword,
                format!("the master must be one node; this set has {} nodes", masters.len()),
            ));
        };
        let dependents: Vec<usize> = dependents.into_iter().filter(|&n| n != master).collect();
        if dependents.is_empty() {
            return Err(err(&mpc.loc, &keyword, "the dependent node is the master node itself"));
        }
        model.links.push(RigidLink {
            kind: mpc.kind,
            master,
            rot_node: None,
            dependents,
            keyword,
            loc: mpc.loc.clone(),
        });
    }
    Ok(())
}

/// `*EQUATION`s into [`Equation`]s (eliminated exactly by `crate::assembly`, which refuses a
/// dependent DOF that is supported, made dependent twice, or on a cycle, at the equation's
/// line). A node set as a term follows Abaqus: the sets of more than one node must have the
/// same size n, and n equations are written, the k-th with the k-th node of each set (sets in
/// ascending node label, Abaqus's order) and single nodes (or one-node sets) in every one.
fn equations(deck: &Deck, node_map: &HashMap<u64, usize>, model: &mut Model) -> Result<(), ModelError> {
    let kw = "*EQUATION";
    for eq in &deck.equations {
        let mut columns: Vec<Vec<usize>> = Vec::with_capacity(eq.terms.len());
        let mut size: Option<(usize, String)> = None;
        for t in &eq.terms {
            let mut nodes = target_nodes(model, node_map, &t.target, kw)?;
            if let Target::Set(name, loc) = &t.target {
                nodes.sort_by_key(|&n| model.nodes[n].id.0);
                if nodes.is_empty() {
                    return Err(err(loc, kw, format!("node set {name} is empty")));
                }
                if nodes.len() > 1 && deck.unsorted_sets.contains(name) {
                    return Err(err(
                        loc,
                        kw,
                        format!(
                            "node set {name} is declared UNSORTED: Abaqus pairs the nodes of such a set in the \
                             order written, deckspec only in ascending label order; write the equations \
                             node by node, or drop UNSORTED if the labels already ascend in the pairing wanted"
                        ),
                    ));
                }
                if nodes.len() > 1 {
                    match &size {
                        Some((n, first)) if *n != nodes.len() => {
                            return Err(err(
                                loc,
                                kw,
                                format!(
                                    "node set {name} has {} nodes but node set {first} of the same equation \
                                     has {n}: the sets of an equation must have the same number of nodes \
                                     (or one node)",
                                    nodes.len()
                                ),
                            ));
                        }
                        Some(_) => {}
                        None => size = Some((nodes.len(), name.clone())),
                    }
                }
            }
            columns.push(nodes);
        }
        let count = size.as_ref().map_or(1, |s| s.0);
        for k in 0..count {
            let terms = eq
                .terms
                .iter()
                .zip(&columns)
                .map(|(t, nodes)| (if nodes.len() == 1 { nodes[0] } else { nodes[k] }, t.dof, t.coef))
                .collect();
            model.equations.push(Equation { terms, keyword: kw.to_string(), loc: eq.loc.clone() });
        }
    }
    Ok(())
}
