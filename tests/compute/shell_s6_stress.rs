//! `shell_stress` on S6 against closed forms (issue #18 item 3): the stress operator
//! (`element::shell_stress_operator`, σ₁₁, σ₂₂, τ₁₂ at the centroid on the bottom, mid and top
//! surfaces, in the lamina frame: e₃ the normal of the counter-clockwise node order, e₁ along
//! ∂x/∂r, side 1–2 for centred midside nodes, e₂ = e₃ × e₁) applied to nodal displacements of an exact plate state.
//!
//! The state, in plate axes (x, y in the plane, z along the normal): a constant membrane
//! strain (εxx, εyy, γxy) and a constant curvature, w = −(κx x² + κy y² + 2κxy xy)/2 with the
//! Kirchhoff rotations θx = ∂w/∂y, θy = −∂w/∂x (no transverse shear), so that
//! ε(z) = ε_m + z (κx, κy, 2κxy) and σ = E/(1 − ν²)(εxx + ν εyy, εyy + ν εxx), τ = G γ: a
//! displacement field in the element's quadratic space, which a consistent element must
//! recover exactly (the stress form of the patch test). The triangle is straight-sided but
//! neither right nor isosceles, in a plane tilted out of every global axis, its side 1–2 not
//! along the plate axes, so the frame rotation is checked as well. For the membrane state
//! alone the midside nodes are also moved along their sides (a non-affine map, in which the
//! isoparametric element still reproduces a linear field exactly).
//!
//! Tolerance 1e-9 of the largest stress: the operator is a product of O(1)-conditioned 3 × 3
//! Jacobians and the 36 nodal values, so rounding is ~1e-14 relative (measured 8e-16 …
//! 2.7e-14); a frame or sign error would be of order 1, a wrong thickness coordinate of
//! order 1e-1.

use std::fmt::Write;

use deckspec::element::shell_stress_operator;
use deckspec::input::parse_inp_str;

const E: f64 = 2.1e11;
const NU: f64 = 0.3;
const H: f64 = 0.02;

type V3 = [f64; 3];

fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn unit(a: V3) -> V3 {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// Plate axes (g1, g2, n) of a plane tilted out of every global axis, and its origin.
fn plate_axes() -> (V3, V3, V3, V3) {
    let n = unit([0.3, -0.5, 0.8]);
    let g1 = unit(cross([0.2, 1.0, 0.1], n));
    let g2 = cross(n, g1);
    (g1, g2, n, [1.0, 2.0, -0.5])
}

/// One S6 with corners at plate coordinates `corners` (counter-clockwise about n) and its
/// midside nodes at fraction `along` of each side from its first corner.
fn deck(corners: [[f64; 2]; 3], along: [f64; 3]) -> (String, Vec<[f64; 2]>) {
    let (g1, g2, _, o) = plate_axes();
    let lerp = |a: [f64; 2], b: [f64; 2], t: f64| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
    let [c1, c2, c3] = corners;
    let pts = vec![c1, c2, c3, lerp(c1, c2, along[0]), lerp(c2, c3, along[1]), lerp(c3, c1, along[2])];
    let mut t = String::from("*NODE\n");
    for (i, p) in pts.iter().enumerate() {
        let x: Vec<f64> = (0..3).map(|k| o[k] + p[0] * g1[k] + p[1] * g2[k]).collect();
        writeln!(t, "{}, {:.17e}, {:.17e}, {:.17e}", i + 1, x[0], x[1], x[2]).expect("string");
    }
    t += "*ELEMENT, TYPE=S6, ELSET=P\n1, 1, 2, 3, 4, 5, 6\n";
    t += "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n";
    writeln!(t, "*SHELL SECTION, ELSET=P, MATERIAL=STEEL\n{H}").expect("string");
    (t, pts)
}

/// Nodal DOFs (ux uy uz rx ry rz, global) of the membrane strain `em` = (εxx, εyy, γxy) and
/// the curvature `k` = (κx, κy, κxy) at plate points `pts`.
fn state(pts: &[[f64; 2]], em: V3, k: V3) -> Vec<f64> {
    let (g1, g2, n, _) = plate_axes();
    let mut u = Vec::new();
    for &[x, y] in pts {
        // membrane: u = εxx x + γ/2 y, v = γ/2 x + εyy y (no rigid rotation)
        let (ux, uy) = (em[0] * x + 0.5 * em[2] * y, 0.5 * em[2] * x + em[1] * y);
        let w = -(k[0] * x * x + k[1] * y * y + 2.0 * k[2] * x * y) / 2.0;
        let (wx, wy) = (-(k[0] * x + k[2] * y), -(k[1] * y + k[2] * x));
        let (tx, ty) = (wy, -wx);
        for c in 0..3 {
            u.push(ux * g1[c] + uy * g2[c] + w * n[c]);
        }
        for c in 0..3 {
            u.push(tx * g1[c] + ty * g2[c]);
        }
    }
    u
}

/// The exact (σ₁₁, σ₂₂, τ₁₂) at thickness coordinate z in the frame whose e₁ makes angle `a`
/// with the plate's x.
fn exact(em: V3, k: V3, z: f64, a: f64) -> V3 {
    let (exx, eyy, gxy) = (em[0] + z * k[0], em[1] + z * k[1], em[2] + 2.0 * z * k[2]);
    let c = E / (1.0 - NU * NU);
    let (sxx, syy, txy) = (c * (exx + NU * eyy), c * (eyy + NU * exx), E / (2.0 * (1.0 + NU)) * gxy);
    let (co, si) = (a.cos(), a.sin());
    [
        sxx * co * co + syy * si * si + 2.0 * txy * si * co,
        sxx * si * si + syy * co * co - 2.0 * txy * si * co,
        (syy - sxx) * si * co + txy * (co * co - si * si),
    ]
}

fn check(corners: [[f64; 2]; 3], along: [f64; 3], em: V3, k: V3, what: &str) {
    let (text, pts) = deck(corners, along);
    let model = parse_inp_str(&text, "s6.inp").expect("deck");
    let s = shell_stress_operator(&model, 0).expect("operator");
    let u = state(&pts, em, k);
    let sigma: Vec<f64> = (0..9).map(|r| (0..36).map(|j| s[(r, j)] * u[j]).sum()).collect();
    // e₁ along ∂x/∂r at the centroid, (x₂ − x₁)/3 + 4(x₅ − x₆)/3 from the quadratic shape
    // functions' derivatives there (side 1–2 when the midside nodes are centred): its angle
    // from the plate's x
    let d: [f64; 2] =
        std::array::from_fn(|c| (pts[1][c] - pts[0][c]) / 3.0 + 4.0 * (pts[4][c] - pts[5][c]) / 3.0);
    let a = d[1].atan2(d[0]);
    let want: Vec<f64> = [-H / 2.0, 0.0, H / 2.0].iter().flat_map(|&z| exact(em, k, z, a)).collect();
    let scale = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for (i, (g, w)) in sigma.iter().zip(&want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-9 * scale,
            "{what}: row {i} ({} {}): {g:.9e} vs {w:.9e}",
            ["bottom", "mid", "top"][i / 3],
            ["s11", "s22", "t12"][i % 3]
        );
    }
}

#[test]
fn s6_recovers_the_exact_stress_of_a_constant_strain_and_curvature_state() {
    let corners = [[0.1, -0.05], [0.9, 0.35], [0.25, 0.7]];
    let mid = [0.5; 3];
    let em = [4e-4, -1.5e-4, 2.5e-4];
    let k = [3e-3, -2e-3, 1.2e-3]; // 1/m: top-surface strains of 3e-5 at h/2 = 0.01 m
    check(corners, mid, em, [0.0; 3], "membrane");
    check(corners, mid, [0.0; 3], k, "bending");
    check(corners, mid, em, k, "membrane + bending");
    // midside nodes moved along their straight sides: the map is no longer affine, a linear
    // field is still reproduced exactly
    check(corners, [0.4, 0.6, 0.45], em, [0.0; 3], "membrane, non-affine map");
    // the same triangle with its nodes renumbered (side 1–2 another side): other frame, same
    // stress state
    check([corners[1], corners[2], corners[0]], mid, em, k, "renumbered");
}

/// The plate strip of `shell_quadratic_stress.rs` (1 × 0.1 × 0.01 m along x, clamped at x = 0,
/// ρ = 1e-3 kg/m³) meshed nx × ny quads, each split into two S6 along its diagonal, with
/// 300 kg spread evenly over the tip nodes. Returns the deck and the tip node ids.
fn strip(nx: usize, ny: usize) -> (String, Vec<usize>) {
    let (cx, cy) = (2 * nx + 1, 2 * ny + 1);
    let id = |i: usize, j: usize| cy * i + j + 1;
    let mut t = String::from("*NODE\n");
    for i in 0..cx {
        for j in 0..cy {
            let (x, y) = (i as f64 / (2 * nx) as f64, 0.1 * j as f64 / (2 * ny) as f64);
            writeln!(t, "{}, {x}, {y}, 0", id(i, j)).expect("string");
        }
    }
    t += "*ELEMENT, TYPE=S6, ELSET=P\n";
    let mut e = 0;
    for a in 0..nx {
        for b in 0..ny {
            let (i, j) = (2 * a, 2 * b);
            // lower-right triangle (i,j) (i+2,j) (i+2,j+2), upper-left (i,j) (i+2,j+2) (i,j+2)
            for [p, q, r, pq, qr, rp] in [
                [id(i, j), id(i + 2, j), id(i + 2, j + 2), id(i + 1, j), id(i + 2, j + 1), id(i + 1, j + 1)],
                [id(i, j), id(i + 2, j + 2), id(i, j + 2), id(i + 1, j + 1), id(i + 1, j + 2), id(i, j + 1)],
            ] {
                e += 1;
                writeln!(t, "{e}, {p}, {q}, {r}, {pq}, {qr}, {rp}").expect("string");
            }
        }
    }
    let tip: Vec<usize> = (0..cy).map(|j| id(cx - 1, j)).collect();
    t += "*ELEMENT, TYPE=MASS, ELSET=TIP\n";
    for (k, n) in tip.iter().enumerate() {
        writeln!(t, "{}, {n}", 100_000 + k).expect("string");
    }
    writeln!(t, "*MASS, ELSET=TIP\n{}", 300.0 / cy as f64).expect("string");
    t += "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n1e-3\n";
    t += "*SHELL SECTION, ELSET=P, MATERIAL=STEEL\n0.01\n*BOUNDARY\n";
    for j in 0..cy {
        writeln!(t, "{}, 1, 6", id(0, j)).expect("string");
    }
    (t, tip)
}

/// The largest |σxx − beam theory| over the strip's S6 elements on the top surface, in the
/// first (z-bending) mode, relative to the root stress 6|F|/(b h²); `from` skips the
/// elements whose centroid is nearer the clamp than that (m).
fn strip_error(nx: usize, ny: usize, from: f64) -> f64 {
    use deckspec::eigen::EigenOptions;
    use deckspec::model::Dof;
    use deckspec::modes::{ModalOptions, analyse};
    let (text, tip) = strip(nx, ny);
    let model = parse_inp_str(&text, "strip.inp").expect("deck");
    let opts = ModalOptions { eigen: EigenOptions { modes: 1, ..Default::default() }, reference: None };
    let a = analyse(&model, &opts).expect("modes");
    let w2 = a.modes.lambda[0];
    let m_node = 300.0 / tip.len() as f64;
    let f: f64 = tip
        .iter()
        .map(|&id| {
            let n = model.nodes.iter().position(|x| x.id.0 == id as u64).expect("tip node");
            w2 * m_node * a.modes.phi[(a.topology.free_index(n, Dof::Uz).expect("free uz"), 0)]
        })
        .sum();
    let root = 6.0 * f.abs() / (0.1 * 0.01 * 0.01);
    let mut worst = 0.0_f64;
    for e in 0..model.elements.len() {
        let el = &model.elements[e];
        if el.nodes.len() != 6 {
            continue;
        }
        let p = |k: usize| model.nodes[el.nodes[k]].xyz;
        let xc = (p(0)[0] + p(1)[0] + p(2)[0]) / 3.0;
        if xc < from {
            continue;
        }
        let s = deckspec::outputs::shell_stresses(&model, &a, e).expect("stresses");
        let (s11, s22, t12) = (s[6].modal[0], s[7].modal[0], s[8].modal[0]);
        // e₁ along side 1–2 (centred midside nodes, a flat mesh in z = 0 with e₃ = +z)
        let ang = (p(1)[1] - p(0)[1]).atan2(p(1)[0] - p(0)[0]);
        let (c, si) = (ang.cos(), ang.sin());
        let sxx = s11 * c * c + s22 * si * si - 2.0 * t12 * c * si;
        // top in compression when the tip moves up: σxx = −6M/(b h²), M = F (1 − x)
        let want = -6.0 * f * (1.0 - xc) / (0.1 * 0.01 * 0.01);
        worst = worst.max((sxx - want).abs() / root);
    }
    worst
}

#[test]
fn s6_strip_stresses_converge_to_beam_theory() {
    // The 1.2–3.7 % of the coarse strip (4 × 1 quads, 8 triangles, one triangle across) is the
    // mesh, not the element's stress recovery (exact in the test above). The triangles'
    // centroids lie at 1/3 and 2/3 of the width, where the centroid value samples the plate's
    // departure from beam theory across the free-edged strip (anticlastic bending, and the
    // clamp's disturbance decaying over about one width from x = 0), which coarse triangles
    // resolve only roughly; S8's centroids lie on the centre line (0.31 % there).
    // Measured, the largest |σxx − σ_beam| on the top surface over the elements whose
    // centroid is beyond x = 0.1 m, relative to the root stress: 4 × 1 quads 3.62 %, 8 × 2
    // 2.05 %, 16 × 4 0.95 %, 32 × 8 0.51 % (halving with h), and 0.13 % on 32 × 8 beyond
    // x = 0.2 m (two widths from the clamp). Asserted: each within 25 % above its
    // measurement, and falling with refinement.
    let errors = [strip_error(4, 1, 0.1), strip_error(8, 2, 0.1), strip_error(16, 4, 0.1)];
    for (e, bound) in errors.iter().zip([0.0362, 0.0205, 0.0095]) {
        assert!(*e <= 1.25 * bound, "{errors:?}");
    }
    assert!(errors.windows(2).all(|w| w[1] < 0.7 * w[0]), "refinement: {errors:?}");
}
