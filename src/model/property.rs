//! The properties elements take: beam sections and their shapes, bar, plate and matrix
//! properties, and how each lumps or distributes its mass.

use super::{Dof, MatIdx, SourceLoc};

/// Beam cross-section shapes (`*BEAM SECTION, SECTION=…`), dimensions in m, with the
/// CalculiX/Abaqus meaning of each data-line entry. Local axis 1 is the orientation
/// vector n1, local axis 2 is n2 = t × n1.
#[derive(Debug, Clone, PartialEq)]
pub enum SectionShape {
    /// Solid rectangle: `a` along n1, `b` along n2.
    Rect { a: f64, b: f64 },
    /// Solid circle of radius `r`.
    Circ { r: f64 },
    /// Thin/thick-walled pipe: outer radius `r`, wall thickness `t`.
    Pipe { r: f64, t: f64 },
    /// Hollow rectangle: outer `a` along n1, `b` along n2, wall thicknesses t1..t4
    /// (Abaqus order: t1 at +n1 side... as documented by the reader).
    Box { a: f64, b: f64, t: [f64; 4] },
    /// I-section (Abaqus: l, h, b1, b2, t1, t2, t3): offset `l` of the origin from the
    /// bottom flange, height `h` along n2, bottom flange width `b1` and top flange width `b2`
    /// along n1, flange thicknesses t1 (bottom), t2 (top) and web thickness t3.
    I { l: f64, h: f64, b1: f64, b2: f64, t1: f64, t2: f64, t3: f64 },
    /// `*BEAM GENERAL SECTION` values: A, I11, I12, I22, J (m², m⁴).
    General { area: f64, i11: f64, i12: f64, i22: f64, j: f64 },
}

/// How an element gets its properties.
#[derive(Debug, Clone, PartialEq)]
pub enum Property {
    /// `*BEAM SECTION` / `*BEAM GENERAL SECTION`.
    Beam {
        material: MatIdx,
        shape: SectionShape,
        /// Orientation vector n1 in global axes, as given (not yet normalised or
        /// orthogonalised against the beam axis).
        n1: [f64; 3],
        loc: SourceLoc,
    },
    /// `*SOLID SECTION` on truss elements: cross-section area (m²).
    Truss {
        material: MatIdx,
        area: f64,
        /// Declared as a cable: it must carry a positive pretension in a modal step.
        cable: bool,
        loc: SourceLoc,
    },
    /// `*MASS`: point mass (kg), with optional `*ROTARY INERTIA` (kg·m²) I11 I22 I33 I12 I13 I23
    /// about global axes.
    Mass { mass: f64, rotary: Option<[f64; 6]>, loc: SourceLoc },
    /// `*SPRING`: stiffness (N/m or N·m/rad) between DOF `dof1` of node 1 and `dof2` of node 2
    /// (SPRING2) or to ground (SPRING1, `dof2` unused).
    Spring { dof1: Dof, dof2: Option<Dof>, stiffness: f64, loc: SourceLoc },
    /// `*SHELL SECTION`: thickness (m) and offset (fraction of thickness, 0 = mid-surface).
    /// With `nodal_thickness` (`*SHELL SECTION, NODAL THICKNESS`) the thickness at each node
    /// is [`crate::model::Model::nodal_thickness`]'s, interpolated over the element (S8, S8R,
    /// S6); `thickness` is then the section line's, unused, as in CalculiX.
    Shell { material: MatIdx, thickness: f64, offset: f64, nodal_thickness: bool, loc: SourceLoc },
    /// Stiffness and mass given as matrices in global axes, 6 DOFs per node of the element
    /// (a Nastran CONM1/CONM2 point mass with offset and inertia, a scalar spring or mass
    /// CELAS/CMASS on DOFs of a displacement system, a CBUSH): see [`MatrixProperty`].
    Matrix(Box<MatrixProperty>),
    /// A bar, beam or rod given by its section constants, Nastran style (CBAR/PBAR,
    /// CBEAM/PBEAM, CROD/PROD, …): see [`BarProperty`].
    Bar(Box<BarProperty>),
    /// A shell given Nastran style (PSHELL): see [`PlateProperty`].
    Plate(Box<PlateProperty>),
    /// `*SOLID SECTION` on solid elements (C3D…): the material alone (isotropic `*ELASTIC`
    /// and `*DENSITY`); issue #18.
    Solid { material: MatIdx, loc: SourceLoc },
    // Issue #18 (quadratic shells and beams, axial spring).
    /// `*SPRING` on SPRINGA elements: axial stiffness (N/m) along the line between the nodes.
    AxialSpring { stiffness: f64, loc: SourceLoc },
}

/// Element matrices given directly (global axes, 6 DOFs per node in element node order,
/// column-major, `6n × 6n`; an empty vector is a zero matrix).
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixProperty {
    /// Stiffness (N/m, N, N·m/rad blocks).
    pub k: Vec<f64>,
    /// Mass (kg, kg·m, kg·m² blocks).
    pub m: Vec<f64>,
    /// The card that defined it, for messages (`CONM2`, `CELAS2`, …).
    pub card: String,
    pub loc: SourceLoc,
}

/// Section constants at one end of a bar (Nastran element axes: x from end A to end B, y
/// along the orientation vector orthogonalised, z = x × y; plane 1 is x–y, plane 2 x–z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarSection {
    /// Area A (m²).
    pub area: f64,
    /// I1 = ∫y² dA (m⁴): bending in plane 1 (deflection along y).
    pub i1: f64,
    /// I2 = ∫z² dA (m⁴): bending in plane 2 (deflection along z).
    pub i2: f64,
    /// I12 = ∫yz dA (m⁴).
    pub i12: f64,
    /// Torsion constant J (m⁴); 0 = no torsional stiffness.
    pub j: f64,
    /// Shear stiffness factor K1 (shear along y, plane 1): shear area K1·A; `None` = rigid in
    /// shear (no shear flexibility).
    pub k1: Option<f64>,
    /// K2, likewise for plane 2 (shear along z).
    pub k2: Option<f64>,
    /// Non-structural mass per unit length (kg/m).
    pub nsm: f64,
    /// Torsional mass moment per unit length over ρ (m⁴): the polar moment whose ρ·Ip·L
    /// enters the mass where the element's mass rule takes torsional inertia.
    pub polar: f64,
    /// Non-structural mass moment of inertia per unit length about the axis (kg·m²/m,
    /// PBEAM NSI), added to ρ·Ip where torsional inertia is taken.
    pub nsi: f64,
}

/// How a bar's mass is formed (as Nastran forms it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BarMass {
    /// Half of (ρA + NSM)·L on each end's three translations (CBAR, CROD lumped).
    LumpedTranslational,
    /// As `LumpedTranslational`, plus half of ρ·Ip·L on each end's torsional rotation
    /// (CBEAM lumped).
    LumpedWithTorsion,
    /// Coupled: cubic (Hermite) lateral and linear axial translational mass of ρA + NSM, no
    /// rotary inertia (CBAR with PARAM,COUPMASS,1).
    CoupledBar,
    /// As `CoupledBar`, plus the linear torsional mass of ρ·Ip (CBEAM with
    /// PARAM,COUPMASS,1).
    CoupledBeam,
    /// Coupled rod: linear shape functions for all three translations (CROD/CONROD/CTUBE
    /// with PARAM,COUPMASS,1), no rotary inertia.
    CoupledRod,
}

/// A Nastran-style line element: explicit section constants (constant or tapered),
/// orientation, rigid end offsets, pin flags, non-structural mass and the mass rule of the
/// card. Computed by `crate::element::bar`.
#[derive(Debug, Clone, PartialEq)]
pub struct BarProperty {
    pub material: MatIdx,
    /// Shear modulus G (Pa) as the material gives it (MAT1 G, or completed from E and ν).
    pub shear_modulus: f64,
    /// Section at end A.
    pub end_a: BarSection,
    /// Further stations of a varying section (tapered PBEAM/PBEAML): (ξ = x/L, section) with
    /// 0 < ξ₁ < … ≤ 1, the constants varying linearly between neighbouring stations (end A
    /// at ξ = 0); empty = uniform. A last station below ξ = 1 holds to end B.
    pub stations: Vec<(f64, BarSection)>,
    /// Orientation vector v in global axes (not normalised); ignored for rods.
    pub v: [f64; 3],
    /// Rigid offsets from the grid points to the ends A and B, global axes (m).
    pub offset_a: [f64; 3],
    pub offset_b: [f64; 3],
    /// Pin flags (released DOFs at ends A and B in element axes): bit k = component k+1.
    pub pins: [u8; 2],
    /// A rod (axial and torsion only; no bending or shear).
    pub rod: bool,
    pub mass: BarMass,
    /// The card that defined it (`CBAR`, `CBEAM`, `CROD`, `CONROD`, `CTUBE`).
    pub card: String,
    pub loc: SourceLoc,
}

/// How a plate's mass is formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlateMass {
    /// Equal shares of (ρt + NSM)·area on the corners' three translations (Nastran's lumped
    /// CQUAD4/CTRIA3 mass), carried to the grids through the offset.
    Lumped,
}

/// A Nastran-style shell (PSHELL on CQUAD4/CTRIA3), computed by `crate::element::plate`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateProperty {
    /// Membrane material (MID1).
    pub material: MatIdx,
    /// Thickness T (m).
    pub thickness: f64,
    /// Bending as well as membrane (MID2 given); `false` = membrane only: no bending,
    /// transverse shear or drilling stiffness.
    pub bending: bool,
    /// Non-structural mass per unit area (kg/m²).
    pub nsm: f64,
    /// Offset of the mid-surface from the grids along the element normal (m) (ZOFFS).
    pub z_offset: f64,
    pub mass: PlateMass,
    pub card: String,
    pub loc: SourceLoc,
}
