//! Id lists: single ids and `A THRU B` ranges (SPC1, rigid elements, SPOINT), and the
//! points they name.

use super::{Builder, Point};
use crate::input::nastran::field::{Fields, Value};
use crate::model::ModelError;

/// One item of an id list: an id (with its field) or an `A THRU B` range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum IdItem {
    One(u64, usize),
    Range(u64, u64, usize),
}

/// The items of an id list from data field `from` to the end of the card: integers and
/// `A THRU B` ranges.
pub(crate) fn id_list(f: &Fields<'_>, from: usize, name: &str) -> Result<Vec<IdItem>, ModelError> {
    id_list_to(f, from, f.card.len(), name)
}

/// [`id_list`] over data fields `from..to`.
pub(crate) fn id_list_to(
    f: &Fields<'_>,
    from: usize,
    to: usize,
    name: &str,
) -> Result<Vec<IdItem>, ModelError> {
    let mut out = Vec::new();
    let n = to.min(f.card.len());
    let mut i = from;
    while i < n {
        match f.value(i) {
            Value::Blank => {}
            Value::Int(_) => {
                let a = f.id(i, name)?;
                if f.raw_upper(i + 1) == "THRU" {
                    let b = f.id(i + 2, name)?;
                    if b < a {
                        return Err(f.err(i + 2, name, format!("THRU range {a} to {b} runs backwards")));
                    }
                    out.push(IdItem::Range(a, b, i));
                    i += 3;
                    continue;
                }
                out.push(IdItem::One(a, i));
            }
            _ => return Err(f.err(i, name, format!("expected an id or THRU, found '{}'", f.card.text(i)))),
        }
        i += 1;
    }
    Ok(out)
}

/// Largest THRU range that creates points (SPOINT).
pub(crate) const MAX_CREATED_RANGE: u64 = 1_000_000;

impl Builder<'_> {
    /// The points an id list names: single ids must exist; in a THRU range only the ids
    /// that exist are taken (Nastran's rule for SPC1 and rigid-element lists).
    pub fn points_in(
        &self,
        f: &Fields<'_>,
        items: &[IdItem],
        name: &str,
    ) -> Result<Vec<(u64, Point)>, ModelError> {
        let mut out = Vec::new();
        let mut sorted: Option<Vec<u64>> = None;
        for item in items {
            match *item {
                IdItem::One(id, i) => out.push((id, self.point(f, i, name, id)?)),
                IdItem::Range(a, b, i) => {
                    let ids = sorted.get_or_insert_with(|| {
                        let mut v: Vec<u64> = self.points.keys().copied().collect();
                        v.sort_unstable();
                        v
                    });
                    let lo = ids.partition_point(|&x| x < a);
                    let hi = ids.partition_point(|&x| x <= b);
                    if lo == hi {
                        return Err(f.err(i, name, format!("no grid or scalar point lies in {a} THRU {b}")));
                    }
                    for &id in &ids[lo..hi] {
                        out.push((id, self.point_at[self.points[&id]]));
                    }
                }
            }
        }
        Ok(out)
    }
}
