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

use std::fmt::Write as _;

/// How the jib is luffed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Luffing {
    /// Two hydraulic cylinders (B31 pipes): outer radius, wall (m).
    Cylinders { radius: f64, wall: f64 },
    /// Two wire ropes (T3D2 cables): metallic area (m²) each, elements per rope.
    Ropes { area: f64, elements: usize },
}

/// Where the hook load hangs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hook {
    /// Lumped at the tip plate's centre.
    AtTip,
    /// On a hoist rope of metallic area `area` (m²) hanging `drop` m below the tip.
    Hanging { drop: f64, area: f64 },
}

/// Dimensions of the crane (m, kg) and its mesh density.
#[derive(Debug, Clone, PartialEq)]
pub struct Crane {
    pub radius: f64,
    pub pedestal_height: f64,
    pub pedestal_wall: f64,
    /// Height of the slewing bearing (a rigid link) between pedestal and column (m).
    pub bearing_height: f64,
    pub column_height: f64,
    pub column_wall: f64,
    pub top_plate: f64,
    pub king_post_height: f64,
    pub king_post_wall: f64,
    pub king_post_cap: f64,
    pub jib_length: f64,
    pub jib_angle_deg: f64,
    /// Pin axis height above the column top (m).
    pub heel_height: f64,
    pub heel_depth: f64,
    pub heel_width: f64,
    pub tip_depth: f64,
    pub tip_width: f64,
    pub flange: f64,
    pub web: f64,
    pub diaphragm: f64,
    pub end_plate: f64,
    pub diaphragm_spacing: f64,
    /// Flat-bar stiffeners along the jib flanges and rings in pedestal and column.
    pub stiffeners: bool,
    pub luffing: Luffing,
    pub hook: Hook,
    pub hook_load: f64,
    pub tip_sheave: f64,
    pub king_post_sheave: f64,
    pub machinery: f64,
    /// Nodes around the column (multiple of 8).
    pub n_circ: usize,
    /// Target element length along members (m).
    pub element_length: f64,
    /// Header comment naming the preset.
    pub title: String,
}

const E_STEEL: f64 = 2.1e11;
const RHO_STEEL: f64 = 7850.0;
const E_ROPE: f64 = 1.0e11;
const RHO_ROPE: f64 = 8000.0;
const G: f64 = 9.80665;
/// The lug node lies this far outboard of the jib's heel node, on the pin axis (m).
const LUG_OFFSET: f64 = 0.05;

impl Crane {
    /// B-570-like: shells + beams (stiffeners, hydraulic luffing cylinders, lugs), 30 t
    /// hook load at the tip, ≈ 22,000 DOFs.
    pub fn b570() -> Self {
        Self {
            radius: 1.5,
            pedestal_height: 3.0,
            pedestal_wall: 0.025,
            bearing_height: 0.2,
            column_height: 3.5,
            column_wall: 0.020,
            top_plate: 0.025,
            king_post_height: 6.0,
            king_post_wall: 0.016,
            king_post_cap: 0.020,
            jib_length: 22.0,
            jib_angle_deg: 40.0,
            heel_height: 1.5,
            heel_depth: 1.2,
            heel_width: 1.4,
            tip_depth: 0.6,
            tip_width: 0.5,
            flange: 0.012,
            web: 0.008,
            diaphragm: 0.008,
            end_plate: 0.020,
            diaphragm_spacing: 2.75,
            stiffeners: true,
            luffing: Luffing::Cylinders { radius: 0.16, wall: 0.025 },
            hook: Hook::AtTip,
            hook_load: 30_000.0,
            tip_sheave: 1500.0,
            king_post_sheave: 1000.0,
            machinery: 6000.0,
            n_circ: 48,
            element_length: 0.35,
            title: "B-570-like deck crane: shells + beams, 30 t hook load at the tip".to_string(),
        }
    }

    /// B-577-like: shells + cables (luffing ropes, hoist rope), 25 t hook load hanging 4 m
    /// below the tip, ≈ 16,000 DOFs.
    pub fn b577() -> Self {
        Self {
            stiffeners: false,
            luffing: Luffing::Ropes { area: 6.2e-3, elements: 8 },
            hook: Hook::Hanging { drop: 4.0, area: 1.6e-3 },
            hook_load: 25_000.0,
            n_circ: 40,
            element_length: 0.44,
            title: "B-577-like deck crane: shells + cables, 25 t hook load on 4 m of hoist rope".to_string(),
            ..Self::b570()
        }
    }

    /// The preset of that name (`b570`, `b577`).
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "b570" => Some(Self::b570()),
            "b577" => Some(Self::b577()),
            _ => None,
        }
    }

    /// Checks the dimensions and mesh parameters.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("radius", self.radius),
            ("pedestal_height", self.pedestal_height),
            ("pedestal_wall", self.pedestal_wall),
            ("bearing_height", self.bearing_height),
            ("column_height", self.column_height),
            ("column_wall", self.column_wall),
            ("top_plate", self.top_plate),
            ("king_post_height", self.king_post_height),
            ("king_post_wall", self.king_post_wall),
            ("king_post_cap", self.king_post_cap),
            ("jib_length", self.jib_length),
            ("heel_height", self.heel_height),
            ("heel_depth", self.heel_depth),
            ("heel_width", self.heel_width),
            ("tip_depth", self.tip_depth),
            ("tip_width", self.tip_width),
            ("flange", self.flange),
            ("web", self.web),
            ("diaphragm", self.diaphragm),
            ("end_plate", self.end_plate),
            ("diaphragm_spacing", self.diaphragm_spacing),
            ("element_length", self.element_length),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("crane: {name} = {v} must be finite and > 0"));
            }
        }
        for (name, v) in [
            ("hook_load", self.hook_load),
            ("tip_sheave", self.tip_sheave),
            ("king_post_sheave", self.king_post_sheave),
            ("machinery", self.machinery),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("crane: {name} = {v} must be finite and ≥ 0"));
            }
        }
        if self.n_circ < 16 || self.n_circ % 8 != 0 {
            return Err(format!("crane: n_circ = {} must be a multiple of 8, at least 16", self.n_circ));
        }
        if !(5.0..=80.0).contains(&self.jib_angle_deg) {
            return Err(format!("crane: jib_angle_deg = {} must lie in 5..80", self.jib_angle_deg));
        }
        let a = 0.5 * self.radius;
        if self.heel_width / 2.0 + LUG_OFFSET > a {
            return Err(format!(
                "crane: heel_width = {} does not fit the king post front (width {})",
                self.heel_width,
                2.0 * a
            ));
        }
        if self.heel_height + self.heel_depth > self.king_post_height {
            return Err("crane: the jib heel must lie below the king post top".to_string());
        }
        match self.luffing {
            Luffing::Cylinders { radius, wall } if !(radius > 0.0 && wall > 0.0 && wall <= radius) => {
                return Err(format!("crane: cylinder radius {radius}, wall {wall} invalid"));
            }
            Luffing::Ropes { area, elements } if !(area > 0.0 && elements >= 1) => {
                return Err(format!("crane: rope area {area}, elements {elements} invalid"));
            }
            _ => {}
        }
        if let Hook::Hanging { drop, area } = self.hook {
            if !(drop > 0.0 && area > 0.0 && self.hook_load > 0.0) {
                return Err("crane: a hanging hook needs drop, area and hook_load > 0".to_string());
            }
        }
        Ok(())
    }

    /// Generates the model.
    pub fn build(&self) -> Result<CraneModel, String> {
        self.validate()?;
        let model = Builder::new(self).run();
        check_links(&model.links)?;
        Ok(model)
    }
}

/// Mass written per component (kg).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MassAccount {
    pub items: Vec<(String, f64)>,
}

impl MassAccount {
    fn add(&mut self, name: &str, m: f64) {
        if let Some(e) = self.items.iter_mut().find(|(n, _)| n == name) {
            e.1 += m;
        } else {
            self.items.push((name.to_string(), m));
        }
    }

    /// Total mass (kg).
    pub fn total(&self) -> f64 {
        self.items.iter().map(|(_, m)| m).sum()
    }
}

/// A generated crane: `.inp` text and the generator's own accounting.
#[derive(Debug, Clone)]
pub struct CraneModel {
    pub inp: String,
    pub mass: MassAccount,
    pub nodes: usize,
    pub shells: usize,
    pub beams: usize,
    pub cables: usize,
    /// Nodes fixed at the deck (6 DOFs each).
    pub fixed_nodes: usize,
    /// Pretension of each luffing rope and of the hoist rope (N), if any.
    pub luffing_tension: Option<f64>,
    pub hoist_tension: Option<f64>,
    /// The rigid links written, in the order of the file.
    pub links: Vec<LinkRecord>,
}

/// A rigid link of the generated model (node ids as in the `.inp`, 1-based).
#[derive(Debug, Clone, PartialEq)]
pub enum LinkRecord {
    /// `*RIGID BODY, NSET=name, REF NODE=reference`: the nodes move rigidly with the reference.
    RigidBody { name: String, reference: usize, nodes: Vec<usize> },
    /// `*MPC` PIN: the translations of `dependent` equal those of `master`; rotations free.
    Pin { dependent: usize, master: usize },
}

impl CraneModel {
    /// 6 × (nodes − fixed) upper bound of the free DOFs (the reader also drops DOFs without
    /// stiffness or mass, e.g. the rotations of cable-only nodes).
    pub fn dof_bound(&self) -> usize {
        6 * (self.nodes - self.fixed_nodes)
    }
}

/// The reader's rules for links (`assembly::constraints`): a node depends on at most one link,
/// and a link's master depends on none. Dimensions that crowd the brackets together break
/// them; say so here rather than in the reader.
fn check_links(links: &[LinkRecord]) -> Result<(), String> {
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
                return Err(format!(
                    "crane: node {d} would belong to {other} and to {name}: the mesh is too coarse"
                ));
            }
        }
    }
    for (name, m) in masters {
        if let Some(other) = owner.get(&m) {
            return Err(format!("crane: the master node {m} of {name} depends on {other}"));
        }
    }
    Ok(())
}

type V3 = [f64; 3];

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn norm(a: V3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}
fn lerp(a: V3, b: V3, t: f64) -> V3 {
    add(a, scale(sub(b, a), t))
}

/// A group of elements written under one `*ELEMENT` keyword.
struct Group {
    kind: &'static str,
    elset: String,
    rows: Vec<(usize, Vec<usize>)>,
}

struct Builder<'a> {
    c: &'a Crane,
    xyz: Vec<V3>,
    groups: Vec<Group>,
    next_elem: usize,
    mass: MassAccount,
    /// Mass moment about the pin axis of what the luffing gear holds: Σ m·(x − x_pin) (kg·m).
    jib_moment: f64,
    sections: String,
    extra: String,
    nsets: Vec<(String, Vec<usize>)>,
    links: Vec<LinkRecord>,
    counts: (usize, usize, usize),
}

impl<'a> Builder<'a> {
    fn new(c: &'a Crane) -> Self {
        Self {
            c,
            xyz: Vec::new(),
            groups: Vec::new(),
            next_elem: 1,
            mass: MassAccount::default(),
            jib_moment: 0.0,
            sections: String::new(),
            extra: String::new(),
            nsets: Vec::new(),
            links: Vec::new(),
            counts: (0, 0, 0),
        }
    }

    fn node(&mut self, p: V3) -> usize {
        self.xyz.push(p);
        self.xyz.len()
    }

    fn p(&self, n: usize) -> V3 {
        self.xyz[n - 1]
    }

    fn group(&mut self, kind: &'static str, elset: &str) -> usize {
        if let Some(i) = self.groups.iter().position(|g| g.elset == elset) {
            return i;
        }
        self.groups.push(Group { kind, elset: elset.to_string(), rows: Vec::new() });
        self.groups.len() - 1
    }

    fn elem(&mut self, g: usize, nodes: Vec<usize>) -> usize {
        let id = self.next_elem;
        self.next_elem += 1;
        self.groups[g].rows.push((id, nodes));
        id
    }

    /// A quad shell of thickness `t`; mass booked under `part` (and into the jib moment).
    fn quad(&mut self, g: usize, n: [usize; 4], t: f64, part: &str, on_jib: bool) {
        let [a, b, c, d] = n.map(|i| self.p(i));
        let area = 0.5 * norm(cross(sub(c, a), sub(d, b)));
        let m = RHO_STEEL * t * area;
        self.mass.add(part, m);
        if on_jib {
            let cx = 0.25 * (a[0] + b[0] + c[0] + d[0]);
            self.jib_moment += m * (cx - self.pin_x());
        }
        self.elem(g, n.to_vec());
        self.counts.0 += 1;
    }

    fn beam(&mut self, g: usize, a: usize, b: usize, area: f64, part: &str, on_jib: bool) {
        let (pa, pb) = (self.p(a), self.p(b));
        let m = RHO_STEEL * area * norm(sub(pb, pa));
        self.mass.add(part, m);
        if on_jib {
            self.jib_moment += m * (0.5 * (pa[0] + pb[0]) - self.pin_x());
        }
        self.elem(g, vec![a, b]);
        self.counts.1 += 1;
    }

    fn point_mass(&mut self, elset: &str, node: usize, m: f64, part: &str, on_jib: bool) {
        let g = self.group("MASS", elset);
        self.elem(g, vec![node]);
        self.mass.add(part, m);
        if on_jib {
            self.jib_moment += m * (self.p(node)[0] - self.pin_x());
        }
    }

    /// A `*RIGID BODY` over the node set `name` (written with the other sets) about `reference`.
    fn rigid_body(&mut self, name: &str, reference: usize, nodes: Vec<usize>) {
        let _ = writeln!(self.extra, "*RIGID BODY, NSET={name}, REF NODE={reference}");
        self.nsets.push((name.to_string(), nodes.clone()));
        self.links.push(LinkRecord::RigidBody { name: name.to_string(), reference, nodes });
    }

    fn pin_x(&self) -> f64 {
        self.heel_point()[0]
    }

    /// Half-width of the king post square.
    fn a(&self) -> f64 {
        0.5 * self.c.radius
    }

    fn m(&self) -> usize {
        self.c.n_circ / 4
    }

    fn angle(&self, j: usize) -> f64 {
        (225.0_f64.to_radians()) + std::f64::consts::TAU * (j % self.c.n_circ) as f64 / self.c.n_circ as f64
    }

    /// Canonical boundary point `j` of the square of half-side `a` (counter-clockwise from
    /// the corner (−a, −a)), m segments per side.
    fn square_point(&self, j: usize) -> [f64; 2] {
        let m = self.m();
        let a = self.a();
        let (side, k) = ((j % (4 * m)) / m, (j % m) as f64 / m as f64);
        let s = -a + 2.0 * a * k;
        match side {
            0 => [s, -a],
            1 => [a, s],
            2 => [-s, a],
            _ => [-a, -s],
        }
    }

    /// Jib axes: e1 along the jib, e2 = y, e3 = e1 × e2 (… the jib's "up").
    fn jib_axes(&self) -> (V3, V3, V3) {
        let al = self.c.jib_angle_deg.to_radians();
        let e1 = [al.cos(), 0.0, al.sin()];
        let e2 = [0.0, 1.0, 0.0];
        let e3 = [-al.sin(), 0.0, al.cos()];
        (e1, e2, e3)
    }

    /// Height of the column's bottom ring, on top of the bearing.
    fn z_column(&self) -> f64 {
        self.c.pedestal_height + self.c.bearing_height
    }

    fn z_top(&self) -> f64 {
        self.z_column() + self.c.column_height
    }

    /// Centre of the heel section, on the pin axis: in front of the king post by half the
    /// heel depth's horizontal projection plus 0.1 m clearance.
    fn heel_point(&self) -> V3 {
        let al = self.c.jib_angle_deg.to_radians();
        let x = self.a() + 0.5 * self.c.heel_depth * al.sin() + 0.1;
        [x, 0.0, self.z_top() + self.c.heel_height]
    }

    /// Number of segments for a length with the target element length (at least `min`).
    fn segs(&self, len: f64, min: usize) -> usize {
        ((len / self.c.element_length).round() as usize).max(min)
    }

    /// A rectangular grid plate of nu × nv quads whose boundary nodes are given in canonical
    /// order (from (0,0) along v = 0, then u = nu, then v = nv backwards, then u = 0
    /// backwards); interior nodes at `pos(i, j)`. Returns the node grid.
    #[allow(clippy::too_many_arguments)] // the plate's shape, its mesh and its section
    fn grid_plate(
        &mut self,
        nu: usize,
        nv: usize,
        boundary: &[usize],
        pos: &dyn Fn(usize, usize) -> V3,
        g: usize,
        t: f64,
        part: &str,
        on_jib: bool,
    ) -> Vec<Vec<usize>> {
        let mut grid = vec![vec![0usize; nv + 1]; nu + 1];
        let mut k = 0;
        for i in 0..nu {
            grid[i][0] = boundary[k];
            k += 1;
        }
        for j in 0..nv {
            grid[nu][j] = boundary[k];
            k += 1;
        }
        for i in (1..=nu).rev() {
            grid[i][nv] = boundary[k];
            k += 1;
        }
        for j in (1..=nv).rev() {
            grid[0][j] = boundary[k];
            k += 1;
        }
        for i in 1..nu {
            for j in 1..nv {
                grid[i][j] = self.node(pos(i, j));
            }
        }
        for i in 0..nu {
            for j in 0..nv {
                self.quad(
                    g,
                    [grid[i][j], grid[i + 1][j], grid[i + 1][j + 1], grid[i][j + 1]],
                    t,
                    part,
                    on_jib,
                );
            }
        }
        grid
    }

    /// A ruled tube between consecutive closed rings of nodes.
    fn tube(&mut self, rings: &[Vec<usize>], g: usize, t: f64, part: &str, on_jib: bool) {
        for w in rings.windows(2) {
            let n = w[0].len();
            for j in 0..n {
                let j1 = (j + 1) % n;
                self.quad(g, [w[0][j], w[0][j1], w[1][j1], w[1][j]], t, part, on_jib);
            }
        }
    }

    fn run(mut self) -> CraneModel {
        let c = self.c.clone();
        let n = c.n_circ;
        let m = self.m();
        let r = c.radius;
        let ring = |b: &mut Self, z: f64| -> Vec<usize> {
            (0..n)
                .map(|j| {
                    let th = b.angle(j);
                    b.node([r * th.cos(), r * th.sin(), z])
                })
                .collect()
        };

        // Pedestal and column.
        let n_ped = self.segs(c.pedestal_height, 4);
        let n_col = self.segs(c.column_height, 4);
        let mut rings = Vec::new();
        for k in 0..=n_ped {
            let z = c.pedestal_height * k as f64 / n_ped as f64;
            rings.push(ring(&mut self, z));
        }
        let deck = rings[0].clone();
        let g = self.group("S4", "PEDESTAL");
        self.tube(&rings, g, c.pedestal_wall, "pedestal shell", false);
        let ped_mid = rings[n_ped / 2].clone();
        let z_col = self.z_column();
        let mut col_rings = Vec::new();
        for k in 0..=n_col {
            let z = z_col + c.column_height * k as f64 / n_col as f64;
            col_rings.push(ring(&mut self, z));
        }
        let g = self.group("S4", "COLUMN");
        self.tube(&col_rings, g, c.column_wall, "column shell", false);
        // Slewing bearing: the pedestal's top ring and the column's bottom ring, one rigid body.
        let mut bearing = rings[n_ped].clone();
        bearing.extend_from_slice(&col_rings[0]);
        let centre = self.node([0.0, 0.0, c.pedestal_height + 0.5 * c.bearing_height]);
        self.rigid_body("BEARING", centre, bearing);
        // The luffing cylinders' base level (1 m above the bearing), where a ring stiffener sits;
        // at least two rings above the bearing, so that its bracket patch stays off the bearing.
        let lev_cyl = (((1.0 / c.column_height) * n_col as f64).round() as usize).clamp(2, n_col - 2);
        let col_mid = col_rings[lev_cyl].clone();
        let top_ring = col_rings[n_col].clone();
        let z_top = self.z_top();

        // Top plate: inner square + O-grid ring.
        let layers = ((0.5 * r / c.element_length).round() as usize).max(4);
        let sq: Vec<usize> = (0..n)
            .map(|j| {
                let p = self.square_point(j);
                self.node([p[0], p[1], z_top])
            })
            .collect();
        let mut ogrid = vec![sq.clone()];
        for l in 1..layers {
            let t = l as f64 / layers as f64;
            let row: Vec<usize> = (0..n)
                .map(|j| {
                    let s = self.square_point(j);
                    let th = self.angle(j);
                    let p = lerp([s[0], s[1], z_top], [r * th.cos(), r * th.sin(), z_top], t);
                    self.node(p)
                })
                .collect();
            ogrid.push(row);
        }
        ogrid.push(top_ring.clone());
        let g = self.group("S4", "TOPPLATE");
        self.tube(&ogrid, g, c.top_plate, "top plate", false);
        let a = self.a();
        let sqpos = move |z: f64| {
            move |i: usize, j: usize| -> V3 {
                [-a + 2.0 * a * i as f64 / m as f64, -a + 2.0 * a * j as f64 / m as f64, z]
            }
        };
        let pos = sqpos(z_top);
        self.grid_plate(m, m, &sq, &pos, g, c.top_plate, "top plate", false);
        // Machinery: the ring next to the wall, rear half.
        let mach: Vec<usize> =
            ogrid[layers - 1].iter().copied().filter(|&id| self.p(id)[0] < -0.5 * r).collect();
        for &id in &mach {
            self.point_mass("MACHINERY", id, c.machinery / mach.len() as f64, "machinery", false);
        }

        // King post walls and cap.
        let n_kp = self.segs(c.king_post_height, 4);
        let mut kp = vec![sq.clone()];
        for k in 1..=n_kp {
            let z = z_top + c.king_post_height * k as f64 / n_kp as f64;
            let row: Vec<usize> = (0..n)
                .map(|j| {
                    let s = self.square_point(j);
                    self.node([s[0], s[1], z])
                })
                .collect();
            kp.push(row);
        }
        let g = self.group("S4", "KINGPOST");
        self.tube(&kp, g, c.king_post_wall, "king post", false);
        let z_kp = z_top + c.king_post_height;
        // A bulkhead inside the king post at the pin axis carries the pins' horizontal pull.
        let lev_pin = ((c.heel_height / c.king_post_height) * n_kp as f64).round() as usize;
        let lev_pin = lev_pin.clamp(2, n_kp - 2);
        let g = self.group("S4", "KPBULKHEAD");
        let pos = sqpos(z_top + c.king_post_height * lev_pin as f64 / n_kp as f64);
        let ring_pin = kp[lev_pin].clone();
        self.grid_plate(m, m, &ring_pin, &pos, g, c.king_post_wall, "king post bulkhead", false);
        let g = self.group("S4", "KPCAP");
        let pos = sqpos(z_kp);
        let cap = self.grid_plate(m, m, &kp[n_kp], &pos, g, c.king_post_cap, "king post cap", false);
        let kp_centre = cap[m / 2][m / 2];
        self.point_mass("KPSHEAVE", kp_centre, c.king_post_sheave, "king post sheaves", false);

        // Jib.
        let (e1, e2, e3) = self.jib_axes();
        let h0 = self.heel_point();
        let mw = 4usize;
        let mh = 6usize;
        let n_l = self.segs(c.jib_length, 8);
        let dims = |s: f64| -> (f64, f64) {
            let t = s / c.jib_length;
            (c.heel_width + (c.tip_width - c.heel_width) * t, c.heel_depth + (c.tip_depth - c.heel_depth) * t)
        };
        let at = move |s: f64, y: f64, t: f64| add(add(add(h0, scale(e1, s)), scale(e2, y)), scale(e3, t));
        let perim_pt = |s: f64, k: usize| -> V3 {
            let (w, h) = dims(s);
            let (u, v) = if k < mw {
                (k as f64, 0.0)
            } else if k < mw + mh {
                (mw as f64, (k - mw) as f64)
            } else if k < 2 * mw + mh {
                ((2 * mw + mh - k) as f64, mh as f64)
            } else {
                (0.0, (2 * mw + 2 * mh - k) as f64)
            };
            at(s, -w / 2.0 + w * u / mw as f64, -h / 2.0 + h * v / mh as f64)
        };
        let np = 2 * (mw + mh);
        let mut sections = Vec::new();
        for i in 0..=n_l {
            let s = c.jib_length * i as f64 / n_l as f64;
            let row: Vec<usize> = (0..np).map(|k| self.node(perim_pt(s, k))).collect();
            sections.push(row);
        }
        // Flanges (bottom k in 0..mw, top k in mw+mh..2mw+mh) and webs, as separate sets.
        let gf = self.group("S4", "JIBFLANGE");
        let gw = self.group("S4", "JIBWEB");
        for i in 0..n_l {
            for k in 0..np {
                let k1 = (k + 1) % np;
                let is_flange = k < mw || (mw + mh..2 * mw + mh).contains(&k);
                let q = [sections[i][k], sections[i][k1], sections[i + 1][k1], sections[i + 1][k]];
                if is_flange {
                    self.quad(gf, q, c.flange, "jib flanges", true);
                } else {
                    self.quad(gw, q, c.web, "jib webs", true);
                }
            }
        }
        let n_dia = ((c.jib_length / c.diaphragm_spacing).round() as usize).max(1);
        let gd = self.group("S4", "JIBDIAPHRAGM");
        let ge = self.group("S4", "JIBEND");
        let mut tip_centre = 0;
        let mut dia_sections = Vec::new();
        for d in 0..=n_dia {
            let i = (d * n_l + n_dia / 2) / n_dia;
            if d > 0 && d < n_dia {
                dia_sections.push(i);
            }
            let s = c.jib_length * i as f64 / n_l as f64;
            let (w, h) = dims(s);
            let pos = move |u: usize, v: usize| {
                at(s, -w / 2.0 + w * u as f64 / mw as f64, -h / 2.0 + h * v as f64 / mh as f64)
            };
            let end = d == 0 || d == n_dia;
            let bnd = sections[i].clone();
            let (g, t, part) =
                if end { (ge, c.end_plate, "jib end plates") } else { (gd, c.diaphragm, "jib diaphragms") };
            let grid = self.grid_plate(mw, mh, &bnd, &pos, g, t, part, true);
            if d == n_dia {
                tip_centre = grid[mw / 2][mh / 2];
            }
        }
        self.point_mass("TIPSHEAVE", tip_centre, c.tip_sheave, "tip sheave block", true);

        // Stiffeners.
        if c.stiffeners {
            let g = self.group("B31", "JIBSTIFF");
            let fb = 0.15 * 0.015;
            for &k in &[1usize, mw - 1, mw + mh + 1, 2 * mw + mh - 1] {
                for i in 0..n_l {
                    let (na, nb) = (sections[i][k], sections[i + 1][k]);
                    self.beam(g, na, nb, fb, "jib stiffeners", true);
                }
            }
            let g = self.group("B31", "RINGSTIFF");
            let ra = 0.2 * 0.025;
            for rg in [&ped_mid, &col_mid] {
                for j in 0..n {
                    self.beam(g, rg[j], rg[(j + 1) % n], ra, "ring stiffeners", false);
                }
            }
            let _ = writeln!(
                self.sections,
                "*BEAM SECTION, ELSET=JIBSTIFF, MATERIAL=STEEL, SECTION=RECT\n0.15, 0.015\n{}, {}, {}",
                e3[0], e3[1], e3[2]
            );
            self.sections.push_str(
                "*BEAM SECTION, ELSET=RINGSTIFF, MATERIAL=STEEL, SECTION=RECT\n0.025, 0.2\n0., 0., 1.\n",
            );
        }

        // Pins and lugs.
        let k_right = mw + mh / 2;
        let k_left = 2 * mw + mh + mh / 2;
        let mut lug_patches = Vec::new();
        let mut pins = Vec::new();
        for (k, side) in [(k_right, 1.0), (k_left, -1.0)] {
            let jn = sections[0][k];
            let pj = self.p(jn);
            let lug = self.node([pj[0], pj[1] + side * LUG_OFFSET, pj[2]]);
            let pl = self.p(lug);
            pins.push((jn, lug));
            // King post front wall (square side 1: indices m..=2m), nearest column index and level.
            let jy = (0..=m).min_by(|&x, &y| {
                let dy = |q: usize| (self.square_point(m + q)[1] - pl[1]).abs();
                dy(x).total_cmp(&dy(y))
            });
            let jy = m + jy.unwrap_or(0);
            let lev = lev_pin;
            let mut patch = Vec::new();
            for dl in [lev - 1, lev, lev + 1] {
                for dj in [jy - 1, jy, jy + 1] {
                    patch.push(kp[dl][dj]);
                }
            }
            lug_patches.push((lug, patch));
        }
        for (i, (lug, patch)) in lug_patches.into_iter().enumerate() {
            self.rigid_body(&format!("LUGPATCH{}", i + 1), lug, patch);
        }
        // The pins: each heel node's translations follow its lug node's.
        self.extra.push_str("*MPC\n");
        for (heel, lug) in pins {
            let _ = writeln!(self.extra, "PIN, {heel}, {lug}");
            self.links.push(LinkRecord::Pin { dependent: heel, master: lug });
        }

        let mut bracket_patches: Vec<(usize, Vec<usize>)> = Vec::new();
        // Hook load and hoist rope.
        let mut hoist_tension = None;
        let mut cables: Vec<(String, f64, f64)> = Vec::new();
        let hook_node = match c.hook {
            Hook::AtTip => tip_centre,
            Hook::Hanging { drop, area } => {
                let pt = self.p(tip_centre);
                let ne = 4;
                let g = self.group("T3D2", "HOIST");
                let mut prev = tip_centre;
                for k in 1..=ne {
                    let nn = self.node([pt[0], pt[1], pt[2] - drop * k as f64 / ne as f64]);
                    self.elem(g, vec![prev, nn]);
                    self.counts.2 += 1;
                    prev = nn;
                }
                let rope_mass = RHO_ROPE * area * drop;
                self.mass.add("hoist rope", rope_mass);
                self.jib_moment += rope_mass * (pt[0] - self.pin_x());
                let tension = c.hook_load * G;
                hoist_tension = Some(tension);
                cables.push(("HOIST".to_string(), area, tension / area));
                prev
            }
        };
        self.point_mass("HOOK", hook_node, c.hook_load, "hook load", true);

        // Luffing gear.
        let mut luffing_tension = None;
        match c.luffing {
            Luffing::Cylinders { radius, wall } => {
                // Top end at the diaphragm nearest 35 % of the jib, 0.2 m below the bottom flange.
                let want = (0.35 * n_l as f64).round() as usize;
                let i = dia_sections.iter().copied().min_by_key(|&d| d.abs_diff(want)).unwrap_or(want);
                let area = std::f64::consts::PI * (radius * radius - (radius - wall) * (radius - wall));
                let g = self.group("B31", "CYLINDERS");
                // At the bottom flange's two corners (the web–flange junctions, where the lugs
                // are welded): there the two 3 × 3 bracket patches do not share a node.
                for k in [0usize, mw] {
                    let flange = sections[i][k];
                    let pf = self.p(flange);
                    let top = self.node(sub(pf, scale(e3, 0.2)));
                    let yt = pf[1];
                    let jc = (0..n)
                        .filter(|&j| self.angle(j).cos() > 0.0)
                        .min_by(|&x, &y| {
                            let d = |j: usize| (r * self.angle(j).sin() - yt).abs();
                            d(x).total_cmp(&d(y))
                        })
                        .unwrap_or(0);
                    let wall_node = col_rings[lev_cyl][jc];
                    let pw = self.p(wall_node);
                    let radial = [pw[0] / r, pw[1] / r, 0.0];
                    let base = self.node(add(pw, scale(radial, 0.2)));
                    let mut top_patch = Vec::new();
                    for ii in [i - 1, i, i + 1] {
                        for kk in [k + np - 1, k, k + 1] {
                            top_patch.push(sections[ii][kk % np]);
                        }
                    }
                    let mut base_patch = Vec::new();
                    for l in [lev_cyl - 1, lev_cyl, lev_cyl + 1] {
                        for jj in [jc - 1, jc, jc + 1] {
                            base_patch.push(col_rings[l][jj % n]);
                        }
                    }
                    bracket_patches.push((top, top_patch));
                    bracket_patches.push((base, base_patch));
                    let (pb, ptop) = (self.p(base), self.p(top));
                    let ne = 4;
                    let mut prev = base;
                    for q in 1..=ne {
                        let nn = if q == ne { top } else { self.node(lerp(pb, ptop, q as f64 / ne as f64)) };
                        self.beam(g, prev, nn, area, "luffing cylinders", false);
                        prev = nn;
                    }
                }
                let _ = writeln!(
                    self.sections,
                    "*BEAM SECTION, ELSET=CYLINDERS, MATERIAL=STEEL, SECTION=PIPE\n{radius}, {wall}\n0., 1., 0."
                );
            }
            Luffing::Ropes { area, elements } => {
                let ends =
                    [(kp[n_kp][m], sections[n_l][2 * mw + mh]), (kp[n_kp][2 * m], sections[n_l][mw + mh])];
                // Static tension: Σ moments about the pin axis (y) = 0.
                let pin = h0;
                let mut arm_sum = 0.0;
                for &(kpn, tipn) in &ends {
                    let (pk, pt) = (self.p(kpn), self.p(tipn));
                    let u = scale(sub(pk, pt), 1.0 / norm(sub(pk, pt)));
                    let rr = sub(pt, pin);
                    // Moment about +y of a unit force u at rr: (rr × u)_y = rr_z u_x − rr_x u_z.
                    arm_sum += rr[2] * u[0] - rr[0] * u[2];
                }
                // Gravity (0, 0, −m g) at x gives (r × F)_y = r_x m g.
                let tension = -self.jib_moment * G / arm_sum;
                luffing_tension = Some(tension);
                let g = self.group("T3D2", "LUFFING");
                for &(kpn, tipn) in &ends {
                    let (pk, pt) = (self.p(kpn), self.p(tipn));
                    let mut prev = kpn;
                    for q in 1..=elements {
                        let nn = if q == elements {
                            tipn
                        } else {
                            self.node(lerp(pk, pt, q as f64 / elements as f64))
                        };
                        self.elem(g, vec![prev, nn]);
                        self.counts.2 += 1;
                        prev = nn;
                    }
                    self.mass.add("luffing ropes", RHO_ROPE * area * norm(sub(pt, pk)));
                }
                cables.push(("LUFFING".to_string(), area, tension / area));
            }
        }

        // Cylinder brackets: rigid bodies over 3 × 3 shell nodes.
        for (q, (end, patch)) in bracket_patches.into_iter().enumerate() {
            self.rigid_body(&format!("CYLPATCH{}", q + 1), end, patch);
        }

        // Sets for outputs.
        self.nsets.push(("DECK".to_string(), deck.clone()));
        self.nsets.push(("JIBTIP".to_string(), vec![tip_centre]));
        let front = top_ring[(3 * m / 2) % n];
        self.nsets.push(("COLTOP".to_string(), vec![front]));
        self.nsets.push(("KPTOP".to_string(), vec![kp_centre]));
        self.nsets.push(("HOOKNODE".to_string(), vec![hook_node]));
        self.nsets.push(("DECKFRONT".to_string(), vec![deck[(3 * m / 2) % n]]));
        // Forward, port, aft, starboard: angle(j) = 225° + 90° j / m.
        let quarter: Vec<usize> =
            [3 * m / 2, 5 * m / 2, 7 * m / 2, m / 2].iter().map(|&j| deck[j % n]).collect();
        self.nsets.push(("DECKSUPPORTS".to_string(), quarter));

        // Text.
        let mut s = String::new();
        let _ = writeln!(s, "** deckspec generated crane (deckspec gen crane): {}", c.title);
        s.push_str(
            "** Units SI: m, kg, s, N, Pa. Axes: x forward (jib plane), y port, z up from the deck.\n",
        );
        s.push_str("** Do not edit: regenerate with `deckspec gen crane`; see src/generate/crane.rs.\n");
        for (name, mm) in &self.mass.items {
            let _ = writeln!(s, "** mass {name}: {mm:.3} kg");
        }
        let _ = writeln!(s, "** mass total: {:.3} kg", self.mass.total());
        s.push_str("*HEADING\n");
        let _ = writeln!(s, "{}", c.title);
        s.push_str("*NODE\n");
        for (i, p) in self.xyz.iter().enumerate() {
            let f = |v: f64| if v.abs() < 5e-10 { 0.0 } else { v };
            let _ = writeln!(s, "{}, {:.9}, {:.9}, {:.9}", i + 1, f(p[0]), f(p[1]), f(p[2]));
        }
        for g in &self.groups {
            let _ = writeln!(s, "*ELEMENT, TYPE={}, ELSET={}", g.kind, g.elset);
            for (id, nodes) in &g.rows {
                let list: Vec<String> = nodes.iter().map(ToString::to_string).collect();
                let _ = writeln!(s, "{id}, {}", list.join(", "));
            }
        }
        for (name, ids) in &self.nsets {
            let _ = writeln!(s, "*NSET, NSET={name}");
            for chunk in ids.chunks(16) {
                let list: Vec<String> = chunk.iter().map(ToString::to_string).collect();
                let _ = writeln!(s, "{}", list.join(", "));
            }
        }
        let _ = writeln!(s, "*MATERIAL, NAME=STEEL\n*ELASTIC\n{E_STEEL:e}, 0.3\n*DENSITY\n{RHO_STEEL}");
        if !cables.is_empty() {
            let _ = writeln!(
                s,
                "*MATERIAL, NAME=ROPE\n*ELASTIC\n{E_ROPE:e}, 0.3\n*DENSITY\n{RHO_ROPE}\n*NO COMPRESSION"
            );
        }
        for (name, t) in [
            ("PEDESTAL", c.pedestal_wall),
            ("COLUMN", c.column_wall),
            ("TOPPLATE", c.top_plate),
            ("KINGPOST", c.king_post_wall),
            ("KPCAP", c.king_post_cap),
            ("KPBULKHEAD", c.king_post_wall),
            ("JIBFLANGE", c.flange),
            ("JIBWEB", c.web),
            ("JIBDIAPHRAGM", c.diaphragm),
            ("JIBEND", c.end_plate),
        ] {
            let _ = writeln!(s, "*SHELL SECTION, ELSET={name}, MATERIAL=STEEL\n{t}");
        }
        s.push_str(&self.sections);
        for (name, area, _) in &cables {
            let _ = writeln!(s, "*SOLID SECTION, ELSET={name}, MATERIAL=ROPE\n{area}");
        }
        let masses: Vec<(String, f64)> = {
            let per = |set: &str| -> f64 {
                match set {
                    "MACHINERY" => c.machinery / mach.len() as f64,
                    "KPSHEAVE" => c.king_post_sheave,
                    "TIPSHEAVE" => c.tip_sheave,
                    _ => c.hook_load,
                }
            };
            self.groups
                .iter()
                .filter(|g| g.kind == "MASS")
                .map(|g| (g.elset.clone(), per(&g.elset)))
                .collect()
        };
        for (set, mm) in masses {
            let _ = writeln!(s, "*MASS, ELSET={set}\n{mm}");
        }
        s.push_str(&self.extra);
        s.push_str("*BOUNDARY\nDECK, ENCASTRE\n");
        if !cables.is_empty() {
            s.push_str("** Pretension of the ropes (axial stress S11 = T/A, Pa).\n*INITIAL CONDITIONS, TYPE=STRESS\n");
            for (name, _, sigma) in &cables {
                let _ = writeln!(s, "{name}, {sigma:.6e}");
            }
        }
        s.push_str("*STEP\n*FREQUENCY\n30\n*END STEP\n");
        CraneModel {
            inp: s,
            nodes: self.xyz.len(),
            shells: self.counts.0,
            beams: self.counts.1,
            cables: self.counts.2,
            fixed_nodes: deck.len(),
            mass: self.mass,
            luffing_tension,
            hoist_tension,
            links: self.links,
        }
    }
}
