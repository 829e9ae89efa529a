//! From the bulk data (and the case control's selection) to a [`Model`]: parameters,
//! coordinate systems and grids, materials, then properties (`props`), elements (`elems`),
//! constraints and rigid elements (`rigid`), the eigenvalue method and the notes. Here: the
//! [`Builder`] and its lookups, and [`build`], the order of the stages; `build/grids`
//! (coordinate systems, grids, scalar points), `build/materials`, `build/settings` (PARAMs,
//! METHOD, notes), `build/ids` (id lists with THRU).
//!
//! Every model DOF is a basic-system DOF; a component of a grid's displacement system (CD)
//! is the combination of basic DOFs along that system's direction at the grid. Supports
//! along basic directions become [`crate::model::Support`]s, the others constraint
//! equations.

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::Matrix3;

use super::control::{Control, Selection};
use super::coord::System;
use super::deck::Deck;
use super::field::Fields;
use super::lexer::Card;
use crate::model::{Diagnostic, Dof, Equation, Model, ModelError, NodeIdx, SourceLoc};

mod grids;
mod ids;
mod materials;
mod settings;

pub(crate) use ids::{IdItem, MAX_CREATED_RANGE, id_list, id_list_to};

/// Relative size below which a direction component counts as zero (round-off of the
/// coordinate-system transformations).
pub(crate) const DIRECTION_ZERO: f64 = 1e-12;

/// A hasher for integer ids (Fibonacci multiplicative, finished by a shift): the maps of
/// 200,000 grids spend most of their time hashing with the default SipHash, which guards
/// against adversarial keys this reader does not need to fear (a crafted deck can make the
/// maps slower, not wrong).
#[derive(Default, Clone, Copy)]
pub(crate) struct IdHasher(u64);

impl std::hash::Hasher for IdHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ u64::from(b)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        }
    }

    fn write_u64(&mut self, v: u64) {
        let h = (self.0 ^ v).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        self.0 = h ^ (h >> 29);
    }
}

/// A map keyed by Nastran ids.
pub(crate) type IdMap<V> = HashMap<u64, V, std::hash::BuildHasherDefault<IdHasher>>;

/// A material as Nastran completes it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Mat {
    pub idx: usize,
    pub young: f64,
    pub shear: f64,
    pub poisson: f64,
}

/// What the builder knows of a grid or scalar point.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Point {
    pub idx: NodeIdx,
    pub scalar: bool,
    /// Displacement system id (CD).
    pub cd: u64,
    /// Columns: the directions of components 1–3 (and 4–6) of CD at the grid, basic.
    pub dirs: Matrix3<f64>,
}

pub(crate) struct Builder<'a> {
    pub files: &'a [Arc<str>],
    pub deck: &'a Deck,
    pub control: &'a Control,
    pub sel: Selection,
    pub model: Model,
    /// Node index of each grid or scalar point id.
    pub points: IdMap<NodeIdx>,
    /// What is known of each node, by node index.
    pub point_at: Vec<Point>,
    /// `points` as a table indexed by id (`u32::MAX` = none) when the ids are dense enough
    /// (at most 8 slots per point): lookups without hashing or cache misses on big meshes.
    pub dense: Vec<u32>,
    pub systems: IdMap<System>,
    pub mats: IdMap<Mat>,
    /// Element ids of every element-like card (elements, masses, springs, rigid elements).
    pub elem_ids: IdMap<SourceLoc>,
    pub rigid_ids: IdMap<SourceLoc>,
    pub wtmass: f64,
    pub coupled: bool,
    pub notes: Vec<Diagnostic>,
    /// Constrained components per node (bit k = component k+1; bit 0 for a scalar point),
    /// with where the first constraint came from: PS and the selected SPC set.
    pub spc: std::collections::BTreeMap<NodeIdx, (u8, SourceLoc)>,
    /// Elements by property id (element sets `PID<n>`).
    pub property_sets: std::collections::BTreeMap<u64, Vec<usize>>,
}

/// Reads a PARAM value: from case control (the selected subcase's, then the global), else
/// the bulk PARAM card; `None` when absent.
fn param_text(b: &Builder<'_>, name: &str) -> Option<(String, SourceLoc)> {
    if let Some((_, v, loc)) = b.sel.params.iter().rev().find(|(n, _, _)| n == name) {
        return Some((v.clone(), loc.clone()));
    }
    b.deck.get("PARAM").iter().rev().find(|c| c.text(0).eq_ignore_ascii_case(name)).map(|c| {
        let f = Fields::new(c, b.files);
        (c.text(1).to_string(), f.loc(1))
    })
}

impl<'a> Builder<'a> {
    pub fn fields(&self, card: &'a Card) -> Fields<'a> {
        Fields::new(card, self.files)
    }

    /// The model index of grid or scalar point `id` named in field `i` of `f`.
    pub fn point(&self, f: &Fields<'_>, i: usize, name: &str, id: u64) -> Result<Point, ModelError> {
        let found = if self.dense.is_empty() {
            self.points.get(&id).copied()
        } else {
            usize::try_from(id)
                .ok()
                .and_then(|k| self.dense.get(k))
                .filter(|&&n| n != u32::MAX)
                .map(|&n| n as usize)
        };
        found
            .map(|n| self.point_at[n])
            .ok_or_else(|| f.err(i, name, format!("grid or scalar point {id} is not defined")))
    }

    /// A required grid (not a scalar point) in field `i`.
    pub fn grid(&self, f: &Fields<'_>, i: usize, name: &str) -> Result<Point, ModelError> {
        let id = f.id(i, name)?;
        let p = self.point(f, i, name, id)?;
        if p.scalar {
            return Err(f.err(
                i,
                name,
                format!("{id} is a scalar point (SPOINT); a grid point is needed here"),
            ));
        }
        Ok(p)
    }

    /// The material `mid` named in field `i`.
    pub fn material(&self, f: &Fields<'_>, i: usize, name: &str, mid: u64) -> Result<Mat, ModelError> {
        self.mats
            .get(&mid)
            .copied()
            .ok_or_else(|| f.err(i, name, format!("material {mid} is not defined (MAT1)")))
    }

    /// Registers an element id (unique across all elements, masses and springs).
    pub fn element_id(&mut self, f: &Fields<'_>, id: u64) -> Result<(), ModelError> {
        if let Some(first) = self.elem_ids.get(&id) {
            return Err(f.err(0, "EID", format!("element id {id} is already used at {first}")));
        }
        self.elem_ids.insert(id, f.loc(0));
        Ok(())
    }

    /// Registers a rigid element id (unique among RBE2, RBE3 and RBAR; Nastran keeps them
    /// apart from the other elements' ids).
    pub fn rigid_id(&mut self, f: &Fields<'_>, id: u64) -> Result<(), ModelError> {
        if let Some(first) = self.rigid_ids.get(&id) {
            return Err(f.err(0, "EID", format!("rigid element id {id} is already used at {first}")));
        }
        self.rigid_ids.insert(id, f.loc(0));
        Ok(())
    }

    /// The basic-DOF combination of component `c` (1–6; 0 for a scalar point) of point `p`:
    /// (DOF, direction cosine) pairs.
    pub fn component(p: &Point, c: u8) -> Vec<(Dof, f64)> {
        if p.scalar {
            return vec![(Dof::Ux, 1.0)];
        }
        let block = if c >= 4 { 3 } else { 0 };
        let col = p.dirs.column(((c - 1) % 3) as usize);
        (0..3).filter(|&k| col[k].abs() > DIRECTION_ZERO).map(|k| (Dof::ALL[block + k], col[k])).collect()
    }

    /// The direction of component `c` (1–6) of point `p` as a 6-vector over its basic DOFs.
    pub fn direction6(p: &Point, c: u8) -> [f64; 6] {
        let mut a = [0.0; 6];
        for (d, v) in Self::component(p, c) {
            a[d.index()] = v;
        }
        a
    }

    pub fn note(&mut self, loc: Option<&SourceLoc>, msg: impl Into<String>) {
        self.notes.push(Diagnostic::note(loc, None, msg));
    }

    pub fn warn(&mut self, loc: Option<&SourceLoc>, entity: Option<String>, msg: impl Into<String>) {
        self.notes.push(Diagnostic::warning(loc, entity, msg));
    }

    pub fn push_equation(&mut self, terms: Vec<(NodeIdx, Dof, f64)>, keyword: String, loc: SourceLoc) {
        self.model.equations.push(Equation { terms, keyword, loc });
    }
}

/// Builds the model.
pub(crate) fn build(files: &[Arc<str>], deck: &Deck, control: &Control) -> Result<Model, ModelError> {
    let sel = control.selected();
    let mut b = Builder {
        files,
        deck,
        control,
        sel,
        model: Model::default(),
        points: IdMap::with_capacity_and_hasher(deck.get("GRID").len(), Default::default()),
        point_at: Vec::with_capacity(deck.get("GRID").len()),
        dense: Vec::new(),
        systems: IdMap::default(),
        mats: IdMap::default(),
        elem_ids: IdMap::default(),
        rigid_ids: IdMap::default(),
        wtmass: 1.0,
        coupled: false,
        notes: Vec::new(),
        spc: std::collections::BTreeMap::new(),
        property_sets: std::collections::BTreeMap::new(),
    };
    b.params()?;
    // the elements that take the model's mass formulation (PSOLID solids, CQUAD8/CTRIA6):
    // lumped unless PARAM,COUPMASS > 0, as Nastran forms them
    b.model.mass_formulation = if b.coupled {
        crate::model::MassFormulation::Consistent
    } else {
        crate::model::MassFormulation::Lumped
    };
    b.coordinates_and_grids()?;
    b.materials()?;
    let props = super::props::read(&mut b)?;
    super::elems::read(&mut b, &props)?;
    super::rigid::read(&mut b)?;
    b.method()?;
    b.final_notes();
    let mut model = b.model;
    for (pid, set) in std::mem::take(&mut b.property_sets) {
        model.elsets.insert(format!("PID{pid}"), set);
    }
    model.warnings.extend(b.notes);
    model.scalar_points.sort_unstable();
    Ok(model)
}
