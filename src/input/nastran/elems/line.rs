//! Line elements: CBAR and CBEAM (with the BAROR/BEAMOR defaults, orientation and offsets),
//! CROD, CTUBE and CONROD.

use super::{
    Orientation, add_element, distinct, in_property_set, prop_of, read_orientation, vec3, wrong_property,
};
use crate::input::nastran::build::{Builder, IdMap};
use crate::input::nastran::field::{Fields, Value};
use crate::input::nastran::lexer::Card;
use crate::input::nastran::props::Prop;
use crate::model::{BarMass, BarProperty, BarSection, ElementType, ModelError, Property};

/// Defaults of BAROR/BEAMOR: property, orientation (vector or G0) and OFFT.
#[derive(Default, Clone)]
struct Orient {
    pid: Option<u64>,
    x: Option<Orientation>,
    offt: Option<String>,
}

fn orientation_default(b: &Builder<'_>, name: &str) -> Result<Orient, ModelError> {
    let cards = b.deck.get(name);
    if cards.len() > 1 {
        return Err(b.fields(&cards[1]).card_err(format!("only one {name} is allowed")));
    }
    let Some(card) = cards.first() else { return Ok(Orient::default()) };
    let f = b.fields(card);
    let pid = f.id_opt(1, "PID")?;
    let x = read_orientation(&f)?;
    let offt = match f.value(7) {
        Value::Blank => None,
        Value::Text(t) => Some(t.to_ascii_uppercase()),
        _ => return Err(f.err(7, "OFFT", "expected an offset code such as GGG")),
    };
    Ok(Orient { pid, x, offt })
}

/// The offset code: three letters from B, G, O.
fn offt(f: &Fields<'_>, default: Option<&String>) -> Result<[u8; 3], ModelError> {
    let s = match f.value(7) {
        Value::Blank => default.cloned().unwrap_or_else(|| "GGG".into()),
        Value::Text(t) => t.to_ascii_uppercase(),
        Value::Int(1 | 2) => "GGG".into(),
        Value::Real(_) => {
            return Err(f.err(7, "BIT", "a built-in twist (BIT, beam p-elements) is not supported"));
        }
        _ => {
            return Err(f.err(
                7,
                "OFFT",
                format!("'{}': expected an offset code such as GGG", f.card.text(7)),
            ));
        }
    };
    let b = s.as_bytes();
    let ok =
        b.len() == 3 && matches!(b[0], b'B' | b'G') && b[1..].iter().all(|c| matches!(c, b'B' | b'G' | b'O'));
    if !ok {
        return Err(f.err(
            7,
            "OFFT",
            format!("'{s}': expected three letters, the first B or G, the others B, G or O"),
        ));
    }
    Ok([b[0], b[1], b[2]])
}

pub(super) fn line_elements<'a>(b: &mut Builder<'a>, props: &IdMap<Prop<'a>>) -> Result<(), ModelError> {
    let baror = orientation_default(b, "BAROR")?;
    let beamor = orientation_default(b, "BEAMOR")?;
    let deck = b.deck;
    for (name, defaults) in [("CBAR", &baror), ("CBEAM", &beamor)] {
        for card in deck.get(name) {
            bar_or_beam(b, props, card, defaults)?;
        }
    }
    for name in ["CROD", "CTUBE", "CONROD"] {
        for card in deck.get(name) {
            let f = b.fields(card);
            let eid = f.id(0, "EID")?;
            b.element_id(&f, eid)?;
            let (mat, section, gi, pid) = if name == "CONROD" {
                let mat = b.material(&f, 3, "MID", f.id(3, "MID")?)?;
                let area = f.real(4, "A")?;
                if area.is_nan() || area <= 0.0 {
                    return Err(f.err(4, "A", format!("{area} must be > 0")));
                }
                let j = f.real_or(5, "J", 0.0)?;
                if j < 0.0 {
                    return Err(f.err(5, "J", format!("{j} must be ≥ 0")));
                }
                let nsm = f.real_or(7, "NSM", 0.0)? * b.wtmass;
                let s = BarSection {
                    area,
                    i1: 0.0,
                    i2: 0.0,
                    i12: 0.0,
                    j,
                    k1: None,
                    k2: None,
                    nsm,
                    polar: 0.0,
                    nsi: 0.0,
                };
                (mat, s, 1, None)
            } else {
                let (pid, p) = prop_of(&f, props, eid, None, "PROD/PTUBE")?;
                match p {
                    Prop::Rod { mat, section, card: pc } => {
                        let want = if name == "CTUBE" { "PTUBE" } else { "PROD" };
                        if pc.name != want {
                            return Err(wrong_property(&f, name, want, pid, &pc.name));
                        }
                        (*mat, *section, 2, Some(pid))
                    }
                    other => {
                        return Err(wrong_property(&f, name, "PROD/PTUBE", pid, &other.card().name));
                    }
                }
            };
            let ga = b.grid(&f, gi, "G1")?;
            let gb = b.grid(&f, gi + 1, "G2")?;
            distinct(&f, &[(gi, f.id(gi, "G1")?), (gi + 1, f.id(gi + 1, "G2")?)])?;
            let prop = BarProperty {
                material: mat.idx,
                shear_modulus: mat.shear,
                end_a: section,
                stations: Vec::new(),
                v: [0.0; 3],
                offset_a: [0.0; 3],
                offset_b: [0.0; 3],
                pins: [0, 0],
                rod: true,
                mass: if b.coupled { BarMass::CoupledRod } else { BarMass::LumpedTranslational },
                card: name.to_string(),
                loc: f.card_loc(),
            };
            add_element(b, &f, eid, ElementType::T3D2, vec![ga.idx, gb.idx], Property::Bar(Box::new(prop)));
            if let Some(pid) = pid {
                in_property_set(b, pid);
            }
        }
    }
    Ok(())
}

fn bar_or_beam<'a>(
    b: &mut Builder<'a>,
    props: &IdMap<Prop<'a>>,
    card: &'a Card,
    dflt: &Orient,
) -> Result<(), ModelError> {
    let f = b.fields(card);
    let name = card.name.as_str();
    let beam = name == "CBEAM";
    let eid = f.id(0, "EID")?;
    b.element_id(&f, eid)?;
    let (pid, p) = prop_of(&f, props, eid, dflt.pid, if beam { "PBEAM/PBEAML" } else { "PBAR/PBARL" })?;
    let (mat, a, stations) = match (beam, p) {
        (false, Prop::Bar { mat, section, .. }) => (*mat, *section, Vec::new()),
        (true, Prop::Beam { mat, a, stations, .. }) => (*mat, *a, stations.clone()),
        (_, other) => {
            let want = if beam { "PBEAM or PBEAML" } else { "PBAR or PBARL" };
            return Err(wrong_property(&f, name, want, pid, &other.card().name));
        }
    };
    let ga = b.grid(&f, 2, "GA")?;
    let gb = b.grid(&f, 3, "GB")?;
    distinct(&f, &[(2, f.id(2, "GA")?), (3, f.id(3, "GB")?)])?;
    // legacy field 9 integer flag: 2 = field 6 is G0
    if matches!(f.value(7), Value::Int(2)) && !matches!(f.value(4), Value::Int(_)) {
        return Err(f.err(4, "G0", "field 9 = 2 says field 6 holds G0, but it is not an integer"));
    }
    let orientation = read_orientation(&f)?.or(dflt.x).ok_or_else(|| {
        f.err(
            4,
            "X1/G0",
            format!(
                "{name} without an orientation: give X1–X3 or G0 (or a {})",
                if beam { "BEAMOR" } else { "BAROR" }
            ),
        )
    })?;
    let code = offt(&f, dflt.offt.as_ref())?;
    let xa = vec3(b.model.nodes[ga.idx].xyz);
    let v = match orientation {
        Orientation::G0(g0) => {
            let p0 = b.point(&f, 4, "G0", g0)?;
            if p0.scalar {
                return Err(f.err(4, "G0", format!("{g0} is a scalar point")));
            }
            if p0.idx == ga.idx || p0.idx == gb.idx {
                return Err(f.err(4, "G0", format!("G0 = {g0} must differ from GA and GB")));
            }
            vec3(b.model.nodes[p0.idx].xyz) - xa
        }
        Orientation::Vector(x) => {
            if code[0] == b'G' {
                ga.dirs * vec3(x)
            } else {
                vec3(x)
            }
        }
    };
    let mut offsets = [[0.0; 3]; 2];
    for (end, (g, at, letter)) in [(ga, 10usize, code[1]), (gb, 13, code[2])].into_iter().enumerate() {
        let w = [f.real_or(at, "W1", 0.0)?, f.real_or(at + 1, "W2", 0.0)?, f.real_or(at + 2, "W3", 0.0)?];
        if w == [0.0; 3] {
            continue;
        }
        let wv = match letter {
            b'G' => g.dirs * vec3(w),
            b'B' => vec3(w),
            _ => {
                return Err(f.err(
                    at,
                    "W1",
                    "offsets in the element system (OFFT letter O) are not supported",
                ));
            }
        };
        offsets[end] = [wv.x, wv.y, wv.z];
    }
    let pins = [f.components(8, "PA", true)?, f.components(9, "PB", true)?];
    if beam {
        for (i, name) in [(16, "SA"), (17, "SB")] {
            if !f.is_blank(i) {
                return Err(f.err(i, name, "warping scalar points are not supported"));
            }
        }
        f.none_after(18, "continuation 2 field 4")?;
    } else {
        f.none_after(16, "continuation 2 field 2")?;
    }
    let mass = match (b.coupled, beam) {
        (true, true) => BarMass::CoupledBeam,
        (true, false) => BarMass::CoupledBar,
        (false, true) => BarMass::LumpedWithTorsion,
        (false, false) => BarMass::LumpedTranslational,
    };
    let shear = a.k1.is_some() || a.k2.is_some();
    let prop = BarProperty {
        material: mat.idx,
        shear_modulus: mat.shear,
        end_a: a,
        stations,
        v: [v.x, v.y, v.z],
        offset_a: offsets[0],
        offset_b: offsets[1],
        pins,
        rod: false,
        mass,
        card: name.to_string(),
        loc: f.card_loc(),
    };
    let kind = if shear { ElementType::B31 } else { ElementType::B33 };
    add_element(b, &f, eid, kind, vec![ga.idx, gb.idx], Property::Bar(Box::new(prop)));
    in_property_set(b, pid);
    Ok(())
}
