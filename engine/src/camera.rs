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
    /// render from), if any; cameras with a [`crate::RenderTarget`] draw into their target
    /// instead and are never the active one.
    pub fn active(world: &hecs::World) -> Option<Camera> {
        world
            .query::<(hecs::Entity, &Camera)>()
            .without::<&crate::RenderTarget>()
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
    ///
    /// The direction `target - eye` is taken in f64 and, like `up`, scaled by a power of
    /// two before the f32 basis is built: exact (the same matrix as `D3DXMatrixLookAtLH` in
    /// f32 wherever that does not overflow), and finite for eyes and targets anywhere in the
    /// f32 range. Degenerate input (`eye == target`, a zero `up` or one parallel to the
    /// view direction) gives a NaN matrix and a blank frame (an error at render time):
    /// [`Camera::try_look_at`] rejects it up front.
    pub fn look_at(eye: Vec3, target: Vec3, up: Vec3, projection: Projection) -> Self {
        let dir = rescale_pow2(target.as_dvec3() - eye.as_dvec3()).as_vec3();
        let up = rescale_pow2(up.as_dvec3()).as_vec3();
        Self {
            view_from_world: Mat4::look_at_lh(Vec3::ZERO, dir, up),
            origin: eye.as_dvec3(),
            projection,
        }
    }

    /// [`Camera::look_at`], or an error naming the parameter that would leave the frame
    /// blank: a non-finite input, `eye == target`, a zero `up`, `up` within
    /// [`MIN_UP_ANGLE`] of the view direction, or a projection [`Projection::validate`]
    /// rejects.
    pub fn try_look_at(
        eye: Vec3,
        target: Vec3,
        up: Vec3,
        projection: Projection,
    ) -> Result<Self, CameraError> {
        let error = |field, message: String| Err(CameraError { field, message });
        for (field, v) in [("eye", eye), ("target", target), ("up", up)] {
            if !v.is_finite() {
                return error(field, format!("must be finite (got {v})"));
            }
        }
        let dir = target.as_dvec3() - eye.as_dvec3();
        if dir == DVec3::ZERO {
            return error("target", "target must differ from eye".into());
        }
        if up == Vec3::ZERO {
            return error("up", "up must be non-zero".into());
        }
        let sine = up.as_dvec3().normalize().cross(dir.normalize()).length();
        if sine < MIN_UP_ANGLE.sin() {
            return error(
                "up",
                format!(
                    "up {up} is (nearly) parallel to the view direction {dir}: the roll is \
                     undefined (the angle between them must be at least {MIN_UP_ANGLE} rad)"
                ),
            );
        }
        projection.validate()?;
        let camera = Self::look_at(eye, target, up, projection);
        if !camera.view_from_world.is_finite() {
            return error("up", "the view basis is not finite".into());
        }
        Ok(camera)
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

/// Smallest angle (radians) between a look-at camera's `up` and its view direction that
/// [`Camera::try_look_at`] accepts: 1e-4 rad (0.0057 degrees). Exactly parallel vectors
/// give a zero cross product and a NaN basis; closer than this, f32 rounding of the inputs
/// (about 6e-8 relative) would decide the roll to worse than a milliradian.
pub const MIN_UP_ANGLE: f64 = 1e-4;

/// Why a camera cannot render: the parameter (`eye`, `target`, `up`, `fov_y`, `near`,
/// `far`, `height`, `projection`) and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CameraError {
    /// The parameter at fault.
    pub field: &'static str,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for CameraError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for CameraError {}

/// `v` scaled by a power of two so its largest component is in [1, 2) (unchanged when zero
/// or not finite): exact, so a normalised f32 copy is the one `v` itself would give, but
/// without overflow or underflow at the ends of the f32 range.
pub(crate) fn rescale_pow2(v: DVec3) -> DVec3 {
    let m = v.abs().max_element();
    if m == 0.0 || !m.is_finite() {
        return v;
    }
    v * 2f64.powi(-(m.log2().floor() as i32))
}

impl Projection {
    /// Checks that the projection can render: perspective `0 < fov_y < pi`, `0 < near <
    /// far`; orthographic `height > 0`, `near < far` (a negative `near` is allowed, as in
    /// `D3DXMatrixOrthoLH`: it shows what is behind the eye), `far - near` finite; every
    /// value finite; and a matrix (at aspect 1) that is finite in f32 (a field of view so
    /// small that its cotangent overflows is rejected here).
    pub fn validate(&self) -> Result<(), CameraError> {
        let error = |field, message: String| Err(CameraError { field, message });
        match *self {
            Projection::Perspective { fov_y, near, far } => {
                if !(fov_y > 0.0 && fov_y < std::f32::consts::PI) {
                    return error("fov_y", format!("must be in (0, pi) radians (got {fov_y})"));
                }
                if !(near > 0.0 && near.is_finite()) {
                    return error("near", format!("must be finite and > 0 (got {near})"));
                }
                if !(far > near && far.is_finite()) {
                    return error("far", format!("far ({far}) must exceed near ({near})"));
                }
            }
            Projection::Orthographic { height, near, far } => {
                if !(height > 0.0 && height.is_finite()) {
                    return error("height", format!("must be finite and > 0 (got {height})"));
                }
                if !near.is_finite() {
                    return error("near", format!("must be finite (got {near})"));
                }
                if !(far > near && (far - near).is_finite()) {
                    return error(
                        "far",
                        format!("far ({far}) must exceed near ({near}) by a finite f32"),
                    );
                }
            }
            Projection::Matrix(_) => {}
        }
        let camera = Camera {
            projection: *self,
            ..Camera::default()
        };
        if !camera.clip_from_view(1.0).is_finite() {
            return error("projection", "its matrix is not finite in f32".into());
        }
        Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    fn persp() -> Projection {
        Projection::Perspective {
            fov_y: 1.0,
            near: 0.1,
            far: 100.0,
        }
    }

    #[test]
    fn the_active_camera_is_the_lowest_id_without_a_render_target() {
        // hand-checked: three cameras, the first draws into a target, so the second is
        // active; despawning it makes the third active; none left: no camera
        let cam = |x: f32| Camera {
            view_from_world: Mat4::from_translation(glam::Vec3::new(x, 0.0, 0.0)),
            origin: glam::DVec3::ZERO,
            projection: persp(),
        };
        let mut world = hecs::World::new();
        let target = crate::RenderTarget::new(8, 8).unwrap();
        world.spawn((cam(1.0), target));
        let second = world.spawn((cam(2.0),));
        let third = world.spawn((cam(3.0),));
        let x = |w: &hecs::World| Camera::active(w).map(|c| c.view_from_world.w_axis.x);
        assert_eq!(x(&world), Some(2.0));
        world.despawn(second).unwrap();
        assert_eq!(x(&world), Some(3.0));
        world.despawn(third).unwrap();
        assert_eq!(x(&world), None);
    }

    #[test]
    fn look_at_is_unchanged_for_ordinary_input() {
        // The power-of-two rescale is exact: the same bits as glam's look_at_lh.
        for (eye, target, up) in [
            (Vec3::new(0.0, 2.0, -5.0), Vec3::ZERO, Vec3::Y),
            (
                Vec3::new(1.3, -0.7, 2.9),
                Vec3::new(-3.1, 0.2, 0.05),
                Vec3::new(0.1, 3.0, 0.2),
            ),
            (
                Vec3::new(1e3, 5e2, -7e2),
                Vec3::new(0.25, 0.5, 0.75),
                Vec3::new(0.0, 0.01, 0.0),
            ),
        ] {
            let c = Camera::look_at(eye, target, up, persp());
            assert_eq!(
                c.view_from_world,
                Mat4::look_at_lh(Vec3::ZERO, target - eye, up)
            );
        }
    }

    #[test]
    fn look_at_stays_finite_at_the_ends_of_the_f32_range() {
        // target - eye overflows f32 (6e38), and tiny vectors underflow when squared: both
        // gave NaN bases. Now they give the basis of the same direction.
        let expect = Mat4::look_at_lh(Vec3::ZERO, Vec3::X, Vec3::Y);
        for (eye, target, up) in [
            (
                Vec3::new(-3e38, 0.0, 0.0),
                Vec3::new(3e38, 0.0, 0.0),
                Vec3::Y,
            ),
            (
                Vec3::ZERO,
                Vec3::new(1e-30, 0.0, 0.0),
                Vec3::new(0.0, 1e-30, 0.0),
            ),
            (
                Vec3::ZERO,
                Vec3::new(1e30, 0.0, 0.0),
                Vec3::new(0.0, 1e30, 0.0),
            ),
        ] {
            let c = Camera::try_look_at(eye, target, up, persp()).unwrap();
            assert!(
                c.view_from_world.abs_diff_eq(expect, 1e-6),
                "{eye} {target} {up}"
            );
        }
        assert_eq!(
            rescale_pow2(DVec3::new(0.0, 3.0, -6.0)),
            DVec3::new(0.0, 0.75, -1.5)
        );
        assert_eq!(rescale_pow2(DVec3::ZERO), DVec3::ZERO);
    }

    #[test]
    fn degenerate_look_at_cameras_name_the_parameter() {
        let field = |eye: Vec3, target: Vec3, up: Vec3, p: Projection| {
            Camera::try_look_at(eye, target, up, p).unwrap_err().field
        };
        let eye = Vec3::new(0.0, 0.0, -5.0);
        assert_eq!(field(eye, eye, Vec3::Y, persp()), "target");
        assert_eq!(field(eye, Vec3::ZERO, Vec3::ZERO, persp()), "up");
        assert_eq!(field(eye, Vec3::ZERO, Vec3::Z, persp()), "up");
        assert_eq!(field(eye, Vec3::ZERO, Vec3::NEG_Z * 3.0, persp()), "up");
        // Within 1e-4 rad of the view direction: still refused; 1e-3 rad is fine.
        assert_eq!(
            field(eye, Vec3::ZERO, Vec3::new(5e-5, 0.0, 1.0), persp()),
            "up"
        );
        assert!(Camera::try_look_at(eye, Vec3::ZERO, Vec3::new(1e-3, 0.0, 1.0), persp()).is_ok());
        assert_eq!(field(Vec3::NAN, Vec3::ZERO, Vec3::Y, persp()), "eye");
        let p = |fov_y, near, far| Projection::Perspective { fov_y, near, far };
        for (proj, name) in [
            (p(0.0, 0.1, 10.0), "fov_y"),
            (p(-1.0, 0.1, 10.0), "fov_y"),
            (p(std::f32::consts::PI, 0.1, 10.0), "fov_y"),
            (p(1.0, 0.0, 10.0), "near"),
            (p(1.0, -1.0, 10.0), "near"),
            (p(1.0, 1.0, 1.0), "far"),
            (p(1.0, 2.0, 1.0), "far"),
            (p(1.0, 0.1, f32::INFINITY), "far"),
            (p(1e-40, 0.1, 10.0), "projection"), // cot(fov/2) overflows f32
        ] {
            assert_eq!(proj.validate().unwrap_err().field, name, "{proj:?}");
        }
        let o = |height, near, far| Projection::Orthographic { height, near, far };
        for (proj, name) in [
            (o(0.0, 0.1, 10.0), "height"),
            (o(-2.0, 0.1, 10.0), "height"),
            (o(2.0, 5.0, 5.0), "far"),
            (o(2.0, -3e38, 3e38), "far"), // far - near overflows
            (o(1e-45, 0.1, 10.0), "projection"),
        ] {
            assert_eq!(proj.validate().unwrap_err().field, name, "{proj:?}");
        }
        // Documented: an orthographic near plane behind the eye is allowed (D3DX's too).
        o(2.0, -10.0, 10.0).validate().unwrap();
    }

    /// `from_d3d` takes D3D9's row-vector matrices as Wine's tests write them: the view's
    /// translation in the fourth row, so p * V = p + (1, 2, 3); the projection as given.
    #[test]
    fn from_d3d_takes_row_vector_matrices() {
        #[rustfmt::skip]
        let view: D3dMatrix = [
            1.0, 0.0, 0.0, 0.0,
            0.0, 1.0, 0.0, 0.0,
            0.0, 0.0, 1.0, 0.0,
            1.0, 2.0, 3.0, 1.0,
        ];
        let mut proj: D3dMatrix = [0.0; 16];
        proj[0] = 2.0; // x * 2
        proj[5] = 0.5; // y / 2
        proj[10] = 1.0;
        proj[15] = 1.0;
        let c = Camera::from_d3d(&view, &proj);
        let p = c.view_from_world_f64() * glam::DVec4::new(1.0, 1.0, 1.0, 1.0);
        assert_eq!(p, glam::DVec4::new(2.0, 3.0, 4.0, 1.0));
        let q = c.clip_from_view(4.0 / 3.0) * glam::Vec4::new(1.0, 1.0, 1.0, 1.0);
        assert_eq!(q, glam::Vec4::new(2.0, 0.5, 1.0, 1.0));
        assert_eq!(c.origin, DVec3::ZERO);
    }

    /// `view_matrix` is the f64 view rounded once: a camera 1000.5 units out maps its
    /// eye to the camera-space origin and a point 1 ahead to (0, 0, 1), to f32 rounding.
    #[test]
    fn view_matrix_is_the_complete_view_in_f32() {
        let eye = Vec3::new(1000.5, 2.0, 3.0);
        let c = Camera::look_at(eye, eye + Vec3::Z, Vec3::Y, persp());
        let m = c.view_matrix();
        assert!(m.transform_point3(eye).length() < 1e-3, "{m:?}");
        let ahead = m.transform_point3(eye + Vec3::Z);
        assert!((ahead - Vec3::Z).length() < 1e-3, "{ahead}");
    }

    /// An orthographic camera's volume is `height` tall and `height * aspect` wide:
    /// height 2, aspect 2 puts (2, 1) at the top-right corner (1, 1) of NDC.
    #[test]
    fn the_orthographic_width_is_the_height_times_the_aspect() {
        let c = Camera {
            view_from_world: Mat4::IDENTITY,
            origin: DVec3::ZERO,
            projection: Projection::Orthographic {
                height: 2.0,
                near: 0.0,
                far: 10.0,
            },
        };
        let corner = c.clip_from_view(2.0) * glam::Vec4::new(2.0, 1.0, 5.0, 1.0);
        assert!(
            (corner - glam::Vec4::new(1.0, 1.0, 0.5, 1.0)).length() < 1e-6,
            "{corner}"
        );
    }

    /// A camera error reads "field: message" (what scene files and `try_look_at` report).
    #[test]
    fn a_camera_error_names_its_field() {
        let e = CameraError {
            field: "up",
            message: "up must be non-zero".into(),
        };
        assert_eq!(e.to_string(), "up: up must be non-zero");
    }
}
