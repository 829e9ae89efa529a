//! A parametric ship deck crane (luffing-jib type, 25–40 t safe working load) as an `.inp`
//! model: thin shells for the steelwork, beams for stiffeners and luffing cylinders,
//! pretensioned cables for the wire ropes, point masses for sheaves, machinery and the hook
//! load, and rigid links (`*RIGID BODY`, `*MPC` PIN) for the slewing bearing, the pins and
//! the brackets.
//!
//! # What is modelled (dimensions of the presets, SI)
//! - **Pedestal**: a cylinder of radius R = 1.5 m (Ø 3.0 m), 3.0 m high, wall 25 mm,
//!   S4 facets (in the beam variant, ring stiffeners 200 × 25 mm at mid-height and at the
//!   cylinders' base in the column); the bottom ring is welded to the deck: node set `DECK`,
//!   `ENCASTRE`.
//! - **Slewing bearing** between the pedestal's top ring (z = 3.0 m) and the slewing column's
//!   bottom ring 0.2 m above it (the slewing ring's height with its two flanges): both rings
//!   are one `*RIGID BODY` (node set `BEARING`, REF NODE on the axis at mid-height). The
//!   races and flanges are much stiffer than the shells and keep the rings round and plane;
//!   the slewing drive's pinion locks the slewing rotation, so the bearing transmits all six
//!   components.
//! - **Slewing column** (crane house): the same radius, 3.5 m high, wall 20 mm, closed by a
//!   25 mm top plate meshed as an O-grid (a square of m × m quads in the middle, four
//!   transfinite patches out to the circle).
//! - **King post**: a square box tube (side 2a = R, i.e. 1.5 m; 6.0 m high; walls 16 mm;
//!   20 mm cap plate and a 16 mm bulkhead at the pin level) standing on the O-grid's inner
//!   square, so its walls share the top plate's nodes. It carries the luffing and hoist
//!   sheaves (1.0 t at the cap's centre).
//! - **Jib**: a tapered box girder, 22 m long, luffed 40° above the horizontal (working radius
//!   ≈ 18 m from the slewing axis), depth × width 1.2 × 1.4 m at the heel and 0.6 × 0.5 m at the
//!   tip; flanges 12 mm, webs 8 mm; 8 mm diaphragms about every 2.75 m and 20 mm end plates;
//!   tip sheave block 1.5 t at the tip plate's centre. Optional B31 flat-bar stiffeners
//!   (150 × 15 mm) along two lines of each flange.
//! - **Jib heel pins**: the jib's heel node on each side wall at mid-depth follows the
//!   translations of a lug node 50 mm outboard on the pin axis (`*MPC` PIN: translations
//!   equal, rotations free), so the jib hinges freely about the pin axis and the pair of pins
//!   holds it in every other direction. Each lug node is the REF NODE of a `*RIGID BODY`
//!   over a 3 × 3 patch of the king post's front wall nodes at the bulkhead level (the lug
//!   plate and its doubler). The luffing cylinders' ends are held the same way, on rigid
//!   3 × 3 patches of the column wall and of the jib's bottom flange corners (at a
//!   diaphragm), 0.2 m off the shell; the cylinders' own clevis pins are not modelled (their
//!   ends are fixed to the brackets).
//! - **Luffing**: either two hydraulic cylinders (B31 pipes, Ø 320 × 25 mm, barrel and rod
//!   as one equivalent tube) from the column wall 1 m above the bearing to the jib's bottom
//!   flange corners at 35 % of its length, or two luffing wire ropes (each the equivalent of
//!   8 falls of a 36 mm rope: metallic area 6.2e-3 m², E = 100 GPa, 8 T3D2 cables each of a
//!   `*NO COMPRESSION` material) from the king post's top front corners to the jib tip's top
//!   corners. The ropes' pretension is the static one: the moment of the jib's own weight,
//!   its stiffeners, the tip sheave and the hook load about the pin axis divided by the ropes'
//!   lever arm (rope self-weight and the jib's axial compression are neglected).
//! - **Hook load**: a point mass (kg, the load with its hook block) either lumped at the tip
//!   plate's centre (hoisted to the sheave) or hanging on a hoist rope (4 T3D2 cable elements,
//!   pretension = its weight) of a given drop below it: a pendulum of period 2π√(L/g).
//! - **Machinery** (winches, drives, slewing gear): 6 t spread evenly over the top plate's
//!   nodes in the ring next to the column wall on the rear half (x < −0.5 R).
//! - Steel: E = 210 GPa, ν = 0.3, ρ = 7850 kg/m³; rope: E = 100 GPa, ν = 0.3, ρ = 8000 kg/m³
//!   on the metallic area. The rigid links carry no mass.
//!
//! The generator keeps its own account of the mass it writes (shell areas × thickness × ρ,
//! beam and cable lengths × section area × ρ, point masses): [`CraneModel::mass`]. The
//! tests compare it with the reader's element masses. [`CraneModel::links`] lists the
//! links it writes, for the tests of their kinematics.
//!
//! Node sets for outputs: `JIBTIP` (tip plate centre), `COLTOP` (the column's top ring, front),
//! `KPTOP` (king post cap centre), `HOOKNODE` (the hook load), `DECK` (the welded ring),
//! `DECKFRONT` and `DECKSUPPORTS` (four nodes of the deck ring: forward, port, aft, starboard).
//!
//! Axes: x forward along the jib's plane, y to port, z up from the deck; the slewing axis is
//! the z axis.
mod builder;
mod spec;

pub use spec::{Crane, CraneModel, Hook, LinkRecord, Luffing, MassAccount};

use builder::Builder;

/// Why a crane cannot be generated.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CraneError {
    /// A dimension or mesh parameter is out of range (the sentence names it).
    #[error("{0}")]
    Dimensions(String),
    /// Two links would hold one node (a node may depend on one link only).
    #[error("crane: node {node} would belong to {first} and to {second}: the mesh is too coarse")]
    SharedNode { node: usize, first: String, second: String },
    /// A link's master node depends on another link.
    #[error("crane: the master node {node} of {link} depends on {on}")]
    DependentMaster { node: usize, link: String, on: String },
}

impl Crane {
    /// Generates the model.
    pub fn build(&self) -> Result<CraneModel, CraneError> {
        self.validate().map_err(CraneError::Dimensions)?;
        let model = Builder::new(self).run();
        check_links(&model.links)?;
        Ok(model)
    }
}

/// The reader's rules for links (`assembly::constraints`): a node depends on at most one link,
/// and a link's master depends on none. Dimensions that crowd the brackets together break
/// them; say so here rather than in the reader.
fn check_links(links: &[LinkRecord]) -> Result<(), CraneError> {
    let mut owner: std::collections::HashMap<usize, String> = std::collections::HashMap::new();
    let mut masters = Vec::new();
    for l in links {
        let (name, master, dependents) = match l {
            LinkRecord::RigidBody { name, reference, nodes } => (name.clone(), *reference, nodes.clone()),
            LinkRecord::Pin { dependent, master } => (format!("pin {dependent}"), *master, vec![*dependent]),
        };
        masters.push((name.clone(), master));
        for d in dependents {
            if let Some(other) = owner.insert(d, name.clone()) {
                return Err(CraneError::SharedNode { node: d, first: other, second: name });
            }
        }
    }
    for (name, m) in masters {
        if let Some(other) = owner.get(&m) {
            return Err(CraneError::DependentMaster { node: m, link: name, on: other.clone() });
        }
    }
    Ok(())
}
