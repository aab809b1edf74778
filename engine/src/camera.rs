//! `Camera`: the view and projection (D3D9's `D3DTS_VIEW` and `D3DTS_PROJECTION`).

use glam::{Mat4, Vec3};

use crate::d3d_matrix::{mat4_from_d3d, D3dMatrix};

/// How the camera projects. All variants are left-handed with NDC depth 0..1 (D3D9 = wgpu).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// `D3DXMatrixPerspectiveFovLH`: vertical field of view in radians `(0, pi)`, near and far
    /// plane distances in world units, `0 < near < far`. Aspect comes from the target size.
    Perspective {
        /// Vertical field of view, radians.
        fov_y: f32,
        /// Near plane distance.
        near: f32,
        /// Far plane distance.
        far: f32,
    },
    /// `D3DXMatrixOrthoLH`: view volume `height` world units tall (width from the aspect).
    Orthographic {
        /// Height of the view volume, world units.
        height: f32,
        /// Near plane distance.
        near: f32,
        /// Far plane distance.
        far: f32,
    },
    /// An explicit projection matrix (glam form; build it with [`mat4_from_d3d`] from a file).
    Matrix(Mat4),
}

/// The camera: a view matrix plus a projection. One entity with a `Camera` is the active one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// `view_from_world` (glam form). Lighting happens in this camera space: eye at origin,
    /// looking along +z, y up.
    pub view_from_world: Mat4,
    /// The projection.
    pub projection: Projection,
}

impl Camera {
    /// A perspective camera at `eye` looking at `target` (left-handed, `D3DXMatrixLookAtLH`).
    pub fn look_at_perspective(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        fov_y: f32,
        near: f32,
        far: f32,
    ) -> Self {
        Self {
            view_from_world: Mat4::look_at_lh(eye, target, up),
            projection: Projection::Perspective { fov_y, near, far },
        }
    }

    /// Explicit D3D9 matrices (row-vector convention), as Wine's conformance tests set them.
    pub fn from_d3d(view: &D3dMatrix, projection: &D3dMatrix) -> Self {
        Self {
            view_from_world: mat4_from_d3d(view),
            projection: Projection::Matrix(mat4_from_d3d(projection)),
        }
    }

    /// `clip_from_view` for a target of the given aspect ratio (width / height).
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        match self.projection {
            Projection::Perspective { fov_y, near, far } => {
                Mat4::perspective_lh(fov_y, aspect, near, far)
            }
            Projection::Orthographic { height, near, far } => {
                let half_h = height * 0.5;
                let half_w = half_h * aspect;
                Mat4::orthographic_lh(-half_w, half_w, -half_h, half_h, near, far)
            }
            Projection::Matrix(m) => m,
        }
    }
}

impl Default for Camera {
    /// D3D9's default: identity view and projection.
    fn default() -> Self {
        Self {
            view_from_world: Mat4::IDENTITY,
            projection: Projection::Matrix(Mat4::IDENTITY),
        }
    }
}
