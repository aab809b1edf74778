//! `Input`: keyboard and mouse state as a resource the game reads each fixed step.

use std::collections::HashSet;

use glam::{DVec3, Vec2, Vec3};

use crate::camera::{Camera, Projection};

/// Keys the engine reports (a game-sized subset, independent of winit).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// Escape.
    Escape,
    /// Space bar.
    Space,
    /// Enter / Return.
    Enter,
    /// Arrow left.
    Left,
    /// Arrow right.
    Right,
    /// Arrow up.
    Up,
    /// Arrow down.
    Down,
    /// Home.
    Home,
    /// Tab.
    Tab,
    /// Function keys F1..F12.
    F(u8),
    /// A letter or digit (upper case letters).
    Char(char),
}

impl Key {
    /// Parses a key name as scripts write it: `Escape`, `Space`, `Enter`, `Left`, `Right`,
    /// `Up`, `Down`, `Home`, `Tab`, `F1`..`F12`, or a single letter or digit.
    pub fn parse(name: &str) -> Option<Key> {
        Some(match name {
            "Escape" | "Esc" => Key::Escape,
            "Space" => Key::Space,
            "Enter" | "Return" => Key::Enter,
            "Left" => Key::Left,
            "Right" => Key::Right,
            "Up" => Key::Up,
            "Down" => Key::Down,
            "Home" => Key::Home,
            "Tab" => Key::Tab,
            f if f.len() >= 2 && f.starts_with('F') && f[1..].parse::<u8>().is_ok() => {
                let n: u8 = f[1..].parse().ok()?;
                if !(1..=12).contains(&n) {
                    return None;
                }
                Key::F(n)
            }
            c if c.chars().count() == 1 => {
                let ch = c.chars().next()?.to_ascii_uppercase();
                if !ch.is_ascii_alphanumeric() {
                    return None;
                }
                Key::Char(ch)
            }
            _ => return None,
        })
    }
}

/// Mouse buttons.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MouseButton {
    /// Left button.
    Left,
    /// Right button.
    Right,
    /// Middle button.
    Middle,
}

/// An input event, from the window or a script.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InputEvent {
    /// A key went down.
    KeyDown(Key),
    /// A key went up.
    KeyUp(Key),
    /// A mouse button went down.
    MouseDown(MouseButton),
    /// A mouse button went up.
    MouseUp(MouseButton),
    /// The cursor moved to this position in window pixels (x right, y down).
    MouseMove(Vec2),
    /// The mouse wheel turned by this many lines (positive: away from the user).
    Wheel(f32),
    /// The window lost focus: everything held is released.
    FocusLost,
}

/// Keyboard and mouse state. `pressed` / `released` hold for exactly one fixed step.
#[derive(Clone, Debug, Default)]
pub struct Input {
    down: HashSet<Key>,
    pressed: HashSet<Key>,
    released: HashSet<Key>,
    buttons_down: HashSet<MouseButton>,
    buttons_pressed: HashSet<MouseButton>,
    buttons_released: HashSet<MouseButton>,
    /// Cursor position in window pixels (x right, y down).
    pub mouse: Vec2,
    /// Window size in pixels.
    pub window_size: (u32, u32),
    /// Wheel lines turned during this step (positive: away from the user).
    pub wheel: f32,
}

impl Input {
    /// Input for a window of `size` pixels, nothing held, cursor at (0, 0).
    pub fn with_window_size(size: (u32, u32)) -> Self {
        Self {
            window_size: size,
            ..Default::default()
        }
    }

    /// Applies one event.
    pub fn apply(&mut self, event: InputEvent) {
        match event {
            InputEvent::KeyDown(k) => {
                if self.down.insert(k) {
                    self.pressed.insert(k);
                }
            }
            InputEvent::KeyUp(k) => {
                if self.down.remove(&k) {
                    self.released.insert(k);
                }
            }
            InputEvent::MouseDown(b) => {
                if self.buttons_down.insert(b) {
                    self.buttons_pressed.insert(b);
                }
            }
            InputEvent::MouseUp(b) => {
                if self.buttons_down.remove(&b) {
                    self.buttons_released.insert(b);
                }
            }
            InputEvent::MouseMove(p) => self.mouse = p,
            InputEvent::Wheel(lines) => {
                if lines.is_finite() {
                    self.wheel += lines;
                }
            }
            InputEvent::FocusLost => {
                self.released.extend(self.down.drain());
                self.buttons_released.extend(self.buttons_down.drain());
            }
        }
    }

    /// Ends a fixed step: `pressed`, `released` and the wheel are cleared.
    pub fn end_step(&mut self) {
        self.wheel = 0.0;
        self.pressed.clear();
        self.released.clear();
        self.buttons_pressed.clear();
        self.buttons_released.clear();
    }

    /// Whether `key` is held.
    pub fn is_down(&self, key: Key) -> bool {
        self.down.contains(&key)
    }

    /// Whether `key` went down during this step.
    pub fn just_pressed(&self, key: Key) -> bool {
        self.pressed.contains(&key)
    }

    /// Whether `key` went up during this step.
    pub fn just_released(&self, key: Key) -> bool {
        self.released.contains(&key)
    }

    /// Whether a mouse button is held.
    pub fn button_down(&self, b: MouseButton) -> bool {
        self.buttons_down.contains(&b)
    }

    /// Whether a mouse button went down during this step.
    pub fn button_pressed(&self, b: MouseButton) -> bool {
        self.buttons_pressed.contains(&b)
    }

    /// The world-space ray under the cursor: (origin, unit direction), f64 origin so picking
    /// works far from the world origin. `None` for a degenerate window or camera.
    pub fn mouse_ray(&self, camera: &Camera) -> Option<(DVec3, Vec3)> {
        let (w, h) = self.window_size;
        if w == 0 || h == 0 {
            return None;
        }
        // D3D9 pixel centres: pixel (x, y) is sampled at integer coordinates.
        let ndc = Vec2::new(
            self.mouse.x / w as f32 * 2.0 - 1.0,
            1.0 - self.mouse.y / h as f32 * 2.0,
        );
        let clip_from_view = camera.clip_from_view(w as f32 / h as f32);
        let view_from_clip = clip_from_view.inverse();
        let world_from_view = camera.view_from_world.inverse();
        if !view_from_clip.is_finite() || !world_from_view.is_finite() {
            return None;
        }
        let near = view_from_clip.project_point3(ndc.extend(0.0));
        let far = view_from_clip.project_point3(ndc.extend(1.0));
        let (origin_view, dir_view) = match camera.projection {
            Projection::Orthographic { .. } => (near, (far - near).normalize_or_zero()),
            _ => (Vec3::ZERO, (far - near).normalize_or_zero()),
        };
        let origin = world_from_view.transform_point3(origin_view).as_dvec3() + camera.origin;
        let dir = world_from_view
            .transform_vector3(dir_view)
            .normalize_or_zero();
        (dir != Vec3::ZERO).then_some((origin, dir))
    }

    /// Where the cursor ray meets the horizontal plane `y = height` (world), if in front.
    pub fn pick_plane_y(&self, camera: &Camera, height: f64) -> Option<DVec3> {
        let (origin, dir) = self.mouse_ray(camera)?;
        if dir.y.abs() < 1e-6 {
            return None;
        }
        let t = (height - origin.y) / dir.y as f64;
        (t > 0.0).then(|| origin + dir.as_dvec3() * t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressed_lasts_one_step_and_focus_loss_releases() {
        let mut i = Input::default();
        i.apply(InputEvent::KeyDown(Key::Space));
        assert!(i.is_down(Key::Space) && i.just_pressed(Key::Space));
        i.end_step();
        assert!(i.is_down(Key::Space) && !i.just_pressed(Key::Space));
        i.apply(InputEvent::KeyDown(Key::Space)); // key repeat is not a new press
        assert!(!i.just_pressed(Key::Space));
        i.apply(InputEvent::FocusLost);
        assert!(!i.is_down(Key::Space) && i.just_released(Key::Space));
        assert_eq!(Key::parse("F3"), Some(Key::F(3)));
        assert_eq!(Key::parse("q"), Some(Key::Char('Q')));
        assert_eq!(Key::parse("F13"), None);
        assert_eq!(Key::parse("Banana"), None);
    }

    #[test]
    fn mouse_ray_through_the_centre_hits_the_look_at_target() {
        let camera = Camera::look_at_perspective(
            Vec3::new(1e6, 10.0, -10.0),
            Vec3::new(1e6, 0.0, 0.0),
            Vec3::Y,
            1.0,
            0.1,
            100.0,
        );
        let mut i = Input::with_window_size((640, 480));
        i.apply(InputEvent::MouseMove(Vec2::new(320.0, 240.0)));
        let hit = i.pick_plane_y(&camera, 0.0).unwrap();
        assert!((hit - DVec3::new(1e6, 0.0, 0.0)).length() < 1e-3, "{hit}");
        i.mouse = Vec2::new(320.0, 0.0); // top edge: above the horizon? still hits far away
        assert!(i.mouse_ray(&camera).is_some());
    }
}
