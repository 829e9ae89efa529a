//! Element cards: CBAR, CBEAM, CROD, CONROD, CTUBE, CQUAD4, CTRIA3, CQUAD8, CTRIA6, CHEXA,
//! CPENTA, CTETRA, CONM1, CONM2, CMASS1–4, CELAS1–4, CBUSH, each onto a
//! [`crate::model::Element`] with its own property. One reader per family: `line` (bars,
//! beams, rods), `plate` (linear and quadratic shells), `solid`, `mass`, `scalar` (CELAS and
//! CMASS), `bush`; the pieces they share (the element's property, its grids, the element
//! and property sets, the orientation fields, coordinate system directions) are here.

use nalgebra::{Matrix3, Vector3};

use super::build::{Builder, IdMap};
use super::field::{Fields, Value};
use super::props::Prop;
use crate::model::{Element, ElementId, ElementType, ModelError, NodeIdx, Property};

mod bush;
mod line;
mod mass;
mod plate;
mod scalar;
mod solid;

#[derive(Clone, Copy)]
pub(super) enum Orientation {
    Vector([f64; 3]),
    G0(u64),
}

/// X1–X3 (reals) or G0 (integer in field 6), or nothing.
pub(super) fn read_orientation(f: &Fields<'_>) -> Result<Option<Orientation>, ModelError> {
    Ok(match f.value(4) {
        Value::Blank if f.is_blank(5) && f.is_blank(6) => None,
        Value::Int(_) => Some(Orientation::G0(f.id(4, "G0")?)),
        _ => Some(Orientation::Vector([
            f.real_or(4, "X1", 0.0)?,
            f.real_or(5, "X2", 0.0)?,
            f.real_or(6, "X3", 0.0)?,
        ])),
    })
}

pub(super) fn add_element(
    b: &mut Builder<'_>,
    f: &Fields<'_>,
    id: u64,
    kind: ElementType,
    nodes: Vec<NodeIdx>,
    prop: Property,
) {
    let p = b.model.properties.len();
    b.model.properties.push(prop);
    let e = b.model.elements.len();
    b.model.elements.push(Element {
        id: ElementId(id),
        kind,
        nodes,
        property: Some(p),
        prestress: None,
        loc: f.card_loc(),
    });
    match b.model.elsets.get_mut(&f.card.name) {
        Some(set) => set.push(e),
        None => {
            b.model.elsets.insert(f.card.name.clone(), vec![e]);
        }
    }
}

/// Adds element `e` (the last one) to the set of its property, `PID<n>`.
pub(super) fn in_property_set(b: &mut Builder<'_>, pid: u64) {
    let e = b.model.elements.len() - 1;
    b.property_sets.entry(pid).or_default().push(e);
}

pub(super) fn distinct(f: &Fields<'_>, pts: &[(usize, u64)]) -> Result<(), ModelError> {
    for (k, &(i, a)) in pts.iter().enumerate() {
        if let Some(&(_, _)) = pts[..k].iter().find(|(_, b)| *b == a) {
            return Err(f.err(i, "G", format!("grid {a} appears twice in the element")));
        }
    }
    Ok(())
}

/// The element's `n` grids G1 … Gn in data fields 2 … n + 1: each defined, none twice.
pub(super) fn grids(b: &Builder<'_>, f: &Fields<'_>, n: usize) -> Result<Vec<NodeIdx>, ModelError> {
    let mut nodes = Vec::with_capacity(n);
    let mut ids = Vec::with_capacity(n);
    for k in 0..n {
        let g = b.grid(f, 2 + k, &format!("G{}", k + 1))?;
        ids.push((2 + k, f.id(2 + k, "G")?));
        nodes.push(g.idx);
    }
    distinct(f, &ids)?;
    Ok(nodes)
}

/// The refusal of element `name`'s property `pid` (field PID), a `got` where it needs a `want`.
pub(super) fn wrong_property(f: &Fields<'_>, name: &str, want: &str, pid: u64, got: &str) -> ModelError {
    f.err(1, "PID", format!("{name} needs a {want}, property {pid} is a {got}"))
}

pub(crate) fn read<'a>(b: &mut Builder<'a>, props: &IdMap<Prop<'a>>) -> Result<(), ModelError> {
    line::line_elements(b, props)?;
    plate::plates(b, props)?;
    plate::quadratic_plates(b, props)?;
    solid::solids(b, props)?;
    mass::masses(b, props)?;
    scalar::springs(b, props)?;
    bush::bushes(b, props)?;
    Ok(())
}

/// The property of an element: PID in field 2 (blank = the element id), of the right kind.
pub(super) fn prop_of<'p, 'a>(
    f: &Fields<'_>,
    props: &'p IdMap<Prop<'a>>,
    eid: u64,
    default_pid: Option<u64>,
    wants: &str,
) -> Result<(u64, &'p Prop<'a>), ModelError> {
    let pid = f.id_opt(1, "PID")?.or(default_pid).unwrap_or(eid);
    let p =
        props.get(&pid).ok_or_else(|| f.err(1, "PID", format!("property {pid} is not defined ({wants})")))?;
    Ok((pid, p))
}

pub(super) fn vec3(p: [f64; 3]) -> Vector3<f64> {
    Vector3::from(p)
}

/// The directions (columns, basic) of system `cid` at the basic point `at`.
pub(super) fn system_dirs(
    b: &Builder<'_>,
    f: &Fields<'_>,
    i: usize,
    cid: u64,
    at: Vector3<f64>,
) -> Result<Matrix3<f64>, ModelError> {
    let sys = b
        .systems
        .get(&cid)
        .ok_or_else(|| f.err(i, "CID", format!("coordinate system {cid} is not defined")))?;
    Ok(sys.directions_at(at))
}
