//! Output quantities of an FE modal analysis as modal coefficients for the spectral engine
//! ([`OutputCoefficients`]): relative nodal displacements and rotations, absolute nodal
//! accelerations, and the support reactions with the total base forces and overturning
//! moments.
//!
//! Section forces of beams and trusses come from the element's end forces f = K_e u_e
//! turned into the element frame (t, n1, n2): at end 1 the internal forces are −f₁, at end
//! 2 they are +f₂ (forces on the positive face of a cut; tension positive), so a cantilever
//! bent by a tip load shows the same sign of moment at both ends of an element.
//!
//! Reactions are the elastic forces the structure puts on its supports, r = K_sf q_f
//! (supported rows, free columns of K), so per mode c_ρ = K_sf φ_ρ. The inertia of masses
//! sitting on supported nodes (which move with the deck) and damping forces are not
//! included; for the total base force this equals −Σ Γ_ρ ω_ρ² x_ρ, the standard modal base
//! shear. With rigid links, K is the reduced TᵀKT, so a supported master of a rigid body
//! carries the forces of its dependents.
//!
//! Beam stresses (`element E end1 sxx`, `… end2 sxx`) are the nominal axial stresses at a
//! point (y, z) of a two-node beam's section, y along n1 and z along n2 measured from the
//! node line (the section origin of `*BEAM SECTION`: the centre of RECT, CIRC, PIPE and BOX,
//! the point `l` above the bottom face of I), from the end's section forces and the section's
//! A, I11, I22, I12 and centroid ([`beam_fibre_weights`]): for a section with principal axes
//! n1, n2 and its centroid on the node line σ = N/A + M_y z/I_yy − M_z y/I_zz, with M_y, M_z
//! the section moments about n1, n2 (the `section_force` components `my`, `mz`), I_yy = I11 =
//! ∫z² dA, I_zz = I22 = ∫y² dA; tension positive. The shear and torsion stresses are not
//! included (nominal stress; the hot spot is the fatigue request's SCF).
//!
//! Shell stresses (`element E top sxx`, …) are the membrane + bending stresses at the
//! element centroid on the bottom, mid and top surfaces, σxx σyy τxy in the element frame
//! (`crate::element::shell::stress`); each is linear in the modes. Von Mises is not: it
//! needs the cross-spectra of the three components, so it is not offered as an output.
//!
//! Solid stresses (`element E sxx`, …, `element E syz`) are the six stress components at the
//! centroid of a solid element in global axes (`crate::element::solid`).
//!
//! DOFs that depend on others through rigid links (`*RIGID BODY`, `*MPC`) are recovered
//! from their masters (u = T u_master) in every output.

use crate::element::ElementMatrices;
use crate::modal::{OutputCoefficients, Quantity};
use crate::model::{Dof, ElemIdx, Model, ModelError, NodeIdx};
use crate::modes::ModalAnalysis;

/// A nodal output: relative displacement/rotation or absolute acceleration of one DOF.
pub fn nodal(
    model: &Model,
    analysis: &ModalAnalysis,
    node: NodeIdx,
    dof: Dof,
    absolute_acceleration: bool,
) -> Result<OutputCoefficients, ModelError> {
    let n = &model.nodes[node];
    let name = format!("node {} {}", n.id.0, crate::assembly::dof_name(dof));
    if !analysis.topology.dofs.has_dof(node, dof) {
        return Err(ModelError::new(
            Some(&n.loc),
            Some(n.id.to_string()),
            format!(
                "has no {}: only solid elements reach it, and they carry no rotations (ask for ux, uy or uz)",
                crate::assembly::dof_name(dof)
            ),
        ));
    }
    let rotation = dof.index() >= 3;
    // A supported DOF moves with the base: zero relative motion; a DOF that depends on
    // others through a rigid link is recovered from its masters.
    let comb = analysis.topology.combination(node, dof);
    let modal: Vec<f64> = (0..analysis.modes.len())
        .map(|j| comb.iter().map(|&(i, c)| c * analysis.modes.phi[(i, j)]).sum())
        .collect();
    let direct = analysis.topology.rigid_body_influence_row(model, analysis.reference, node, dof);
    Ok(if absolute_acceleration {
        OutputCoefficients {
            name: format!("{name} absolute acceleration"),
            quantity: if rotation { Quantity::Rotation } else { Quantity::Acceleration },
            derivative: 2,
            modal,
            direct,
        }
    } else {
        OutputCoefficients {
            name,
            quantity: if rotation { Quantity::Rotation } else { Quantity::Displacement },
            derivative: 0,
            modal,
            direct: [0.0; 6],
        }
    })
}

/// Reaction coefficients: one output per supported DOF (`node N ux reaction`, …) followed by
/// the six totals about the base reference point (`base Fx`, …, `base Mz`).
pub fn reactions(model: &Model, analysis: &ModalAnalysis) -> Result<Vec<OutputCoefficients>, ModelError> {
    reactions_with(model, analysis, None)
}

/// [`reactions`] with the element stiffness the modes were solved with: `elements` (all of
/// them, in model order) for a prestressed analysis, whose K + K_σ carries part of the
/// reaction (a tensioned rope swinging pulls its support sideways by T θ); `None`: each
/// element's own [`crate::element::element_matrices`] (its initial stress included).
pub fn reactions_with(
    model: &Model,
    analysis: &ModalAnalysis,
    elements: Option<&[ElementMatrices]>,
) -> Result<Vec<OutputCoefficients>, ModelError> {
    let v = analysis.modes.len();
    let topo = &analysis.topology;
    // supported (node, dof) → row of K_sf φ
    let mut rows: std::collections::BTreeMap<(NodeIdx, usize), Vec<f64>> = Default::default();
    for s in &topo.dofs.supported {
        rows.insert((s.node, s.dof.index()), vec![0.0; v]);
    }
    // r = (TᵀKT)_sf q_f element by element: the reduced element matrix carries the forces of
    // rigid-link dependents to their (supported) masters.
    for e in 0..model.elements.len() {
        let crate::assembly::ElementReduction { t, free, cols } = topo.element_reduction(e);
        if !cols.iter().any(|&(n, d)| rows.contains_key(&(n, d.index()))) {
            continue;
        }
        let own;
        let mat: &ElementMatrices = if let Some(all) = elements {
            &all[e]
        } else {
            own = crate::element::element_matrices(model, e)?;
            &own
        };
        let k = match t {
            None => std::borrow::Cow::Borrowed(&mat.k),
            Some(t) => std::borrow::Cow::Owned(t.transpose() * &mat.k * t),
        };
        for (a, &(na, da)) in cols.iter().enumerate() {
            let Some(row) = rows.get_mut(&(na, da.index())) else { continue };
            for (b, j) in free.iter().enumerate() {
                let Some(j) = *j else { continue };
                let kab = k[(a, b)];
                if kab == 0.0 {
                    continue;
                }
                for (rho, r) in row.iter_mut().enumerate() {
                    *r += kab * analysis.modes.phi[(j, rho)];
                }
            }
        }
    }
    let mut out = Vec::new();
    let mut totals = vec![vec![0.0; v]; 6];
    let deps = topo.dofs.dependencies();
    for (&(node, d_own), row) in &rows {
        let dof = Dof::ALL[d_own];
        let n = &model.nodes[node];
        // a ROT NODE's translations are the rotations of its rigid body: their reactions are
        // moments
        let d = if deps.is_rot_node(node) && d_own < 3 { d_own + 3 } else { d_own };
        out.push(OutputCoefficients {
            name: format!("node {} {} reaction", n.id.0, crate::assembly::dof_name(dof)),
            quantity: if d < 3 { Quantity::Force } else { Quantity::Moment },
            derivative: 0,
            modal: row.clone(),
            direct: [0.0; 6],
        });
        // totals: forces add; moments about the reference point add r × F plus the moments
        let arm = [
            n.xyz[0] - analysis.reference[0],
            n.xyz[1] - analysis.reference[1],
            n.xyz[2] - analysis.reference[2],
        ];
        for rho in 0..v {
            let value = row[rho];
            if d < 3 {
                totals[d][rho] += value;
                let mut f = [0.0; 3];
                f[d] = value;
                totals[3][rho] += arm[1] * f[2] - arm[2] * f[1];
                totals[4][rho] += arm[2] * f[0] - arm[0] * f[2];
                totals[5][rho] += arm[0] * f[1] - arm[1] * f[0];
            } else {
                totals[d][rho] += value;
            }
        }
    }
    for (d, modal) in totals.into_iter().enumerate() {
        out.push(OutputCoefficients {
            name: format!("base {}", ["Fx", "Fy", "Fz", "Mx", "My", "Mz"][d]),
            quantity: if d < 3 { Quantity::Force } else { Quantity::Moment },
            derivative: 0,
            modal,
            direct: [0.0; 6],
        });
    }
    Ok(out)
}

/// Section forces at both ends of a beam (N, V1, V2, T, M1, M2 in the element frame, 12
/// outputs named `element E end1 N`, …; a B32/B32R gives 18, the middle node's six after
/// the ends': [`beam3_forces`]) or the axial force of a truss (`element E N`).
pub fn element_forces(
    model: &Model,
    analysis: &ModalAnalysis,
    e: ElemIdx,
) -> Result<Vec<OutputCoefficients>, ModelError> {
    use crate::model::{ElementType, Property};
    let el = &model.elements[e];
    if matches!(el.kind, ElementType::B32 | ElementType::B32R) {
        return beam3_forces(model, analysis, e);
    }
    let rotation = match (el.kind, el.property.and_then(|p| model.properties.get(p))) {
        (ElementType::B31 | ElementType::B33, Some(Property::Beam { n1, .. })) => {
            crate::element::transform::beam_frame(model, e, *n1)?.rotation()
        }
        (ElementType::B31 | ElementType::B33, Some(Property::Bar(bar))) => {
            let (xa, xb) = (model.nodes[el.nodes[0]].xyz, model.nodes[el.nodes[1]].xyz);
            crate::element::bar::bar_rotation(bar, xa, xb, model.size())
                .map_err(|msg| ModelError::new(Some(&el.loc), Some(el.id.to_string()), msg))?
        }
        (ElementType::T3D2, _) => {
            let axis = crate::element::transform::element_axis(model, e)?;
            // only the axial row is used for a truss
            nalgebra::Matrix3::from_rows(&[
                axis.t.transpose(),
                nalgebra::RowVector3::zeros(),
                nalgebra::RowVector3::zeros(),
            ])
        }
        _ => {
            return Err(ModelError::new(
                Some(&el.loc),
                Some(el.id.to_string()),
                format!("section forces are available for beams and trusses, not for {}", el.kind.name()),
            ));
        }
    };
    let mat = crate::element::element_matrices(model, e)?;
    let v = analysis.modes.len();
    // global end forces per mode: f = K_e u_e, u_e the mode's element DOFs
    let ndof = mat.k.nrows();
    let modal_u = element_modal_displacements(analysis, el, 6);
    let names = ["N", "V1", "V2", "T", "M1", "M2"];
    let mut out: Vec<Vec<f64>> = vec![vec![0.0; v]; 12];
    for rho in 0..v {
        let u = &modal_u[rho];
        let f: Vec<f64> = (0..ndof).map(|a| (0..ndof).map(|b| mat.k[(a, b)] * u[b]).sum()).collect();
        for end in 0..2 {
            let sign = if end == 0 { -1.0 } else { 1.0 };
            for block in 0..2 {
                let g = nalgebra::Vector3::new(
                    f[6 * end + 3 * block],
                    f[6 * end + 3 * block + 1],
                    f[6 * end + 3 * block + 2],
                );
                let l = rotation * g;
                for c in 0..3 {
                    out[6 * end + 3 * block + c][rho] = sign * l[c];
                }
            }
        }
    }
    let id = el.id.0;
    if el.kind == ElementType::T3D2 {
        return Ok(vec![OutputCoefficients {
            name: format!("element {id} N"),
            quantity: Quantity::Force,
            derivative: 0,
            modal: out.swap_remove(0),
            direct: [0.0; 6],
        }]);
    }
    Ok(out
        .into_iter()
        .enumerate()
        .map(|(i, modal)| OutputCoefficients {
            name: format!("element {id} end{} {}", i / 6 + 1, names[i % 6]),
            quantity: if i % 6 < 3 { Quantity::Force } else { Quantity::Moment },
            derivative: 0,
            modal,
            direct: [0.0; 6],
        })
        .collect())
}

/// Section forces of a B32/B32R beam (N, V1, V2, T, M1, M2 in the frame (t, n1, n2) of its
/// orientation at each point, [`crate::element::beam3_section_force_operator`]): 18 outputs
/// `element E end1 N` … `end1 M2`, `end2 …`, then `mid …` (the middle node), so that the
/// first twelve are ordered as a B31's. The ends as B31's (−f₁ and +f₃ of f = K u, forces on
/// the positive face of a cut); the middle from the section stiffness and the strains at the
/// two Barlow points, interpolated to the middle node.
fn beam3_forces(
    model: &Model,
    analysis: &ModalAnalysis,
    e: ElemIdx,
) -> Result<Vec<OutputCoefficients>, ModelError> {
    let s = crate::element::beam3_section_force_operator(model, e)?;
    let el = &model.elements[e];
    let modal_u = element_modal_displacements(analysis, el, 6);
    let names = ["N", "V1", "V2", "T", "M1", "M2"];
    let id = el.id.0;
    // operator rows: end 1, middle, end 2
    let order = [(0usize, "end1"), (2, "end2"), (1, "mid")];
    let mut out = Vec::with_capacity(18);
    for (slot, label) in order {
        for (c, name) in names.iter().enumerate() {
            let r = 6 * slot + c;
            out.push(OutputCoefficients {
                name: format!("element {id} {label} {name}"),
                quantity: if c < 3 { Quantity::Force } else { Quantity::Moment },
                derivative: 0,
                modal: modal_u.iter().map(|u| (0..u.len()).map(|j| s[(r, j)] * u[j]).sum()).collect(),
                direct: [0.0; 6],
            });
        }
    }
    Ok(out)
}

/// Weights w on an element end's section forces (N, V1, V2, T, M1, M2: the order of
/// [`element_forces`]) that give the nominal axial stress σ = Σ w_k F_k at the section point
/// `point_m` = (y, z) from the node line (m), for the section `sec` in the axes (n1, n2).
///
/// With the centroid c = (c1, c2) off the node line, the moments about the centroid are
/// M1c = M1 − c2 N and M2c = M2 + c1 N (the node-line forces moved to the centroid). A linear
/// σ = N/A + a z' + b y' about the centroid (y' = y − c1, z' = z − c2) whose resultants on
/// the positive face are N = ∫σ dA, M1 = ∫σ z' dA and M2 = −∫σ y' dA gives
/// [I11 I12; I12 I22] (a, b) = (M1c, −M2c), so, with Δ = I11 I22 − I12²,
/// σ = N/A + [(M1c I22 + M2c I12) z' − (M2c I11 + M1c I12) y']/Δ; for I12 = 0 and c = 0,
/// σ = N/A + M1 z/I11 − M2 y/I22.
pub fn beam_fibre_weights(sec: &crate::element::section::SectionProps, point_m: [f64; 2]) -> [f64; 6] {
    let [c1, c2] = sec.centroid;
    let (y, z) = (point_m[0] - c1, point_m[1] - c2);
    let det = sec.i11 * sec.i22 - sec.i12 * sec.i12;
    let g1 = (z * sec.i22 - y * sec.i12) / det;
    let g2 = (z * sec.i12 - y * sec.i11) / det;
    [1.0 / sec.area - c2 * g1 + c1 * g2, 0.0, 0.0, 0.0, g1, g2]
}

/// The section of beam element `e` for its nominal stress at `point_m` (y, z from the node
/// line, m), checked: a two-node beam (B31, B33) with a `*BEAM SECTION` or `*BEAM GENERAL
/// SECTION`, and the point inside the section's outer outline (RECT and BOX: |y| ≤ a/2,
/// |z| ≤ b/2; CIRC and PIPE: y² + z² ≤ r²; I: |y| ≤ max(b1, b2)/2, −l ≤ z ≤ h − l, to 1e-9
/// of the section's size; a GENERAL section has no outline and is not checked). The error
/// is a sentence naming the element, for the caller to locate.
pub fn beam_stress_section(
    model: &Model,
    e: ElemIdx,
    point_m: [f64; 2],
) -> Result<crate::element::section::SectionProps, String> {
    use crate::element::section::{section_props, shape_name};
    use crate::model::{ElementType, Property, SectionShape};
    let el = &model.elements[e];
    let id = el.id.0;
    match el.kind {
        ElementType::B31 | ElementType::B33 => {}
        ElementType::T3D2 => {
            return Err(format!(
                "element {id} is a truss (T3D2): it has no bending section (I); its axial force is quantity \
                 = \"section_force\", component = \"n\""
            ));
        }
        other => {
            return Err(format!(
                "element {id} is {}: beam stresses are available for two-node beams (B31, B33) with a *BEAM \
                 SECTION or *BEAM GENERAL SECTION",
                other.name()
            ));
        }
    }
    let shape = match el.property.and_then(|p| model.properties.get(p)) {
        Some(Property::Beam { shape, .. }) => shape,
        Some(Property::Bar(_)) => {
            return Err(format!(
                "element {id} has a Nastran bar or beam property: beam_stress reads the A and I of a *BEAM \
                 SECTION or *BEAM GENERAL SECTION only; ask for its section forces (quantity = \
                 \"section_force\")"
            ));
        }
        _ => return Err(format!("element {id} has no *BEAM SECTION or *BEAM GENERAL SECTION (no A, I)")),
    };
    // ν enters only the shear areas, which the nominal axial stress does not use.
    let sec = section_props(shape, 0.0)
        .map_err(|m| format!("element {id}: beam section {}: {m}", shape_name(shape)))?;
    let [y, z] = point_m;
    let outside = |outline: String, inside: bool| {
        if inside {
            Ok(())
        } else {
            Err(format!(
                "point [y, z] = [{y}, {z}] m lies outside the {} section of element {id} ({outline}); y is \
                 along n1, z along n2, from the node line, in metres",
                shape_name(shape)
            ))
        }
    };
    let slack = |size: f64| 1e-9 * size;
    match *shape {
        SectionShape::Rect { a, b } | SectionShape::Box { a, b, .. } => {
            let s = slack(a.max(b));
            outside(
                format!("|y| ≤ a/2 = {} m, |z| ≤ b/2 = {} m", metres(a / 2.0), metres(b / 2.0)),
                y.abs() <= a / 2.0 + s && z.abs() <= b / 2.0 + s,
            )?;
        }
        SectionShape::Circ { r } | SectionShape::Pipe { r, .. } => {
            outside(format!("y² + z² ≤ r², r = {r} m"), y.hypot(z) <= r + slack(r))?;
        }
        SectionShape::I { l, h, b1, b2, .. } => {
            let (w, s) = (b1.max(b2), slack(h.max(b1).max(b2)));
            outside(
                format!(
                    "|y| ≤ max(b1, b2)/2 = {} m, −l ≤ z ≤ h − l: {} ≤ z ≤ {} m",
                    metres(w / 2.0),
                    metres(-l),
                    metres(h - l)
                ),
                y.abs() <= w / 2.0 + s && z >= -l - s && z <= h - l + s,
            )?;
        }
        SectionShape::General { .. } => {}
    }
    Ok(sec)
}

/// A length (m) for a message, to the nanometre: `0.2`, not the `0.19999999999999998` of
/// 0.3 − 0.1.
fn metres(x: f64) -> String {
    let s = format!("{x:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// Nominal axial stresses of beam element `e` at the section point `point_m` (y, z from the
/// node line along n1, n2, m) at both ends: `element E end1 sxx`, `element E end2 sxx` (Pa),
/// each the combination [`beam_fibre_weights`] of that end's [`element_forces`], so linear in
/// the modes like any other output.
pub fn beam_stresses(
    model: &Model,
    analysis: &ModalAnalysis,
    e: ElemIdx,
    point_m: [f64; 2],
) -> Result<Vec<OutputCoefficients>, ModelError> {
    let el = &model.elements[e];
    let sec = beam_stress_section(model, e, point_m)
        .map_err(|m| ModelError::new(Some(&el.loc), Some(el.id.to_string()), m))?;
    let w = beam_fibre_weights(&sec, point_m);
    let forces = element_forces(model, analysis, e)?;
    let id = el.id.0;
    Ok((0..2)
        .map(|end| OutputCoefficients {
            name: format!("element {id} end{} sxx", end + 1),
            quantity: Quantity::Stress,
            derivative: 0,
            modal: (0..analysis.modes.len())
                .map(|rho| (0..6).map(|k| w[k] * forces[6 * end + k].modal[rho]).sum())
                .collect(),
            direct: [0.0; 6],
        })
        .collect())
}

/// Per mode, the element's global DOF vector (`dofs_per_node` = 6 per node, or 3 for a
/// solid; nodes in element order) of the mode shape: u_e = Σ c·φ_i over each DOF's
/// combination of free DOFs (constrained and dependent DOFs included).
fn element_modal_displacements(
    analysis: &ModalAnalysis,
    el: &crate::model::Element,
    dofs_per_node: usize,
) -> Vec<Vec<f64>> {
    let map: Vec<Vec<(usize, f64)>> = el
        .nodes
        .iter()
        .flat_map(|&n| Dof::ALL[..dofs_per_node].iter().map(move |&d| (n, d)))
        .map(|(n, d)| analysis.topology.combination(n, d))
        .collect();
    (0..analysis.modes.len())
        .map(|rho| {
            map.iter().map(|comb| comb.iter().map(|&(i, c)| c * analysis.modes.phi[(i, rho)]).sum()).collect()
        })
        .collect()
}

/// Shell stresses at the centroid of shell element `e`: nine outputs `element E bottom sxx`,
/// `… bottom syy`, `… bottom txy`, then `mid …`, `top …` (Pa, element frame; see
/// [`crate::element::shell::stress`]).
pub fn shell_stresses(
    model: &Model,
    analysis: &ModalAnalysis,
    e: ElemIdx,
) -> Result<Vec<OutputCoefficients>, ModelError> {
    use crate::element::shell::stress::{COMPONENTS, SURFACES};
    let s = crate::element::shell_stress_operator(model, e)?;
    let el = &model.elements[e];
    let modal_u = element_modal_displacements(analysis, el, 6);
    let v = analysis.modes.len();
    let mut out: Vec<Vec<f64>> = vec![vec![0.0; v]; 9];
    for rho in 0..v {
        let u = &modal_u[rho];
        for (r, o) in out.iter_mut().enumerate() {
            o[rho] = (0..u.len()).map(|j| s[(r, j)] * u[j]).sum();
        }
    }
    let id = el.id.0;
    Ok(out
        .into_iter()
        .enumerate()
        .map(|(i, modal)| OutputCoefficients {
            name: format!("element {id} {} {}", SURFACES[i / 3], COMPONENTS[i % 3]),
            quantity: Quantity::Stress,
            derivative: 0,
            modal,
            direct: [0.0; 6],
        })
        .collect())
}

/// Solid stresses at the centroid of solid element `e`: six outputs `element E sxx`,
/// `… syy`, `… szz`, `… sxy`, `… sxz`, `… syz` (Pa, global axes; see
/// [`crate::element::solid::stress_operator`]).
pub fn solid_stresses(
    model: &Model,
    analysis: &ModalAnalysis,
    e: ElemIdx,
) -> Result<Vec<OutputCoefficients>, ModelError> {
    use crate::element::solid::STRESS_COMPONENTS;
    let s = crate::element::solid_stress_operator(model, e)?;
    let el = &model.elements[e];
    let modal_u = element_modal_displacements(analysis, el, 3);
    let id = el.id.0;
    Ok(STRESS_COMPONENTS
        .iter()
        .enumerate()
        .map(|(r, name)| OutputCoefficients {
            name: format!("element {id} {name}"),
            quantity: Quantity::Stress,
            derivative: 0,
            modal: modal_u.iter().map(|u| (0..u.len()).map(|j| s[(r, j)] * u[j]).sum()).collect(),
            direct: [0.0; 6],
        })
        .collect())
}
