//! `Camera`: the view and projection (D3D9's `D3DTS_VIEW` and `D3DTS_PROJECTION`).

use glam::{DMat4, DVec3, Mat4, Vec3};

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
///
/// A world point `p` is at `view_from_world * (p - origin)` in camera space. `origin` is f64
/// so a camera far from the world origin keeps its precision: the look-at constructors put
/// the eye there and keep `view_from_world` a rotation. Use [`Camera::view_from_world_f64`]
/// for the complete transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// `view_from_world` relative to `origin` (glam form). Lighting happens in this camera
    /// space: eye at origin, looking along +z, y up.
    pub view_from_world: Mat4,
    /// World position (f64) the view is relative to; 0 for explicit matrices.
    pub origin: DVec3,
    /// The projection.
    pub projection: Projection,
}

impl Camera {
    /// The active camera of `world`: the `Camera` entity with the lowest id (what frames
    /// render from), if any.
    pub fn active(world: &hecs::World) -> Option<Camera> {
        world
            .query::<(hecs::Entity, &Camera)>()
            .iter()
            .min_by_key(|(e, _)| e.id())
            .map(|(_, c)| *c)
    }

    /// A perspective camera at `eye` looking at `target` (left-handed, `D3DXMatrixLookAtLH`).
    pub fn look_at_perspective(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        fov_y: f32,
        near: f32,
        far: f32,
    ) -> Self {
        Self::look_at(
            eye,
            target,
            up,
            Projection::Perspective { fov_y, near, far },
        )
    }

    /// A camera at `eye` looking at `target` with any projection (origin = eye).
    pub fn look_at(eye: Vec3, target: Vec3, up: Vec3, projection: Projection) -> Self {
        Self {
            view_from_world: Mat4::look_at_lh(Vec3::ZERO, target - eye, up),
            origin: eye.as_dvec3(),
            projection,
        }
    }

    /// The complete `view_from_world` in f64 (origin applied).
    pub fn view_from_world_f64(&self) -> DMat4 {
        self.view_from_world.as_dmat4() * DMat4::from_translation(-self.origin)
    }

    /// The complete `view_from_world` in f32 (loses precision far from the world origin).
    pub fn view_matrix(&self) -> Mat4 {
        self.view_from_world_f64().as_mat4()
    }

    /// Explicit D3D9 matrices (row-vector convention), as Wine's conformance tests set them.
    pub fn from_d3d(view: &D3dMatrix, projection: &D3dMatrix) -> Self {
        Self {
            view_from_world: mat4_from_d3d(view),
            origin: DVec3::ZERO,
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
            origin: DVec3::ZERO,
            projection: Projection::Matrix(Mat4::IDENTITY),
        }
    }
}
