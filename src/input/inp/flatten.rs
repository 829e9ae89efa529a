//! Parts, instances and the assembly flattened into one model, once, after the first pass.
//!
//! Every instance gets its own copy of its part's nodes (translated, then rotated about the
//! axis a → b, as Abaqus places an instance), elements, sets, sections, masses, springs and
//! node surfaces. Ids are remapped to unique internal ids: instance k (1-based, in the order
//! written) adds k·S to the part's ids, where S is the smallest power of ten above every id of
//! the deck, so the model's own (assembly-level) ids keep their values and `Mast-1.13` of the
//! second instance of a deck with ids below 1000 is internal node 2013. The map is kept: each
//! copied node and element has a label (`Mast-1.13`) and keeps the file:line of its part.
//! Sets and surfaces of a part are named `INSTANCE.SET` (upper case, as the reader stores
//! names): `Mast-1.Base`. At assembly and model level, `Mast-1.13` names node 13 of instance
//! Mast-1, `Mast-1.Base` its set, and `*NSET`/`*ELSET` with `INSTANCE=` list that instance's
//! ids and sets.

use std::collections::{HashMap, HashSet};

use super::deck::{Deck, RawInstance, RawPart, SectionData, SetEntry, SetOp, Target};
use super::lexer::{Field, normalise};
use crate::model::{Diagnostic, ModelError, SourceLoc};

/// An instance ready to copy: its part, id offset and placement.
struct Placed<'a> {
    inst: &'a RawInstance,
    part: &'a RawPart,
    offset: u64,
    /// The rotation matrix and axis point a, when the instance is rotated.
    rotation: Option<([[f64; 3]; 3], [f64; 3])>,
    nodes: HashSet<u64>,
    elements: HashSet<u64>,
}

impl Placed<'_> {
    fn place(&self, x: [f64; 3]) -> [f64; 3] {
        let t = self.inst.translation;
        let p = [x[0] + t[0], x[1] + t[1], x[2] + t[2]];
        match &self.rotation {
            None => p,
            Some((r, a)) => {
                let d = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
                let rd = rotate(r, d);
                [a[0] + rd[0], a[1] + rd[1], a[2] + rd[2]]
            }
        }
    }

    fn name(&self, set: &str) -> String {
        format!("{}.{}", self.inst.name, set)
    }

    fn label(&self, id: u64) -> String {
        format!("{}.{}", self.inst.written, id)
    }

    fn missing(&self, what: &str, id: u64, loc: &SourceLoc, entity: &str) -> ModelError {
        ModelError::new(
            Some(loc),
            Some(entity.to_string()),
            format!(
                "{what} {id} is not defined in part {} (instance {})",
                self.part.written, self.inst.written
            ),
        )
    }
}

fn rotate(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
}

/// The rotation by `deg` degrees, right-handed about the axis from `a` to `b` (Rodrigues).
fn rotation_matrix(a: [f64; 3], b: [f64; 3], deg: f64) -> [[f64; 3]; 3] {
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let k = [d[0] / n, d[1] / n, d[2] / n];
    let (s, c) = deg.to_radians().sin_cos();
    let kx = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let id = if i == j { 1.0 } else { 0.0 };
            c * id + s * kx[i][j] + (1.0 - c) * k[i] * k[j]
        })
    })
}

/// Flattens the parts and instances of `deck` into its model-level records (nothing to do
/// for a deck without instances; a part without an instance is not in the model, as in
/// Abaqus, and gets a warning).
pub(crate) fn flatten(deck: &mut Deck) -> Result<(), ModelError> {
    let parts = std::mem::take(&mut deck.parts);
    let instances = std::mem::take(&mut deck.instances);
    for p in &parts {
        if !instances.iter().any(|i| i.part.text == p.name) {
            deck.warnings.push(Diagnostic::warning(
                Some(&p.loc),
                Some(format!("part {}", p.written)),
                "has no *INSTANCE: it is not in the model (as in Abaqus)",
            ));
        }
    }
    if instances.is_empty() {
        return Ok(());
    }
    let max_id = deck
        .nodes
        .iter()
        .map(|n| n.id)
        .chain(deck.elements.iter().map(|e| e.id))
        .chain(parts.iter().flat_map(|p| p.deck.nodes.iter().map(|n| n.id)))
        .chain(parts.iter().flat_map(|p| p.deck.elements.iter().map(|e| e.id)))
        .max()
        .unwrap_or(0);
    let mut stride: u64 = 10;
    while stride <= max_id {
        stride = stride.checked_mul(10).ok_or_else(|| too_many(&instances[0].loc))?;
    }
    let mut placed = Vec::with_capacity(instances.len());
    for (k, inst) in instances.iter().enumerate() {
        let Some(part) = parts.iter().find(|p| p.name == inst.part.text) else {
            let known: Vec<&str> = parts.iter().map(|p| p.written.as_str()).collect();
            let known = if known.is_empty() {
                "no *PART is defined".to_string()
            } else {
                format!("parts: {}", known.join(", "))
            };
            return Err(ModelError::new(
                Some(&inst.part.loc),
                Some("*INSTANCE".into()),
                format!("instance {}: part {} is not defined ({known})", inst.written, inst.part.text),
            ));
        };
        let offset = (k as u64 + 1).checked_mul(stride).filter(|o| o.checked_add(stride).is_some());
        let offset = offset.ok_or_else(|| too_many(&inst.loc))?;
        let rotation =
            inst.rotation.filter(|r| r.2 != 0.0).map(|(a, b, deg)| (rotation_matrix(a, b, deg), a));
        placed.push(Placed {
            inst,
            part,
            offset,
            rotation,
            nodes: part.deck.nodes.iter().map(|n| n.id).collect(),
            elements: part.deck.elements.iter().map(|e| e.id).collect(),
        });
    }
    let by_name: HashMap<&str, &Placed> = placed.iter().map(|p| (p.inst.name.as_str(), p)).collect();
    let names = Names { by_name };
    names.rewrite(deck)?;

    let mut front = Vec::new();
    for p in &placed {
        copy(p, deck, &mut front)?;
    }
    front.append(&mut deck.set_ops);
    deck.set_ops = front;
    Ok(())
}

fn too_many(loc: &SourceLoc) -> ModelError {
    ModelError::new(
        Some(loc),
        Some("*INSTANCE".into()),
        "the ids of the deck are too large to give every instance its own range of internal ids",
    )
}

/// One instance's copy of its part.
fn copy(p: &Placed, deck: &mut Deck, front: &mut Vec<SetOp>) -> Result<(), ModelError> {
    let src = &p.part.deck;
    let (node0, elem0) = (deck.nodes.len(), deck.elements.len());
    for n in &src.nodes {
        let mut c = n.clone();
        c.id += p.offset;
        c.xyz = p.place(n.xyz);
        deck.node_labels.push((c.id, p.label(n.id)));
        deck.nodes.push(c);
    }
    for e in &src.elements {
        let mut c = e.clone();
        let entity = format!("element {}", p.label(e.id));
        for (nid, loc) in &mut c.nodes {
            if !p.nodes.contains(nid) {
                return Err(p.missing("node", *nid, loc, &entity));
            }
            *nid += p.offset;
        }
        c.id += p.offset;
        deck.element_labels.push((c.id, p.label(e.id)));
        deck.elements.push(c);
    }
    for op in &src.set_ops {
        front.push(match op {
            SetOp::NodeBlock { set, range } => {
                SetOp::NodeBlock { set: p.name(set), range: range.start + node0..range.end + node0 }
            }
            SetOp::ElementBlock { set, range } => {
                SetOp::ElementBlock { set: p.name(set), range: range.start + elem0..range.end + elem0 }
            }
            SetOp::Set { node, name, entries, .. } => {
                let entries = entries.iter().map(|e| shift_entry(p, e)).collect();
                SetOp::Set { node: *node, name: p.name(name), entries, instance: None }
            }
        });
    }
    for s in &src.unsorted_sets {
        deck.unsorted_sets.insert(p.name(s));
    }
    for s in &src.sections {
        let mut c = s.clone();
        c.elset.text = p.name(&c.elset.text);
        if let (SectionData::Beam { n1, .. }, Some((r, _))) = (&mut c.data, &p.rotation) {
            *n1 = rotate(r, *n1);
        }
        deck.sections.push(c);
    }
    for m in &src.masses {
        let mut c = m.clone();
        c.elset.text = p.name(&c.elset.text);
        deck.masses.push(c);
    }
    for r in &src.rotary {
        let i = r.inertia;
        let isotropic = i[0] == i[1] && i[1] == i[2] && i[3..].iter().all(|&x| x == 0.0);
        if p.rotation.is_some() && !isotropic {
            return Err(ModelError::new(
                Some(&r.loc),
                Some("*ROTARY INERTIA".into()),
                format!(
                    "instance {} is rotated: a rotary inertia of part {} other than I11 = I22 = I33 with no \
                     products is not read there (its axes would be ambiguous); define it at assembly level",
                    p.inst.written, p.part.written
                ),
            ));
        }
        let mut c = r.clone();
        c.elset.text = p.name(&c.elset.text);
        deck.rotary.push(c);
    }
    for s in &src.springs {
        if p.rotation.is_some() && !s.dofs.is_empty() {
            return Err(ModelError::new(
                Some(&s.loc),
                Some("*SPRING".into()),
                format!(
                    "instance {} is rotated: a spring of part {} acting on given DOFs is not read there (its \
                     directions would be ambiguous); define it at assembly level",
                    p.inst.written, p.part.written
                ),
            ));
        }
        let mut c = s.clone();
        c.elset.text = p.name(&c.elset.text);
        deck.springs.push(c);
    }
    for s in &src.surfaces {
        let mut c = s.clone();
        c.name = p.name(&s.name);
        if let Some(list) = &mut c.nodes {
            for t in list {
                match t {
                    Target::Id(id, loc) => {
                        if !p.nodes.contains(id) {
                            return Err(p.missing("node", *id, loc, "*SURFACE"));
                        }
                        *id += p.offset;
                    }
                    Target::Set(name, _) => *name = p.name(name),
                }
            }
        }
        for f in &mut c.faces {
            match &mut f.target {
                Target::Id(id, loc) => {
                    if !p.elements.contains(id) {
                        return Err(p.missing("element", *id, loc, "*SURFACE"));
                    }
                    *id += p.offset;
                }
                Target::Set(name, _) => *name = p.name(name),
            }
        }
        deck.surfaces.push(c);
    }
    Ok(())
}

/// A set member of a part, in the instance's ids and names.
fn shift_entry(p: &Placed, e: &SetEntry) -> SetEntry {
    match e {
        SetEntry::Id(id, loc) => SetEntry::Id(id + p.offset, loc.clone()),
        SetEntry::Name(n, loc) => SetEntry::Name(p.name(n), loc.clone()),
        SetEntry::Range { first, last, step, loc } => {
            SetEntry::Range { first: first + p.offset, last: last + p.offset, step: *step, loc: loc.clone() }
        }
    }
}

/// The instances by upper-case name, for the instance-qualified references.
struct Names<'a> {
    by_name: HashMap<&'a str, &'a Placed<'a>>,
}

/// Whether a reference is a node or an element.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Node,
    Element,
}

impl Names<'_> {
    /// `INSTANCE.REST` with `INSTANCE` an instance: the instance and `REST`.
    fn qualified<'s>(&self, upper: &'s str) -> Option<(&Placed<'_>, &'s str)> {
        upper
            .match_indices('.')
            .find_map(|(i, _)| self.by_name.get(&upper[..i]).map(|p| (*p, &upper[i + 1..])))
    }

    /// The internal id of `Mast-1.13`, when `upper` is one (an error if the part lacks it).
    fn id_of(
        &self,
        upper: &str,
        kind: Kind,
        loc: &SourceLoc,
        entity: &str,
    ) -> Result<Option<u64>, ModelError> {
        let Some((p, rest)) = self.qualified(upper) else { return Ok(None) };
        let Ok(id) = rest.parse::<u64>() else { return Ok(None) };
        let (ids, what) = match kind {
            Kind::Node => (&p.nodes, "node"),
            Kind::Element => (&p.elements, "element"),
        };
        if !ids.contains(&id) {
            return Err(p.missing(what, id, loc, entity));
        }
        Ok(Some(id + p.offset))
    }

    fn target(&self, t: &mut Target, kind: Kind, entity: &str) -> Result<(), ModelError> {
        if let Target::Set(name, loc) = t {
            if let Some(id) = self.id_of(name, kind, loc, entity)? {
                *t = Target::Id(id, loc.clone());
            }
        }
        Ok(())
    }

    fn field(&self, f: &mut Field, entity: &str) -> Result<(), ModelError> {
        if let Some(id) = self.id_of(&normalise(&f.text), Kind::Node, &f.loc, entity)? {
            f.text = id.to_string();
        }
        Ok(())
    }

    /// The model-level records: instance-qualified node and element references to internal
    /// ids, `INSTANCE=` sets to the instance's members.
    fn rewrite(&self, deck: &mut Deck) -> Result<(), ModelError> {
        for op in &mut deck.set_ops {
            let SetOp::Set { node, name, entries, instance } = op else { continue };
            let kind = if *node { Kind::Node } else { Kind::Element };
            let entity = format!("{} set {name}", if *node { "node" } else { "element" });
            if let Some(i) = instance.take() {
                let Some(p) = self.by_name.get(i.text.as_str()) else {
                    let msg = format!("INSTANCE={}: no *INSTANCE of that name", i.text);
                    return Err(ModelError::new(Some(&i.loc), Some(entity), msg));
                };
                for e in entries.iter_mut() {
                    if let SetEntry::Id(id, loc) = e {
                        let ids = if *node { &p.nodes } else { &p.elements };
                        if !ids.contains(id) {
                            let what = if *node { "node" } else { "element" };
                            return Err(p.missing(what, *id, loc, &entity));
                        }
                    }
                    *e = shift_entry(p, e);
                }
                continue;
            }
            for e in entries.iter_mut() {
                if let SetEntry::Name(n, loc) = e {
                    if let Some(id) = self.id_of(n, kind, loc, &entity)? {
                        *e = SetEntry::Id(id, loc.clone());
                    }
                }
            }
        }
        for b in &mut deck.boundaries {
            self.target(&mut b.target, Kind::Node, "*BOUNDARY")?;
        }
        for s in &mut deck.stresses {
            self.target(&mut s.target, Kind::Element, "*INITIAL CONDITIONS")?;
        }
        for m in &mut deck.mpcs {
            self.target(&mut m.dependent, Kind::Node, "*MPC")?;
            self.target(&mut m.master, Kind::Node, "*MPC")?;
        }
        for eq in &mut deck.equations {
            for t in &mut eq.terms {
                self.target(&mut t.target, Kind::Node, "*EQUATION")?;
            }
        }
        for s in &mut deck.surfaces {
            for t in s.nodes.iter_mut().flatten() {
                self.target(t, Kind::Node, "*SURFACE")?;
            }
            for f in &mut s.faces {
                self.target(&mut f.target, Kind::Element, "*SURFACE")?;
            }
        }
        for c in &mut deck.couplings {
            self.field(&mut c.ref_node, "*COUPLING")?;
        }
        for rb in &mut deck.rigid_bodies {
            self.field(&mut rb.ref_node, "*RIGID BODY")?;
            if let Some(f) = &mut rb.rot_node {
                self.field(f, "*RIGID BODY")?;
            }
        }
        if let Some(pre) = &mut deck.preload {
            for c in &mut pre.cloads {
                self.target(&mut c.target, Kind::Node, "*CLOAD")?;
            }
            for g in &mut pre.gravity {
                if let Some(t) = &mut g.target {
                    self.target(t, Kind::Element, "*DLOAD")?;
                }
            }
            for p in &mut pre.pressure {
                self.target(&mut p.target, Kind::Element, "*DLOAD")?;
            }
            for b in &mut pre.prescribed {
                self.target(&mut b.target, Kind::Node, "*BOUNDARY")?;
            }
        }
        Ok(())
    }
}
