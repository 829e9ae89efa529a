//! Constraints: permanent single-point constraints (GRID PS), the SPC set selected by case
//! control (SPC, SPC1, SPCADD), the MPC set (MPC, MPCADD), the rigid elements (RBE2, RBAR,
//! RBE3, always active as in Nastran) and SUPORT/SUPORT1 (reported).
//!
//! Components are those of each grid's displacement system (CD). A constraint on basic
//! directions is a [`crate::model::Support`]; on rotated directions, or a rigid element's
//! dependent components, it is a set of constraint equations whose dependent DOFs are chosen
//! by Gauss–Jordan elimination with pivoting over the grid's basic translations (or
//! rotations), so that every dependent is a distinct DOF.
//!
//! Here: the shared elimination ([`block_equations`]) and set lookups; `rigid/spc`,
//! `rigid/mpc`, `rigid/elements` (RBE2, RBAR, RBE3) and `rigid/suport` read the cards.

use std::collections::BTreeSet;

use nalgebra::Vector3;

use super::build::{Builder, DIRECTION_ZERO, IdItem, Point, id_list};
use crate::model::{Dof, ModelError, NodeIdx, SourceLoc};

mod elements;
mod mpc;
mod spc;
mod suport;

type Term = (NodeIdx, Dof, f64);

/// Rows of a block constraint: Σ e·u(node, block) + Σ terms = 0.
pub(super) type Rows = Vec<(Vector3<f64>, Vec<Term>)>;

/// Records the PS components of the grids.
pub(crate) fn permanent_constraints(b: &mut Builder<'_>, ps: Vec<(NodeIdx, u8, SourceLoc)>) {
    for (n, mask, loc) in ps {
        let e = b.spc.entry(n).or_insert((0, loc));
        e.0 |= mask;
    }
}

/// Adds terms, merging repeated DOFs.
pub(super) fn merge(out: &mut Vec<Term>, t: Term) {
    match out.iter_mut().find(|x| x.0 == t.0 && x.1 == t.1) {
        Some(x) => x.2 += t.2,
        None => out.push(t),
    }
}

/// Equations Σ_k e_k u(node, block + k) + rhs = 0, one per row, solved for distinct DOFs of
/// the block (Gauss–Jordan with pivoting). `Err` names why the rows cannot be eliminated.
pub(super) fn block_equations(
    node: NodeIdx,
    block: usize,
    rows: Vec<(Vector3<f64>, Vec<Term>)>,
) -> Result<Vec<Vec<Term>>, String> {
    let k = rows.len();
    let (mut e, mut rhs): (Vec<Vector3<f64>>, Vec<Vec<Term>>) = rows.into_iter().unzip();
    let mut used = [false; 3];
    let mut pivot = vec![0usize; k];
    for i in 0..k {
        let norm = e[i].norm();
        let (c, v) = (0..3)
            .filter(|c| !used[*c])
            .map(|c| (c, e[i][c]))
            .fold((0usize, 0.0f64), |a, x| if x.1.abs() > a.1.abs() { x } else { a });
        if v.is_nan() || v.abs() <= 1e-9 * norm.max(f64::MIN_POSITIVE) {
            return Err("the constrained components are not independent".into());
        }
        e[i] /= v;
        for t in &mut rhs[i] {
            t.2 /= v;
        }
        for j in 0..k {
            if j == i {
                continue;
            }
            let fct = e[j][c];
            if fct != 0.0 {
                let ei = e[i];
                e[j] -= ei * fct;
                let ri = rhs[i].clone();
                for t in ri {
                    merge(&mut rhs[j], (t.0, t.1, -fct * t.2));
                }
            }
        }
        used[c] = true;
        pivot[i] = c;
    }
    let mut out = Vec::with_capacity(k);
    for i in 0..k {
        let mut terms = vec![(node, Dof::ALL[block + pivot[i]], 1.0)];
        for c in 0..3 {
            if !used[c] && e[i][c].abs() > DIRECTION_ZERO {
                terms.push((node, Dof::ALL[block + c], e[i][c]));
            }
        }
        for t in &rhs[i] {
            if t.2 != 0.0 {
                merge(&mut terms, *t);
            }
        }
        out.push(terms);
    }
    Ok(out)
}

/// Is `d` ± a basic unit vector? Then the index of that axis.
pub(super) fn aligned(d: &Vector3<f64>) -> Option<usize> {
    let big: Vec<usize> = (0..3).filter(|&k| d[k].abs() > DIRECTION_ZERO).collect();
    (big.len() == 1).then(|| big[0])
}

pub(crate) fn read(b: &mut Builder<'_>) -> Result<(), ModelError> {
    spc::spc_sets(b)?;
    spc::apply_spcs(b)?;
    mpc::mpc_sets(b)?;
    elements::rbe2(b)?;
    elements::rbar(b)?;
    elements::rbe3(b)?;
    suport::suport(b)?;
    Ok(())
}

/// The set ids a set id stands for (itself plus the members of an SPCADD/MPCADD with it).
pub(super) fn members(b: &Builder<'_>, add: &str, sid: u64) -> Result<BTreeSet<u64>, ModelError> {
    let mut out = BTreeSet::from([sid]);
    for card in b.deck.get(add) {
        let f = b.fields(card);
        if f.id(0, "SID")? != sid {
            continue;
        }
        for item in id_list(&f, 1, "S")? {
            match item {
                IdItem::One(s, _) => {
                    out.insert(s);
                }
                IdItem::Range(_, _, i) => return Err(f.err(i, "S", "THRU is not allowed here")),
            }
        }
    }
    Ok(out)
}

pub(super) fn sid_of(card: &super::lexer::Card) -> Option<u64> {
    super::field::parse_int(card.text(0)).and_then(|v| u64::try_from(v).ok())
}

/// Basic-DOF terms of coefficient·(component c of point p).
pub(super) fn component_terms(p: &Point, c: u8, coef: f64) -> Vec<Term> {
    Builder::component(p, c).into_iter().map(|(d, v)| (p.idx, d, coef * v)).collect()
}
