//! Frustum culling by bounding sphere, in camera space, with the clip planes widened by the
//! half-pixel offset.

use glam::{Mat4, Vec3, Vec4};

use crate::mesh::MeshData;
use crate::render::frame::extract::{is_affine, ExtractedFrame};

/// Camera-space bounding sphere of an object (centre, radius, largest axis scale), `None`
/// when `view_from_object` is not affine (a projective matrix has no bounded image) or the
/// sphere is not finite in f32.
pub(super) fn view_sphere(view_from_object: &Mat4, mesh: &MeshData) -> Option<(Vec3, f32, f32)> {
    if !is_affine(view_from_object) {
        return None;
    }
    let (centre, radius) = mesh.bounding_sphere();
    let scale2 = view_from_object
        .x_axis
        .truncate()
        .length_squared()
        .max(view_from_object.y_axis.truncate().length_squared())
        .max(view_from_object.z_axis.truncate().length_squared());
    let scale = scale2.sqrt();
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
