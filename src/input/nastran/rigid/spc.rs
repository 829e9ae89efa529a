//! Single-point constraints: the SPC set selected by case control (SPC, SPC1, SPCADD), with
//! the grids' permanent ones, onto supports or constraint equations.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use nalgebra::Vector3;

use super::{aligned, block_equations, members};
use crate::input::nastran::build::{Builder, IdItem, Point, id_list};
use crate::input::nastran::field::Fields;
use crate::model::{Dof, ModelError, NodeIdx, SourceLoc, Support};

/// The selected SPC set: its components, plus node sets `SPC<sid>` (every SPC/SPC1 set) and
/// `SPC` (the selected one).
pub(super) fn spc_sets(b: &mut Builder<'_>) -> Result<(), ModelError> {
    let deck = b.deck;
    let spc_cards = || deck.get("SPC").iter().chain(deck.get("SPC1"));
    // node sets of every SPC/SPC1 set
    let mut sets: BTreeMap<u64, BTreeSet<NodeIdx>> = BTreeMap::new();
    let mut entries: Vec<(u64, NodeIdx, u8, SourceLoc)> = Vec::new();
    let mut nonzero_d: Option<SourceLoc> = None;
    for card in spc_cards() {
        let f = b.fields(card);
        let sid = f.id(0, "SID")?;
        if card.name == "SPC" {
            for base in [1usize, 4] {
                if base == 4 && f.is_blank(4) {
                    continue;
                }
                let g = f.id(base, "G")?;
                let p = b.point(&f, base, "G", g)?;
                let mask = spc_mask(&f, &p, base + 1)?;
                if f.real_or(base + 2, "D", 0.0)? != 0.0 && nonzero_d.is_none() {
                    nonzero_d = Some(f.loc(base + 2));
                }
                sets.entry(sid).or_default().insert(p.idx);
                entries.push((sid, p.idx, mask, f.loc(base)));
            }
        } else {
            let items = id_list(&f, 2, "G")?;
            for (_, p) in b.points_in(&f, &items, "G")? {
                let mask = spc_mask(&f, &p, 1)?;
                sets.entry(sid).or_default().insert(p.idx);
                entries.push((sid, p.idx, mask, f.loc(2)));
            }
        }
    }
    for (sid, nodes) in &sets {
        b.model.nsets.insert(format!("SPC{sid}"), nodes.iter().copied().collect());
    }
    let selected: Option<u64> = if let Some((sid, loc)) = b.sel.spc.clone() {
        let ids = members(b, "SPCADD", sid)?;
        if !ids.iter().any(|s| sets.contains_key(s)) {
            return Err(ModelError::new(
                Some(&loc),
                Some(format!("SPC = {sid}")),
                "no SPC or SPC1 card belongs to this set (nor to an SPCADD of it)",
            ));
        }
        Some(sid)
    } else {
        // top-level sets: SPCADD ids and SPC ids no SPCADD names
        let mut named: BTreeSet<u64> = BTreeSet::new();
        let mut adds: BTreeSet<u64> = BTreeSet::new();
        for card in deck.get("SPCADD") {
            let f = b.fields(card);
            adds.insert(f.id(0, "SID")?);
            for item in id_list(&f, 1, "S")? {
                if let IdItem::One(s, _) = item {
                    named.insert(s);
                }
            }
        }
        let top: BTreeSet<u64> = sets.keys().copied().filter(|s| !named.contains(s)).chain(adds).collect();
        if top.is_empty() {
            None
        } else if b.control.present {
            let list: Vec<String> = top.iter().map(u64::to_string).collect();
            b.note(
                None,
                format!(
                    "SPC sets {} are not selected by case control (SPC = …) and are not applied",
                    list.join(", ")
                ),
            );
            None
        } else if top.len() == 1 {
            let sid = *top.iter().next().unwrap_or(&0);
            b.note(None, format!("no case control: the one SPC set of the bulk data ({sid}) is applied"));
            Some(sid)
        } else {
            let list: Vec<String> = top.iter().map(u64::to_string).collect();
            let card = spc_cards().next().or_else(|| deck.get("SPCADD").first());
            let loc = card.map(|c| b.fields(c).card_loc());
            return Err(ModelError::new(
                loc.as_ref(),
                None,
                format!(
                    "several SPC sets ({}) and no case control to select one: add SPC = n",
                    list.join(", ")
                ),
            ));
        }
    };
    let Some(sid) = selected else { return Ok(()) };
    let ids = members(b, "SPCADD", sid)?;
    let mut chosen: BTreeSet<NodeIdx> = BTreeSet::new();
    for (s, n, mask, loc) in entries {
        if ids.contains(&s) {
            let e = b.spc.entry(n).or_insert((0, loc));
            e.0 |= mask;
            chosen.insert(n);
        }
    }
    if let Some(loc) = nonzero_d {
        b.note(Some(&loc), "SPC with a non-zero enforced value D: the constraint applies, the value does not enter the normal modes");
    }
    b.model.nsets.insert("SPC".into(), chosen.into_iter().collect());
    Ok(())
}

/// Components of an SPC/SPC1 entry for a point: 1–6 for a grid, 0 or blank for a scalar
/// point (bit 0).
fn spc_mask(f: &Fields<'_>, p: &Point, ci: usize) -> Result<u8, ModelError> {
    let mask = f.components(ci, "C", true)?;
    if p.scalar {
        if mask != 0 {
            return Err(f.err(ci, "C", "a scalar point takes component 0 or blank"));
        }
        return Ok(1);
    }
    if mask == 0 {
        return Err(f.err(ci, "C", "a grid point needs components (1 to 6)"));
    }
    Ok(mask)
}

/// Supports (basic directions) and equations (rotated directions) from `b.spc`.
pub(super) fn apply_spcs(b: &mut Builder<'_>) -> Result<(), ModelError> {
    let spc = std::mem::take(&mut b.spc);
    let by_idx: HashMap<NodeIdx, Point> =
        if spc.is_empty() { HashMap::new() } else { spc.keys().map(|&n| (n, b.point_at[n])).collect() };
    for (n, (mask, loc)) in spc {
        let p = by_idx[&n];
        let mut dofs = Vec::new();
        if p.scalar {
            dofs.push(Dof::Ux);
        } else {
            for block in [0usize, 3] {
                let comps: Vec<usize> = (0..3).filter(|k| mask & (1 << (block + k)) != 0).collect();
                if comps.is_empty() {
                    continue;
                }
                let dirs: Vec<Vector3<f64>> = comps.iter().map(|&k| p.dirs.column(k).into_owned()).collect();
                if comps.len() == 3 {
                    dofs.extend((0..3).map(|k| Dof::ALL[block + k]));
                } else if let Some(axes) = dirs.iter().map(aligned).collect::<Option<Vec<usize>>>() {
                    dofs.extend(axes.into_iter().map(|k| Dof::ALL[block + k]));
                } else {
                    let rows = dirs.into_iter().map(|d| (d, Vec::new())).collect();
                    let eqs = block_equations(n, block, rows).map_err(|m| {
                        ModelError::new(Some(&loc), None, format!("grid {}: {m}", b.model.nodes[n].id.0))
                    })?;
                    for terms in eqs {
                        b.push_equation(
                            terms,
                            format!("SPC on grid {} (CD {})", b.model.nodes[n].id.0, p.cd),
                            loc.clone(),
                        );
                    }
                }
            }
        }
        if !dofs.is_empty() {
            dofs.sort();
            dofs.dedup();
            b.model.supports.push(Support { node: n, dofs, loc });
        }
    }
    Ok(())
}
