//! The Model and Modes screens' figures: the wireframe with its mode shapes, the model
//! summary and the mode table.

use std::f64::consts::PI;

use super::{ModeRow, ModelView, RunResult, Wireframe};
use crate::model::{Dof, ElementType};
use crate::project::result::ModesArtefact;
use crate::report;

fn wireframe(result: &RunResult) -> Wireframe {
    let model = &result.artefacts.model;
    let analysis = match &result.artefacts.modes {
        ModesArtefact::Solved(a) => a,
        ModesArtefact::Imported(imported) => {
            // imported modes: the file's node table (coordinates from the model where it has none)
            let with = (!model.nodes.is_empty()).then_some(&**model);
            return match report::imported_geometry(imported, with) {
                Ok(g) => framed(g.nodes, g.edges, g.points, g.shapes, g.notes),
                Err(why) => framed(Vec::new(), Vec::new(), Vec::new(), Vec::new(), vec![why]),
            };
        }
    };
    let nodes: Vec<[f64; 3]> = model.nodes.iter().map(|n| n.xyz).collect();
    let (edges, points) = report::element_edges(model);
    let phi = &analysis.modes.phi;
    let shapes = (0..analysis.modes.len())
        .map(|j| {
            (0..nodes.len())
                .map(|n| {
                    std::array::from_fn(|k| {
                        analysis.topology.free_index(n, Dof::ALL[k]).map_or(0.0, |i| phi[(i, j)])
                    })
                })
                .collect()
        })
        .collect();
    framed(nodes, edges, points, shapes, Vec::new())
}

/// The wireframe of `nodes`: its bounding box, and the shapes scaled so the largest
/// translation of each is 1.
fn framed(
    nodes: Vec<[f64; 3]>,
    edges: Vec<(usize, usize)>,
    points: Vec<usize>,
    mut shapes: Vec<Vec<[f64; 3]>>,
    notes: Vec<String>,
) -> Wireframe {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in &nodes {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let (center, size) = if nodes.is_empty() {
        ([0.0; 3], 1.0)
    } else {
        (std::array::from_fn(|k| 0.5 * (lo[k] + hi[k])), (0..3).map(|k| hi[k] - lo[k]).fold(1e-3, f64::max))
    };
    for s in &mut shapes {
        let big = s.iter().map(|u| u.iter().map(|x| x * x).sum::<f64>()).fold(0.0, f64::max).sqrt();
        if big > 0.0 {
            for u in s.iter_mut() {
                for x in u.iter_mut() {
                    *x /= big;
                }
            }
        }
    }
    Wireframe { nodes, edges, points, shapes, center, size, notes }
}

pub(super) fn model_view(result: &RunResult) -> ModelView {
    let model = &result.artefacts.model;
    let modes = &result.artefacts.modes;
    let kinds = [
        ElementType::B31,
        ElementType::B33,
        ElementType::T3D2,
        ElementType::S4,
        ElementType::S4R,
        ElementType::S3,
        ElementType::Mass,
        ElementType::Spring1,
        ElementType::Spring2,
        ElementType::S8R,
        ElementType::S8,
        ElementType::S6,
        ElementType::B32,
        ElementType::B32R,
        ElementType::SpringA,
    ]
    .into_iter()
    .chain(crate::element::solid::TYPES);
    let elements = kinds
        .map(|k| (k.name(), model.elements.iter().filter(|e| e.kind == k).count()))
        .filter(|(_, n)| *n > 0)
        .collect();
    let mut supported: Vec<usize> = model.supports.iter().map(|s| s.node).collect();
    supported.sort_unstable();
    supported.dedup();
    ModelView {
        file: result.model.file.clone(),
        nodes: result.model.nodes,
        elements,
        free_dofs: result.model.free_dofs,
        total_mass: result.artefacts.basis.total_mass,
        reference_point_m: result.model.reference_point_m,
        supported_nodes: supported.len(),
        fixed_dofs: modes.supported_dofs(),
        warnings: modes.warnings(),
        wire: wireframe(result),
        modes_from: result.model.modes_from.clone(),
        static_state: result.model.static_state.clone(),
    }
}

pub(super) fn mode_rows(result: &RunResult) -> Vec<ModeRow> {
    let basis = &result.artefacts.basis;
    let xi = &result.artefacts.xi;
    let mut cum = [0.0; 6];
    (0..basis.len())
        .map(|r| {
            let f = basis.omega[r] / (2.0 * PI);
            let meff: [f64; 6] = std::array::from_fn(|k| {
                let t = basis.total_mass[k];
                if t > 0.0 { basis.participation[r][k].powi(2) / t } else { 0.0 }
            });
            for k in 0..6 {
                cum[k] += meff[k];
            }
            ModeRow {
                number: r + 1,
                f_hz: f,
                period_s: if f > 0.0 { 1.0 / f } else { f64::INFINITY },
                xi: xi.get(r).copied().unwrap_or(f64::NAN),
                gamma: basis.participation[r],
                meff,
                cumulative: cum,
            }
        })
        .collect()
}
