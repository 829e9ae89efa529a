//! PSHELL (with its DVPREL1 overrides) and PSOLID.

use super::{Overrides, Prop, Shell, designed, non_negative, positive};
use crate::input::nastran::build::Builder;
use crate::input::nastran::field::Fields;
use crate::input::nastran::lexer::Card;
use crate::model::ModelError;

/// PSOLID: PID MID CORDM IN STRESS ISOP FCTN (QRG fields 2–8).
pub(super) fn psolid<'a>(b: &Builder<'a>, f: &Fields<'_>, card: &'a Card) -> Result<Prop<'a>, ModelError> {
    let mat = b.material(f, 1, "MID", f.id(1, "MID")?)?;
    // the material system orients an anisotropic material; MAT1 is isotropic, so blank, 0
    // (basic) and -1 (element system) give the same K
    match f.int_opt(2, "CORDM")? {
        None | Some(0 | -1) => {}
        Some(c) => {
            return Err(f.err(
                2,
                "CORDM",
                format!("{c}: only a blank, 0 or -1 material coordinate system is supported"),
            ));
        }
    }
    if !f.is_blank(3) {
        return Err(f.err(
            3,
            "IN",
            format!("'{}': only the default integration network (IN blank) is supported", f.card.text(3)),
        ));
    }
    // STRESS (field 6) places stress output only
    let full = match f.raw_upper(5).as_str() {
        "" | "0" | "REDUCED" => false,
        "1" | "FULL" => true,
        other => {
            return Err(f.err(
                5,
                "ISOP",
                format!("'{other}': expected blank, 0 or REDUCED (the default), 1 or FULL"),
            ));
        }
    };
    match f.raw_upper(6).as_str() {
        "" | "SMECH" => {}
        other => {
            return Err(f.err(
                6,
                "FCTN",
                format!("'{other}': only structural solids (SMECH) are supported, not fluid elements"),
            ));
        }
    }
    f.none_after(7, "continuation")?;
    let g = mat.young / (2.0 * (1.0 + mat.poisson));
    if (mat.shear - g).abs() > 1e-6 * g.abs().max(1e-300) {
        let m = &b.model.materials[mat.idx];
        return Err(ModelError::new(
            Some(&m.loc),
            Some(format!("MAT1 {}", m.name)),
            format!(
                "G = {} differs from E/2(1 + ν) = {g}: an independent shear modulus on a solid (PSOLID {}) is not \
                 supported",
                mat.shear,
                f.card.text(0)
            ),
        ));
    }
    Ok(Prop::Solid { card, mat, full })
}

pub(super) fn pshell<'a>(
    b: &mut Builder<'a>,
    f: &Fields<'_>,
    ov: &Overrides,
    pid: u64,
    card: &'a Card,
) -> Result<Shell<'a>, ModelError> {
    let mid1 = f.id_opt(1, "MID1")?;
    let t = designed(
        f,
        ov,
        "PSHELL",
        pid,
        "T",
        f.real_opt(2, "T")?.ok_or_else(|| {
            f.err(2, "T", "a blank thickness (corner thicknesses on the elements) is not supported")
        })?,
    );
    let t = positive(f, 2, "T", t)?;
    let mid2 = match f.int_opt(3, "MID2")? {
        Some(-1) => return Err(f.err(3, "MID2", "MID2 = −1 (plane strain) is not supported")),
        Some(v) if v < 0 => return Err(f.err(3, "MID2", format!("{v} must be > 0 or blank"))),
        Some(0) | None => None,
        Some(v) => Some(v as u64),
    };
    let mid3 = f.id_opt(5, "MID3")?;
    let mid4 = f.id_opt(10, "MID4")?;
    let nsm = non_negative(f, 7, "NSM", f.real_or(7, "NSM", 0.0)? * b.wtmass)?;
    let Some(mid1) = mid1 else {
        return Err(f.err(1, "MID1", "a shell without membrane material (MID1 blank) is not supported"));
    };
    let mat = b.material(f, 1, "MID1", mid1)?;
    if mid4.is_some() {
        return Err(f.err(10, "MID4", "membrane–bending coupling (MID4) is not supported"));
    }
    let Some(mid2) = mid2 else {
        if mid3.is_some() {
            b.warn(
                Some(&f.loc(5)),
                Some(f.entity()),
                "MID3 without MID2 is ignored (membrane only), as in Nastran",
            );
        }
        return Ok(Shell { card, mat, t, bending: false, no_shear: false, nsm });
    };
    if mid2 != mid1 {
        return Err(f.err(
            3,
            "MID2",
            format!("a bending material ({mid2}) other than the membrane material ({mid1}) is not supported"),
        ));
    }
    b.material(f, 3, "MID2", mid2)?;
    let ratio = f.real_or(4, "12I/T**3", 1.0)?;
    if (ratio - 1.0).abs() > 1e-6 {
        return Err(f.err(
            4,
            "12I/T**3",
            format!("{ratio}: a bending stiffness ratio other than 1 is not supported"),
        ));
    }
    let tst = f.real_or(6, "TS/T", 0.833333)?;
    if (tst - 5.0 / 6.0).abs() > 1e-5 {
        return Err(f.err(
            6,
            "TS/T",
            format!("{tst}: a transverse shear thickness ratio other than 5/6 is not supported"),
        ));
    }
    if let Some(m3) = mid3 {
        if m3 != mid1 {
            return Err(f.err(5, "MID3", format!("a transverse shear material ({m3}) other than the membrane material ({mid1}) is not supported")));
        }
        b.material(f, 5, "MID3", m3)?;
    }
    if (mat.shear - mat.young / (2.0 * (1.0 + mat.poisson))).abs() > 1e-6 * mat.shear.abs().max(1e-300) {
        let m = &b.model.materials[mat.idx];
        return Err(ModelError::new(
            Some(&m.loc),
            Some(format!("MAT1 {}", m.name)),
            format!(
                "G = {} differs from E/2(1 + ν) = {}: an independent shear modulus on a bending shell (PSHELL {pid}) is not \
                 supported",
                mat.shear,
                mat.young / (2.0 * (1.0 + mat.poisson))
            ),
        ));
    }
    Ok(Shell { card, mat, t, bending: true, no_shear: mid3.is_none(), nsm })
}
