//! SUPORT/SUPORT1: the listed reference DOFs, reported in a note (deckspec solves the free
//! structure, where their rigid-body modes appear as near-0 Hz modes).

use crate::input::nastran::build::Builder;
use crate::model::{ModelError, SourceLoc};

pub(super) fn suport(b: &mut Builder<'_>) -> Result<(), ModelError> {
    let deck = b.deck;
    let mut listed: Vec<String> = Vec::new();
    let mut first: Option<SourceLoc> = None;
    let sel = b.sel.suport1.clone().map(|s| s.0);
    for card in deck.get("SUPORT").iter().chain(deck.get("SUPORT1")) {
        let f = b.fields(card);
        let slots: Vec<usize> = if card.name == "SUPORT" {
            vec![0, 2, 4, 6]
        } else {
            if Some(f.id(0, "SID")?) != sel {
                continue;
            }
            vec![1, 3, 5]
        };
        for s in slots {
            if f.is_blank(s) {
                continue;
            }
            let g = f.id(s, "ID")?;
            let p = b.point(&f, s, "ID", g)?;
            let c = if p.scalar { 0 } else { f.components(s + 1, "C", false)? };
            let comps: String =
                (1..=6u8).filter(|k| c & (1 << (k - 1)) != 0).map(|k| char::from(b'0' + k)).collect();
            listed.push(if p.scalar { format!("scalar point {g}") } else { format!("grid {g} ({comps})") });
            first.get_or_insert_with(|| f.loc(s));
        }
    }
    if !listed.is_empty() {
        let loc = first;
        b.note(
            loc.as_ref(),
            format!(
                "SUPORT {}: Nastran computes these rigid-body modes apart and prints them as 0 Hz; deckspec solves the free \
                 structure, where they appear as (near-)0 Hz modes",
                listed.join(", ")
            ),
        );
    }
    Ok(())
}
