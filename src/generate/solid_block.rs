//! A rectangular block of solid elements: `cells` hexahedral cells along x, y, z over
//! `size`, each cell one hexahedron (C3D8, C3D8I, C3D8R, C3D20, C3D20R), six tetrahedra
//! (C3D4, C3D10; the Kuhn subdivision along the cell diagonal from its low to its high
//! corner, conforming between cells) or two wedges (C3D6, C3D15; the cell's xy face cut along
//! its diagonal from (0, 0) to (1, 1), extruded in z). Quadratic elements have straight edges
//! with their mid-edge nodes at the middle. The face x = 0 is clamped (node set `FIX`,
//! ux uy uz), the face x = lx is node set `TIP`.
//!
//! [`SolidBlock::build`] gives both the `.inp` text (CalculiX/Abaqus syntax, for peers and
//! for the reader) and the same model as a [`Model`] whose source locations are the lines of
//! that text, so errors found in the model point at the deck.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::model::{
    Dof, Element, ElementId, ElementType, Material, Model, Node, NodeId, Property, SourceLoc, Support,
};

/// What the generated deck's step does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// `*FREQUENCY` with this many modes.
    Frequency(usize),
    /// `*STATIC` with a total force (N) along −z spread evenly over the nodes of `TIP`, and
    /// `*NODE PRINT` of their displacements.
    StaticTipLoad(f64),
}

/// The block's dimensions, mesh and material.
#[derive(Debug, Clone, PartialEq)]
pub struct SolidBlock {
    /// Any solid element type.
    pub kind: ElementType,
    /// lx, ly, lz (m).
    pub size: [f64; 3],
    /// Hexahedral cells along x, y, z (≥ 1 each).
    pub cells: [usize; 3],
    /// E (Pa), ν, ρ (kg/m³).
    pub young: f64,
    pub poisson: f64,
    pub density: f64,
    /// Clamp the face x = 0.
    pub clamped: bool,
}

impl SolidBlock {
    /// Steel (E = 210 GPa, ν = 0.3, ρ = 7850 kg/m³), clamped at x = 0.
    pub fn steel(kind: ElementType, size: [f64; 3], cells: [usize; 3]) -> Self {
        Self { kind, size, cells, young: 210e9, poisson: 0.3, density: 7850.0, clamped: true }
    }

    /// The deck for `step` and the same model (source locations: the lines of the deck in
    /// file `file`).
    pub fn build(&self, file: &str, step: Step) -> Result<(String, Model), String> {
        if !self.kind.is_solid() {
            return Err(format!("{} is not a solid element type", self.kind.name()));
        }
        if self.cells.contains(&0) || self.size.iter().any(|l| !(l.is_finite() && *l > 0.0)) {
            return Err(format!("cells {:?} and size {:?} must be positive", self.cells, self.size));
        }
        let cell = cell_elements(self.kind);
        let [nx, ny, nz] = self.cells;
        // element connectivity on the doubled lattice, then the used lattice points numbered
        // in (z, y, x) order
        let mut elements: Vec<Vec<[usize; 3]>> = Vec::new();
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    for e in &cell {
                        elements.push(e.iter().map(|o| [2 * i + o[0], 2 * j + o[1], 2 * k + o[2]]).collect());
                    }
                }
            }
        }
        let mut index: BTreeMap<[usize; 3], usize> = BTreeMap::new();
        for p in elements.iter().flatten() {
            index.insert([p[2], p[1], p[0]], 0);
        }
        for (n, v) in index.values_mut().enumerate() {
            *v = n;
        }
        let at = |p: &[usize; 3]| index[&[p[2], p[1], p[0]]];
        let h =
            [self.size[0] / (2 * nx) as f64, self.size[1] / (2 * ny) as f64, self.size[2] / (2 * nz) as f64];
        let face = |x: usize| -> Vec<usize> {
            index.iter().filter(|(zyx, _)| zyx[2] == x).map(|(_, &n)| n).collect()
        };
        let mesh = Mesh {
            title: format!(
                "deckspec solid block: {}, {} x {} x {} m, {}x{}x{} cells (generated)",
                self.kind.name(),
                self.size[0],
                self.size[1],
                self.size[2],
                nx,
                ny,
                nz
            ),
            kind: self.kind,
            nodes: index
                .keys()
                .map(|zyx| [zyx[2] as f64 * h[0], zyx[1] as f64 * h[1], zyx[0] as f64 * h[2]])
                .collect(),
            elements: elements.iter().map(|nodes| nodes.iter().map(at).collect()).collect(),
            fix: face(0),
            tip: face(2 * nx),
            material: [self.young, self.poisson, self.density],
            clamped: self.clamped,
        };
        Ok(mesh.deck(file, step))
    }
}

/// The elements of one hexahedral cell of `kind` as lists of node positions on the doubled
/// lattice, offsets 0..=2 from the cell's low corner (corners first, then the mid-edge
/// nodes): one hexahedron, six tetrahedra (Kuhn) or two wedges, as [`SolidBlock`] describes.
/// The tetrahedra and wedges are positively oriented in a right-handed (x, y, z) lattice.
pub(crate) fn cell_elements(kind: ElementType) -> Vec<Vec<[usize; 3]>> {
    let corners: Vec<Vec<[usize; 3]>> = match kind {
        ElementType::C3D4 | ElementType::C3D10 => {
            let mut tets = Vec::new();
            for perm in [[0, 1, 2], [1, 2, 0], [2, 0, 1], [0, 2, 1], [2, 1, 0], [1, 0, 2]] {
                let mut p = [0usize; 3];
                let mut path = vec![p];
                for &axis in &perm {
                    p[axis] += 2;
                    path.push(p);
                }
                // odd permutations: swap two nodes for a positive volume
                let even = matches!(perm, [0, 1, 2] | [1, 2, 0] | [2, 0, 1]);
                if !even {
                    path.swap(1, 2);
                }
                tets.push(path);
            }
            tets
        }
        ElementType::C3D6 | ElementType::C3D15 => {
            let tri = [[[0, 0], [2, 0], [2, 2]], [[0, 0], [2, 2], [0, 2]]];
            tri.iter()
                .map(|t| {
                    let mut w: Vec<[usize; 3]> = t.iter().map(|&[x, y]| [x, y, 0]).collect();
                    w.extend(t.iter().map(|&[x, y]| [x, y, 2]));
                    w
                })
                .collect()
        }
        _ => {
            let hex = crate::element::solid::shape::HEX_NODES[..8]
                .iter()
                .map(|c| [(c[0] + 1.0) as usize, (c[1] + 1.0) as usize, (c[2] + 1.0) as usize])
                .collect();
            vec![hex]
        }
    };
    let quadratic = kind.node_count() > corners[0].len();
    corners
        .into_iter()
        .map(|mut c| {
            if quadratic {
                let edges = crate::element::solid::edges(kind);
                // the split edges run corner → mid → corner: every second pair starts at a
                // corner and ends at the mid-edge node
                let mids: Vec<[usize; 3]> = edges
                    .chunks(2)
                    .map(|pair| {
                        let (a, b) = (c[pair[0][0]], c[pair[1][1]]);
                        [a[0].midpoint(b[0]), a[1].midpoint(b[1]), a[2].midpoint(b[2])]
                    })
                    .collect();
                c.extend(mids);
            }
            c
        })
        .collect()
}

/// A solid mesh ready to be written: node positions (numbered 1.. in this order), element
/// connectivity (indices into `nodes`), the node sets `FIX` (clamped in ux uy uz when
/// `clamped`) and `TIP` (where [`Step::StaticTipLoad`] loads), one isotropic material
/// (E, ν, ρ). Shared by the generators of solid models ([`SolidBlock`],
/// `super::pedestal::Pedestal`).
pub(crate) struct Mesh {
    /// The deck's first comment line (after `** `).
    pub title: String,
    pub kind: ElementType,
    pub nodes: Vec<[f64; 3]>,
    pub elements: Vec<Vec<usize>>,
    pub fix: Vec<usize>,
    pub tip: Vec<usize>,
    pub material: [f64; 3],
    pub clamped: bool,
}

impl Mesh {
    /// The deck for `step` and the same model (source locations: the lines of the deck in
    /// file `file`).
    pub fn deck(self, file: &str, step: Step) -> (String, Model) {
        let file: Arc<str> = Arc::from(file);
        let mut s = String::new();
        let mut line = 0usize;
        let loc = |line: usize| SourceLoc::new(&file, line, 1);
        let mut push = |s: &mut String, text: &str| {
            s.push_str(text);
            s.push('\n');
            line += text.lines().count().max(1);
            line
        };
        let mut model = Model::default();
        push(&mut s, &format!("** {}", self.title));
        push(&mut s, "*NODE, NSET=NALL");
        for (n, xyz) in self.nodes.iter().enumerate() {
            let l = push(&mut s, &format!("{}, {:.12e}, {:.12e}, {:.12e}", n + 1, xyz[0], xyz[1], xyz[2]));
            model.nodes.push(Node { id: NodeId(n as u64 + 1), xyz: *xyz, loc: loc(l) });
        }
        push(&mut s, &format!("*ELEMENT, TYPE={}, ELSET=SOLID", self.kind.name()));
        for (e, nodes) in self.elements.iter().enumerate() {
            let ids: Vec<String> = nodes.iter().map(|n| (n + 1).to_string()).collect();
            // at most 16 entries on a data line: continue the 20-node elements
            let text = if ids.len() > 15 {
                format!("{}, {},\n{}", e + 1, ids[..15].join(", "), ids[15..].join(", "))
            } else {
                format!("{}, {}", e + 1, ids.join(", "))
            };
            let l = push(&mut s, &text);
            model.elements.push(Element {
                id: ElementId(e as u64 + 1),
                kind: self.kind,
                nodes: nodes.clone(),
                property: Some(0),
                prestress: None,
                loc: loc(l + 1 - text.lines().count()),
            });
        }
        let n_elements = self.elements.len();
        for (name, nodes) in [("FIX", self.fix), ("TIP", self.tip)] {
            push(&mut s, &format!("*NSET, NSET={name}"));
            for chunk in nodes.chunks(16) {
                let ids: Vec<String> = chunk.iter().map(|n| (n + 1).to_string()).collect();
                push(&mut s, &ids.join(", "));
            }
            model.nsets.insert(name.to_string(), nodes);
        }
        model.elsets.insert("SOLID".to_string(), (0..n_elements).collect());
        let [young, poisson, density] = self.material;
        let l = push(&mut s, "*MATERIAL, NAME=STEEL");
        model.materials.push(Material {
            name: "STEEL".to_string(),
            young: Some(young),
            poisson: Some(poisson),
            density: Some(density),
            loc: loc(l),
        });
        push(&mut s, "*ELASTIC");
        push(&mut s, &format!("{young:e}, {poisson}"));
        push(&mut s, "*DENSITY");
        push(&mut s, &format!("{density}"));
        let l = push(&mut s, "*SOLID SECTION, ELSET=SOLID, MATERIAL=STEEL");
        model.properties.push(Property::Solid { material: 0, loc: loc(l) });
        if self.clamped {
            push(&mut s, "*BOUNDARY");
            let l = push(&mut s, "FIX, 1, 3");
            for &n in &model.nsets["FIX"] {
                model.supports.push(Support { node: n, dofs: vec![Dof::Ux, Dof::Uy, Dof::Uz], loc: loc(l) });
            }
        }
        push(&mut s, "*STEP");
        match step {
            Step::Frequency(modes) => {
                push(&mut s, "*FREQUENCY");
                push(&mut s, &modes.to_string());
                model.modes_requested = Some(modes);
            }
            Step::StaticTipLoad(force) => {
                let tip = &model.nsets["TIP"];
                push(&mut s, "*STATIC");
                push(&mut s, "*CLOAD");
                push(&mut s, &format!("TIP, 3, {:.9e}", -force / tip.len() as f64));
                push(&mut s, "*NODE PRINT, NSET=TIP");
                push(&mut s, "U");
            }
        }
        push(&mut s, "*END STEP");
        (s, model)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_type_meshes_a_block_with_the_expected_counts_and_positive_volumes() {
        // 2 × 1 × 1 cells: hexahedra 2, tetrahedra 12, wedges 4; volume 2 × 1 × 0.5 = 1 m³
        for kind in crate::element::solid::TYPES {
            let block = SolidBlock::steel(kind, [2.0, 1.0, 0.5], [2, 1, 1]);
            let (text, model) = block.build("block.inp", Step::Frequency(5)).expect("block");
            let per_cell = match kind.node_count() {
                4 | 10 => 6,
                6 | 15 => 2,
                _ => 1,
            };
            assert_eq!(model.elements.len(), 2 * per_cell, "{}", kind.name());
            let mut volume = 0.0;
            for e in 0..model.elements.len() {
                let em = crate::element::element_matrices(&model, e).expect("element");
                // Σ of one direction's consistent mass block = ρ V
                let n = em.m.nrows();
                volume += (0..n)
                    .step_by(3)
                    .map(|i| (0..n).step_by(3).map(|j| em.m[(i, j)]).sum::<f64>())
                    .sum::<f64>()
                    / 7850.0;
            }
            assert!((volume - 1.0).abs() < 1e-12, "{}: volume {volume}", kind.name());
            assert!(text.contains(&format!("*ELEMENT, TYPE={}, ELSET=SOLID", kind.name())));
            // the element's source line is its data line in the text
            let el = &model.elements[1];
            let data = text.lines().nth(el.loc.line - 1).expect("line");
            assert!(data.starts_with("2, "), "{}: {data}", kind.name());
        }
    }
}
