//! CBUSH with PBUSH: six springs in the element system at the spring point.

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::{
    Orientation, add_element, in_property_set, prop_of, read_orientation, system_dirs, vec3, wrong_property,
};
use crate::element::matrix::{entries, scalar_on};
use crate::input::nastran::build::{Builder, IdMap};
use crate::input::nastran::props::Prop;
use crate::model::{ElementType, MatrixProperty, ModelError, NodeIdx, Property};

pub(super) fn bushes<'a>(b: &mut Builder<'a>, props: &IdMap<Prop<'a>>) -> Result<(), ModelError> {
    let deck = b.deck;
    for card in deck.get("CBUSH") {
        let f = b.fields(card);
        let eid = f.id(0, "EID")?;
        b.element_id(&f, eid)?;
        let (pid, p) = prop_of(&f, props, eid, None, "PBUSH")?;
        let Prop::Bush { k, .. } = p else {
            return Err(wrong_property(&f, "CBUSH", "PBUSH", pid, &p.card().name));
        };
        let k = *k;
        let ga = b.grid(&f, 2, "GA")?;
        let gb = match f.id_opt(3, "GB")? {
            Some(_) => Some(b.grid(&f, 3, "GB")?),
            None => None,
        };
        let xa = vec3(b.model.nodes[ga.idx].xyz);
        let xb = gb.map(|g| vec3(b.model.nodes[g.idx].xyz));
        let cid = f.int_opt(7, "CID")?;
        if f.int_or(9, "OCID", -1)? != -1 {
            return Err(f.err(9, "OCID", "a spring location in an offset system (OCID) is not supported"));
        }
        let axes = match cid {
            Some(c) if c >= 0 => system_dirs(b, &f, 7, c as u64, xa)?,
            Some(c) => return Err(f.err(7, "CID", format!("{c} must be ≥ 0 or blank"))),
            None => {
                let Some(xb) = xb else {
                    return Err(f.err(7, "CID", "a grounded CBUSH needs its element system CID"));
                };
                let x = xb - xa;
                let len = x.norm();
                let size = b.model.size().max(len);
                if len.is_nan() || len <= crate::element::transform::ZERO_LENGTH_REL_TOL * size {
                    return Err(f.err(
                        7,
                        "CID",
                        "GA and GB coincide: a CBUSH between coincident grids needs CID",
                    ));
                }
                let x = x / len;
                let v = match read_orientation(&f)? {
                    Some(Orientation::Vector(v)) => ga.dirs * vec3(v),
                    Some(Orientation::G0(g0)) => {
                        let p0 = b.point(&f, 4, "GO", g0)?;
                        vec3(b.model.nodes[p0.idx].xyz) - xa
                    }
                    None => {
                        return Err(f.err(
                            4,
                            "X1/GO",
                            "CBUSH without CID needs an orientation (X1–X3 or GO)",
                        ));
                    }
                };
                let y = v - x * x.dot(&v);
                if y.norm().is_nan() || y.norm() <= 1e-6 * v.norm() {
                    return Err(f.err(4, "X1/GO", "the orientation vector is parallel to GA–GB"));
                }
                let y = y.normalize();
                Matrix3::from_columns(&[x, y, x.cross(&y)])
            }
        };
        let s = f.real_or(8, "S", 0.5)?;
        if !(0.0..=1.0).contains(&s) {
            return Err(f.err(8, "S", format!("{s} must lie in [0, 1]")));
        }
        let point = match xb {
            Some(xb) => xa + (xb - xa) * s,
            None => xa,
        };
        let nodes: Vec<NodeIdx> = std::iter::once(ga.idx).chain(gb.map(|g| g.idx)).collect();
        let n = nodes.len();
        let mut kmat = DMatrix::zeros(6 * n, 6 * n);
        for c in 0..6 {
            if k[c] == 0.0 {
                continue;
            }
            let e = axes.column(c % 3).into_owned();
            let mut a = vec![0.0; 6 * n];
            let ends: Vec<(usize, Vector3<f64>, f64)> =
                std::iter::once((0usize, xa, -1.0)).chain(xb.map(|x| (1usize, x, 1.0))).collect();
            for (slot, x, sign) in ends {
                if c < 3 {
                    // translation of the spring point: u + θ × (P − x); e·(θ × d) = θ·(d × e)
                    let de = (point - x).cross(&e);
                    for q in 0..3 {
                        a[6 * slot + q] += sign * e[q];
                        a[6 * slot + 3 + q] += sign * de[q];
                    }
                } else {
                    for q in 0..3 {
                        a[6 * slot + 3 + q] += sign * e[q];
                    }
                }
            }
            kmat += scalar_on(k[c], &a);
        }
        let kind = if n == 1 { ElementType::Spring1 } else { ElementType::Spring2 };
        let prop =
            MatrixProperty { k: entries(&kmat), m: Vec::new(), card: "CBUSH".into(), loc: f.card_loc() };
        add_element(b, &f, eid, kind, nodes, Property::Matrix(Box::new(prop)));
        in_property_set(b, pid);
    }
    Ok(())
}
