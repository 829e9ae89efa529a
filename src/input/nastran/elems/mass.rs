//! Masses: CONM2, CONM1, and CMASS1–4 (through the scalar element reader).

use nalgebra::{DMatrix, Matrix3, Matrix6};

use super::scalar::scalar_element;
use super::{add_element, system_dirs, vec3};
use crate::element::matrix::{entries, rigid_mass};
use crate::input::nastran::build::{Builder, IdMap};
use crate::input::nastran::props::Prop;
use crate::model::{ElementType, MatrixProperty, ModelError, Property};

pub(super) fn masses<'a>(b: &mut Builder<'a>, props: &IdMap<Prop<'a>>) -> Result<(), ModelError> {
    let deck = b.deck;
    for card in deck.get("CONM2") {
        let f = b.fields(card);
        let eid = f.id(0, "EID")?;
        b.element_id(&f, eid)?;
        let g = b.grid(&f, 1, "G")?;
        let cid = f.int_or(2, "CID", 0)?;
        let m = f.real_or(3, "M", 0.0)?;
        if !(m.is_finite() && m >= 0.0) {
            return Err(f.err(3, "M", format!("{m} must be ≥ 0")));
        }
        let x = vec3([f.real_or(4, "X1", 0.0)?, f.real_or(5, "X2", 0.0)?, f.real_or(6, "X3", 0.0)?]);
        let names = ["I11", "I21", "I22", "I31", "I32", "I33"];
        let mut iv = [0.0; 6];
        for (k, v) in iv.iter_mut().enumerate() {
            *v = f.real_or(8 + k, names[k], 0.0)?;
        }
        f.none_after(14, "continuation 1 field 8")?;
        let [i11, i21, i22, i31, i32, i33] = iv;
        // the inertia matrix with the products entered as negatives (QRG CONM2)
        let j = Matrix3::new(i11, -i21, -i31, -i21, i22, -i32, -i31, -i32, i33);
        let xg = vec3(b.model.nodes[g.idx].xyz);
        let (d, jb) = if cid == -1 {
            (x - xg, j)
        } else if cid >= 0 {
            let dirs = system_dirs(b, &f, 2, cid as u64, xg)?;
            (dirs * x, dirs * j * dirs.transpose())
        } else {
            return Err(f.err(2, "CID", format!("{cid}: expected −1 or a coordinate system id")));
        };
        let eig = nalgebra::SymmetricEigen::new(jb).eigenvalues;
        let scale = i11.abs().max(i22.abs()).max(i33.abs());
        if eig.min() < -1e-9 * scale {
            return Err(f.err(
                8,
                "I11",
                format!(
                    "the inertia matrix is not positive semidefinite (smallest principal moment {:e})",
                    eig.min()
                ),
            ));
        }
        let w = b.wtmass;
        let mm = rigid_mass(m * w, [d.x, d.y, d.z], &(jb * w));
        let mat = DMatrix::from_column_slice(6, 6, mm.as_slice());
        let prop =
            MatrixProperty { k: Vec::new(), m: entries(&mat), card: "CONM2".into(), loc: f.card_loc() };
        add_element(b, &f, eid, ElementType::Mass, vec![g.idx], Property::Matrix(Box::new(prop)));
    }
    for card in deck.get("CONM1") {
        let f = b.fields(card);
        let eid = f.id(0, "EID")?;
        b.element_id(&f, eid)?;
        let g = b.grid(&f, 1, "G")?;
        let cid = f.id_opt(2, "CID")?.unwrap_or(0);
        let mut m6 = Matrix6::zeros();
        let mut k = 3;
        for r in 0..6 {
            for c in 0..=r {
                let v = f.real_or(k, &format!("M{}{}", r + 1, c + 1), 0.0)?;
                m6[(r, c)] = v;
                m6[(c, r)] = v;
                k += 1;
            }
        }
        let xg = vec3(b.model.nodes[g.idx].xyz);
        let dirs = system_dirs(b, &f, 2, cid, xg)?;
        let mut t = Matrix6::zeros();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&dirs);
        t.fixed_view_mut::<3, 3>(3, 3).copy_from(&dirs);
        let mb = t * m6 * t.transpose() * b.wtmass;
        let eig = nalgebra::SymmetricEigen::new(mb).eigenvalues;
        if eig.min() < -1e-9 * mb.abs().max() {
            return Err(f.err(3, "M11", "the mass matrix is not positive semidefinite"));
        }
        let mat = DMatrix::from_column_slice(6, 6, mb.as_slice());
        let prop =
            MatrixProperty { k: Vec::new(), m: entries(&mat), card: "CONM1".into(), loc: f.card_loc() };
        add_element(b, &f, eid, ElementType::Mass, vec![g.idx], Property::Matrix(Box::new(prop)));
    }
    for name in ["CMASS1", "CMASS2", "CMASS3", "CMASS4"] {
        for card in deck.get(name) {
            scalar_element(b, props, card, true)?;
        }
    }
    Ok(())
}
