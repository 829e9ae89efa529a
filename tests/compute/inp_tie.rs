//! `*TIE` between element-face surfaces (issue #17 item 5): two C3D8 blocks meshed
//! differently across a plane interface, the slave nodes tied to the master faces by exact
//! equations u_s = Σ N_i(ξ, η) u_i (no penalty). Checked: the equations themselves (one per
//! translation, coefficients the face's shape functions at the projection), rigid-body modes
//! of a free tied assembly (six; four with ADJUST=NO across a gap: the control that shows
//! the adjustment matters), the patch test (exact on a nested interface; its error on a
//! non-nested one, which node-to-surface ties do not pass exactly), a tied cantilever
//! against conforming meshes, and the warnings and refusals with their exact messages.

use crate::common::modal;
use deckspec::input::parse_inp_str;
use deckspec::model::Model;
use std::fmt::Write as _;

/// A box of C3D8 cells over [x0, x1] × [0, b] × [0, h]: node ids from `n0`, element ids from
/// `e0`, node (i, j, k) is n0 + i + (nx + 1)(j + (ny + 1)k). Local ξ, η, ζ along x, y, z, so
/// face S4 is the x = x1 face and S6 the x = x0 face.
struct Block {
    kind: &'static str,
    n0: u64,
    e0: u64,
    x: [f64; 2],
    cells: [usize; 3],
}

const B: f64 = 0.1;
const H: f64 = 0.15;

impl Block {
    fn node(&self, i: usize, j: usize, k: usize) -> u64 {
        let [nx, ny, _] = self.cells;
        self.n0 + (i + (nx + 1) * (j + (ny + 1) * k)) as u64
    }

    fn xyz(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        let [nx, ny, nz] = self.cells;
        let t = i as f64 / nx as f64;
        [self.x[0] + t * (self.x[1] - self.x[0]), B * j as f64 / ny as f64, H * k as f64 / nz as f64]
    }

    /// `*NODE` and `*ELEMENT` lines, elements in element set `set`.
    fn write(&self, out: &mut String, set: &str) {
        let [nx, ny, nz] = self.cells;
        out.push_str("*NODE, NSET=NALL\n");
        for k in 0..=nz {
            for j in 0..=ny {
                for i in 0..=nx {
                    let p = self.xyz(i, j, k);
                    writeln!(out, "{}, {:?}, {:?}, {:?}", self.node(i, j, k), p[0], p[1], p[2])
                        .expect("write");
                }
            }
        }
        writeln!(out, "*ELEMENT, TYPE={}, ELSET={set}", self.kind).expect("write");
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let n = |a, b, c| self.node(i + a, j + b, k + c);
                    writeln!(
                        out,
                        "{}, {}, {}, {}, {}, {}, {}, {}, {}",
                        self.elem(i, j, k),
                        n(0, 0, 0),
                        n(1, 0, 0),
                        n(1, 1, 0),
                        n(0, 1, 0),
                        n(0, 0, 1),
                        n(1, 0, 1),
                        n(1, 1, 1),
                        n(0, 1, 1)
                    )
                    .expect("write");
                }
            }
        }
    }

    fn elem(&self, i: usize, j: usize, k: usize) -> u64 {
        let [nx, ny, _] = self.cells;
        self.e0 + (i + nx * (j + ny * k)) as u64
    }

    /// The element surface of the cells at i = `i` (face `face`).
    fn surface(&self, out: &mut String, name: &str, i: usize, face: &str) {
        let [_, ny, nz] = self.cells;
        writeln!(out, "*SURFACE, NAME={name}").expect("write");
        for k in 0..nz {
            for j in 0..ny {
                writeln!(out, "{}, {face}", self.elem(i, j, k)).expect("write");
            }
        }
    }
}

/// Two blocks along x, A over [0, xa] (master, its S4 faces) and B over [xa + gap, L]
/// (slave, its S6 faces), with `tie` the *TIE lines and `rest` what follows (supports, step).
fn deck(
    a: [usize; 3],
    b: [usize; 3],
    length: f64,
    gap: f64,
    tie: &str,
    rest: &str,
) -> (String, Block, Block) {
    let xa = 0.5 * length;
    let ba = Block { kind: "C3D8", n0: 1, e0: 1, x: [0.0, xa], cells: a };
    let bb = Block { kind: "C3D8", n0: 10_001, e0: 10_001, x: [xa + gap, length], cells: b };
    let mut s = String::from("*HEADING\ntwo tied blocks\n");
    ba.write(&mut s, "EA");
    bb.write(&mut s, "EB");
    ba.surface(&mut s, "MA", a[0] - 1, "S4");
    bb.surface(&mut s, "SB", 0, "S6");
    s.push_str("*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850.\n");
    s.push_str("*SOLID SECTION, ELSET=EA, MATERIAL=STEEL\n*SOLID SECTION, ELSET=EB, MATERIAL=STEEL\n");
    s.push_str(tie);
    s.push_str(rest);
    (s, ba, bb)
}

const TIE: &str = "*TIE, NAME=T1\nSB, MA\n";
const FREQ: &str = "*STEP\n*FREQUENCY\n10\n*END STEP\n";

fn model(text: &str) -> Model {
    parse_inp_str(text, "tie.inp").unwrap_or_else(|e| panic!("{e}"))
}

/// The warnings of the ties (the interface nodes of the two meshes also coincide, which is
/// a warning of its own).
fn tie_warnings(m: &Model) -> Vec<String> {
    m.warnings
        .iter()
        .filter(|w| w.entity.as_deref().is_some_and(|e| e.starts_with("*TIE")))
        .map(ToString::to_string)
        .collect()
}

/// The 1-based number of the first line of `text` that starts with `start`.
fn line_of(text: &str, start: &str) -> usize {
    1 + text.lines().position(|l| l.starts_with(start)).unwrap_or_else(|| panic!("no line {start}"))
}

fn err(text: &str) -> String {
    match parse_inp_str(text, "bad.inp") {
        Ok(_) => panic!("must fail:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// Each slave node on the interface gets one equation per translation, u_s − Σ N_i u_i = 0,
/// whose coefficients are the bilinear face's shape functions at the node: they sum to one
/// and interpolate the node's position exactly (to rounding, 1e-15 m on a 0.1 m face).
#[test]
fn each_slave_node_is_tied_by_the_shape_functions_of_its_master_face() {
    let (text, _, bb) = deck([2, 2, 2], [2, 3, 3], 1.0, 0.0, TIE, FREQ);
    let m = model(&text);
    assert!(tie_warnings(&m).is_empty(), "{:?}", m.warnings);
    // 4 × 4 slave nodes, three translations each
    assert_eq!(m.equations.len(), 48);
    for eq in &m.equations {
        assert_eq!(eq.keyword, "*TIE T1");
        let (s, d, c) = eq.terms[0];
        assert_eq!(c, 1.0);
        assert!(m.nodes[s].id.0 >= bb.n0);
        let sum: f64 = eq.terms[1..].iter().map(|t| -t.2).sum();
        assert!((sum - 1.0).abs() < 1e-14, "Σ N = {sum}");
        let mut x = [0.0; 3];
        for &(n, e, c) in &eq.terms[1..] {
            assert_eq!(e, d);
            assert!(m.nodes[n].id.0 < bb.n0, "master nodes are block A's");
            for k in 0..3 {
                x[k] -= c * m.nodes[n].xyz[k];
            }
        }
        for k in 0..3 {
            assert!((x[k] - m.nodes[s].xyz[k]).abs() < 1e-15, "{x:?} vs {:?}", m.nodes[s].xyz);
        }
    }
}

/// A free tied assembly keeps its six rigid-body modes (the ties reproduce linear fields),
/// the seventh mode well above them. Across a gap of 1e-4 m (inside the default tolerance
/// of 2.5 % of √(area)/3 ≈ 5.1e-4 m) ADJUST=YES moves the slave nodes onto the master
/// faces and keeps six. A uniform gap keeps six even with ADJUST=NO (the slave block
/// rotates with the master and translates by θ × gap); one slave node off the plane by 1e-4
/// m with ADJUST=NO is tied where it is, so a rotation about an in-plane axis no longer
/// satisfies its u_s = Σ N_i u_i and only four remain (the rotation about the interface's
/// normal and the three translations): the control that shows the rigid rotations are a
/// property of ties onto the face, checked by the solver and not assumed.
#[test]
fn a_free_tied_assembly_keeps_its_six_rigid_body_modes() {
    let (text, ..) = deck([3, 2, 2], [3, 3, 3], 0.6, 0.0, TIE, FREQ);
    let a = modal(&model(&text), 8);
    assert_eq!(a.modes.rigid, 6, "{:?}", &a.modes.lambda[..8]);
    assert!(a.frequency_hz(6) > 100.0, "{}", a.frequency_hz(6));
    let (gapped, _, bb) = deck([3, 2, 2], [3, 3, 3], 0.6, 1e-4, TIE, FREQ);
    let m = model(&gapped);
    let moved = m.nodes.iter().find(|n| n.id.0 == bb.node(0, 1, 1)).expect("write");
    assert_eq!(moved.xyz[0], 0.3, "ADJUST=YES moves the slave node onto x = 0.3");
    assert_eq!(modal(&m, 8).modes.rigid, 6);
    let (no_adjust, ..) = deck([3, 2, 2], [3, 3, 3], 0.6, 0.0, "*TIE, NAME=T1, ADJUST=NO\nSB, MA\n", FREQ);
    let id = bb.node(0, 1, 1);
    let bumped = no_adjust.replace(&format!("\n{id}, 0.3, "), &format!("\n{id}, 0.3001, "));
    assert_ne!(bumped, no_adjust);
    let a = modal(&model(&bumped), 8);
    assert_eq!(a.modes.rigid, 4, "{:?}", &a.modes.lambda[..8]);
}

/// The patch test, as a residual: u = E x (E a full constant gradient) is in the tied space
/// (the ties reproduce linear fields), and the static solution with u prescribed on the
/// outer surface is that field iff the reduced internal forces r = Tᵀ K T u vanish at every
/// DOF off the outer surface (interior and interface nodes). r is computed on the assembled
/// free-free system. Node-to-surface ties pass it exactly when the master's interface
/// shape functions lie in the slave mesh's interpolation space: the slave here is the
/// master mesh refined by two (2 × 2 faces against 4 × 4), and r is rounding (measured
/// 2.6e-15 of the boundary forces; bound 1e-12). On a non-nested interface (2 × 2 against
/// 3 × 3) they do not pass it exactly, as is known of node-to-segment ties: the master's
/// nodal forces ∫N_j t dA are not those its slaves' equations carry over,
/// Σ_s N_j(x_s) ∫N_s t dA (for the middle node of a 2 × 2 master face against 3 × 3 slaves,
/// (4/9)² against (1/2)² of the face's force); measured 7.0e-2, asserted between 1e-3 and
/// 0.2 so that a change shows. CalculiX's *TIE is the same node-to-surface equations.
#[test]
fn a_uniform_strain_passes_a_nested_tied_interface_exactly() {
    let grad = [[1e-4, 2e-5, -3e-5], [2e-5, -5e-5, 1e-5], [-3e-5, 1e-5, 8e-5]];
    let field =
        |x: [f64; 3]| -> [f64; 3] { std::array::from_fn(|r| (0..3).map(|c| grad[r][c] * x[c]).sum()) };
    let residual = |a: [usize; 3], b: [usize; 3]| -> f64 {
        let outer = |x: [f64; 3]| {
            let e = 1e-12;
            x[0] < e || x[0] > 1.0 - e || x[1] < e || x[1] > B - e || x[2] < e || x[2] > H - e
        };
        let (text, ..) = deck(a, b, 1.0, 0.0, TIE, FREQ);
        let m = model(&text);
        let an = modal(&m, 7);
        let owners = &an.topology.dofs.owners;
        let u: Vec<f64> = owners.iter().map(|o| field(m.nodes[o.node].xyz)[o.dof.index()]).collect();
        let mut r = vec![0.0; u.len()];
        deckspec::assembly::sym_upper_mul(&an.system.k, &u, &mut r);
        let (mut inner, mut boundary) = (0.0f64, 0.0f64);
        for (o, ri) in owners.iter().zip(&r) {
            if outer(m.nodes[o.node].xyz) {
                boundary = boundary.max(ri.abs());
            } else {
                inner = inner.max(ri.abs());
            }
        }
        inner / boundary
    };
    let nested = residual([2, 2, 2], [2, 4, 4]);
    assert!(nested < 1e-12, "nested: {nested:e}");
    let other = residual([2, 2, 2], [2, 3, 3]);
    assert!(other > 1e-3 && other < 0.2, "non-nested: {other:e}");
}

/// A slave node farther from the master surface than the tolerance is not tied, with a
/// warning naming it; a supported slave DOF is not tied, with a warning (as CalculiX does).
#[test]
fn untied_slave_nodes_and_supported_slave_dofs_are_named_in_warnings() {
    let (_, _, bb) = deck([1, 1, 1], [1, 1, 1], 1.0, 0.0, "", "");
    let (near, far) = (bb.node(0, 0, 0), bb.node(1, 0, 0));
    let tie = format!("*SURFACE, NAME=SN, TYPE=NODE\n{near}\n{far}\n*TIE, NAME=T1\nSN, MA\n");
    let (text, ..) = deck([1, 1, 1], [1, 1, 1], 1.0, 0.0, &tie, FREQ);
    let l = line_of(&text, "*TIE");
    assert_eq!(
        tie_warnings(&model(&text)),
        [format!(
            "tie.inp:{l}:1: warning: *TIE T1: 1 of the 2 nodes of slave surface SN is farther than the position \
             tolerance (1.0206207261596574e-3 m) from master surface MA and not tied (as CalculiX does): node {far}"
        )]
    );
    let rest = format!("*BOUNDARY\n{near}, 1, 3\n{FREQ}");
    let (text, ..) = deck([1, 1, 1], [1, 1, 1], 1.0, 0.0, TIE, &rest);
    let l = line_of(&text, "*TIE");
    assert_eq!(
        tie_warnings(&model(&text)),
        [format!(
            "tie.inp:{l}:1: warning: *TIE T1: 3 slave DOFs not tied (as CalculiX does, which leaves them free of \
             the master surface): node {near} x is supported, node {near} y is supported, node {near} z is supported"
        )]
    );
}

#[test]
fn tie_and_element_surface_refusals_name_the_line() {
    let with = |tie: &str| deck([1, 1, 1], [1, 1, 1], 1.0, 0.0, tie, FREQ).0;
    let cases: Vec<(String, &str, String)> = vec![
        (with("*TIE, NAME=T1\nNOPE, MA\n"), "*TIE", "+1:1: *TIE T1: surface NOPE is not defined".into()),
        (
            with("*SURFACE, NAME=NS, TYPE=NODE\n1\n*TIE, NAME=T1\nSB, NS\n"),
            "*TIE",
            "+1:5: *TIE T1: master surface NS (at bad.inp:{S}:1) is a node surface: the master of a tie must be an \
             element surface (*SURFACE, TYPE=ELEMENT, the default), whose faces interpolate the slave nodes"
                .into(),
        ),
        (
            with("*TIE, NAME=T1\nMA, MA\n"),
            "*TIE",
            "+1:1: *TIE T1: node 2 is on both the slave surface MA and the master surface MA: a node cannot be tied \
             to a face it belongs to"
                .into(),
        ),
        (
            deck([1, 1, 1], [1, 1, 1], 1.0, 0.01, "*TIE, NAME=T1, POSITION TOLERANCE=0.001\nSB, MA\n", FREQ).0,
            "*TIE",
            "+0:1: *TIE T1: no node of slave surface SB lies within the position tolerance (1e-3 m) of master \
             surface MA: the tie ties nothing"
                .into(),
        ),
        (
            with("*TIE, NAME=T1, CYCLIC SYMMETRY\nSB, MA\n"),
            "*TIE",
            "+0:16: *TIE: CYCLIC SYMMETRY is not supported yet (cyclic symmetry and multistage models are not \
             implemented); ignoring it would change the results"
                .into(),
        ),
        (
            with("*TIE, NAME=T1, TYPE=SURFACE TO SURFACE\nSB, MA\n"),
            "*TIE",
            "+0:16: *TIE: parameter TYPE is not supported yet; ignoring it would change the results".into(),
        ),
        (
            with("*TIE, NAME=T1, ADJUST=MAYBE\nSB, MA\n"),
            "*TIE",
            "+0:16: *TIE: ADJUST=MAYBE is not supported (read: ADJUST=YES, the default, and ADJUST=NO)".into(),
        ),
        (
            with("*TIE, NAME=T1\nSB, MA\nSB, MA\n"),
            "*TIE",
            "+2:1: *TIE: a *TIE takes one data line (slave surface, master surface); the tie at bad.inp:{T}:1 has \
             it already"
                .into(),
        ),
        (
            with("*TIE, NAME=T1\n"),
            "*TIE",
            "+0:1: *TIE: no data line: a *TIE is followed by one line, the slave surface and the master surface"
                .into(),
        ),
        (
            with("*TIE, NAME=T1\nSB\n"),
            "*TIE",
            "+1:1: *TIE: missing master surface: the data line is the slave surface, then the master surface".into(),
        ),
        (
            with("*SURFACE, NAME=BAD\n1, SPOS\n*TIE, NAME=T1\nSB, BAD\n"),
            "*SURFACE, NAME=BAD",
            "+1:4: *SURFACE: element 1 is a C3D8 element, not a shell (S3, S4, S4R, S6, S8, S8R): SPOS names a side \
             or an edge of a shell"
                .into(),
        ),
        (
            with("*SURFACE, NAME=BAD\n1, S7\n*TIE, NAME=T1\nSB, BAD\n"),
            "*SURFACE, NAME=BAD",
            "+1:4: *SURFACE: face label 'S7' is not one of S1 ... S6 (the faces of solid elements), SPOS, SNEG (the \
             sides of shells) or E1 ... E4 (the edges of shells)"
                .into(),
        ),
        (
            with("*SURFACE, NAME=BAD\n1\n*TIE, NAME=T1\nSB, BAD\n"),
            "*SURFACE, NAME=BAD",
            "+1:1: *SURFACE: missing face label: an element surface names each face (element or element set, then \
             S1 ... S6 of a solid, SPOS, SNEG or E1 ... E4 of a shell)"
                .into(),
        ),
        (
            with("*SURFACE, NAME=BAD\nNOSET, S1\n*TIE, NAME=T1\nSB, BAD\n"),
            "*SURFACE, NAME=BAD",
            "+1:1: *SURFACE: element set NOSET is not defined".into(),
        ),
        (
            deck([1, 1, 1], [1, 1, 1], 1.0, 0.0, "", "*STEP\n*TIE, NAME=T1\nSB, MA\n*FREQUENCY\n2\n*END STEP\n").0,
            "*TIE",
            "+0:1: *TIE: must be placed before all step definitions (as CalculiX requires); the step at \
             bad.inp:{P}:1 is open"
                .into(),
        ),
    ];
    for (text, at, want) in cases {
        let l = line_of(&text, at);
        let (off, rest) = want.split_once(':').expect("write");
        let off: usize = off.trim_start_matches('+').parse().expect("write");
        let mut rest = rest.to_string();
        for (key, start) in [("{S}", "*SURFACE, NAME=NS"), ("{T}", "*TIE"), ("{P}", "*STEP")] {
            if rest.contains(key) {
                rest = rest.replace(key, &line_of(&text, start).to_string());
            }
        }
        assert_eq!(err(&text), format!("bad.inp:{}:{rest}", l + off), "{want}");
    }
}

/// The first `n` frequencies (Hz) of a cantilever 1 m × 0.1 m × 0.15 m of `kind`, clamped at
/// x = 0: one block of `one` cells, or two blocks tied at x = 0.5 (`tied`: master A, slave
/// B, the finer one, as the slave usually is).
fn cantilever_hz(
    kind: &'static str,
    one: Option<[usize; 3]>,
    tied: Option<([usize; 3], [usize; 3])>,
    n: usize,
) -> Vec<f64> {
    let mut text = String::from("*HEADING\ncantilever\n");
    let rest = "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850.\n";
    let mut sets = Vec::new();
    if let Some(cells) = one {
        Block { kind, n0: 1, e0: 1, x: [0.0, 1.0], cells }.write(&mut text, "EA");
        sets.push("EA");
    }
    if let Some((a, b)) = tied {
        let ba = Block { kind, n0: 1, e0: 1, x: [0.0, 0.5], cells: a };
        let bb = Block { kind, n0: 10_001, e0: 10_001, x: [0.5, 1.0], cells: b };
        ba.write(&mut text, "EA");
        bb.write(&mut text, "EB");
        ba.surface(&mut text, "MA", a[0] - 1, "S4");
        bb.surface(&mut text, "SB", 0, "S6");
        text.push_str(TIE);
        sets.extend(["EA", "EB"]);
    }
    text.push_str(rest);
    for set in sets {
        writeln!(text, "*SOLID SECTION, ELSET={set}, MATERIAL=STEEL").expect("write");
    }
    let clamped: Vec<u64> =
        model(&(text.clone() + FREQ)).nodes.iter().filter(|p| p.xyz[0] == 0.0).map(|p| p.id.0).collect();
    text.push_str("*NSET, NSET=FIX\n");
    for id in clamped {
        writeln!(text, "{id}").expect("write");
    }
    text.push_str("*BOUNDARY\nFIX, 1, 3\n");
    text.push_str(FREQ);
    let a = modal(&model(&text), n);
    (0..n).map(|i| a.frequency_hz(i)).collect()
}

/// A cantilever of two tied meshes against one conforming mesh (C3D8I, good in bending).
/// Matching meshes tied (8 × 4 × 4 on each half) equal the conforming 16 × 4 × 4 mesh:
/// measured 9e-13 relative over six modes (bound 1e-10: the tie equations of coincident
/// nodes are u_s = u_m exactly, so only rounding is left). Non-matching, the tied model
/// (8 × 3 × 3 cells on the clamped half, master; 8 × 4 × 4 on the free half, slave, the
/// finer one, as slaves usually are) against the conforming 16 × 4 × 4 (fine) and
/// 16 × 3 × 3 (coarse) meshes: its difference from the fine mesh is the coarse cross-
/// section's own discretisation error (the coarse mesh's difference, the "band") plus the
/// interface's error, node-to-surface ties failing the patch test on a non-nested
/// interface. Measured, relative to the fine mesh, modes 1–6 (bending z, y, torsion,
/// bending, axial/bending, bending): tied −2.1e-4, −2.8e-4, +3.8e-4, +1.34e-2, +1.3e-3,
/// −1.8e-4; band −4.5e-5, +7.9e-5, +9.1e-4, +1.67e-2, +1.9e-3, −1.0e-5. Asserted: within
/// the band or 3e-4, whichever is larger; and converging: at twice the mesh (16 × 6 × 6
/// tied to 16 × 8 × 8 against 32 × 8 × 8) every mode's difference is less than half
/// (measured −2.9e-5, −7.5e-5, +8.4e-5, +4.1e-3, +3.9e-4, −8.0e-5: ratios 2.3 to 7.2).
/// CalculiX's *TIE gives the same interface error: `ccx -i tied1` on this deck (ccx 2.20)
/// gives, relative to its own 16 × 4 × 4, −2.15e-4, −2.7e-4, +4.4e-4, +1.35e-2, +1.2e-3,
/// −2.7e-4 (its C3D8I differs from deckspec's by 2.6e-4 in absolute terms, so the
/// direct comparison is the C3D8 test below).
#[test]
fn a_tied_cantilever_converges_to_the_conforming_mesh() {
    let n = 6;
    let k = "C3D8I";
    let fine = cantilever_hz(k, Some([16, 4, 4]), None, n);
    let matching = cantilever_hz(k, None, Some(([8, 4, 4], [8, 4, 4])), n);
    for i in 0..n {
        assert!(
            (matching[i] - fine[i]).abs() < 1e-10 * fine[i],
            "mode {}: {} vs {}",
            i + 1,
            matching[i],
            fine[i]
        );
    }
    let tied = cantilever_hz(k, None, Some(([8, 3, 3], [8, 4, 4])), n);
    let coarse = cantilever_hz(k, Some([16, 3, 3]), None, n);
    let tied2 = cantilever_hz(k, None, Some(([16, 6, 6], [16, 8, 8])), n);
    let fine2 = cantilever_hz(k, Some([32, 8, 8]), None, n);
    for i in 0..n {
        let rel = (tied[i] - fine[i]) / fine[i];
        let band = (coarse[i] - fine[i]) / fine[i];
        let rel2 = (tied2[i] - fine2[i]) / fine2[i];
        assert!(rel.abs() <= band.abs().max(3e-4), "mode {}: tied {rel:e}, band {band:e}", i + 1);
        assert!(rel2.abs() < 0.5 * rel.abs(), "mode {}: {rel:e} then {rel2:e}", i + 1);
    }
}

/// The same decks in C3D8 (whose formulation and mass are CalculiX's: `solid_calculix`
/// shows 1e-6) against CalculiX 2.20 on the very decks: `ccx -i tied1` (8 × 3 × 3 tied to
/// 8 × 4 × 4) and `ccx -i fine1` (16 × 4 × 4), the CYCLES/TIME column of their .dat.
/// Measured 2.8e-7 at most (tied) and 3.3e-7 (conforming). Tolerance 2e-6: the
/// reference's 7 digits (5e-7) and the solvers' residuals; a different
/// tie (other weights, other faces, a penalty) would show at the interface error's size,
/// 1e-4 and more (the tied model is 3.7e-3 above the fine one in mode 1).
#[test]
fn a_tied_c3d8_cantilever_gives_calculix_frequencies() {
    let ccx_tied = [90.72859, 129.5088, 546.4241, 716.0625, 744.9071, 1302.242];
    let ccx_fine = [90.39773, 129.1560, 545.1032, 706.7677, 742.8199, 1302.337];
    let tied = cantilever_hz("C3D8", None, Some(([8, 3, 3], [8, 4, 4])), 6);
    let fine = cantilever_hz("C3D8", Some([16, 4, 4]), None, 6);
    for i in 0..6 {
        assert!(
            (tied[i] / ccx_tied[i] - 1.0).abs() < 2e-6,
            "mode {}: {} vs ccx {}",
            i + 1,
            tied[i],
            ccx_tied[i]
        );
        assert!(
            (fine[i] / ccx_fine[i] - 1.0).abs() < 2e-6,
            "mode {}: {} vs ccx {}",
            i + 1,
            fine[i],
            ccx_fine[i]
        );
    }
}

/// `*COUPLING` + `*KINEMATIC` on an element surface couples every node of its faces: a
/// cantilever block whose end face (S4 of the last cells) carries a point mass through a
/// kinematic coupling equals the same coupling on a node surface of the end face's nodes
/// (the same equations, so to rounding: bound 1e-12 relative over six modes), and the mass
/// lowers the first mode (the control that the coupling carries it: 112.65 Hz against
/// 155.05 Hz without, asserted at least 5 % lower).
#[test]
fn a_kinematic_coupling_on_an_element_surface_couples_the_faces_nodes() {
    let block = Block { kind: "C3D8", n0: 1, e0: 1, x: [0.0, 1.0], cells: [4, 2, 2] };
    let mut base = String::from("*HEADING\ncoupled end mass\n");
    block.write(&mut base, "EA");
    base.push_str("*NODE\n99999, 1.1, 0.05, 0.075\n*ELEMENT, TYPE=MASS, ELSET=EM\n99999, 99999\n");
    base.push_str("*MASS, ELSET=EM\n20.\n");
    base.push_str("*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850.\n");
    base.push_str("*SOLID SECTION, ELSET=EA, MATERIAL=STEEL\n*NSET, NSET=FIX\n");
    let mut end = String::from("*SURFACE, NAME=END, TYPE=NODE\n");
    for k in 0..=2 {
        for j in 0..=2 {
            writeln!(base, "{}", block.node(0, j, k)).expect("write");
            writeln!(end, "{}", block.node(4, j, k)).expect("write");
        }
    }
    base.push_str("*BOUNDARY\nFIX, 1, 3\n");
    let mut faces = String::new();
    block.surface(&mut faces, "END", 3, "S4");
    let coupling = "*COUPLING, REF NODE=99999, SURFACE=END\n*KINEMATIC\n";
    let hz = |surface: &str| {
        let m = model(&format!("{base}{surface}{coupling}{FREQ}"));
        let a = modal(&m, 6);
        (0..6).map(|i| a.frequency_hz(i)).collect::<Vec<f64>>()
    };
    let (by_faces, by_nodes) = (hz(&faces), hz(&end));
    for i in 0..6 {
        assert!((by_faces[i] - by_nodes[i]).abs() < 1e-12 * by_nodes[i], "mode {}", i + 1);
    }
    let bare = cantilever_hz("C3D8", Some([4, 2, 2]), None, 1);
    assert!(by_faces[0] < 0.95 * bare[0], "{} vs {}", by_faces[0], bare[0]);
}

/// A face a solid type does not have, and a slave node of a beam (beam ties are not read;
/// shell ties are `inp_tie_shell.rs`'s), with their exact messages.
#[test]
fn a_missing_face_and_a_slave_node_with_rotations_are_refused() {
    let tet = "*NODE\n80001, 2.0, 0.0, 0.0\n80002, 2.1, 0.0, 0.0\n80003, 2.0, 0.1, 0.0\n80004, 2.0, 0.0, 0.1\n\
               *ELEMENT, TYPE=C3D4, ELSET=ET\n80001, 80001, 80002, 80003, 80004\n\
               *SOLID SECTION, ELSET=ET, MATERIAL=STEEL\n*SURFACE, NAME=BAD\n80001, S5\n*TIE, NAME=T1\nSB, BAD\n";
    let text = deck([1, 1, 1], [1, 1, 1], 1.0, 0.0, tet, FREQ).0;
    let l = line_of(&text, "80001, S5");
    assert_eq!(
        err(&text),
        format!("bad.inp:{l}:8: *SURFACE: element 80001 (C3D4) has no face S5: it has S1 ... S4")
    );
    let beam = "*NODE\n90001, 0.5, 0.05, 0.075\n90002, 0.5, 0.3, 0.075\n*ELEMENT, TYPE=B31, ELSET=EBEAM\n90001, 90001, \
                90002\n*BEAM SECTION, ELSET=EBEAM, MATERIAL=STEEL, SECTION=RECT\n0.01, 0.01\n\
                *SURFACE, NAME=SN, TYPE=NODE\n90001\n*TIE, NAME=T1\nSN, MA\n";
    let text = deck([1, 1, 1], [1, 1, 1], 1.0, 0.0, beam, FREQ).0;
    let l = line_of(&text, "SN, MA");
    assert_eq!(
        err(&text),
        format!(
            "bad.inp:{l}:1: *TIE T1: node 90001 of slave surface SN belongs to a B31 element: tying a beam node \
             is not supported yet (ties are read between solids and between shells)"
        )
    );
}
