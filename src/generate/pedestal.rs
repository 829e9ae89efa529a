//! A crane pedestal of solid elements: a hollow steel cylinder (outer diameter, wall,
//! height) clamped at its base, with a flange ring at its top (the slewing-ring seat: from the
//! wall's inner face out to a larger diameter, thicker than the wall), issue #18's benchmark
//! model.
//!
//! The mesh is structured in (r, θ, z): cell boundaries evenly spaced across the wall, across
//! the flange's overhang (outer face of the wall → flange diameter), around the circumference,
//! up the wall below the flange and through the flange. A cell is part of the pedestal when it
//! lies in the wall or in the flange's layers. Each cell is split as
//! [`SolidBlock`](super::solid_block::SolidBlock)'s cells are
//! (six Kuhn tetrahedra for C3D4/C3D10, one hexahedron, two wedges), with the (r, θ, z)
//! lattice as (x, y, z) (right-handed, so the orientation is kept), periodic in θ.
//!
//! Geometry, stated: every corner node is on its circle r = rᵢ at θⱼ = 2πj/n, every edge is
//! **straight** and the mid-edge nodes of quadratic elements are at the middle of the straight
//! edge (the chord), not on the circle. So the cells are prisms over plane trapezoids with
//! plane faces, the elements are exactly affine (C3D10) and the mesh's volume is exactly that
//! of the faceted pedestal, n/2 · sin(2π/n) · Σ (r_out² − r_in²) h, a factor
//! sin(2π/n)/(2π/n) ≈ 1 − (2π/n)²/6 of the round one ([`Pedestal::faceted_volume`],
//! [`Pedestal::volume`]).
//!
//! Node sets: `FIX` the base z = 0 (clamped in ux uy uz), `TIP` the top face of the flange.
//! [`Pedestal::build`] gives the `.inp` text and the same [`Model`], as
//! [`SolidBlock::build`](super::solid_block::SolidBlock::build).

use std::collections::BTreeMap;
use std::f64::consts::PI;

use super::solid_block::{Mesh, Step, cell_elements};
use crate::model::{ElementType, Model};

/// The pedestal's dimensions (m), mesh and material.
#[derive(Debug, Clone, PartialEq)]
pub struct Pedestal {
    /// Any solid element type.
    pub kind: ElementType,
    /// Outer diameter of the cylinder.
    pub outer_diameter: f64,
    /// Wall thickness (inner diameter = outer − 2 · wall).
    pub wall: f64,
    /// Height from the base to the top of the flange.
    pub height: f64,
    /// Outer diameter of the flange ring (≥ the cylinder's; equal: no overhang, a plain tube).
    pub flange_diameter: f64,
    /// Thickness of the flange ring (along z, at the top).
    pub flange_thickness: f64,
    /// Cells across the wall, across the flange's overhang (0 when there is none), around the
    /// circumference (≥ 3), up the wall below the flange, through the flange.
    pub cells_wall: usize,
    pub cells_overhang: usize,
    pub cells_around: usize,
    pub cells_up: usize,
    pub cells_flange: usize,
    /// E (Pa), ν, ρ (kg/m³).
    pub young: f64,
    pub poisson: f64,
    pub density: f64,
}

impl Pedestal {
    /// Issue #18's benchmark model: a steel pedestal, outer Ø 2.0 m, wall 40 mm, 4.0 m high,
    /// with a flange ring Ø 2.4 m × 100 mm at its top, C3D10, one cell across the wall (40
    /// mm), 90 around (70 mm at the outer face), 27 up the wall (144 mm), 3 across the
    /// overhang (67 mm), 1 through the flange: 16,740 elements, 34,020 nodes, 100,440 free
    /// DOFs.
    pub fn crane() -> Self {
        Self {
            kind: ElementType::C3D10,
            outer_diameter: 2.0,
            wall: 0.04,
            height: 4.0,
            flange_diameter: 2.4,
            flange_thickness: 0.1,
            cells_wall: 1,
            cells_overhang: 3,
            cells_around: 90,
            cells_up: 27,
            cells_flange: 1,
            young: 210e9,
            poisson: 0.3,
            density: 7850.0,
        }
    }

    /// The same pedestal on a coarse mesh (a test size): 24 cells around, 6 up the wall, 1
    /// across the overhang: 1,152 C3D10, 2,448 nodes, 6,912 free DOFs.
    pub fn coarse() -> Self {
        Self { cells_overhang: 1, cells_around: 24, cells_up: 6, ..Self::crane() }
    }

    /// Inner, outer and flange radii.
    fn radii(&self) -> [f64; 3] {
        let ro = 0.5 * self.outer_diameter;
        [ro - self.wall, ro, 0.5 * self.flange_diameter]
    }

    /// Nodes of the mesh: 2n · [(2w + 1)(2(u + f) + 1) + 2o(2f + 1)] for quadratic tetrahedra
    /// (every point of the doubled lattice is used; n around, w across the wall, o across the
    /// overhang, u up, f through the flange); n · [(w + 1)(u + f + 1) + o(f + 1)] for
    /// elements with corner nodes only; `None` for the other quadratic types.
    pub fn node_count(&self) -> Option<usize> {
        let (w, o, n, u, f) =
            (self.cells_wall, self.cells_overhang, self.cells_around, self.cells_up, self.cells_flange);
        let points = |d: usize| d * n * ((d * w + 1) * (d * (u + f) + 1) + d * o * (d * f + 1));
        match self.kind.node_count() {
            4 | 6 | 8 => Some(points(1)),
            10 => Some(points(2)),
            _ => None,
        }
    }

    /// Elements of the mesh: cells × (6 tetrahedra, 2 wedges or 1 hexahedron).
    pub fn element_count(&self) -> usize {
        let cells = self.cells_around
            * (self.cells_wall * (self.cells_up + self.cells_flange)
                + self.cells_overhang * self.cells_flange);
        cells * cell_elements(self.kind).len()
    }

    /// Volume of the round pedestal (m³): π[(r_o² − r_i²) H + (r_f² − r_o²) t_f].
    pub fn volume(&self) -> f64 {
        let [ri, ro, rf] = self.radii();
        PI * ((ro * ro - ri * ri) * self.height + (rf * rf - ro * ro) * self.flange_thickness)
    }

    /// Volume of the faceted pedestal the mesh fills (m³): [`Self::volume`] × sin(2π/n)/(2π/n).
    pub fn faceted_volume(&self) -> f64 {
        let a = 2.0 * PI / self.cells_around as f64;
        self.volume() * a.sin() / a
    }

    /// The deck for `step` and the same model (source locations: the lines of the deck in
    /// file `file`).
    pub fn build(&self, file: &str, step: Step) -> Result<(String, Model), String> {
        if !self.kind.is_solid() {
            return Err(format!("{} is not a solid element type", self.kind.name()));
        }
        let [ri, ro, rf] = self.radii();
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let valid = positive(self.wall)
            && positive(ri)
            && positive(self.flange_thickness)
            && positive(self.height - self.flange_thickness)
            && rf >= ro;
        if !valid {
            return Err(format!(
                "pedestal Ø {} m, wall {} m, height {} m, flange Ø {} m × {} m: need 0 < wall < radius, \
                 0 < flange thickness < height and flange Ø ≥ outer Ø",
                self.outer_diameter, self.wall, self.height, self.flange_diameter, self.flange_thickness
            ));
        }
        if self.cells_wall == 0
            || self.cells_up == 0
            || self.cells_flange == 0
            || self.cells_around < 3
            || (self.cells_overhang == 0) != (rf == ro)
        {
            return Err(format!(
                "pedestal cells: wall {}, overhang {}, around {}, up {}, flange {}: need ≥ 1 across the wall, \
                 up and through the flange, ≥ 3 around, and ≥ 1 across the overhang exactly when the \
                 flange is wider than the cylinder",
                self.cells_wall, self.cells_overhang, self.cells_around, self.cells_up, self.cells_flange
            ));
        }
        let (w, o, n, u, f) =
            (self.cells_wall, self.cells_overhang, self.cells_around, self.cells_up, self.cells_flange);
        // cell boundaries along r and z
        let mut r: Vec<f64> = (0..=w).map(|i| ri + (ro - ri) * i as f64 / w as f64).collect();
        r.extend((1..=o).map(|i| ro + (rf - ro) * i as f64 / o as f64));
        r[w] = ro;
        let z0 = self.height - self.flange_thickness;
        let mut z: Vec<f64> = (0..=u).map(|k| z0 * k as f64 / u as f64).collect();
        z.extend((1..=f).map(|k| z0 + self.flange_thickness * k as f64 / f as f64));
        z[u + f] = self.height;
        let corner = |i: usize, j: usize, k: usize| {
            let t = 2.0 * PI * (j % n) as f64 / n as f64;
            [r[i] * t.cos(), r[i] * t.sin(), z[k]]
        };
        let cell = cell_elements(self.kind);
        let mut elements: Vec<Vec<[usize; 3]>> = Vec::with_capacity(self.element_count());
        for k in 0..u + f {
            for j in 0..n {
                for i in 0..w + o {
                    if i < w || k >= u {
                        for e in &cell {
                            elements.push(
                                e.iter()
                                    .map(|q| [2 * i + q[0], (2 * j + q[1]) % (2 * n), 2 * k + q[2]])
                                    .collect(),
                            );
                        }
                    }
                }
            }
        }
        // the used lattice points numbered in (z, θ, r) order
        let mut index: BTreeMap<[usize; 3], usize> = BTreeMap::new();
        for p in elements.iter().flatten() {
            index.insert([p[2], p[1], p[0]], 0);
        }
        for (m, v) in index.values_mut().enumerate() {
            *v = m;
        }
        // a point of the doubled lattice is the middle of the straight edge from its low
        // corner (halved indices) to the corner one step up along each odd index
        let nodes = index
            .keys()
            .map(|&[c, b, a]| {
                let lo = corner(a / 2, b / 2, c / 2);
                let hi = corner(a / 2 + a % 2, b / 2 + b % 2, c / 2 + c % 2);
                [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])]
            })
            .collect();
        let at = |p: &[usize; 3]| index[&[p[2], p[1], p[0]]];
        let level = |c: usize| -> Vec<usize> {
            index.iter().filter(|(zta, _)| zta[0] == c).map(|(_, &m)| m).collect()
        };
        let mesh = Mesh {
            title: format!(
                "deckspec crane pedestal: {}, outer diameter {} m, wall {} m, height {} m, flange diameter {} m x {} m, \
                 cells wall {w}, overhang {o}, around {n}, up {u}, flange {f} (generated)",
                self.kind.name(),
                self.outer_diameter,
                self.wall,
                self.height,
                self.flange_diameter,
                self.flange_thickness
            ),
            kind: self.kind,
            nodes,
            elements: elements.iter().map(|e| e.iter().map(at).collect()).collect(),
            fix: level(0),
            tip: level(2 * (u + f)),
            material: [self.young, self.poisson, self.density],
            clamped: true,
        };
        Ok(mesh.deck(file, step))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signed volume of a tetrahedron's corners.
    fn tet_volume(x: [[f64; 3]; 4]) -> f64 {
        let d = |i: usize| [x[i][0] - x[0][0], x[i][1] - x[0][1], x[i][2] - x[0][2]];
        let (a, b, c) = (d(1), d(2), d(3));
        (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]))
            / 6.0
    }

    #[test]
    fn the_pedestal_fills_the_faceted_volume_with_positive_elements_and_the_counted_nodes() {
        for p in [
            Pedestal::coarse(),
            Pedestal { cells_wall: 2, cells_around: 7, cells_up: 2, cells_flange: 2, ..Pedestal::coarse() },
            // a plain tube (no overhang)
            Pedestal {
                flange_diameter: 2.0,
                cells_overhang: 0,
                cells_around: 5,
                cells_up: 3,
                ..Pedestal::coarse()
            },
        ] {
            let (text, model) = p.build("pedestal.inp", Step::Frequency(5)).expect("pedestal");
            assert_eq!(Some(model.nodes.len()), p.node_count(), "{p:?}");
            assert_eq!(model.elements.len(), p.element_count(), "{p:?}");
            // every corner tetrahedron positive, and the sum of their volumes is the faceted
            // pedestal's to rounding (sums of ~1e3 terms of 1e-4 m³: 1e-12 relative)
            let mut corners = 0.0;
            for e in &model.elements {
                let x = [0, 1, 2, 3].map(|i| model.nodes[e.nodes[i]].xyz);
                let v = tet_volume(x);
                assert!(v > 0.0, "element {} volume {v}", e.id.0);
                corners += v;
            }
            let faceted = p.faceted_volume();
            assert!((corners - faceted).abs() < 1e-12 * faceted, "{corners} vs {faceted}");
            // the C3D10 mass (Σ of one direction's consistent mass block = ρ V, which also
            // checks the Jacobians at every integration point) gives the same volume
            let mut volume = 0.0;
            for e in 0..model.elements.len() {
                let em = crate::element::element_matrices(&model, e).expect("element");
                let k = em.m.nrows();
                volume += (0..k)
                    .step_by(3)
                    .map(|i| (0..k).step_by(3).map(|j| em.m[(i, j)]).sum::<f64>())
                    .sum::<f64>()
                    / p.density;
            }
            assert!((volume - faceted).abs() < 1e-12 * faceted, "{volume} vs {faceted}");
            // and the faceting shortfall is (2π/n)²/6 to leading order
            let a = 2.0 * PI / p.cells_around as f64;
            let short = 1.0 - faceted / p.volume();
            assert!((short - a * a / 6.0).abs() < a.powi(4) / 100.0, "{short}");
            // mid-edge nodes at the middle of their straight edge
            for e in model.elements.iter().take(50) {
                for (m, [a, b]) in [[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]].iter().enumerate() {
                    let (xa, xb, xm) = (
                        model.nodes[e.nodes[*a]].xyz,
                        model.nodes[e.nodes[*b]].xyz,
                        model.nodes[e.nodes[4 + m]].xyz,
                    );
                    for d in 0..3 {
                        assert!((0.5 * (xa[d] + xb[d]) - xm[d]).abs() < 1e-15, "element {}", e.id.0);
                    }
                }
            }
            // the base is clamped, the top set is the flange's top face
            assert!(model.nsets["FIX"].iter().all(|&m| model.nodes[m].xyz[2] == 0.0));
            assert!(model.nsets["TIP"].iter().all(|&m| model.nodes[m].xyz[2] == p.height));
            assert_eq!(model.supports.len(), model.nsets["FIX"].len());
            assert!(text.starts_with("** deckspec crane pedestal: C3D10"));
        }
        // the bench model's counts
        let crane = Pedestal::crane();
        assert_eq!((crane.node_count(), crane.element_count()), (Some(34_020), 16_740));
        let coarse = Pedestal::coarse();
        assert_eq!((coarse.node_count(), coarse.element_count()), (Some(2_448), 1_152));
    }

    #[test]
    fn a_pedestal_that_cannot_be_meshed_is_refused() {
        let e = Pedestal { cells_around: 2, ..Pedestal::coarse() }
            .build("p.inp", Step::Frequency(1))
            .unwrap_err();
        assert!(e.starts_with("pedestal cells: wall 1, overhang 1, around 2, up 6, flange 1: need"), "{e}");
        let e = Pedestal { wall: 1.5, ..Pedestal::coarse() }.build("p.inp", Step::Frequency(1)).unwrap_err();
        assert!(e.starts_with("pedestal Ø 2 m, wall 1.5 m, height 4 m, flange Ø 2.4 m × 0.1 m: need"), "{e}");
    }
}
