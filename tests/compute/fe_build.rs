//! Builders for small models written in Rust (the `.inp` reader does not know the quadratic
//! shells, B32/B32R and SPRINGA yet): nodes, elements, one material, properties, supports,
//! and a modal solve through the library (`deckspec::modes::analyse`).

use std::sync::Arc;

use deckspec::eigen::EigenOptions;
use deckspec::model::{
    Dof, Element, ElementId, ElementType, MassFormulation, Material, Model, Node, NodeId, Property,
    SectionShape, SourceLoc, Support,
};
use deckspec::modes::{ModalAnalysis, ModalOptions, analyse};

/// A source location in a fictitious `model.inp`.
pub fn loc(line: usize) -> SourceLoc {
    SourceLoc::new(&Arc::from("model.inp"), line, 1)
}

/// A model under construction. Node and element ids are their 1-based positions.
pub struct Builder {
    pub model: Model,
}

impl Builder {
    /// An empty model with one material (index 0).
    pub fn new(young: f64, poisson: f64, density: f64) -> Self {
        let material = Material {
            name: "STEEL".into(),
            young: Some(young),
            poisson: Some(poisson),
            density: Some(density),
            loc: loc(1),
        };
        Self { model: Model { materials: vec![material], ..Model::default() } }
    }

    pub fn node(&mut self, xyz: [f64; 3]) -> usize {
        let id = self.model.nodes.len() as u64 + 1;
        self.model.nodes.push(Node { id: NodeId(id), xyz, loc: loc(10 + id as usize) });
        self.model.nodes.len() - 1
    }

    pub fn property(&mut self, p: Property) -> usize {
        self.model.properties.push(p);
        self.model.properties.len() - 1
    }

    pub fn shell_section(&mut self, thickness: f64, offset: f64) -> usize {
        self.property(Property::Shell { material: 0, thickness, offset, nodal_thickness: false, loc: loc(2) })
    }

    pub fn beam_section(&mut self, shape: SectionShape, n1: [f64; 3]) -> usize {
        self.property(Property::Beam { material: 0, shape, n1, loc: loc(3) })
    }

    pub fn element(&mut self, kind: ElementType, nodes: &[usize], property: usize) -> usize {
        let id = self.model.elements.len() as u64 + 1;
        self.model.elements.push(Element {
            id: ElementId(id),
            kind,
            nodes: nodes.to_vec(),
            property: Some(property),
            prestress: None,
            loc: loc(1000 + id as usize),
        });
        self.model.elements.len() - 1
    }

    pub fn support(&mut self, node: usize, dofs: &[Dof]) {
        self.model.supports.push(Support { node, dofs: dofs.to_vec(), loc: loc(5) });
    }

    pub fn lumped(&mut self) {
        self.model.mass_formulation = MassFormulation::Lumped;
    }
}

/// The lowest `count` modes of a model (sparse solver, Sturm check on).
pub fn solve(model: &Model, count: usize) -> ModalAnalysis {
    let opts =
        ModalOptions { eigen: EigenOptions { modes: count, ..EigenOptions::default() }, reference: None };
    analyse(model, &opts).expect("modal analysis")
}

/// Frequencies (Hz) of the lowest `count` modes.
pub fn frequencies(model: &Model, count: usize) -> Vec<f64> {
    let a = solve(model, count);
    (0..a.modes.len()).map(|i| a.frequency_hz(i)).collect()
}
