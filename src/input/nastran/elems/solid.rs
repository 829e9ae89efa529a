//! Solids: CHEXA, CPENTA, CTETRA with PSOLID, and the mid-side node order against CalculiX.

use super::{add_element, grids, in_property_set, prop_of, wrong_property};
use crate::input::nastran::build::{Builder, IdMap};
use crate::input::nastran::props::Prop;
use crate::model::{ElementType, ModelError, Property};

/// Nastran's mid-side node order of CHEXA (G9–G12 on 1–2 … 4–1, G13–G16 on 1–5 … 4–8,
/// G17–G20 on 5–6 … 8–5) and CPENTA (G7–G9 on 1–2 … 3–1, G10–G12 on 1–4 … 3–6, G13–G15 on
/// 4–5 … 6–4) against CalculiX's C3D20 (13–16 on 5–6 …, 17–20 on 1–5 …) and C3D15 (10–12 on
/// 4–5 …, 13–15 on 1–4 …): `ORDER[k]` is the Nastran grid (0-based) of CalculiX node k.
/// CTETRA10 and the corners have the same order in both.
const HEXA20_ORDER: [usize; 20] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 16, 17, 18, 19, 12, 13, 14, 15];
const PENTA15_ORDER: [usize; 15] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 13, 14, 9, 10, 11];

/// CHEXA (8, 20 grids), CPENTA (6, 15), CTETRA (4, 10) with PSOLID, onto C3D8I/C3D8 (ISOP
/// FULL), C3D20, C3D6, C3D15, C3D4, C3D10. Grid k of the card is data field 2 + k.
pub(super) fn solids<'a>(b: &mut Builder<'a>, props: &IdMap<Prop<'a>>) -> Result<(), ModelError> {
    let deck = b.deck;
    for (name, corners, all) in [("CHEXA", 8usize, 20usize), ("CPENTA", 6, 15), ("CTETRA", 4, 10)] {
        for card in deck.get(name) {
            let f = b.fields(card);
            let eid = f.id(0, "EID")?;
            b.element_id(&f, eid)?;
            let (pid, p) = prop_of(&f, props, eid, None, "PSOLID")?;
            let Prop::Solid { mat, full, .. } = p else {
                return Err(wrong_property(&f, name, "PSOLID", pid, &p.card().name));
            };
            f.none_after(2 + all, &format!("field after G{all}"))?;
            let given: Vec<usize> = (corners..all).filter(|&k| !f.is_blank(2 + k)).collect();
            let n = if given.is_empty() {
                corners
            } else if given.len() == all - corners {
                all
            } else {
                let missing: Vec<String> =
                    (corners..all).filter(|k| !given.contains(k)).map(|k| format!("G{}", k + 1)).collect();
                return Err(f.err(
                    2 + given[0],
                    &format!("G{}", given[0] + 1),
                    format!(
                        "{name} with some mid-side grids only ({} blank) is not supported: give all {} mid-side \
                         grids or none",
                        missing.join(", "),
                        all - corners
                    ),
                ));
            };
            let idx = grids(b, &f, n)?;
            let (kind, nodes) = match (name, n) {
                ("CHEXA", 8) => (if *full { ElementType::C3D8 } else { ElementType::C3D8I }, idx),
                ("CHEXA", _) => (ElementType::C3D20, HEXA20_ORDER.iter().map(|&k| idx[k]).collect()),
                ("CPENTA", 6) => (ElementType::C3D6, idx),
                ("CPENTA", _) => (ElementType::C3D15, PENTA15_ORDER.iter().map(|&k| idx[k]).collect()),
                (_, 4) => (ElementType::C3D4, idx),
                _ => (ElementType::C3D10, idx),
            };
            let prop = Property::Solid { material: mat.idx, loc: f.card_loc() };
            add_element(b, &f, eid, kind, nodes, prop);
            in_property_set(b, pid);
        }
    }
    Ok(())
}
