//! The finite-element model as plain data: nodes, elements, materials, sections, sets,
//! supports, and where each came from in the input (for file:line:col diagnostics).
//!
//! Readers (`crate::input`) build a [`Model`]; elements (`crate::element`) and assembly
//! (`crate::assembly`) read it. Nothing here computes mechanics. Node and element references
//! are resolved to indices at load time, so no later stage meets a dangling id.

mod diagnostic;
mod load;
mod property;

pub use diagnostic::{Diagnostic, ModelError, Severity, SourceLoc};
pub use load::{GravityLoad, LoadCase, LoadFace, LoadKey, NodalLoad, PrescribedDisplacement, PressureLoad};
pub use property::{
    BarMass, BarProperty, BarSection, MatrixProperty, PlateMass, PlateProperty, Property, SectionShape,
};

use std::collections::BTreeMap;

/// One of the six degrees of freedom of a node, and equally one of the six rigid-body
/// directions of the base (translations along, rotations about the global axes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dof {
    /// Translation along x (m).
    Ux,
    /// Translation along y (m).
    Uy,
    /// Translation along z (m).
    Uz,
    /// Rotation about x (rad).
    Rx,
    /// Rotation about y (rad).
    Ry,
    /// Rotation about z (rad).
    Rz,
}

impl Dof {
    /// All six in their storage order (ux uy uz rx ry rz).
    pub const ALL: [Dof; 6] = [Dof::Ux, Dof::Uy, Dof::Uz, Dof::Rx, Dof::Ry, Dof::Rz];

    /// Position 0..6 within a node's block of DOFs.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Abaqus/CalculiX DOF number 1..6.
    pub fn from_abaqus(n: u32) -> Option<Dof> {
        match n {
            1..=6 => Some(Dof::ALL[(n - 1) as usize]),
            _ => None,
        }
    }

    /// Short key used in JSON and tables for the base direction: x y z rx ry rz.
    pub fn key(self) -> &'static str {
        ["x", "y", "z", "rx", "ry", "rz"][self.index()]
    }
}

/// Index of a node in [`Model::nodes`] (not the user's id).
pub type NodeIdx = usize;
/// Index of an element in [`Model::elements`].
pub type ElemIdx = usize;
/// Index of a material in [`Model::materials`].
pub type MatIdx = usize;

/// A node's user id as written in the input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct NodeId(pub u64);

/// An element's user id as written in the input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct ElementId(pub u64);

impl std::fmt::Display for NodeId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "node {}", self.0)
    }
}

impl std::fmt::Display for ElementId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "element {}", self.0)
    }
}

/// A node: id and global coordinates (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub id: NodeId,
    pub xyz: [f64; 3],
    pub loc: SourceLoc,
}

/// Linear elastic isotropic material. Missing constants stay `None` so that the element
/// that needs one can name the material in its error.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Name as written (matching is case-insensitive: stored upper-case in the maps).
    pub name: String,
    /// Young's modulus E (Pa).
    pub young: Option<f64>,
    /// Poisson's ratio ν (−).
    pub poisson: Option<f64>,
    /// Density ρ (kg/m³).
    pub density: Option<f64>,
    pub loc: SourceLoc,
}

/// Element types of the supported `.inp` subset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum ElementType {
    /// 2-node 3-D beam, Timoshenko (shear-deformable).
    B31,
    /// 2-node 3-D beam, Euler–Bernoulli.
    B33,
    /// 2-node truss / cable (axial only, plus geometric stiffness from pretension).
    T3D2,
    /// Point mass at one node (optionally with rotary inertia).
    Mass,
    /// Grounded spring on one DOF of one node.
    Spring1,
    /// Spring between one DOF each of two nodes.
    Spring2,
    /// 4-node thin shell (fully integrated).
    S4,
    /// 4-node thin shell (reduced integration in Abaqus; treated as S4 here).
    S4R,
    /// 3-node thin shell.
    S3,
    // ---- solid elements (issue #18): 3 DOFs per node, `*SOLID SECTION` → Property::Solid
    /// 4-node linear tetrahedron.
    C3D4,
    /// 6-node linear wedge.
    C3D6,
    /// 8-node hexahedron, full integration.
    C3D8,
    /// 8-node hexahedron with incompatible modes.
    C3D8I,
    /// 8-node hexahedron, reduced integration with hourglass control.
    C3D8R,
    /// 10-node quadratic tetrahedron.
    C3D10,
    /// 15-node quadratic wedge.
    C3D15,
    /// 20-node quadratic hexahedron, full integration.
    C3D20,
    /// 20-node quadratic hexahedron, reduced integration.
    C3D20R,
    // ---- end of solid elements
    // Quadratic shells and beams and the axial spring (issue #18): element matrices in
    // `crate::element` (`shell::quad8`, `shell::tri6`, `beam3`, `spring_axial`); the `.inp`
    // reader does not produce them yet.
    /// 8-node quadratic shell, thick, reduced (2 × 2) integration.
    S8R,
    /// 8-node quadratic shell, thick, full (3 × 3) integration.
    S8,
    /// 6-node quadratic triangular shell, thick.
    S6,
    /// 3-node quadratic Timoshenko beam (end, middle, end).
    B32,
    /// 3-node quadratic Timoshenko beam, "reduced" in CalculiX (its bricks); the same
    /// 2-point beam as B32 here (`crate::element::beam3`).
    B32R,
    /// Axial spring along the line between its two nodes (`*SPRING` with its stiffness).
    SpringA,
}

impl ElementType {
    /// Number of nodes the type takes.
    #[allow(clippy::match_same_arms)] // the solid elements keep their own block of arms
    pub fn node_count(self) -> usize {
        match self {
            ElementType::Mass | ElementType::Spring1 => 1,
            ElementType::B31
            | ElementType::B33
            | ElementType::T3D2
            | ElementType::Spring2
            | ElementType::SpringA => 2,
            ElementType::S3 | ElementType::B32 | ElementType::B32R => 3,
            ElementType::S4 | ElementType::S4R => 4,
            // solid elements
            ElementType::C3D4 => 4,
            ElementType::C3D6 => 6,
            ElementType::C3D8 | ElementType::C3D8I | ElementType::C3D8R => 8,
            ElementType::C3D10 => 10,
            ElementType::C3D15 => 15,
            ElementType::C3D20 | ElementType::C3D20R => 20,
            ElementType::S8R | ElementType::S8 => 8,
            ElementType::S6 => 6,
        }
    }

    /// The keyword as written in `.inp` files.
    pub fn name(self) -> &'static str {
        match self {
            ElementType::B31 => "B31",
            ElementType::B33 => "B33",
            ElementType::T3D2 => "T3D2",
            ElementType::Mass => "MASS",
            ElementType::Spring1 => "SPRING1",
            ElementType::Spring2 => "SPRING2",
            ElementType::S4 => "S4",
            ElementType::S4R => "S4R",
            ElementType::S3 => "S3",
            // solid elements
            ElementType::C3D4 => "C3D4",
            ElementType::C3D6 => "C3D6",
            ElementType::C3D8 => "C3D8",
            ElementType::C3D8I => "C3D8I",
            ElementType::C3D8R => "C3D8R",
            ElementType::C3D10 => "C3D10",
            ElementType::C3D15 => "C3D15",
            ElementType::C3D20 => "C3D20",
            ElementType::C3D20R => "C3D20R",
            ElementType::S8R => "S8R",
            ElementType::S8 => "S8",
            ElementType::S6 => "S6",
            ElementType::B32 => "B32",
            ElementType::B32R => "B32R",
            ElementType::SpringA => "SPRINGA",
        }
    }

    /// A 3-D solid (continuum) element: 3 DOFs per node, no rotations, `Property::Solid`.
    pub fn is_solid(self) -> bool {
        matches!(
            self,
            ElementType::C3D4
                | ElementType::C3D6
                | ElementType::C3D8
                | ElementType::C3D8I
                | ElementType::C3D8R
                | ElementType::C3D10
                | ElementType::C3D15
                | ElementType::C3D20
                | ElementType::C3D20R
        )
    }
}

/// An element: type, nodes (indices), the property it takes, initial axial stress.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    pub id: ElementId,
    pub kind: ElementType,
    pub nodes: Vec<NodeIdx>,
    /// Index into [`Model::properties`]; `None` until a section assigns one (an error at
    /// assembly if still `None`).
    pub property: Option<usize>,
    /// Initial axial stress σ₀ (Pa, tension positive) from `*INITIAL CONDITIONS, TYPE=STRESS`;
    /// the pretension is T = σ₀·A.
    pub prestress: Option<f64>,
    pub loc: SourceLoc,
}

/// A homogeneous boundary condition: the listed DOFs of a node are fixed (zero).
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    pub node: NodeIdx,
    pub dofs: Vec<Dof>,
    pub loc: SourceLoc,
}

/// How a link ties its dependent nodes to the master (`crate::assembly` eliminates the
/// dependent DOFs exactly: u_dependent = T u_master).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LinkKind {
    /// Rigid (`*RIGID BODY`, `*MPC` BEAM): all six DOFs follow the master's small rigid
    /// motion, u_s = u_m + θ_m × (x_s − x_m), θ_s = θ_m.
    Rigid,
    /// `*MPC` TIE: all six DOFs equal to the master's (no offset term).
    Tie,
    /// `*MPC` PIN: translations equal to the master's, rotations independent.
    Pin,
}

/// A rigid link or joint: `dependents` follow `master` (and, for a `*RIGID BODY` with
/// `ROT NODE`, the rotations of the body are the translations of `rot_node`).
#[derive(Debug, Clone, PartialEq)]
pub struct RigidLink {
    pub kind: LinkKind,
    pub master: NodeIdx,
    /// CalculiX `ROT NODE`: its ux uy uz are the rotations θx θy θz (rad) of the body; the
    /// master's own rotations then depend on it too.
    pub rot_node: Option<NodeIdx>,
    /// The dependent (slave) nodes, unique, without the master.
    pub dependents: Vec<NodeIdx>,
    /// What defined it, for messages: `*RIGID BODY` or `*MPC BEAM` etc.
    pub keyword: String,
    pub loc: SourceLoc,
}

/// How element mass matrices are formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MassFormulation {
    /// Consistent mass (default): upper-bound frequencies, best accuracy per element.
    #[default]
    Consistent,
    /// Lumped (diagonal) mass.
    Lumped,
}

/// A linear constraint Σ cᵢ·u(nodeᵢ, DOFᵢ) = 0 whose first term's DOF is eliminated
/// (dependent); the rest may be independent, supported, or dependent themselves (then
/// substituted; cycles are refused). A Nastran MPC, an RBE2/RBAR/RBE3 DOF, a support in a
/// rotated displacement system.
#[derive(Debug, Clone, PartialEq)]
pub struct Equation {
    pub terms: Vec<(NodeIdx, Dof, f64)>,
    /// What defined it, for messages (`MPC 100`, `RBE2 2106`, …).
    pub keyword: String,
    pub loc: SourceLoc,
}

/// What assembly does with a DOF that carries mass but no stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum UnstiffenedDofs {
    /// An error naming the DOFs (a mechanism): deckspec's default.
    #[default]
    Error,
    /// Constrained and reported (Nastran AUTOSPC = YES).
    Constrain,
    /// Kept: each such DOF is a 0 Hz mode (Nastran AUTOSPC = NO).
    Keep,
}

/// The frequency band of a `*FREQUENCY` request (Hz): the modes wanted lie at or above
/// `lower_hz` (0: no lower bound) and at or below `upper_hz` (`None`: no upper bound).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct FrequencyBand {
    pub lower_hz: f64,
    pub upper_hz: Option<f64>,
}

/// The whole model as read.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Model {
    pub nodes: Vec<Node>,
    pub elements: Vec<Element>,
    pub materials: Vec<Material>,
    pub properties: Vec<Property>,
    pub supports: Vec<Support>,
    /// Rigid links and joints (`*RIGID BODY`, `*MPC`), eliminated in assembly.
    pub links: Vec<RigidLink>,
    /// Node sets by upper-case name.
    pub nsets: BTreeMap<String, Vec<NodeIdx>>,
    /// Element sets by upper-case name.
    pub elsets: BTreeMap<String, Vec<ElemIdx>>,
    /// Number of modes asked for by `*FREQUENCY`, if any.
    pub modes_requested: Option<usize>,
    /// The frequency band of the `*FREQUENCY` request, when it gives one.
    pub frequency_band: Option<FrequencyBand>,
    pub mass_formulation: MassFormulation,
    /// Warnings met while reading (unknown keywords, coincident nodes, …).
    pub warnings: Vec<Diagnostic>,
    /// Linear constraint equations (Nastran MPC and rigid elements), eliminated in assembly.
    pub equations: Vec<Equation>,
    /// DOFs with mass and no stiffness: error (default), constrained or kept.
    pub unstiffened: UnstiffenedDofs,
    /// Frequency window of the modes returned (Hz): lower and upper bound (Nastran EIGRL
    /// V1/V2); modes outside it are dropped after the solve.
    pub frequency_window_hz: [Option<f64>; 2],
    /// Nodes that are scalar points (Nastran SPOINT): their one DOF is ux; they take no part
    /// in rigid-body motion.
    pub scalar_points: Vec<NodeIdx>,
    /// The preload of a prestressed modal analysis (issue #19): the loads of the linear
    /// `*STATIC` step a `*STEP, PERTURBATION` frequency step follows. When present,
    /// [`crate::modes::analyse`] computes the modes about its static state.
    pub preload: Option<LoadCase>,
    /// Instance-qualified names (`Mast-1.13`) of the nodes an `.inp` reader copied from
    /// parts, by internal [`NodeId`] (see `crate::input::inp`); empty for a flat deck.
    pub node_labels: BTreeMap<u64, String>,
    /// Likewise for elements, by internal [`ElementId`].
    pub element_labels: BTreeMap<u64, String>,
    /// Shell thickness at nodes (m), `*NODAL THICKNESS`: used by the shells whose
    /// `*SHELL SECTION` says NODAL THICKNESS.
    pub nodal_thickness: BTreeMap<NodeIdx, f64>,
    /// The nodes with local axes (`*TRANSFORM`), each with the transform as a reader says
    /// it (`*TRANSFORM, NSET=RING, TYPE=C at file:line`): their supports, equations and
    /// loads were read in those axes, but every output is global, which a project says.
    pub local_axes: BTreeMap<NodeIdx, String>,
}

impl Model {
    /// How messages name a node: `node Mast-1.13` (internal 2013) for a node copied from a
    /// part, else `node 13`.
    pub fn node_name(&self, id: NodeId) -> String {
        match self.node_labels.get(&id.0) {
            Some(l) => format!("node {l}"),
            None => id.to_string(),
        }
    }

    /// How messages name an element, as [`Model::node_name`].
    pub fn element_name(&self, id: ElementId) -> String {
        match self.element_labels.get(&id.0) {
            Some(l) => format!("element {l}"),
            None => id.to_string(),
        }
    }

    /// Index of the node with user id `id`.
    pub fn node_index(&self, id: u64) -> Option<NodeIdx> {
        self.nodes.iter().position(|n| n.id.0 == id)
    }

    /// The nodes of a set by name: a node set of [`Model::nsets`], or an id
    /// range `a:b` (the nodes whose ids lie in [a, b], in model order; Nastran ids are kept,
    /// so `"100:200"` names GRIDs 100 to 200). `None` when there is no such set, or no node in
    /// the range.
    pub fn node_set(&self, name: &str) -> Option<std::borrow::Cow<'_, [NodeIdx]>> {
        // Sets are stored by upper-case name (`.inp` names are case-insensitive): `Mast-1.Base`
        // is set MAST-1.BASE.
        if let Some(set) = self.nsets.get(name).or_else(|| self.nsets.get(&name.to_uppercase())) {
            return Some(std::borrow::Cow::Borrowed(set.as_slice()));
        }
        let (a, b) = name.split_once(':')?;
        let (a, b) = (a.trim().parse::<u64>().ok()?, b.trim().parse::<u64>().ok()?);
        let nodes: Vec<NodeIdx> =
            (0..self.nodes.len()).filter(|&n| (a..=b).contains(&self.nodes[n].id.0)).collect();
        (!nodes.is_empty()).then_some(std::borrow::Cow::Owned(nodes))
    }

    /// Largest extent of the model's bounding box (m), the length scale for tolerances.
    pub fn size(&self) -> f64 {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for n in &self.nodes {
            for k in 0..3 {
                lo[k] = lo[k].min(n.xyz[k]);
                hi[k] = hi[k].max(n.xyz[k]);
            }
        }
        (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max)
    }
}
