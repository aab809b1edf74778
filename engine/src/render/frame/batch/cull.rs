//! Frustum culling by bounding sphere, in camera space, with the clip planes widened by the
//! half-pixel offset.

use glam::{Mat4, Vec3, Vec4};

use crate::mesh::MeshData;
use crate::render::frame::extract::{is_affine, ExtractedFrame};

/// The most `m` stretches any vector (its spectral norm, the square root of the largest
/// eigenvalue of m^T m, in f64), rounded up by 1e-5. The longest column is not enough: a
/// sheared matrix stretches some diagonal further (x + y by 1.618 for the shear
/// [1 1; 0 1], whose columns are 1 and 1.414), and a sphere scaled by the column would miss
/// vertices (found by the stress suite: a light culled from a sheared object it lit).
fn max_stretch(m: &glam::Mat3) -> f32 {
    let m = m.as_dmat3();
    let g = m.transpose() * m;
    let (a, b, c) = (g.x_axis.x, g.y_axis.y, g.z_axis.z);
    let (d, e, f) = (g.y_axis.x, g.z_axis.x, g.z_axis.y);
    // Orthogonal columns (rotations times scales, the common case): the longest column is
    // the norm, exactly; off-diagonal terms under 1e-6 of the diagonal's stretch it by less
    // than the 1e-5 margin. Only a real shear pays for the eigenvalue.
    let off = d * d + e * e + f * f;
    let largest = if off <= 1e-12 * (a * b).min(a * c).min(b * c) || off == 0.0 {
        a.max(b).max(c)
    } else {
        // symmetric 3x3 eigenvalues, trigonometric form (Smith 1961)
        let q = (a + b + c) / 3.0;
        let p = (((a - q).powi(2) + (b - q).powi(2) + (c - q).powi(2) + 2.0 * off) / 6.0).sqrt();
        let bm = (g - glam::DMat3::from_diagonal(glam::DVec3::splat(q))) * (1.0 / p);
        let r = (bm.determinant() * 0.5).clamp(-1.0, 1.0);
        q + 2.0 * p * (r.acos() / 3.0).cos()
    };
    // never below the longest column (exact for rotations times scales)
    let column = a.max(b).max(c);
    (largest.max(column).sqrt() * (1.0 + 1e-5)) as f32
}

/// Camera-space bounding sphere of an object (centre, radius, largest stretch), `None`
/// when `view_from_object` is not affine (a projective matrix has no bounded image), the
/// mesh is pre-transformed or the sphere is not finite in f32.
pub(super) fn view_sphere(view_from_object: &Mat4, mesh: &MeshData) -> Option<(Vec3, f32, f32)> {
    // pre-transformed vertices are in screen space: object-space bounds say nothing
    if !is_affine(view_from_object) || mesh.pretransformed {
        return None;
    }
    let (centre, radius) = mesh.bounding_sphere();
    let scale = max_stretch(&glam::Mat3::from_mat4(*view_from_object));
    let (centre, radius) = (view_from_object.transform_point3(centre), radius * scale);
    // A sphere f32 cannot hold (a mesh 1e24 across, or a matrix whose products overflow)
    // culls nothing: a NaN centre would otherwise drop every light (found by fuzzing).
    if !(centre.is_finite() && radius.is_finite() && scale.is_finite()) {
        return None;
    }
    Some((centre, radius, scale))
}

/// The frame's unit-normal frustum planes, x/y widened by 3 pixels (the half-pixel shift
/// plus rounding).
pub(super) fn frustum_planes_of(frame: &ExtractedFrame) -> [Vec4; 6] {
    let width = (frame.width as f32).max(1.0);
    let height = (frame.height as f32).max(1.0);
    normalized(frustum_planes(
        &frame.clip_from_view,
        Vec3::new(3.0 / width, 3.0 / height, 1e-6),
    ))
}

/// Frustum planes (camera space, unnormalised `a x + b y + c z + d >= 0` inside) of
/// `clip_from_view`, x/y widened by `margin` of w (the half-pixel shift plus rounding).
fn frustum_planes(clip_from_view: &Mat4, margin: Vec3) -> [Vec4; 6] {
    let r = clip_from_view.transpose(); // rows as columns
    let (r0, r1, r2, r3) = (r.x_axis, r.y_axis, r.z_axis, r.w_axis);
    [
        r3 * (1.0 + margin.x) + r0,
        r3 * (1.0 + margin.x) - r0,
        r3 * (1.0 + margin.y) + r1,
        r3 * (1.0 + margin.y) - r1,
        r2 + r3 * margin.z,
        r3 * (1.0 + margin.z) - r2,
    ]
}

/// Planes scaled to unit normals (degenerate planes become always-inside).
fn normalized(planes: [Vec4; 6]) -> [Vec4; 6] {
    planes.map(|p| {
        let len = p.truncate().length();
        if len > 0.0 && len.is_finite() {
            p / len
        } else {
            Vec4::new(0.0, 0.0, 0.0, 1.0)
        }
    })
}

/// Whether the sphere lies entirely outside one of the planes (with a small margin).
pub(super) fn outside(planes: &[Vec4; 6], centre: Vec3, radius: f32) -> bool {
    planes
        .iter()
        .any(|p| p.truncate().dot(centre) + p.w < -radius * (1.0 + 1e-4) - 1e-6)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stretch_of_a_shear_is_its_spectral_norm_not_its_longest_column() {
        let shear = glam::Mat3::from_cols(Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Z);
        let golden = (1.0 + 5f32.sqrt()) / 2.0;
        let s = max_stretch(&shear);
        assert!(s >= golden && s < golden * 1.0001, "{s}");
        // rotations times scales: the largest scale
        let m =
            glam::Mat3::from_rotation_y(0.7) * glam::Mat3::from_diagonal(Vec3::new(2.0, 3.0, 0.5));
        assert!((max_stretch(&m) - 3.0).abs() < 1e-3);
        assert_eq!(max_stretch(&glam::Mat3::ZERO), 0.0);
    }
}
