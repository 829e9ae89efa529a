//! Coordinate transformation of two-node line elements: the local frame (t, n1, n2) from the
//! node coordinates and the orientation vector, and the 12 × 12 block rotation that takes
//! local element matrices to global axes.
//!
//! Conventions (as CalculiX documents for beams): t is the unit vector from node 1 to node 2;
//! the given orientation n1 is orthogonalised against t (Gram–Schmidt) and normalised; then
//! n2 = t × n1. The rotation matrix R has the rows tᵀ, n1ᵀ, n2ᵀ, so u_local = R u_global for
//! both translations and rotations, and K_global = Tᵀ K_local T with T = diag(R, R, R, R).

use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::model::{ElemIdx, Element, Model, ModelError};

/// A 12 × 12 matrix (two nodes, six DOFs each).
pub type Mat12 = SMatrix<f64, 12, 12>;

/// Coincident end nodes: an element shorter than this fraction of the model size is an error.
pub const ZERO_LENGTH_REL_TOL: f64 = 1e-9;

/// n1 parallel to the axis: an error when |n1 − (n1·t)t| ≤ this × |n1| (angle below ~1e-6 rad).
pub const PARALLEL_REL_TOL: f64 = 1e-6;

/// Axis of a two-node element: unit vector from node 1 to node 2 and the length (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// Unit vector t from node 1 to node 2.
    pub t: Vector3<f64>,
    /// Length L (m).
    pub length: f64,
}

/// Right-handed orthonormal frame of a beam: axis t, n1, n2 = t × n1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Unit axis, node 1 → node 2.
    pub t: Vector3<f64>,
    /// Local direction 1 (the orientation vector, orthogonalised and normalised).
    pub n1: Vector3<f64>,
    /// Local direction 2 = t × n1.
    pub n2: Vector3<f64>,
    /// Length L (m).
    pub length: f64,
}

impl Frame {
    /// Rotation with rows tᵀ, n1ᵀ, n2ᵀ: local components = R · global components.
    pub fn rotation(&self) -> Matrix3<f64> {
        Matrix3::from_rows(&[self.t.transpose(), self.n1.transpose(), self.n2.transpose()])
    }

    /// The same frame turned about t by `angle` (rad): n1' = cos·n1 + sin·n2, n2' = t × n1'.
    #[must_use]
    pub fn rotated_about_axis(&self, angle: f64) -> Frame {
        let (s, c) = angle.sin_cos();
        let n1 = self.n1 * c + self.n2 * s;
        let n2 = self.t.cross(&n1);
        Frame { t: self.t, n1, n2, length: self.length }
    }
}

/// Error about an element, located at the element's line.
pub(crate) fn element_error(el: &Element, message: impl Into<String>) -> ModelError {
    ModelError::new(Some(&el.loc), Some(el.id.to_string()), message)
}

/// The element and the global coordinates of its nodes, checked for count and finiteness.
pub(crate) fn element_nodes(model: &Model, e: ElemIdx) -> Result<(&Element, Vec<Vector3<f64>>), ModelError> {
    let el = model
        .elements
        .get(e)
        .ok_or_else(|| ModelError::new(None, None, format!("element index {e} is out of range")))?;
    let want = el.kind.node_count();
    if el.nodes.len() != want {
        return Err(element_error(
            el,
            format!("{} takes {want} node(s), got {}", el.kind.name(), el.nodes.len()),
        ));
    }
    let mut xyz = Vec::with_capacity(want);
    for &n in &el.nodes {
        let node =
            model.nodes.get(n).ok_or_else(|| element_error(el, format!("node index {n} is out of range")))?;
        if node.xyz.iter().any(|c| !c.is_finite()) {
            return Err(element_error(el, format!("{} has non-finite coordinates", node.id)));
        }
        xyz.push(Vector3::from(node.xyz));
    }
    Ok((el, xyz))
}

/// Axis and length of a two-node element; zero length (relative to the model size) is an error.
pub fn element_axis(model: &Model, e: ElemIdx) -> Result<Axis, ModelError> {
    element_axis_in(model, e, model.size())
}

/// [`element_axis`] with the model's length scale [`Model::size`] given.
pub fn element_axis_in(model: &Model, e: ElemIdx, size: f64) -> Result<Axis, ModelError> {
    let (el, xyz) = element_nodes(model, e)?;
    if xyz.len() != 2 {
        return Err(element_error(el, format!("{} is not a two-node line element", el.kind.name())));
    }
    let d = xyz[1] - xyz[0];
    let length = d.norm();
    let tol = ZERO_LENGTH_REL_TOL * size;
    if length <= tol {
        let id = |k: usize| model.nodes[el.nodes[k]].id;
        return Err(element_error(
            el,
            format!(
                "zero-length element: end nodes {} and {} coincide (length {length:e} m, \
                 tolerance {tol:e} m = {ZERO_LENGTH_REL_TOL:e} × model size)",
                id(0).0,
                id(1).0
            ),
        ));
    }
    Ok(Axis { t: d / length, length })
}

/// Local frame of a beam from its nodes and the orientation vector n1 (global axes).
pub fn beam_frame(model: &Model, e: ElemIdx, n1: [f64; 3]) -> Result<Frame, ModelError> {
    beam_frame_in(model, e, n1, model.size())
}

/// [`beam_frame`] with the model's length scale [`Model::size`] given.
pub fn beam_frame_in(model: &Model, e: ElemIdx, n1: [f64; 3], size: f64) -> Result<Frame, ModelError> {
    let axis = element_axis_in(model, e, size)?;
    let el = &model.elements[e];
    let given = Vector3::from(n1);
    let fmt_v = |v: &Vector3<f64>| format!("({}, {}, {})", v[0], v[1], v[2]);
    if given.iter().any(|c| !c.is_finite()) || given.norm() == 0.0 {
        return Err(element_error(
            el,
            format!("beam orientation n1 = {} must be a finite non-zero vector", fmt_v(&given)),
        ));
    }
    let perp = given - axis.t * given.dot(&axis.t);
    if perp.norm() <= PARALLEL_REL_TOL * given.norm() {
        return Err(element_error(
            el,
            format!(
                "beam orientation n1 = {} is parallel to the element axis {}",
                fmt_v(&given),
                fmt_v(&axis.t)
            ),
        ));
    }
    let n1 = perp.normalize();
    let n2 = axis.t.cross(&n1);
    Ok(Frame { t: axis.t, n1, n2, length: axis.length })
}

/// The 12 × 12 block rotation T = diag(R, R, R, R).
pub fn block_rotation(r: &Matrix3<f64>) -> Mat12 {
    let mut t = Mat12::zeros();
    for b in 0..4 {
        t.fixed_view_mut::<3, 3>(3 * b, 3 * b).copy_from(r);
    }
    t
}

/// Local element matrix to global axes: Tᵀ A T, symmetrised against rounding.
pub fn to_global(a_local: &Mat12, r: &Matrix3<f64>) -> Mat12 {
    let t = block_rotation(r);
    let g = t.transpose() * a_local * t;
    (g + g.transpose()) * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_rotation_is_orthogonal_and_frame_right_handed() {
        let f = Frame {
            t: Vector3::new(1.0, 2.0, 2.0) / 3.0,
            n1: Vector3::new(2.0, 1.0, -2.0) / 3.0,
            n2: Vector3::new(1.0, 2.0, 2.0).cross(&Vector3::new(2.0, 1.0, -2.0)) / 9.0,
            length: 1.0,
        };
        let t = block_rotation(&f.rotation());
        // Orthogonality to rounding (entries O(1), 12-term sums).
        assert!((t.transpose() * t - Mat12::identity()).norm() < 1e-14);
        assert!((f.rotation().determinant() - 1.0).abs() < 1e-14);
        let g = f.rotated_about_axis(std::f64::consts::FRAC_PI_2);
        assert!((g.n1 - f.n2).norm() < 1e-15 && (g.n2 + f.n1).norm() < 1e-15);
    }
}
