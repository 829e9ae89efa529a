//! Degenerated-solid shell kernel (Ahmad, Irons & Zienkiewicz 1970, "Analysis of thick and
//! thin shell structures by curved finite elements", IJNME 2) shared by the quadratic shells
//! S8/S8R ([`super::quad8`]) and S6 ([`super::tri6`]).
//!
//! Geometry: x(ξ, η, ζ) = Σ Nᵢ(ξ, η) (xᵢ + dᵢ(ζ) nᵢ), dᵢ = s + ζ h/2, with xᵢ the nodes on the
//! reference surface, nᵢ the element's unit normal at node i (from the element's own
//! isoparametric surface), h the thickness and s = −offset·h the position of the mid-surface
//! from the nodes along n (`*SHELL SECTION, OFFSET`, as for S4). With a thickness per node
//! (`*SHELL SECTION, NODAL THICKNESS`) h and s are hᵢ and sᵢ = −offset·hᵢ in the sum, so the
//! thickness is interpolated with the shape functions, h(ξ, η) = Σ Nᵢ hᵢ: the geometry of
//! CalculiX's expansion of such a shell into bricks (nodes at xᵢ ± hᵢ/2 nᵢ). Displacements: u = Σ Nᵢ
//! (uᵢ + dᵢ θᵢ × nᵢ), with 6 global DOFs per node (ux uy uz rx ry rz), so elements of any
//! orientation join without transformations; straight normals, no thickness change.
//!
//! Strains at a point: the 3-D displacement gradient ∂u/∂x, projected onto the lamina frame
//! (e₁, e₂ tangent, e₃ normal to the surface ζ = const): ε₁₁, ε₂₂, γ₁₂ with plane stress
//! (σ₃₃ = 0), γ₁₃, γ₂₃ with the shear factor 5/6. Thickness integration: 2-point Gauss.
//! Rigid-body motions give zero strain exactly (u = a + θ × x is reproduced by the field).
//!
//! Drilling: θ·e₃ has no displacement; it is held by the penalty of the flat shells,
//! k_d = [`super::DRILL_ALPHA`]·G·h per unit area on θ·e₃ − ½(∂u₂/∂x₁ − ∂u₁/∂x₂) at the
//! mid-surface, integrated with the element's full in-plane rule (with the reduced rule it
//! would leave zero-energy drilling patterns). Rigid rotations have θ·e₃ = ω: no energy.
//!
//! Mass: consistent, ρh on the mid-surface translation (which includes the offset lever
//! s θ × n) and ρh³/12 on all three rotations, as the MITC4 quad, with the full rule.

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::{DRILL_ALPHA, SHEAR_FACTOR, ShellError, ShellMaterial};

/// Shape functions and their ξ, η derivatives at a point, one entry per node.
pub(super) struct Shape {
    pub n: Vec<f64>,
    pub dxi: Vec<f64>,
    pub deta: Vec<f64>,
}

/// A quadrature rule on the element's reference domain: (ξ, η, weight).
pub(super) type Rule = [(f64, f64, f64)];

/// 2-point Gauss abscissa 1/√3 (through the thickness, and the 2 × 2 rules).
pub(super) const G2: f64 = 0.577_350_269_189_625_8;

/// A quadratic shell element prepared for integration.
pub(super) struct Curved<'a> {
    x: Vec<Vector3<f64>>,
    normals: Vec<Vector3<f64>>,
    shape: fn(f64, f64) -> Shape,
    /// Thickness at each node (m).
    h: Vec<f64>,
    /// Mid-surface position from each node along n (m): −offset·hᵢ.
    shift: Vec<f64>,
    /// All hᵢ equal: h(ξ, η) is h₀ exactly (no rounding of Σ Nᵢ h₀).
    uniform: bool,
    mat: &'a ShellMaterial,
}

/// What the strain operator needs at one point.
struct Point {
    shape: Shape,
    /// c[a][b] = (X⁻¹ e_b)_a: the natural-coordinate weights of ∂u/∂x · e_b.
    c: Matrix3<f64>,
    /// Lamina frame: columns e₁, e₂, e₃.
    frame: Matrix3<f64>,
    /// det X (volume element per dξ dη dζ, m³).
    det: f64,
}

fn v3(p: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(p[0], p[1], p[2])
}

impl<'a> Curved<'a> {
    /// Prepares an element: the nodal normals from the surface through the nodes, at the
    /// nodes' natural coordinates `nodes_nat`, oriented with `mean_normal`. Every point of
    /// `check` (and every node) must have a surface Jacobian (x,ξ × x,η)·n̄ > `tol`, else the
    /// element folds (misplaced midside node, wrong order): an error naming the point.
    pub(super) fn new(
        xyz: &[[f64; 3]],
        nodes_nat: &[(f64, f64)],
        shape: fn(f64, f64) -> Shape,
        h: &[f64],
        offset: f64,
        mat: &'a ShellMaterial,
        check: &Rule,
    ) -> Result<Self, ShellError> {
        for (i, p) in xyz.iter().enumerate() {
            if p.iter().any(|c| !c.is_finite()) {
                return Err(ShellError::NonFiniteCoordinate(i + 1));
            }
        }
        let x: Vec<Vector3<f64>> = xyz.iter().map(v3).collect();
        let tangents = |xi: f64, eta: f64| {
            let s = shape(xi, eta);
            let mut a = Vector3::zeros();
            let mut b = Vector3::zeros();
            for i in 0..x.len() {
                a += s.dxi[i] * x[i];
                b += s.deta[i] * x[i];
            }
            (a, b)
        };
        // Mean normal and size: the surface normal integrated over the element.
        let mut mean = Vector3::zeros();
        for &(xi, eta, w) in check {
            let (a, b) = tangents(xi, eta);
            mean += w * a.cross(&b);
        }
        let area = mean.norm();
        let size = (1..x.len()).map(|i| (x[i] - x[0]).norm()).fold(0.0, f64::max);
        let tol = super::frame::DEGENERATE_AREA * size * size;
        if area.is_nan() || area <= tol {
            return Err(ShellError::Degenerate { area, tol });
        }
        let mean = mean / area;
        let jac = |xi: f64, eta: f64| {
            let (a, b) = tangents(xi, eta);
            (a.cross(&b), a.cross(&b).dot(&mean))
        };
        let mut normals = Vec::with_capacity(x.len());
        for (k, &(xi, eta)) in nodes_nat.iter().enumerate() {
            let (nv, det) = jac(xi, eta);
            if det.is_nan() || det <= tol {
                return Err(ShellError::CurvedJacobian { det, xi, eta, node: Some(k + 1) });
            }
            normals.push(nv / nv.norm());
        }
        for &(xi, eta, _) in check {
            let (_, det) = jac(xi, eta);
            if det.is_nan() || det <= tol {
                return Err(ShellError::CurvedJacobian { det, xi, eta, node: None });
            }
        }
        let uniform = h.iter().all(|&t| t == h[0]);
        let shift = h.iter().map(|&t| -offset * t).collect();
        Ok(Self { x, normals, shape, h: h.to_vec(), shift, uniform, mat })
    }

    /// The thickness h(ξ, η) = Σ Nᵢ hᵢ at a point with shape functions `n`.
    fn thickness(&self, n: &[f64]) -> f64 {
        if self.uniform { self.h[0] } else { n.iter().zip(&self.h).map(|(a, b)| a * b).sum() }
    }

    fn ndof(&self) -> usize {
        6 * self.x.len()
    }

    /// Geometry at (ξ, η, ζ).
    fn point(&self, xi: f64, eta: f64, zeta: f64) -> Result<Point, ShellError> {
        let shape = (self.shape)(xi, eta);
        let mut xa = Vector3::zeros();
        let mut xb = Vector3::zeros();
        let mut xc = Vector3::zeros();
        let mut ma = Vector3::zeros(); // mid-surface tangent (ζ-independent frame)
        for i in 0..self.x.len() {
            let d = self.shift[i] + 0.5 * zeta * self.h[i];
            let p = self.x[i] + d * self.normals[i];
            xa += shape.dxi[i] * p;
            xb += shape.deta[i] * p;
            xc += (0.5 * self.h[i] * shape.n[i]) * self.normals[i];
            ma += shape.dxi[i] * (self.x[i] + self.shift[i] * self.normals[i]);
        }
        let xmat = Matrix3::from_columns(&[xa, xb, xc]);
        let det = xmat.determinant();
        let inv = xmat.try_inverse().filter(|_| det > 0.0).ok_or(ShellError::CurvedJacobian {
            det,
            xi,
            eta,
            node: None,
        })?;
        let e3 = xa.cross(&xb).normalize();
        let e1 = (ma - e3 * e3.dot(&ma)).normalize();
        let e2 = e3.cross(&e1);
        let frame = Matrix3::from_columns(&[e1, e2, e3]);
        Ok(Point { shape, c: inv * frame, frame, det })
    }

    /// For node i: the natural-derivative weights (along ξ, η, ζ) of a unit translation
    /// (g) and of a unit rotation's displacement field (g', times e_k × nᵢ).
    fn weights(&self, p: &Point, i: usize, zeta: f64) -> ([f64; 3], [f64; 3]) {
        let d = self.shift[i] + 0.5 * zeta * self.h[i];
        let s = &p.shape;
        ([s.dxi[i], s.deta[i], 0.0], [s.dxi[i] * d, s.deta[i] * d, 0.5 * self.h[i] * s.n[i]])
    }

    /// Lamina strains (ε₁₁, ε₂₂, γ₁₂, γ₁₃, γ₂₃) at (ξ, η, ζ) as rows over the element DOFs,
    /// and the drilling row θ·e₃ − ω (meaningful at ζ = 0), and det X.
    fn strain(&self, xi: f64, eta: f64, zeta: f64) -> Result<(DMatrix<f64>, Vec<f64>, f64), ShellError> {
        let p = self.point(xi, eta, zeta)?;
        let nn = self.x.len();
        let mut b = DMatrix::zeros(5, 6 * nn);
        let mut drill = vec![0.0; 6 * nn];
        let e = |k: usize| p.frame.column(k).into_owned();
        let (e1, e2, e3) = (e(0), e(1), e(2));
        // s_b = Σ_a c[a][b] g_a: the coefficient of the DOF's field vector in ∂u/∂x · e_b.
        let along = |g: &[f64; 3]| -> [f64; 3] {
            std::array::from_fn(|bb| (0..3).map(|a| p.c[(a, bb)] * g[a]).sum())
        };
        // ε from v_b = s_b·w (w the DOF's displacement direction): ε_ab = ½(e_a·w s_b + e_b·w s_a).
        let mut put = |col: usize, w: &Vector3<f64>, s: &[f64; 3], extra_drill: f64| {
            let ew = [e1.dot(w), e2.dot(w), e3.dot(w)];
            b[(0, col)] = ew[0] * s[0];
            b[(1, col)] = ew[1] * s[1];
            b[(2, col)] = ew[0] * s[1] + ew[1] * s[0];
            b[(3, col)] = ew[0] * s[2] + ew[2] * s[0];
            b[(4, col)] = ew[1] * s[2] + ew[2] * s[1];
            // ω = ½(e₂·H e₁ − e₁·H e₂)
            drill[col] = extra_drill - 0.5 * (ew[1] * s[0] - ew[0] * s[1]);
        };
        for i in 0..nn {
            let (g, gr) = self.weights(&p, i, zeta);
            let (s, sr) = (along(&g), along(&gr));
            for k in 0..3 {
                let mut ek = Vector3::zeros();
                ek[k] = 1.0;
                put(6 * i + k, &ek, &s, 0.0);
                let w = ek.cross(&self.normals[i]);
                put(6 * i + 3 + k, &w, &sr, p.shape.n[i] * e3[k]);
            }
        }
        Ok((b, drill, p.det))
    }

    /// Stiffness (6n × 6n, global): membrane, bending and transverse shear with the in-plane
    /// rule `rule` (2-point Gauss through the thickness), drilling with `drill_rule`.
    pub(super) fn stiffness(&self, rule: &Rule, drill_rule: &Rule) -> Result<DMatrix<f64>, ShellError> {
        let nu = self.mat.poisson;
        let c = self.mat.young / (1.0 - nu * nu);
        let g = self.mat.shear_modulus();
        let diag_shear = SHEAR_FACTOR * g;
        let ndof = self.ndof();
        let mut k = DMatrix::zeros(ndof, ndof);
        for &(xi, eta, w) in rule {
            for zeta in [-G2, G2] {
                let (b, _, det) = self.strain(xi, eta, zeta)?;
                // D B row by row (D is block diagonal: plane stress 3 × 3, shear 2 × 2).
                let mut db = DMatrix::zeros(5, ndof);
                for col in 0..ndof {
                    db[(0, col)] = c * (b[(0, col)] + nu * b[(1, col)]);
                    db[(1, col)] = c * (nu * b[(0, col)] + b[(1, col)]);
                    db[(2, col)] = c * 0.5 * (1.0 - nu) * b[(2, col)];
                    db[(3, col)] = diag_shear * b[(3, col)];
                    db[(4, col)] = diag_shear * b[(4, col)];
                }
                k += (w * det) * (b.transpose() * db);
            }
        }
        // Drilling penalty ∫ α G h (θ·e₃ − ω)² dA at the mid-surface, dA = det X · 2/h dξ dη
        // (h and det X at the point: dA·h/2 = det X dξ dη, so f = w det X · 2 α G).
        for &(xi, eta, w) in drill_rule {
            let (_, d, det) = self.strain(xi, eta, 0.0)?;
            let h = self.thickness(&(self.shape)(xi, eta).n);
            let f = w * det * 2.0 / h * (DRILL_ALPHA * g * h);
            for a in 0..ndof {
                if d[a] == 0.0 {
                    continue;
                }
                for bcol in 0..ndof {
                    k[(a, bcol)] += f * d[a] * d[bcol];
                }
            }
        }
        super::frame::symmetrize(&mut k);
        Ok(k)
    }

    /// Consistent mass (6n × 6n, global) with the rule `rule`.
    pub(super) fn mass(&self, rule: &Rule) -> Result<DMatrix<f64>, ShellError> {
        let nn = self.x.len();
        let ndof = self.ndof();
        let mut m = DMatrix::zeros(ndof, ndof);
        for &(xi, eta, w) in rule {
            let p = self.point(xi, eta, 0.0)?;
            let h = self.thickness(&p.shape.n);
            let rho_h = self.mat.density * h;
            let rho_i = self.mat.density * h.powi(3) / 12.0;
            let da = w * p.det * 2.0 / h;
            // u_mid = Σ Nᵢ (uᵢ + sᵢ θᵢ × nᵢ), θ = Σ Nᵢ θᵢ: rows (3) over the DOFs.
            let mut nu = DMatrix::zeros(3, ndof);
            for i in 0..nn {
                let ni = p.shape.n[i];
                for k in 0..3 {
                    nu[(k, 6 * i + k)] = ni;
                    let mut ek = Vector3::zeros();
                    ek[k] = 1.0;
                    let lever = ek.cross(&self.normals[i]) * (self.shift[i] * ni);
                    for r in 0..3 {
                        nu[(r, 6 * i + 3 + k)] = lever[r];
                    }
                }
            }
            m += (da * rho_h) * (nu.transpose() * &nu);
            for a in 0..nn {
                for bb in 0..nn {
                    let v = da * rho_i * p.shape.n[a] * p.shape.n[bb];
                    for k in 0..3 {
                        m[(6 * a + 3 + k, 6 * bb + 3 + k)] += v;
                    }
                }
            }
        }
        super::frame::symmetrize(&mut m);
        Ok(m)
    }

    /// Stress operator at (ξ, η): rows (bottom, mid, top) × (σ₁₁, σ₂₂, τ₁₂) in the lamina frame
    /// there, plane stress from the in-plane strains at ζ = −1, 0, 1 (Pa per unit DOF).
    pub(super) fn stress_operator(&self, xi: f64, eta: f64) -> Result<DMatrix<f64>, ShellError> {
        let nu = self.mat.poisson;
        let c = self.mat.young / (1.0 - nu * nu);
        let ndof = self.ndof();
        let mut s = DMatrix::zeros(9, ndof);
        for (k, zeta) in [-1.0, 0.0, 1.0].into_iter().enumerate() {
            let (b, _, _) = self.strain(xi, eta, zeta)?;
            for col in 0..ndof {
                s[(3 * k, col)] = c * (b[(0, col)] + nu * b[(1, col)]);
                s[(3 * k + 1, col)] = c * (nu * b[(0, col)] + b[(1, col)]);
                s[(3 * k + 2, col)] = c * 0.5 * (1.0 - nu) * b[(2, col)];
            }
        }
        Ok(s)
    }

    /// The lamina frame (columns e₁, e₂, e₃) at (ξ, η) on the mid-surface.
    pub(super) fn frame(&self, xi: f64, eta: f64) -> Result<Matrix3<f64>, ShellError> {
        Ok(self.point(xi, eta, 0.0)?.frame)
    }
}

/// HRZ lumping (Hinton, Rock & Zienkiewicz 1976, "A note on mass lumping and related
/// processes in the finite element method", Earthq. Eng. Struct. Dyn. 4): per DOF kind (ux,
/// uy, uz, rx, ry, rz), the diagonal of the consistent mass scaled so that the kind keeps its
/// total Σᵢⱼ Mᵢⱼ. Unlike the row sum it stays positive for quadratic elements (the row sums of
/// an 8-node serendipity mass are negative at the corners, those of a 6-node triangle zero).
pub(super) fn lump_hrz(m: &DMatrix<f64>) -> DMatrix<f64> {
    let nn = m.nrows() / 6;
    let mut diag = vec![0.0; m.nrows()];
    for d in 0..6 {
        let total: f64 =
            (0..nn).flat_map(|a| (0..nn).map(move |b| (a, b))).map(|(a, b)| m[(6 * a + d, 6 * b + d)]).sum();
        let dsum: f64 = (0..nn).map(|a| m[(6 * a + d, 6 * a + d)]).sum();
        for a in 0..nn {
            diag[6 * a + d] = m[(6 * a + d, 6 * a + d)] * total / dsum;
        }
    }
    DMatrix::from_diagonal(&nalgebra::DVector::from_vec(diag))
}
