//! Scalar elements: CELAS1–4 springs and CMASS1–4 masses on two components.

use super::{add_element, in_property_set, prop_of, wrong_property};
use crate::element::matrix::{entries, scalar_on};
use crate::input::nastran::build::{Builder, IdMap, Point};
use crate::input::nastran::field::Fields;
use crate::input::nastran::lexer::Card;
use crate::input::nastran::props::Prop;
use crate::model::{ElementType, MatrixProperty, ModelError, NodeIdx, Property};

pub(super) fn springs<'a>(b: &mut Builder<'a>, props: &IdMap<Prop<'a>>) -> Result<(), ModelError> {
    let deck = b.deck;
    for name in ["CELAS1", "CELAS2", "CELAS3", "CELAS4"] {
        for card in deck.get(name) {
            scalar_element(b, props, card, false)?;
        }
    }
    Ok(())
}

/// One end of a scalar element: (point, component) or grounded.
fn scalar_end(
    b: &Builder<'_>,
    f: &Fields<'_>,
    gi: usize,
    ci: Option<usize>,
) -> Result<Option<(Point, u8)>, ModelError> {
    let g = f.id_opt(gi, "G")?;
    let Some(g) = g else {
        if let Some(ci) = ci {
            if !f.is_blank(ci) && f.int(ci, "C")? != 0 {
                return Err(f.err(ci, "C", "a component without a grid point"));
            }
        }
        return Ok(None);
    };
    let p = b.point(f, gi, "G", g)?;
    let c = match ci {
        Some(ci) => f.int_or(ci, "C", 0)?,
        None => 0,
    };
    if p.scalar {
        if c != 0 {
            return Err(f.err(
                ci.unwrap_or(gi),
                "C",
                format!("{g} is a scalar point: its component must be 0 or blank"),
            ));
        }
        return Ok(Some((p, 0)));
    }
    if !(1..=6).contains(&c) {
        return Err(f.err(
            ci.unwrap_or(gi),
            "C",
            format!("{c}: a grid point component must be one of 1 to 6"),
        ));
    }
    Ok(Some((p, c as u8)))
}

/// CELAS1–4 / CMASS1–4: a spring or mass on the combination aᵀu of two components.
pub(super) fn scalar_element<'a>(
    b: &mut Builder<'a>,
    props: &IdMap<Prop<'a>>,
    card: &'a Card,
    mass: bool,
) -> Result<(), ModelError> {
    let f = b.fields(card);
    let name = card.name.as_str();
    let eid = f.id(0, "EID")?;
    b.element_id(&f, eid)?;
    let by_prop = name.ends_with('1') || name.ends_with('3');
    let scalar_only = name.ends_with('3') || name.ends_with('4');
    let (value, pid) = if by_prop {
        let (pid, p) = prop_of(&f, props, eid, None, if mass { "PMASS" } else { "PELAS" })?;
        match (mass, p) {
            (true, Prop::Mass { m, .. }) => (*m, Some(pid)),
            (false, Prop::Elas { k, .. }) => (*k, Some(pid)),
            (_, other) => {
                return Err(wrong_property(
                    &f,
                    name,
                    if mass { "PMASS" } else { "PELAS" },
                    pid,
                    &other.card().name,
                ));
            }
        }
    } else {
        let v = f.real(1, if mass { "M" } else { "K" })?;
        if !v.is_finite() || v < 0.0 {
            return Err(f.err(
                1,
                if mass { "M" } else { "K" },
                format!(
                    "{v} must be ≥ 0 (a negative {} makes the matrix indefinite)",
                    if mass { "mass" } else { "spring" }
                ),
            ));
        }
        (if mass { v * b.wtmass } else { v }, None)
    };
    let (e1, e2) = if scalar_only {
        let a = scalar_end(b, &f, 2, None)?;
        let c = scalar_end(b, &f, 3, None)?;
        for (end, i) in [(&a, 2usize), (&c, 3)] {
            if let Some((p, _)) = end {
                if !p.scalar {
                    return Err(f.err(
                        i,
                        "S",
                        format!(
                            "{name} connects scalar points only; {} is a grid",
                            b.model.nodes[p.idx].id.0
                        ),
                    ));
                }
            }
        }
        (a, c)
    } else {
        (scalar_end(b, &f, 2, Some(3))?, scalar_end(b, &f, 4, Some(5))?)
    };
    let ends: Vec<(Point, u8, f64)> =
        [e1.map(|(p, c)| (p, c, 1.0)), e2.map(|(p, c)| (p, c, -1.0))].into_iter().flatten().collect();
    if ends.is_empty() {
        return Err(f.card_err(format!("{name} connects no point")));
    }
    if ends.len() == 2 && ends[0].0.idx == ends[1].0.idx && ends[0].1 == ends[1].1 {
        return Err(f.card_err(format!("{name}: both ends are the same component of the same point")));
    }
    let mut nodes: Vec<NodeIdx> = Vec::new();
    for (p, _, _) in &ends {
        if !nodes.contains(&p.idx) {
            nodes.push(p.idx);
        }
    }
    let mut a = vec![0.0; 6 * nodes.len()];
    for (p, c, sign) in &ends {
        let at = nodes.iter().position(|n| *n == p.idx).unwrap_or(0);
        let dir = if p.scalar { [1.0, 0.0, 0.0, 0.0, 0.0, 0.0] } else { Builder::direction6(p, *c) };
        for k in 0..6 {
            a[6 * at + k] += sign * dir[k];
        }
    }
    let mat = scalar_on(value, &a);
    let (k, m) = if mass { (Vec::new(), entries(&mat)) } else { (entries(&mat), Vec::new()) };
    let kind = match (nodes.len(), mass) {
        (1, true) => ElementType::Mass,
        (1, false) => ElementType::Spring1,
        _ => ElementType::Spring2,
    };
    let prop = MatrixProperty { k, m, card: name.to_string(), loc: f.card_loc() };
    add_element(b, &f, eid, kind, nodes, Property::Matrix(Box::new(prop)));
    if let Some(pid) = pid {
        in_property_set(b, pid);
    }
    Ok(())
}
