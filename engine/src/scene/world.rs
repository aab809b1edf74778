//! `Scene`: the ECS world plus the resources rendering reads.

use glam::Vec4;

use crate::program_library::ProgramLibrary;
use crate::render_states::RenderStates;

/// Elapsed simulation time, seconds, for programs that animate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Time {
    /// Seconds since the scene started (f64 so large times stay exact).
    pub seconds: f64,
    /// Seconds since the previous update.
    pub delta: f64,
}

impl Time {
    /// The largest scene time, in seconds either side of 0, a scene may be drawn at: 1e9 s
    /// (about 31.7 years). The water's phases and amplitudes are computed in f64 and wrapped
    /// before they reach the GPU, so the lit water is as exact at 1e9 s as at 1 s (the
    /// stress suite checks it). The time also reaches shaders as an f32 (Ripple.vsh's
    /// `c4.x`), whose spacing at `t` is `2^(floor(log2 t) - 23)`, at most `t * 2^-23`: 1 ms
    /// up to 2^13 s, one 1/60 s step up to 2^17 s, 1 s up to 2^24 s (~1.68e7), 64 s at 1e9
    /// s; Ripple.vsh's phase `d * t` carries that error by the seed's design. Beyond about
    /// 3.4e38 s the f32 would be infinite and the frame NaN.
    pub const MAX_SECONDS: f64 = 1e9;

    /// `seconds` if it is finite and within [`Time::MAX_SECONDS`] of 0.
    pub fn check_seconds(seconds: f64) -> Result<f64, TimeRangeError> {
        if seconds.is_finite() && seconds.abs() <= Self::MAX_SECONDS {
            Ok(seconds)
        } else {
            Err(TimeRangeError { seconds })
        }
    }

    /// Sets the scene time, or errors (leaving it unchanged) when `seconds` is not finite or
    /// more than [`Time::MAX_SECONDS`] from 0. Frames check it too: rendering a scene whose
    /// time is out of range is a [`crate::RenderError::Time`].
    pub fn set_seconds(&mut self, seconds: f64) -> Result<(), TimeRangeError> {
        self.seconds = Self::check_seconds(seconds)?;
        Ok(())
    }
}

/// A scene time outside `-Time::MAX_SECONDS..=Time::MAX_SECONDS` (or not finite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeRangeError {
    /// The time asked for, seconds.
    pub seconds: f64,
}

impl std::fmt::Display for TimeRangeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "time {} s is out of range: scene times must be finite and within {:e} s of 0 \
             (f32 shader time keeps whole seconds only below 2^24 s)",
            self.seconds,
            Time::MAX_SECONDS
        )
    }
}

impl std::error::Error for TimeRangeError {}

/// A world of entities (lights, cameras, drawables) and the scene-wide resources.
pub struct Scene {
    /// Entities and their components (`Light`, `Camera`, `Transform`, `Mesh`, `Material`,
    /// `ShaderProgram`).
    pub world: hecs::World,
    /// D3D9 render states.
    pub states: RenderStates,
    /// Colour the target is cleared to (unbounded; saturated when written).
    pub clear_color: Vec4,
    /// The value the stencil buffer is cleared to each frame (D3D9 `Clear`'s Stencil;
    /// default 0).
    pub clear_stencil: u8,
    /// The depth the depth buffer is cleared to each frame (D3D9 `Clear`'s Z, 0..=1;
    /// default 1).
    pub clear_depth: f32,
    /// Shader programs entities may use.
    pub programs: ProgramLibrary,
    /// Scene time.
    pub time: Time,
}

impl Scene {
    /// An empty scene with D3D9 default states, cleared to black.
    pub fn new() -> Self {
        Self {
            world: hecs::World::new(),
            states: RenderStates::default(),
            clear_color: Vec4::new(0.0, 0.0, 0.0, 1.0),
            clear_stencil: 0,
            clear_depth: 1.0,
            programs: ProgramLibrary::new(),
            time: Time::default(),
        }
    }
}

impl Default for Scene {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_is_bounded_and_its_f32_spacing_is_as_documented() {
        let mut t = Time::default();
        for ok in [0.0, -2.5, 1e6, Time::MAX_SECONDS, -Time::MAX_SECONDS] {
            t.set_seconds(ok).unwrap();
            assert_eq!(t.seconds, ok);
        }
        for bad in [1e39, -1e39, 1.0000001e9, f64::INFINITY, f64::NAN, f64::MAX] {
            let e = t.set_seconds(bad).unwrap_err();
            assert!(e.to_string().contains("out of range"), "{e}");
            assert_eq!(t.seconds, -Time::MAX_SECONDS, "unchanged after {bad}");
        }
        // The documented spacing: 1 s just below 2^24 s, 64 s at the bound.
        let below = 1.6e7f32;
        assert_eq!(f32::from_bits(below.to_bits() + 1) - below, 1.0);
        let at = Time::MAX_SECONDS as f32;
        assert_eq!(f32::from_bits(at.to_bits() + 1) - at, 64.0);
        assert!((1e39f64 as f32).is_infinite());
    }
}
