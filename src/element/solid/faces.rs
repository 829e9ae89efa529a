//! The faces of the solid elements, numbered as Abaqus and CalculiX number them (`S1` … `S6`
//! in `*SURFACE, TYPE=ELEMENT`, `P1` … `P6` in `*DLOAD`), and the shape functions of a face.
//!
//! Each face lists its element-local nodes (0-based) corners first, in the order of the
//! Abaqus manual (section "Three-dimensional solid element library", face node tables), then
//! for the quadratic elements the midside nodes of its edges in the same cyclic order
//! (the midside node of corners 1–2 first). With that order the right-hand normal of the
//! corners, (x₂ − x₁) × (x₃ − x₁), points **into** the element on every face of every type
//! (the test below checks it on the reference elements), which is why a positive pressure
//! in Abaqus and CalculiX acts into the element: its load is p·n_right-hand·dA.
//!
//! | type | faces |
//! |---|---|
//! | C3D8, C3D8I, C3D8R, C3D20, C3D20R | S1 1-2-3-4, S2 5-8-7-6, S3 1-5-6-2, S4 2-6-7-3, S5 3-7-8-4, S6 4-8-5-1 |
//! | C3D4, C3D10 | S1 1-2-3, S2 1-4-2, S3 2-4-3, S4 3-4-1 |
//! | C3D6, C3D15 | S1 1-2-3, S2 4-6-5, S3 1-4-5-2, S4 2-5-6-3, S5 3-6-4-1 |

use crate::model::ElementType;

/// The shape of a face: its node count and interpolation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaceShape {
    /// 3-node linear triangle, natural coordinates (ξ, η) with ξ, η ≥ 0, ξ + η ≤ 1.
    Tri3,
    /// 6-node quadratic triangle (corners, then the midsides of 1-2, 2-3, 3-1).
    Tri6,
    /// 4-node bilinear quadrilateral, (ξ, η) ∈ [−1, 1]².
    Quad4,
    /// 8-node serendipity quadrilateral (corners, then the midsides of 1-2, 2-3, 3-4, 4-1).
    Quad8,
}

/// Dunavant's 6-point rule (degree 4) on the triangle ξ, η ≥ 0, ξ + η ≤ 1: (ξ, η, weight),
/// the weights summing to ½ (the triangle's area). Used on triangular faces and by the
/// 6-node shell.
pub const TRI_RULE_6: [(f64, f64, f64); 6] = {
    const A: f64 = 0.445_948_490_915_965;
    const B: f64 = 0.091_576_213_509_771;
    const WA: f64 = 0.111_690_794_839_005;
    const WB: f64 = 0.054_975_871_827_661;
    [
        (A, A, WA),
        (1.0 - 2.0 * A, A, WA),
        (A, 1.0 - 2.0 * A, WA),
        (B, B, WB),
        (1.0 - 2.0 * B, B, WB),
        (B, 1.0 - 2.0 * B, WB),
    ]
};

/// The values and natural derivatives of a face's shape functions at one point; only the
/// first [`FaceShape::node_count`] entries are used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceShapeValues {
    pub n: [f64; 8],
    pub dn: [[f64; 2]; 8],
}

impl FaceShape {
    /// Number of nodes of the face.
    pub fn node_count(self) -> usize {
        match self {
            FaceShape::Tri3 => 3,
            FaceShape::Tri6 => 6,
            FaceShape::Quad4 => 4,
            FaceShape::Quad8 => 8,
        }
    }

    /// Whether the face is a triangle (natural domain ξ, η ≥ 0, ξ + η ≤ 1) rather than a
    /// quadrilateral ((ξ, η) ∈ [−1, 1]²).
    pub fn is_triangle(self) -> bool {
        matches!(self, FaceShape::Tri3 | FaceShape::Tri6)
    }

    /// Shape functions N and their derivatives ∂N/∂ξ, ∂N/∂η at (ξ, η).
    pub fn eval(self, xi: f64, eta: f64) -> FaceShapeValues {
        let mut v = FaceShapeValues { n: [0.0; 8], dn: [[0.0; 2]; 8] };
        match self {
            FaceShape::Tri3 => {
                v.n[..3].copy_from_slice(&[1.0 - xi - eta, xi, eta]);
                v.dn[..3].copy_from_slice(&[[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]]);
            }
            FaceShape::Tri6 => {
                // Area coordinates L1 = 1 − ξ − η, L2 = ξ, L3 = η and their (ξ, η) gradients.
                let l = [1.0 - xi - eta, xi, eta];
                let dl = [[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]];
                for a in 0..3 {
                    v.n[a] = l[a] * (2.0 * l[a] - 1.0);
                    for d in 0..2 {
                        v.dn[a][d] = (4.0 * l[a] - 1.0) * dl[a][d];
                    }
                }
                for (m, (a, b)) in [(0, 1), (1, 2), (2, 0)].into_iter().enumerate() {
                    v.n[3 + m] = 4.0 * l[a] * l[b];
                    for d in 0..2 {
                        v.dn[3 + m][d] = 4.0 * (dl[a][d] * l[b] + l[a] * dl[b][d]);
                    }
                }
            }
            FaceShape::Quad4 => {
                for (a, [xa, ya]) in QUAD_CORNERS.into_iter().enumerate() {
                    v.n[a] = 0.25 * (1.0 + xa * xi) * (1.0 + ya * eta);
                    v.dn[a] = [0.25 * xa * (1.0 + ya * eta), 0.25 * ya * (1.0 + xa * xi)];
                }
            }
            FaceShape::Quad8 => {
                for (a, [xa, ya]) in QUAD_CORNERS.into_iter().enumerate() {
                    let (p, q) = (1.0 + xa * xi, 1.0 + ya * eta);
                    let s = xa * xi + ya * eta - 1.0;
                    v.n[a] = 0.25 * p * q * s;
                    v.dn[a] = [0.25 * xa * q * (s + p), 0.25 * ya * p * (s + q)];
                }
                // Midsides of 1-2 (η = −1), 2-3 (ξ = 1), 3-4 (η = 1), 4-1 (ξ = −1).
                for (m, [xa, ya]) in
                    [[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]].into_iter().enumerate()
                {
                    let a = 4 + m;
                    if xa == 0.0 {
                        v.n[a] = 0.5 * (1.0 - xi * xi) * (1.0 + ya * eta);
                        v.dn[a] = [-xi * (1.0 + ya * eta), 0.5 * ya * (1.0 - xi * xi)];
                    } else {
                        v.n[a] = 0.5 * (1.0 + xa * xi) * (1.0 - eta * eta);
                        v.dn[a] = [0.5 * xa * (1.0 - eta * eta), -eta * (1.0 + xa * xi)];
                    }
                }
            }
        }
        v
    }

    /// Natural coordinates of the face's nodes, in its node order.
    pub fn node_coords(self) -> &'static [[f64; 2]] {
        match self {
            FaceShape::Tri3 => &TRI_NODES[..3],
            FaceShape::Tri6 => &TRI_NODES,
            FaceShape::Quad4 => &QUAD_NODES[..4],
            FaceShape::Quad8 => &QUAD_NODES,
        }
    }
}

const QUAD_CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
const QUAD_NODES: [[f64; 2]; 8] =
    [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]];
const TRI_NODES: [[f64; 2]; 6] = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.5, 0.0], [0.5, 0.5], [0.0, 0.5]];

// Element-local node indices (0-based) of each face, corners then midsides.
const HEX8: [&[usize]; 6] =
    [&[0, 1, 2, 3], &[4, 7, 6, 5], &[0, 4, 5, 1], &[1, 5, 6, 2], &[2, 6, 7, 3], &[3, 7, 4, 0]];
const HEX20: [&[usize]; 6] = [
    &[0, 1, 2, 3, 8, 9, 10, 11],
    &[4, 7, 6, 5, 15, 14, 13, 12],
    &[0, 4, 5, 1, 16, 12, 17, 8],
    &[1, 5, 6, 2, 17, 13, 18, 9],
    &[2, 6, 7, 3, 18, 14, 19, 10],
    &[3, 7, 4, 0, 19, 15, 16, 11],
];
const TET4: [&[usize]; 4] = [&[0, 1, 2], &[0, 3, 1], &[1, 3, 2], &[2, 3, 0]];
const TET10: [&[usize]; 4] =
    [&[0, 1, 2, 4, 5, 6], &[0, 3, 1, 7, 8, 4], &[1, 3, 2, 8, 9, 5], &[2, 3, 0, 9, 7, 6]];
const WEDGE6: [&[usize]; 5] = [&[0, 1, 2], &[3, 5, 4], &[0, 3, 4, 1], &[1, 4, 5, 2], &[2, 5, 3, 0]];
const WEDGE15: [&[usize]; 5] = [
    &[0, 1, 2, 6, 7, 8],
    &[3, 5, 4, 11, 10, 9],
    &[0, 3, 4, 1, 12, 9, 13, 6],
    &[1, 4, 5, 2, 13, 10, 14, 7],
    &[2, 5, 3, 0, 14, 11, 12, 8],
];

/// The faces of a solid element type, each its local nodes and its shape (face `S1` is
/// index 0); `None` for a type that is not a solid.
pub fn faces(ty: ElementType) -> Option<Vec<(&'static [usize], FaceShape)>> {
    let table: &[&'static [usize]] = match ty {
        ElementType::C3D8 | ElementType::C3D8I | ElementType::C3D8R => &HEX8,
        ElementType::C3D20 | ElementType::C3D20R => &HEX20,
        ElementType::C3D4 => &TET4,
        ElementType::C3D10 => &TET10,
        ElementType::C3D6 => &WEDGE6,
        ElementType::C3D15 => &WEDGE15,
        _ => return None,
    };
    Some(
        table
            .iter()
            .map(|nodes| {
                let shape = match nodes.len() {
                    3 => FaceShape::Tri3,
                    4 => FaceShape::Quad4,
                    6 => FaceShape::Tri6,
                    _ => FaceShape::Quad8,
                };
                (*nodes, shape)
            })
            .collect(),
    )
}

/// Face `face` (1-based, as in `S3` or `P3`) of a solid element type: its local nodes and
/// shape, or `None` when the type is not a solid or has no such face.
pub fn face(ty: ElementType, face: usize) -> Option<(&'static [usize], FaceShape)> {
    let all = faces(ty)?;
    face.checked_sub(1).and_then(|i| all.get(i).copied())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::solid::shape::{HEX_NODES, TET_NODES, WEDGE_NODES};

    fn reference_nodes(ty: ElementType) -> Vec<[f64; 3]> {
        let n = ty.node_count();
        match ty {
            ElementType::C3D4 | ElementType::C3D10 => TET_NODES[..n].to_vec(),
            ElementType::C3D6 | ElementType::C3D15 => WEDGE_NODES[..n].to_vec(),
            _ => HEX_NODES[..n].to_vec(),
        }
    }

    fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }

    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    }

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    /// On the reference element of each type, every face's right-hand normal (from its
    /// first three corners) points from the face's centroid towards the element's, its
    /// corners lie in one plane, every local node appears on some face, and each midside
    /// node sits halfway between the two corners of its edge (exact in binary: the
    /// coordinates are 0, ±1 and 0.5).
    #[test]
    fn faces_are_closed_inward_and_their_midsides_are_on_their_edges() {
        for ty in crate::element::solid::TYPES {
            let x = reference_nodes(ty);
            let n = x.len();
            let centroid = x.iter().fold([0.0; 3], |c, p| {
                [c[0] + p[0] / n as f64, c[1] + p[1] / n as f64, c[2] + p[2] / n as f64]
            });
            let mut seen = vec![false; n];
            for (f, (nodes, shape)) in faces(ty).unwrap().into_iter().enumerate() {
                assert_eq!(nodes.len(), shape.node_count(), "{ty:?} S{}", f + 1);
                let corners = if shape.is_triangle() { 3 } else { 4 };
                let normal = cross(sub(x[nodes[1]], x[nodes[0]]), sub(x[nodes[2]], x[nodes[0]]));
                let face_centroid = nodes[..corners].iter().fold([0.0; 3], |c, &a| {
                    let p = x[a];
                    let k = corners as f64;
                    [c[0] + p[0] / k, c[1] + p[1] / k, c[2] + p[2] / k]
                });
                assert!(
                    dot(normal, sub(centroid, face_centroid)) > 0.0,
                    "{ty:?} S{}: normal points out",
                    f + 1
                );
                for &a in &nodes[..corners] {
                    assert_eq!(dot(normal, sub(x[a], x[nodes[0]])), 0.0, "{ty:?} S{} planar", f + 1);
                }
                for m in corners..nodes.len() {
                    let (a, b) = (nodes[m - corners], nodes[(m - corners + 1) % corners]);
                    let mid =
                        [0.5 * (x[a][0] + x[b][0]), 0.5 * (x[a][1] + x[b][1]), 0.5 * (x[a][2] + x[b][2])];
                    assert_eq!(x[nodes[m]], mid, "{ty:?} S{} midside {m}", f + 1);
                }
                for &a in nodes {
                    seen[a] = true;
                }
            }
            assert!(seen.iter().all(|&s| s), "{ty:?}: a node on no face");
        }
        assert_eq!(face(ElementType::C3D10, 4).map(|f| f.0), Some(&[2, 3, 0, 9, 7, 6][..]));
        assert_eq!(face(ElementType::C3D10, 5), None);
        assert_eq!(face(ElementType::C3D10, 0), None);
        assert_eq!(face(ElementType::S4, 1), None);
    }

    /// Each face shape is an interpolation: N_a(x_b) = δ_ab at its nodes, ΣN = 1 and
    /// Σ∂N = 0 everywhere, and the derivatives equal central differences of N (step 1e-6:
    /// the shapes are quadratic, so the difference is exact up to rounding, ≈ 1e-10).
    #[test]
    fn face_shapes_interpolate_and_their_derivatives_are_right() {
        for shape in [FaceShape::Tri3, FaceShape::Tri6, FaceShape::Quad4, FaceShape::Quad8] {
            let k = shape.node_count();
            for (b, &[xi, eta]) in shape.node_coords().iter().enumerate() {
                let v = shape.eval(xi, eta);
                for a in 0..k {
                    let want = if a == b { 1.0 } else { 0.0 };
                    assert!((v.n[a] - want).abs() < 1e-15, "{shape:?} N{a} at node {b}");
                }
            }
            let (xi, eta) = (0.21, 0.33);
            let v = shape.eval(xi, eta);
            assert!((v.n[..k].iter().sum::<f64>() - 1.0).abs() < 1e-14);
            let h = 1e-6;
            for d in 0..2 {
                assert!(v.dn[..k].iter().map(|g| g[d]).sum::<f64>().abs() < 1e-14);
                let (p, m) = if d == 0 {
                    (shape.eval(xi + h, eta), shape.eval(xi - h, eta))
                } else {
                    (shape.eval(xi, eta + h), shape.eval(xi, eta - h))
                };
                for a in 0..k {
                    let fd = (p.n[a] - m.n[a]) / (2.0 * h);
                    assert!((fd - v.dn[a][d]).abs() < 1e-9, "{shape:?} dN{a}/d{d}");
                }
            }
        }
    }
}
