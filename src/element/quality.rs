//! Shell mesh quality (VERIFICATION B7): one element's report, and the model's worst values
//! at a glance ([`MeshQuality`]).

use super::shell;
use crate::model::{Element, ElementType, Model};

/// The mesh-quality report of a shell element (`None` for other elements or missing nodes).
pub(super) fn shell_quality(model: &Model, el: &Element) -> Option<shell::QualityReport> {
    if !matches!(el.kind, ElementType::S4 | ElementType::S4R | ElementType::S3) {
        return None;
    }
    let xyz: Vec<[f64; 3]> = el.nodes.iter().filter_map(|&n| model.nodes.get(n)).map(|n| n.xyz).collect();
    match xyz.as_slice() {
        [a, b, c] => Some(shell::check_tri(&[*a, *b, *c])),
        [a, b, c, d] => Some(shell::check_quad(&[*a, *b, *c, *d])),
        _ => None,
    }
}

/// The extreme value of one quality measure over a model's shells, and where it is.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct QualityExtreme {
    pub value: f64,
    /// Element id (the number of the `*ELEMENT` line).
    pub element: u64,
}

/// Mesh quality of a model's shell elements at a glance (VERIFICATION B7): how many were
/// checked, how many have warnings or errors, and the worst value of each measure with the
/// element that has it. The per-element findings are [`element_warnings`](super::element_warnings).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshQuality {
    pub shell_elements: usize,
    pub with_warnings: usize,
    pub with_errors: usize,
    /// Largest warp (quads; corner distance from the mean plane / mean diagonal).
    pub warp_max: Option<QualityExtreme>,
    /// Largest aspect ratio (longest / shortest edge).
    pub aspect_max: Option<QualityExtreme>,
    /// Smallest skew angle (°; 90 for a rectangle or an equilateral triangle).
    pub skew_min_deg: Option<QualityExtreme>,
    /// Smallest and largest interior angle (°).
    pub angle_min_deg: Option<QualityExtreme>,
    pub angle_max_deg: Option<QualityExtreme>,
    /// Smallest Jacobian ratio (min / max det J; quads).
    pub jacobian_ratio_min: Option<QualityExtreme>,
}

/// The [`MeshQuality`] of the model's shells; `None` when it has none.
pub fn mesh_quality(model: &Model) -> Option<MeshQuality> {
    let mut q = MeshQuality {
        shell_elements: 0,
        with_warnings: 0,
        with_errors: 0,
        warp_max: None,
        aspect_max: None,
        skew_min_deg: None,
        angle_min_deg: None,
        angle_max_deg: None,
        jacobian_ratio_min: None,
    };
    // keeps the element with the larger `key(value)`; NaN never replaces a value
    let keep = |slot: &mut Option<QualityExtreme>, value: f64, key: fn(f64) -> f64, el: &Element| {
        if slot.as_ref().is_none_or(|x| key(value) > key(x.value)) {
            *slot = Some(QualityExtreme { value, element: el.id.0 });
        }
    };
    for el in &model.elements {
        let Some(r) = shell_quality(model, el) else { continue };
        q.shell_elements += 1;
        if r.has_errors() {
            q.with_errors += 1;
        } else if !r.issues.is_empty() {
            q.with_warnings += 1;
        }
        // written to skip NaN too
        if r.jacobian_min.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            continue; // the measures of a degenerate or inverted element mean nothing
        }
        if el.kind != ElementType::S3 {
            keep(&mut q.warp_max, r.warp, |v| v, el);
            keep(&mut q.jacobian_ratio_min, r.jacobian_ratio, |v| -v, el);
        }
        keep(&mut q.aspect_max, r.aspect, |v| v, el);
        keep(&mut q.skew_min_deg, r.skew_deg, |v| -v, el);
        keep(&mut q.angle_min_deg, r.min_angle_deg, |v| -v, el);
        keep(&mut q.angle_max_deg, r.max_angle_deg, |v| v, el);
    }
    (q.shell_elements > 0).then_some(q)
}

impl std::fmt::Display for MeshQuality {
    /// One line: `mesh quality of 3 shell element(s): 1 with warnings, 0 with errors; worst
    /// warp 0.0712 (element 17), aspect ratio 6.20 (element 33), …`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "mesh quality of {} shell element(s): {} with warnings, {} with errors",
            self.shell_elements, self.with_warnings, self.with_errors
        )?;
        let items = [
            ("warp", &self.warp_max, 4, ""),
            ("aspect ratio", &self.aspect_max, 2, ""),
            ("skew", &self.skew_min_deg, 1, "°"),
            ("smallest angle", &self.angle_min_deg, 1, "°"),
            ("largest angle", &self.angle_max_deg, 1, "°"),
            ("Jacobian ratio", &self.jacobian_ratio_min, 3, ""),
        ];
        let mut sep = "; worst";
        for (name, x, prec, unit) in items {
            if let Some(x) = x {
                write!(f, "{sep} {name} {:.prec$}{unit} (element {})", x.value, x.element)?;
                sep = ",";
            }
        }
        Ok(())
    }
}
