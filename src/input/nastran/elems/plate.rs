//! Shells: CQUAD4 and CTRIA3 onto S4/S3 with a PSHELL plate property, CQUAD8 and CTRIA6
//! onto S8R/S6.

use super::{add_element, grids, in_property_set, prop_of, wrong_property};
use crate::input::nastran::build::{Builder, IdMap};
use crate::input::nastran::field::Fields;
use crate::input::nastran::props::Prop;
use crate::model::{ElementType, ModelError, PlateMass, PlateProperty, Property};

pub(super) fn plates<'a>(b: &mut Builder<'a>, props: &IdMap<Prop<'a>>) -> Result<(), ModelError> {
    let deck = b.deck;
    let mut noted_shear = false;
    for (name, n) in [("CQUAD4", 4usize), ("CTRIA3", 3)] {
        for card in deck.get(name) {
            let f = b.fields(card);
            let eid = f.id(0, "EID")?;
            b.element_id(&f, eid)?;
            let (pid, p) = prop_of(&f, props, eid, None, "PSHELL")?;
            let Prop::Shell(sh) = p else {
                return Err(wrong_property(&f, name, "PSHELL", pid, &p.card().name));
            };
            let nodes = grids(b, &f, n)?;
            let (zi, theta) = if n == 4 { (7, 6) } else { (6, 5) };
            let _ = theta; // THETA/MCID: material orientation, no effect on an isotropic MAT1
            let zoffs = f.real_or(zi, "ZOFFS", 0.0)?;
            let tflag = f.int_or(10, "TFLAG", 0)?;
            corner_thicknesses(&f, 11, n, tflag, sh.t)?;
            if b.coupled {
                return Err(f.card_err(format!(
                    "PARAM,COUPMASS > 0 (coupled mass) on a {name}: Nastran's coupled shell mass is not implemented (only the lumped mass, COUPMASS −1)"
                )));
            }
            if sh.bending && sh.no_shear && n == 4 && !noted_shear {
                noted_shear = true;
                let loc = b.fields(sh.card).loc(5);
                b.note(
                    Some(&loc),
                    "PSHELL with MID3 blank: Nastran has no transverse shear flexibility there; deckspec's S4 (MITC4) keeps \
                     the Reissner–Mindlin shear with k = 5/6 (a difference of order (t/L)²)",
                );
            }
            let prop = PlateProperty {
                material: sh.mat.idx,
                thickness: sh.t,
                bending: sh.bending,
                nsm: sh.nsm,
                z_offset: zoffs,
                mass: PlateMass::Lumped,
                card: name.to_string(),
                loc: f.card_loc(),
            };
            let kind = if n == 4 { ElementType::S4 } else { ElementType::S3 };
            add_element(b, &f, eid, kind, nodes, Property::Plate(Box::new(prop)));
            in_property_set(b, pid);
        }
    }
    Ok(())
}

/// CQUAD8 (onto S8R) and CTRIA6 (onto S6) with a bending PSHELL.
pub(super) fn quadratic_plates<'a>(b: &mut Builder<'a>, props: &IdMap<Prop<'a>>) -> Result<(), ModelError> {
    let deck = b.deck;
    // (name, grids, field of the first thickness T1, of THETA/MCID, of ZOFFS, of TFLAG)
    for (name, n, ti, zi, fi) in [("CQUAD8", 8usize, 10usize, 15usize, 16usize), ("CTRIA6", 6, 10, 9, 13)] {
        for card in deck.get(name) {
            let f = b.fields(card);
            let eid = f.id(0, "EID")?;
            b.element_id(&f, eid)?;
            let (pid, p) = prop_of(&f, props, eid, None, "PSHELL")?;
            let Prop::Shell(sh) = p else {
                return Err(wrong_property(&f, name, "PSHELL", pid, &p.card().name));
            };
            let corners = n / 2;
            let blank: Vec<usize> = (corners..n).filter(|&k| f.is_blank(2 + k)).collect();
            if let Some(&first) = blank.first() {
                let blank: Vec<String> = blank.iter().map(|k| format!("G{}", k + 1)).collect();
                return Err(f.err(
                    2 + first,
                    &format!("G{}", first + 1),
                    format!(
                        "{name} without its mid-side grids ({} blank) is not supported: give all {corners}",
                        blank.join(", ")
                    ),
                ));
            }
            let nodes = grids(b, &f, n)?;
            let tflag = f.int_or(fi, "TFLAG", 0)?;
            corner_thicknesses(&f, ti, corners, tflag, sh.t)?;
            if f.real_or(zi, "ZOFFS", 0.0)? != 0.0 {
                return Err(f.err(zi, "ZOFFS", format!("an offset on a {name} is not supported yet")));
            }
            f.none_after(fi + 1, "field after TFLAG")?;
            let pshell = b.fields(sh.card);
            if !sh.bending {
                return Err(pshell.err(
                    3,
                    "MID2",
                    format!(
                        "a membrane-only PSHELL (MID2 blank) on a {name} (element {eid}) is not supported"
                    ),
                ));
            }
            if sh.nsm != 0.0 {
                return Err(pshell.err(
                    7,
                    "NSM",
                    format!("non-structural mass on a {name} (element {eid}) is not supported yet"),
                ));
            }
            let prop = Property::Shell {
                material: sh.mat.idx,
                thickness: sh.t,
                offset: 0.0,
                nodal_thickness: false,
                loc: f.card_loc(),
            };
            let kind = if n == 8 { ElementType::S8R } else { ElementType::S6 };
            add_element(b, &f, eid, kind, nodes, prop);
            in_property_set(b, pid);
        }
    }
    Ok(())
}

/// The corner thicknesses T1 … T`corners` from field `first` on: blank, or the PSHELL's
/// `t` (1.0 with TFLAG = 1, where they are relative to it).
fn corner_thicknesses(
    f: &Fields<'_>,
    first: usize,
    corners: usize,
    tflag: i64,
    t: f64,
) -> Result<(), ModelError> {
    let t_shell = t;
    for k in 0..corners {
        let i = first + k;
        if let Some(t) = f.real_opt(i, &format!("T{}", k + 1))? {
            let same =
                if tflag == 1 { (t - 1.0).abs() <= 1e-9 } else { (t - t_shell).abs() <= 1e-9 * t_shell };
            if !same {
                return Err(f.err(
                    i,
                    &format!("T{}", k + 1),
                    format!(
                        "{t}: corner thicknesses other than the PSHELL's T = {t_shell} are not supported"
                    ),
                ));
            }
        }
    }
    Ok(())
}
