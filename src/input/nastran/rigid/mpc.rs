//! Multipoint constraints: the MPC set selected by case control (MPC, MPCADD).

use std::collections::BTreeSet;

use super::{Term, component_terms, members, merge, sid_of};
use crate::input::nastran::build::Builder;
use crate::model::ModelError;

pub(super) fn mpc_sets(b: &mut Builder<'_>) -> Result<(), ModelError> {
    let deck = b.deck;
    let selected = if let Some((sid, loc)) = b.sel.mpc.clone() {
        let ids = members(b, "MPCADD", sid)?;
        let any = deck.get("MPC").iter().any(|c| sid_of(c).is_some_and(|s| ids.contains(&s)));
        if !any {
            return Err(ModelError::new(
                Some(&loc),
                Some(format!("MPC = {sid}")),
                "no MPC card belongs to this set (nor to an MPCADD of it)",
            ));
        }
        Some(ids)
    } else {
        let sids: BTreeSet<u64> = deck.get("MPC").iter().filter_map(sid_of).collect();
        if sids.is_empty() {
            None
        } else if b.control.present || sids.len() > 1 {
            let list: Vec<String> = sids.iter().map(u64::to_string).collect();
            if !b.control.present {
                let loc = b.fields(&deck.get("MPC")[0]).card_loc();
                return Err(ModelError::new(
                    Some(&loc),
                    None,
                    format!("several MPC sets ({}) and no case control to select one", list.join(", ")),
                ));
            }
            b.note(
                None,
                format!(
                    "MPC sets {} are not selected by case control (MPC = …) and are not applied",
                    list.join(", ")
                ),
            );
            None
        } else {
            b.note(None, "no case control: the one MPC set of the bulk data is applied");
            Some(sids)
        }
    };
    let Some(ids) = selected else { return Ok(()) };
    for card in deck.get("MPC") {
        let f = b.fields(card);
        let sid = f.id(0, "SID")?;
        if !ids.contains(&sid) {
            continue;
        }
        let mut triples = Vec::new();
        let mut line = 0;
        loop {
            let base = 8 * line;
            let slots: &[usize] = if line == 0 { &[1, 4] } else { &[base + 1, base + 4] };
            if base >= card.len() {
                break;
            }
            for &s in slots {
                if f.is_blank(s) && f.is_blank(s + 1) && f.is_blank(s + 2) {
                    continue;
                }
                triples.push(s);
            }
            line += 1;
        }
        let mut terms: Vec<Term> = Vec::new();
        let mut first = true;
        for s in triples {
            let g = f.id(s, "G")?;
            let p = b.point(&f, s, "G", g)?;
            let c = f.int_or(s + 1, "C", 0)?;
            if p.scalar && c != 0 {
                return Err(f.err(
                    s + 1,
                    "C",
                    format!("{g} is a scalar point: its component must be 0 or blank"),
                ));
            }
            if !p.scalar && !(1..=6).contains(&c) {
                return Err(f.err(s + 1, "C", format!("{c}: a grid component must be one of 1 to 6")));
            }
            let a = f.real(s + 2, "A")?;
            let mut t = component_terms(&p, c as u8, a);
            if first {
                if a == 0.0 {
                    return Err(f.err(s + 2, "A", "the dependent term's coefficient is 0"));
                }
                // the dependent: the largest basic component of the first term
                let k = (0..t.len()).fold(0, |m, k| if t[k].2.abs() > t[m].2.abs() { k } else { m });
                t.swap(0, k);
                first = false;
            }
            for x in t {
                merge(&mut terms, x);
            }
        }
        if terms.is_empty() {
            return Err(f.card_err("an MPC without terms"));
        }
        let loc = f.card_loc();
        b.push_equation(terms, format!("MPC {sid}"), loc);
    }
    Ok(())
}
