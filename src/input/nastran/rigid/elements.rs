//! Rigid elements, always active as in Nastran: RBE2, RBAR and RBE3.

use nalgebra::{DMatrix, Vector3};

use super::{Rows, Term, block_equations, component_terms, merge};
use crate::input::nastran::build::{Builder, DIRECTION_ZERO, IdItem, Point, id_list_to};
use crate::input::nastran::field::{Fields, Value};
use crate::model::{Dof, ModelError};

/// An RBE3 weight group: weight, components, grids (with their fields).
type Group = (f64, u8, Vec<(usize, Point)>);

/// The equations making components `cm` of the dependent point `s` follow the rigid motion
/// of the independent grid `n` (all six DOFs of `n`).
fn rigid_rows(b: &Builder<'_>, n: &Point, s: &Point, cm: u8) -> Vec<(usize, Rows)> {
    let xn = Vector3::from(b.model.nodes[n.idx].xyz);
    let xs = Vector3::from(b.model.nodes[s.idx].xyz);
    let d = xs - xn;
    let mut blocks = Vec::new();
    for block in [0usize, 3] {
        let mut rows = Vec::new();
        for k in 0..3 {
            if cm & (1 << (block + k)) == 0 {
                continue;
            }
            let e = s.dirs.column(k).into_owned();
            // e·u_s − e·u_n − e·(θ_n × d) = 0 (translations); e·θ_s − e·θ_n = 0 (rotations)
            let mut rhs: Vec<Term> = Vec::new();
            for q in 0..3 {
                if e[q] != 0.0 {
                    rhs.push((n.idx, Dof::ALL[block + q], -e[q]));
                }
            }
            if block == 0 {
                let de = d.cross(&e);
                for q in 0..3 {
                    if de[q].abs() > DIRECTION_ZERO * d.norm().max(1.0) {
                        rhs.push((n.idx, Dof::ALL[3 + q], -de[q]));
                    }
                }
            }
            rows.push((e, rhs));
        }
        if !rows.is_empty() {
            blocks.push((block, rows));
        }
    }
    blocks
}

fn push_rigid(
    b: &mut Builder<'_>,
    f: &Fields<'_>,
    field: usize,
    n: &Point,
    s: &Point,
    cm: u8,
    keyword: &str,
) -> Result<(), ModelError> {
    if s.scalar {
        return Err(f.err(field, "GM", format!("{} is a scalar point", b.model.nodes[s.idx].id.0)));
    }
    if s.idx == n.idx {
        return Err(f.err(field, "GM", "the independent grid cannot also be dependent"));
    }
    for (block, rows) in rigid_rows(b, n, s, cm) {
        let eqs = block_equations(s.idx, block, rows).map_err(|m| f.err(field, "GM", m))?;
        for terms in eqs {
            b.push_equation(terms, keyword.to_string(), f.loc(field));
        }
    }
    Ok(())
}

pub(super) fn rbe2(b: &mut Builder<'_>) -> Result<(), ModelError> {
    let deck = b.deck;
    for card in deck.get("RBE2") {
        let f = b.fields(card);
        let eid = f.id(0, "EID")?;
        b.rigid_id(&f, eid)?;
        let n = b.grid(&f, 1, "GN")?;
        let cm = f.components(2, "CM", false)?;
        if cm == 0 {
            return Err(f.err(2, "CM", "no dependent components"));
        }
        // dependent grids up to the first real (ALPHA, TREF)
        let end = (3..card.len()).find(|&i| matches!(f.value(i), Value::Real(_))).unwrap_or(card.len());
        let items = id_list_to(&f, 3, end, "GM")?;
        if items.is_empty() {
            return Err(f.err(3, "GM1", "no dependent grid"));
        }
        let deps = b.points_in(&f, &items, "GM")?;
        let keyword = format!("RBE2 {eid}");
        for (_, s) in deps {
            let field = items.first().map_or(3, |i| match i {
                IdItem::One(_, k) | IdItem::Range(_, _, k) => *k,
            });
            push_rigid(b, &f, field, &n, &s, cm, &keyword)?;
        }
    }
    Ok(())
}

pub(super) fn rbar(b: &mut Builder<'_>) -> Result<(), ModelError> {
    let deck = b.deck;
    for card in deck.get("RBAR") {
        let f = b.fields(card);
        let eid = f.id(0, "EID")?;
        b.rigid_id(&f, eid)?;
        let ga = b.grid(&f, 1, "GA")?;
        let gb = b.grid(&f, 2, "GB")?;
        if ga.idx == gb.idx {
            return Err(f.err(2, "GB", "GA and GB must differ"));
        }
        let cna = f.components(3, "CNA", true)?;
        let cnb = f.components(4, "CNB", true)?;
        let cma = f.components(5, "CMA", true)?;
        let cmb = f.components(6, "CMB", true)?;
        let all = 0b11_1111;
        let keyword = format!("RBAR {eid}");
        if cna == all && cnb == 0 && cma == 0 {
            let cm = if cmb == 0 { all } else { cmb };
            push_rigid(b, &f, 2, &ga, &gb, cm, &keyword)?;
        } else if cnb == all && cna == 0 && cmb == 0 {
            let cm = if cma == 0 { all } else { cma };
            push_rigid(b, &f, 1, &gb, &ga, cm, &keyword)?;
        } else {
            return Err(f.err(
                3,
                "CNA",
                "an RBAR whose independent DOFs are not all six at one end (CNA = 123456 or CNB = 123456) is not supported yet",
            ));
        }
    }
    Ok(())
}

pub(super) fn rbe3(b: &mut Builder<'_>) -> Result<(), ModelError> {
    let deck = b.deck;
    for card in deck.get("RBE3") {
        let f = b.fields(card);
        let eid = f.id(0, "EID")?;
        b.rigid_id(&f, eid)?;
        let r = b.grid(&f, 2, "REFGRID")?;
        let refc = f.components(3, "REFC", false)?;
        if refc == 0 {
            return Err(f.err(3, "REFC", "no dependent components"));
        }
        // groups of (weight, components, grids)
        let mut groups: Vec<Group> = Vec::new();
        let mut i = 4;
        while i < card.len() {
            match f.value(i) {
                Value::Blank => i += 1,
                Value::Real(w) => {
                    if w.is_nan() || w <= 0.0 {
                        return Err(f.err(i, "WT", format!("{w} must be > 0")));
                    }
                    let c = f.components(i + 1, "C", false)?;
                    if c == 0 {
                        return Err(f.err(i + 1, "C", "no components"));
                    }
                    let mut grids = Vec::new();
                    let mut j = i + 2;
                    while j < card.len() {
                        match f.value(j) {
                            Value::Int(_) => {
                                let g = b.grid(&f, j, "G")?;
                                grids.push((j, g));
                            }
                            Value::Blank => {}
                            _ => break,
                        }
                        j += 1;
                    }
                    if grids.is_empty() {
                        return Err(f.err(i, "WT", "a weight without grid points"));
                    }
                    groups.push((w, c, grids));
                    i = j;
                }
                Value::Text(t) if t.eq_ignore_ascii_case("UM") => {
                    return Err(f.err(i, "UM", "alternative dependent DOFs (UM) are not supported yet"));
                }
                Value::Text(t) if t.eq_ignore_ascii_case("ALPHA") || t.eq_ignore_ascii_case("TREF") => break,
                _ => return Err(f.err(i, "WT", format!("expected a weight, found '{}'", card.text(i)))),
            }
        }
        if groups.is_empty() {
            return Err(f.err(4, "WT1", "no independent grid points"));
        }
        let xr = Vector3::from(b.model.nodes[r.idx].xyz);
        // characteristic length: mean distance of the independent grids from the reference
        let all: Vec<&(usize, Point)> = groups.iter().flat_map(|g| g.2.iter()).collect();
        let lc = all.iter().map(|(_, p)| (Vector3::from(b.model.nodes[p.idx].xyz) - xr).norm()).sum::<f64>()
            / all.len() as f64;
        // rows of S (component motion from the reference's rigid motion) and weights
        let mut srows: Vec<[f64; 6]> = Vec::new();
        let mut weights: Vec<f64> = Vec::new();
        let mut cols: Vec<(Point, u8)> = Vec::new();
        for (w, c, grids) in &groups {
            for (j, p) in grids {
                if p.idx == r.idx {
                    return Err(f.err(*j, "G", "the reference grid cannot be an independent grid"));
                }
                let x = Vector3::from(b.model.nodes[p.idx].xyz) - xr;
                for comp in 1..=6u8 {
                    if c & (1 << (comp - 1)) == 0 {
                        continue;
                    }
                    let d = p.dirs.column(((comp - 1) % 3) as usize).into_owned();
                    let row = if comp <= 3 {
                        let xd = x.cross(&d);
                        [d.x, d.y, d.z, xd.x, xd.y, xd.z]
                    } else {
                        [0.0, 0.0, 0.0, d.x, d.y, d.z]
                    };
                    srows.push(row);
                    weights.push(if comp <= 3 { *w } else { w * lc * lc });
                    cols.push((*p, comp));
                }
            }
        }
        let m = srows.len();
        let s = DMatrix::from_fn(m, 6, |i, j| srows[i][j]);
        let wd = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(weights));
        let stw = s.transpose() * &wd;
        let a = &stw * &s;
        let scale = a.diagonal().iter().fold(0.0f64, |x, v| x.max(v.abs()));
        let chol = nalgebra::Cholesky::new(a.clone())
            .filter(|c| c.l().diagonal().iter().all(|d| *d > 1e-7 * scale.sqrt()))
            .ok_or_else(|| f.err(4, "WT1", "the independent grids do not determine the reference grid's motion (too few, or collinear, or without the needed components)"))?;
        let g = chol.solve(&stw); // 6 × m: u_ref = G u_ind
        let keyword = format!("RBE3 {eid}");
        for block in [0usize, 3] {
            let mut rows = Vec::new();
            for k in 0..3 {
                if refc & (1 << (block + k)) == 0 {
                    continue;
                }
                let e = r.dirs.column(k).into_owned();
                let mut rhs: Vec<Term> = Vec::new();
                for (col, (p, comp)) in cols.iter().enumerate() {
                    let coef: f64 = (0..3).map(|q| e[q] * g[(block + q, col)]).sum();
                    if coef != 0.0 {
                        for t in component_terms(p, *comp, -coef) {
                            merge(&mut rhs, t);
                        }
                    }
                }
                rows.push((e, rhs));
            }
            if rows.is_empty() {
                continue;
            }
            let eqs = block_equations(r.idx, block, rows).map_err(|m| f.err(3, "REFC", m))?;
            for terms in eqs {
                b.push_equation(terms, keyword.clone(), f.loc(2));
            }
        }
    }
    Ok(())
}
