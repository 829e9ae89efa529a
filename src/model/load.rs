//! Static load cases: the preload of a prestressed modal analysis (issue #19).
//!
//! A [`LoadCase`] is plain data, with every reference resolved to an index as the rest of
//! the model is: nodal forces and moments, gravity on the whole model or on element sets,
//! pressures on shell faces, prescribed (non-zero) displacements of supported DOFs. The
//! readers build it (the `.inp` reader from a linear `*STATIC` step's `*CLOAD`, `*DLOAD`
//! GRAV/P and `*BOUNDARY` values, the project from `[model] preload`); `crate::statics`
//! solves it. Each item keeps where it came from (`loc`), so an error about it names the
//! file and line. Units SI: N, N·m, m/s², Pa, m, rad.
//!
//! The initial stresses of `*INITIAL CONDITIONS, TYPE=STRESS` stay on the elements
//! ([`crate::model::Element::prestress`]) and add to the stress state the load case makes.

use super::{Dof, ElemIdx, NodeIdx, SourceLoc};

/// A concentrated force (N, on ux uy uz) or moment (N·m, on rx ry rz) at a node, in global
/// axes (`*CLOAD`).
#[derive(Debug, Clone, PartialEq)]
pub struct NodalLoad {
    pub node: NodeIdx,
    pub dof: Dof,
    /// Force (N) or moment (N·m).
    pub value: f64,
    pub loc: Option<SourceLoc>,
}

/// Gravity (`*DLOAD, GRAV`): the uniform acceleration field `acceleration` (m/s², global
/// axes: magnitude times direction, e.g. (0, 0, −9.80665)) acting on the mass of the listed
/// elements, or of every element (point masses included) when `elements` is `None`. The
/// load is the consistent one, f = M·r_g (M the element mass matrices of the model's mass
/// formulation, r_g the rigid translation by `acceleration`).
#[derive(Debug, Clone, PartialEq)]
pub struct GravityLoad {
    /// Acceleration of gravity (m/s²), global axes.
    pub acceleration: [f64; 3],
    /// Elements whose mass is loaded (an element set, resolved); `None` = the whole model.
    pub elements: Option<Vec<ElemIdx>>,
    pub loc: Option<SourceLoc>,
}

/// Which face of an element a pressure acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LoadFace {
    /// A shell's reference surface (the nodes' surface; `*DLOAD, P` on S3/S4/S4R/S6/S8/S8R).
    /// A positive pressure pushes along the shell's normal, the right-hand normal of the node
    /// order (n = (x3 − x1) × (x4 − x2) for a flat quad), as CalculiX 2.20 applies it
    /// (measured, `statics::pressure`).
    Shell,
    /// Face `n` (1-based, `P1`…`P6` in CalculiX; `solid::faces`) of a solid element; a
    /// positive pressure pushes into the element.
    Solid(u8),
}

/// A uniform pressure (Pa) on one face of one element (`*DLOAD, P`), with its consistent
/// nodal loads (f_i = −p ∫ N_i n dA over the face). The load does not follow the
/// deformation (no load stiffness).
#[derive(Debug, Clone, PartialEq)]
pub struct PressureLoad {
    pub element: ElemIdx,
    pub face: LoadFace,
    /// Pressure (Pa); positive against the face normal (into a solid).
    pub pressure: f64,
    pub loc: Option<SourceLoc>,
}

/// A prescribed displacement (m) or rotation (rad) of a supported DOF (`*BOUNDARY` with a
/// non-zero value). The DOF must be one of [`crate::model::Model::supports`]: the reader
/// adds the support and the value here, so the modes about the loaded state keep the DOF
/// fixed, as CalculiX's perturbation step does.
#[derive(Debug, Clone, PartialEq)]
pub struct PrescribedDisplacement {
    pub node: NodeIdx,
    pub dof: Dof,
    /// Displacement (m) or rotation (rad).
    pub value: f64,
    pub loc: Option<SourceLoc>,
}

/// A static load case: the loads of one linear static step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LoadCase {
    /// Name for messages and tables (the step's name, or `preload` for the project option).
    pub name: String,
    pub nodal: Vec<NodalLoad>,
    pub gravity: Vec<GravityLoad>,
    pub pressure: Vec<PressureLoad>,
    pub prescribed: Vec<PrescribedDisplacement>,
}

/// Content hash (blake3) of a load case's loads: what the static state depends on besides
/// the model. Stable across runs and platforms (little-endian bit patterns), independent of
/// the name and of the source locations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LoadKey(pub [u8; 32]);

impl LoadCase {
    /// A named, empty load case.
    pub fn new(name: impl Into<String>) -> Self {
        Self { name: name.into(), ..Self::default() }
    }

    /// True when the case loads nothing (its static state is zero).
    pub fn is_empty(&self) -> bool {
        self.nodal.is_empty()
            && self.gravity.is_empty()
            && self.pressure.is_empty()
            && self.prescribed.is_empty()
    }

    /// Gravity `acceleration` (m/s²) on the whole model (point masses included).
    #[must_use]
    pub fn with_gravity(mut self, acceleration: [f64; 3]) -> Self {
        self.gravity.push(GravityLoad { acceleration, elements: None, loc: None });
        self
    }

    /// A force (N) or moment (N·m) `value` on `dof` of `node`.
    #[must_use]
    pub fn with_nodal(mut self, node: NodeIdx, dof: Dof, value: f64) -> Self {
        self.nodal.push(NodalLoad { node, dof, value, loc: None });
        self
    }

    /// A prescribed `value` (m or rad) of the supported `dof` of `node`.
    #[must_use]
    pub fn with_prescribed(mut self, node: NodeIdx, dof: Dof, value: f64) -> Self {
        self.prescribed.push(PrescribedDisplacement { node, dof, value, loc: None });
        self
    }

    /// A pressure (Pa) on the reference surface of shell element `element`.
    #[must_use]
    pub fn with_shell_pressure(mut self, element: ElemIdx, pressure: f64) -> Self {
        self.pressure.push(PressureLoad { element, face: LoadFace::Shell, pressure, loc: None });
        self
    }

    /// The [`LoadKey`] of the loads (for a cache of the static state and its stress
    /// stiffness, keyed with the model's own key).
    pub fn key(&self) -> LoadKey {
        let mut h = blake3::Hasher::new();
        let put_f = |h: &mut blake3::Hasher, v: f64| {
            h.update(&v.to_bits().to_le_bytes());
        };
        let put_u = |h: &mut blake3::Hasher, v: usize| {
            h.update(&(v as u64).to_le_bytes());
        };
        h.update(b"deckspec load case v1");
        put_u(&mut h, self.nodal.len());
        for l in &self.nodal {
            put_u(&mut h, l.node);
            put_u(&mut h, l.dof.index());
            put_f(&mut h, l.value);
        }
        put_u(&mut h, self.gravity.len());
        for g in &self.gravity {
            for a in g.acceleration {
                put_f(&mut h, a);
            }
            match &g.elements {
                None => put_u(&mut h, usize::MAX),
                Some(list) => {
                    put_u(&mut h, list.len());
                    for &e in list {
                        put_u(&mut h, e);
                    }
                }
            }
        }
        put_u(&mut h, self.pressure.len());
        for p in &self.pressure {
            put_u(&mut h, p.element);
            put_u(
                &mut h,
                match p.face {
                    LoadFace::Shell => 0,
                    LoadFace::Solid(n) => 1 + n as usize,
                },
            );
            put_f(&mut h, p.pressure);
        }
        put_u(&mut h, self.prescribed.len());
        for p in &self.prescribed {
            put_u(&mut h, p.node);
            put_u(&mut h, p.dof.index());
            put_f(&mut h, p.value);
        }
        LoadKey(*h.finalize().as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_key_follows_the_loads_not_the_name_or_the_locations() {
        let a = LoadCase::new("a").with_gravity([0.0, 0.0, -9.80665]).with_nodal(3, Dof::Uz, -1e3);
        let mut b = a.clone();
        b.name = "b".into();
        b.nodal[0].loc = Some(SourceLoc::default());
        assert_eq!(a.key(), b.key());
        let c = LoadCase::new("a").with_gravity([0.0, 0.0, -9.80665]).with_nodal(3, Dof::Uz, -1.001e3);
        assert_ne!(a.key(), c.key());
        // the same numbers in another slot differ too
        let d = LoadCase::new("a").with_nodal(3, Dof::Uz, -1e3).with_gravity([0.0, 0.0, -9.80665]);
        assert_eq!(a.key(), d.key(), "order of kinds does not matter, each list is hashed in its own slot");
        let e = LoadCase::new("a").with_prescribed(3, Dof::Uz, -1e3).with_gravity([0.0, 0.0, -9.80665]);
        assert_ne!(a.key(), e.key());
        assert!(LoadCase::new("x").is_empty() && !a.is_empty());
    }
}
