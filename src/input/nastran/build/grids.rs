//! Coordinate systems (CORD1*/CORD2*) and grids (GRID, GRDSET, SPOINT), resolved together
//! since each may depend on the other, and the grids' permanent constraints (PS).

use nalgebra::{Matrix3, Vector3};

use super::{Builder, IdItem, IdMap, MAX_CREATED_RANGE, Point, id_list};
use crate::input::nastran::coord::{Kind, System};
use crate::input::nastran::lexer::Card;
use crate::model::{ModelError, Node, NodeId, NodeIdx, SourceLoc};

impl Builder<'_> {
    /// Resolves CORD1*/CORD2* and the GRID positions, which may depend on each other.
    pub(super) fn coordinates_and_grids(&mut self) -> Result<(), ModelError> {
        self.systems.insert(0, System::BASIC);
        // GRDSET defaults: CP, CD, PS
        let mut def_cp = 0u64;
        let mut def_cd = 0u64;
        let mut def_ps = 0u8;
        if let Some(card) = self.deck.get("GRDSET").first() {
            let f = self.fields(card);
            def_cp = f.id_opt(1, "CP")?.unwrap_or(0);
            def_cd = f.id_opt(5, "CD")?.unwrap_or(0);
            def_ps = f.components(6, "PS", true)?;
            if f.int_opt(7, "SEID")?.is_some_and(|s| s != 0) {
                return Err(f.err(7, "SEID", "superelements are not supported"));
            }
        }
        if self.deck.get("GRDSET").len() > 1 {
            let c = &self.deck.get("GRDSET")[1];
            return Err(self.fields(c).card_err("only one GRDSET is allowed"));
        }
        // CORD2: (cid, rid, A, B, C, kind, card); CORD1: (cid, [g1, g2, g3], kind, card, field)
        struct Cord2<'c> {
            cid: u64,
            rid: u64,
            pts: [[f64; 3]; 3],
            kind: Kind,
            card: &'c Card,
        }
        struct Cord1<'c> {
            cid: u64,
            grids: [u64; 3],
            kind: Kind,
            card: &'c Card,
            base: usize,
        }
        let mut c2: Vec<Cord2<'_>> = Vec::new();
        let mut c1: Vec<Cord1<'_>> = Vec::new();
        let mut defined: IdMap<SourceLoc> = IdMap::default();
        let deck = self.deck;
        for name in ["CORD2R", "CORD2C", "CORD2S"] {
            for card in deck.get(name) {
                let f = self.fields(card);
                let cid = f.id(0, "CID")?;
                let rid = f.id_opt(1, "RID")?.unwrap_or(0);
                let mut pts = [[0.0; 3]; 3];
                for (p, pt) in pts.iter_mut().enumerate() {
                    for (k, v) in pt.iter_mut().enumerate() {
                        let i = 2 + 3 * p + k;
                        *v = f.real_or(
                            i,
                            ["A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"][3 * p + k],
                            0.0,
                        )?;
                    }
                }
                if let Some(first) = defined.insert(cid, f.loc(0)) {
                    return Err(f.err(
                        0,
                        "CID",
                        format!("coordinate system {cid} is already defined at {first}"),
                    ));
                }
                if rid == cid {
                    return Err(f.err(1, "RID", format!("coordinate system {cid} references itself")));
                }
                c2.push(Cord2 { cid, rid, pts, kind: Kind::from_card(name), card });
            }
        }
        for name in ["CORD1R", "CORD1C", "CORD1S"] {
            for card in deck.get(name) {
                let f = self.fields(card);
                for base in [0usize, 4] {
                    if base == 4 && f.is_blank(4) {
                        continue;
                    }
                    let cid = f.id(base, "CID")?;
                    let grids = [f.id(base + 1, "G1")?, f.id(base + 2, "G2")?, f.id(base + 3, "G3")?];
                    if let Some(first) = defined.insert(cid, f.loc(base)) {
                        return Err(f.err(
                            base,
                            "CID",
                            format!("coordinate system {cid} is already defined at {first}"),
                        ));
                    }
                    c1.push(Cord1 { cid, grids, kind: Kind::from_card(name), card, base });
                }
            }
        }
        if defined.contains_key(&0) {
            let card = c2.iter().map(|c| c.card).chain(c1.iter().map(|c| c.card)).next();
            if let Some(card) = card {
                return Err(self.fields(card).err(
                    0,
                    "CID",
                    "coordinate system 0 is the basic system and cannot be redefined",
                ));
            }
        }
        // GRIDs as read (positions resolved when their CP is known)
        struct G<'c> {
            id: u64,
            cp: u64,
            x: [f64; 3],
            cd: u64,
            ps: u8,
            card: &'c Card,
        }
        let mut grids: Vec<G<'_>> = Vec::with_capacity(deck.get("GRID").len());
        let mut ids: IdMap<usize> =
            IdMap::with_capacity_and_hasher(deck.get("GRID").len(), Default::default());
        for card in deck.get("GRID") {
            let f = self.fields(card);
            let id = f.id(0, "ID")?;
            let cp = if f.is_blank(1) {
                def_cp
            } else {
                let v = f.int(1, "CP")?;
                if v < 0 {
                    return Err(f.err(1, "CP", format!("{v} must be ≥ 0")));
                }
                v as u64
            };
            let x = [f.real_or(2, "X1", 0.0)?, f.real_or(3, "X2", 0.0)?, f.real_or(4, "X3", 0.0)?];
            let cd = if f.is_blank(5) {
                def_cd
            } else {
                let v = f.int(5, "CD")?;
                if v < 0 {
                    return Err(f.err(
                        5,
                        "CD",
                        format!("{v}: fluid grid points (CD = −1) are not supported"),
                    ));
                }
                v as u64
            };
            let ps = if f.is_blank(6) { def_ps } else { f.components(6, "PS", true)? };
            if f.int_opt(7, "SEID")?.is_some_and(|s| s != 0) {
                return Err(f.err(7, "SEID", "superelements are not supported"));
            }
            f.none_after(8, "field 10 onward")?;
            if let Some(&first) = ids.get(&id) {
                let other = self.fields(grids[first].card);
                return Err(f.err(0, "ID", format!("grid {id} is already defined at {}", other.loc(0))));
            }
            ids.insert(id, grids.len());
            grids.push(G { id, cp, x, cd, ps, card });
        }
        // resolve systems and grid positions in dependency order
        let mut pos: Vec<Option<Vector3<f64>>> = vec![None; grids.len()];
        let mut left2: Vec<usize> = (0..c2.len()).collect();
        let mut left1: Vec<usize> = (0..c1.len()).collect();
        loop {
            let mut progress = false;
            for (g, p) in grids.iter().zip(pos.iter_mut()) {
                if p.is_none() {
                    if let Some(sys) = self.systems.get(&g.cp) {
                        *p = Some(sys.to_basic(g.x));
                        progress = true;
                    }
                }
            }
            let mut still = Vec::new();
            for &k in &left2 {
                let c = &c2[k];
                let Some(r) = self.systems.get(&c.rid).copied() else {
                    still.push(k);
                    continue;
                };
                let [a, bp, cp] = c.pts.map(|p| r.to_basic(p));
                let sys = System::from_points(c.kind, a, bp, cp).ok_or_else(|| {
                    self.fields(c.card).card_err(format!(
                        "coordinate system {}: points A, B, C are coincident or collinear",
                        c.cid
                    ))
                })?;
                self.systems.insert(c.cid, sys);
                progress = true;
            }
            left2 = still;
            let mut still = Vec::new();
            for &k in &left1 {
                let c = &c1[k];
                let f = self.fields(c.card);
                let mut p3 = [Vector3::zeros(); 3];
                let mut ready = true;
                for (j, g) in c.grids.iter().enumerate() {
                    let Some(&gi) = ids.get(g) else {
                        return Err(f.err(
                            c.base + 1 + j,
                            ["G1", "G2", "G3"][j],
                            format!("grid {g} is not defined"),
                        ));
                    };
                    match pos[gi] {
                        Some(p) => p3[j] = p,
                        None => ready = false,
                    }
                }
                if !ready {
                    still.push(k);
                    continue;
                }
                let sys = System::from_points(c.kind, p3[0], p3[1], p3[2]).ok_or_else(|| {
                    f.err(
                        c.base,
                        "CID",
                        format!("coordinate system {}: grids G1, G2, G3 are coincident or collinear", c.cid),
                    )
                })?;
                self.systems.insert(c.cid, sys);
                progress = true;
            }
            left1 = still;
            if !progress {
                break;
            }
        }
        if let Some(&k) = left2.first() {
            let c = &c2[k];
            let f = self.fields(c.card);
            return Err(if defined.contains_key(&c.rid) {
                f.err(
                    1,
                    "RID",
                    format!(
                        "coordinate system {} cannot be resolved: its reference system {} depends on it (a cycle)",
                        c.cid, c.rid
                    ),
                )
            } else {
                f.err(1, "RID", format!("reference coordinate system {} is not defined", c.rid))
            });
        }
        if let Some(&k) = left1.first() {
            let c = &c1[k];
            return Err(self.fields(c.card).err(
                c.base,
                "CID",
                format!(
                    "coordinate system {} cannot be resolved: its grids are located in systems that depend on it (a cycle)",
                    c.cid
                ),
            ));
        }
        // nodes
        let mut ps_entries: Vec<(NodeIdx, u8, SourceLoc)> = Vec::new();
        for (g, p) in grids.iter().zip(&pos) {
            let f = self.fields(g.card);
            let Some(p) = *p else {
                return Err(f.err(1, "CP", format!("coordinate system {} is not defined", g.cp)));
            };
            if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                return Err(f.err(2, "X1", "the position is not finite"));
            }
            let sys = self
                .systems
                .get(&g.cd)
                .copied()
                .ok_or_else(|| f.err(5, "CD", format!("coordinate system {} is not defined", g.cd)))?;
            let idx = self.model.nodes.len();
            self.model.nodes.push(Node { id: NodeId(g.id), xyz: [p.x, p.y, p.z], loc: f.card_loc() });
            let dirs = sys.directions_at(p);
            self.points.insert(g.id, idx);
            self.point_at.push(Point { idx, scalar: false, cd: g.cd, dirs });
            if g.ps != 0 {
                ps_entries.push((idx, g.ps, f.loc(6)));
            }
        }
        // scalar points at the centroid of the grids (inside the bounding box)
        let centroid = if self.model.nodes.is_empty() {
            [0.0; 3]
        } else {
            let n = self.model.nodes.len() as f64;
            let mut c = [0.0; 3];
            for node in &self.model.nodes {
                for k in 0..3 {
                    c[k] += node.xyz[k] / n;
                }
            }
            c
        };
        for card in deck.get("SPOINT") {
            let f = self.fields(card);
            let mut ids = Vec::new();
            for item in id_list(&f, 0, "ID")? {
                match item {
                    IdItem::One(id, _) => ids.push(id),
                    IdItem::Range(a, b, i) => {
                        if b - a >= MAX_CREATED_RANGE {
                            return Err(f.err(
                                i,
                                "ID",
                                format!(
                                    "{a} THRU {b} would create more than {MAX_CREATED_RANGE} scalar points"
                                ),
                            ));
                        }
                        ids.extend(a..=b);
                    }
                }
            }
            for id in ids {
                if let Some(p) = self.points.get(&id).map(|&i| self.point_at[i]) {
                    let what = if p.scalar { "scalar point" } else { "grid" };
                    return Err(f.card_err(format!(
                        "scalar point {id}: the id is already a {what} ({})",
                        self.model.nodes[p.idx].loc
                    )));
                }
                let idx = self.model.nodes.len();
                self.model.nodes.push(Node { id: NodeId(id), xyz: centroid, loc: f.card_loc() });
                self.model.scalar_points.push(idx);
                self.points.insert(id, idx);
                self.point_at.push(Point { idx, scalar: true, cd: 0, dirs: Matrix3::identity() });
            }
        }
        let max_id = self.points.keys().copied().max().unwrap_or(0);
        if max_id < 8 * self.points.len() as u64 + 1024 && self.points.len() < u32::MAX as usize {
            let mut dense = vec![u32::MAX; max_id as usize + 1];
            for (&id, &n) in &self.points {
                dense[id as usize] = n as u32;
            }
            self.dense = dense;
        }
        crate::input::nastran::rigid::permanent_constraints(self, ps_entries);
        Ok(())
    }
}
