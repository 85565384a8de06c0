//! The spin of a body: about its principal axis of maximum moment (the stable rotation of a
//! relaxed body; the z axis of Castalia's Hudson & Ostro 1994 model is its axis of maximum
//! moment, data/castalia/README.md).

use hopswarm_asteroid::Mesh;
use nalgebra::{Matrix3, SymmetricEigen, Unit, Vector3};

use crate::TerrainError;

/// The principal axis of maximum moment of inertia of `mesh` at uniform density.
///
/// [`Mesh::inertia_unit_density`] is the tensor about the volume centroid (the axis passes
/// through the centroid, not necessarily the frame origin). The sign is fixed: the z component is
/// positive (if it is zero to 1e-12, the y component, then the x component).
pub fn max_moment_axis(mesh: &Mesh) -> Unit<Vector3<f64>> {
    let j = mesh.inertia_unit_density();
    let m = Matrix3::from_fn(|r, c| j[r][c]);
    let eig = SymmetricEigen::new(m);
    let mut best = 0;
    for k in 1..3 {
        if eig.eigenvalues[k] > eig.eigenvalues[best] {
            best = k;
        }
    }
    let mut axis: Vector3<f64> = eig.eigenvectors.column(best).into_owned();
    let sign_from = [2, 1, 0].into_iter().map(|k| axis[k]).find(|c| c.abs() > 1e-12).unwrap_or(1.0);
    if sign_from < 0.0 {
        axis = -axis;
    }
    Unit::new_normalize(axis)
}

/// The angular velocity `2 pi / period_s * axis`, rad/s. A period of 0 or `+inf` means no spin
/// (the zero vector); a negative or NaN period is an error (reverse the axis for retrograde).
pub fn spin_from_period(axis: &Unit<Vector3<f64>>, period_s: f64) -> Result<Vector3<f64>, TerrainError> {
    if period_s.is_nan() || period_s < 0.0 {
        return Err(TerrainError::BadSpinPeriod(period_s));
    }
    if period_s == 0.0 || period_s.is_infinite() {
        return Ok(Vector3::zeros());
    }
    Ok(axis.as_ref() * (std::f64::consts::TAU / period_s))
}
