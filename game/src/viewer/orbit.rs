//! The viewer's camera: orbit (around a target) or fly (from the eye), driven by mouse
//! drag, wheel and WASD, starting from (and reset to) the scene's own camera. D3D9's
//! conventions: left-handed, y up, yaw 0 looks along +z.

use engine::app::{Input, Key, MouseButton};
use engine::glam::{DVec3, Mat4, Vec2, Vec3, Vec4Swizzles};
use engine::{Camera, Projection};

/// How the mouse and keys move the camera.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraMode {
    /// Drag turns the camera around its target, the wheel moves it nearer or farther,
    /// WASD / QE move the target (and the camera with it).
    Orbit,
    /// Drag turns the camera where it stands, WASD / QE move it along its own axes, the
    /// wheel changes the speed.
    Fly,
}

/// Radians the camera turns per pixel of mouse drag.
pub const TURN_PER_PIXEL: f32 = 0.005;
/// Distance factor per wheel line in orbit mode (and speed factor in fly mode).
pub const WHEEL_FACTOR: f32 = 0.9;
/// Pitch stays this far (radians) from straight up or down (the roll stays defined).
const PITCH_LIMIT: f32 = 1.55;

/// The viewer's camera state.
#[derive(Clone, Copy, Debug)]
pub struct ViewCamera {
    /// Orbit or fly.
    pub mode: CameraMode,
    /// The eye, world units.
    pub eye: DVec3,
    /// Heading, radians (0: +z, pi/2: +x).
    pub yaw: f32,
    /// Elevation, radians (positive: looking up), within +-1.55.
    pub pitch: f32,
    /// Orbit distance from the eye to the target, world units (> 0).
    pub distance: f32,
    /// Movement speed, world units per second.
    pub speed: f32,
    /// The scene camera's projection (kept: the viewer moves the camera, not the lens).
    pub projection: Projection,
    /// Whether the camera moved since the last reset (a reload keeps a moved camera).
    pub moved: bool,
    drag_from: Option<Vec2>,
}

impl ViewCamera {
    /// The camera of `scene_camera` (orbiting the point its view axis meets the ground
    /// plane y = 0 when in front and within 1000 units, else 10 units ahead).
    pub fn from_scene(scene_camera: &Camera, mode: CameraMode) -> Self {
        let world_from_view = scene_camera.view_from_world.inverse();
        let eye = scene_camera.origin + world_from_view.w_axis.xyz().as_dvec3();
        let forward = world_from_view.z_axis.xyz().normalize_or(Vec3::Z);
        let ground = (forward.y.abs() > 1e-4)
            .then(|| -(eye.y as f32) / forward.y)
            .filter(|t| *t > 0.0 && *t < 1000.0);
        let distance = ground.unwrap_or(10.0).max(0.1);
        Self {
            mode,
            eye,
            yaw: forward.x.atan2(forward.z),
            pitch: forward
                .y
                .clamp(-1.0, 1.0)
                .asin()
                .clamp(-PITCH_LIMIT, PITCH_LIMIT),
            distance,
            speed: distance.max(1.0),
            projection: scene_camera.projection,
            moved: false,
            drag_from: None,
        }
    }

    /// The unit view direction.
    pub fn forward(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(sy * cp, sp, cy * cp)
    }

    /// The orbit target (`distance` ahead of the eye).
    pub fn target(&self) -> DVec3 {
        self.eye + (self.forward() * self.distance).as_dvec3()
    }

    /// Applies one fixed step of input (`dt` seconds).
    pub fn update(&mut self, input: &Input, dt: f32) {
        let turn = self.drag(input);
        let target = self.target();
        if turn != Vec2::ZERO {
            self.yaw += turn.x * TURN_PER_PIXEL;
            self.pitch = (self.pitch - turn.y * TURN_PER_PIXEL).clamp(-PITCH_LIMIT, PITCH_LIMIT);
            if self.mode == CameraMode::Orbit {
                self.eye = target - (self.forward() * self.distance).as_dvec3();
            }
            self.moved = true;
        }
        if input.wheel != 0.0 {
            let factor = WHEEL_FACTOR.powf(input.wheel);
            match self.mode {
                CameraMode::Orbit => {
                    let target = self.target();
                    self.distance = (self.distance * factor).clamp(1e-3, 1e7);
                    self.eye = target - (self.forward() * self.distance).as_dvec3();
                }
                CameraMode::Fly => self.speed = (self.speed / factor).clamp(1e-3, 1e7),
            }
            self.moved = true;
        }
        let axis = |plus: char, minus: char| {
            f32::from(u8::from(input.is_down(Key::Char(plus))))
                - f32::from(u8::from(input.is_down(Key::Char(minus))))
        };
        let (ahead, side, up) = (axis('W', 'S'), axis('D', 'A'), axis('E', 'Q'));
        if ahead != 0.0 || side != 0.0 || up != 0.0 {
            let forward = self.forward();
            let right = Vec3::Y.cross(forward).normalize_or(Vec3::X);
            let flat = match self.mode {
                // orbit: the target slides over the ground, not into it
                CameraMode::Orbit => Vec3::new(forward.x, 0.0, forward.z).normalize_or(forward),
                CameraMode::Fly => forward,
            };
            let step = (flat * ahead + right * side + Vec3::Y * up) * self.speed * dt;
            self.eye += step.as_dvec3();
            self.moved = true;
        }
    }

    /// The mouse movement while the left button is held, pixels since the last step.
    fn drag(&mut self, input: &Input) -> Vec2 {
        if !input.button_down(MouseButton::Left) {
            self.drag_from = None;
            return Vec2::ZERO;
        }
        let from = self.drag_from.replace(input.mouse).unwrap_or(input.mouse);
        input.mouse - from
    }

    /// The engine camera looking from the eye along the view direction, with the scene
    /// camera's projection.
    pub fn camera(&self) -> Camera {
        let forward = self.forward();
        Camera {
            view_from_world: Mat4::look_at_lh(Vec3::ZERO, forward, Vec3::Y),
            origin: self.eye,
            projection: self.projection,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use engine::app::InputEvent;

    fn scene_camera() -> Camera {
        Camera::look_at_perspective(
            Vec3::new(0.0, 5.0, -10.0),
            Vec3::ZERO,
            Vec3::Y,
            0.8,
            0.1,
            100.0,
        )
    }

    #[test]
    fn the_scene_camera_comes_back_unchanged_and_orbits_its_ground_point() {
        let c = ViewCamera::from_scene(&scene_camera(), CameraMode::Orbit);
        // the view axis meets y = 0 at the look-at target
        assert!(c.target().length() < 1e-4, "{}", c.target());
        let back = c.camera();
        let p = Vec3::new(1.0, 2.0, 3.0);
        let a = scene_camera()
            .view_from_world_f64()
            .transform_point3(p.as_dvec3());
        let b = back.view_from_world_f64().transform_point3(p.as_dvec3());
        assert!((a - b).length() < 1e-5, "{a} vs {b}");
    }

    #[test]
    fn dragging_orbits_at_a_fixed_distance_and_the_wheel_zooms() {
        let mut c = ViewCamera::from_scene(&scene_camera(), CameraMode::Orbit);
        let target = c.target();
        let mut input = Input::with_window_size((640, 480));
        input.apply(InputEvent::MouseMove(Vec2::new(100.0, 100.0)));
        input.apply(InputEvent::MouseDown(MouseButton::Left));
        c.update(&input, 1.0 / 60.0);
        input.apply(InputEvent::MouseMove(Vec2::new(300.0, 150.0)));
        c.update(&input, 1.0 / 60.0);
        assert!((c.target() - target).length() < 1e-4);
        assert!(((c.eye - target).length() as f32 - c.distance).abs() < 1e-4);
        assert!(c.moved);
        let d = c.distance;
        input.apply(InputEvent::Wheel(2.0));
        c.update(&input, 1.0 / 60.0);
        assert!((c.distance - d * 0.81).abs() < 1e-4 * d);
        assert!((c.target() - target).length() < 1e-3);
    }

    #[test]
    fn fly_moves_the_eye_along_the_view() {
        let mut c = ViewCamera::from_scene(&scene_camera(), CameraMode::Fly);
        let eye = c.eye;
        let mut input = Input::default();
        input.apply(InputEvent::KeyDown(Key::Char('W')));
        c.update(&input, 0.5);
        let moved = c.eye - eye;
        let along = moved.normalize().as_vec3().dot(c.forward());
        assert!(along > 0.9999, "{along}");
        assert!((moved.length() as f32 - c.speed * 0.5).abs() < 1e-4);
    }
}
