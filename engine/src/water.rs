//! Ripple water: components for the two water programs.
//!
//! - [`ShaderProgram::RIPPLE`](crate::ShaderProgram::RIPPLE): the seed's `Ripple.vsh`,
//!   exactly: grid position (x, z) in the vertex position's x and y (see
//!   [`crate::primitives::ripple_grid`]), `theta = |(x, 0, z)| * time` wrapped into
//!   [-pi, pi), 4-term Taylor sin/cos, height `y = sin * 0.05`, colour `(1 - cos) / 2`,
//!   unlit. Its phase grows with time, so rings tighten: loop the time.
//! - [`ShaderProgram::WATER`](crate::ShaderProgram::WATER): the engine's lit water. A flat
//!   grid ([`crate::primitives::water_grid`]) displaced along its object y by the damped
//!   travelling waves of [`WaterWaves`], with analytic normals, lit by the scene's lights
//!   through D3D9's fixed-function equations (per vertex or per pixel).
//!
//! Both honour a [`SinCos`] component (default: the seed's Taylor series).

use glam::Vec2;

use crate::scene::checked;

/// How a water program evaluates sin and cos (per entity).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum SinCos {
    /// The seed: wrap into [-pi, pi), first four Taylor terms (error up to 0.0752 for sin,
    /// 0.211 for cos near +-pi).
    #[default]
    SeedTaylor,
    /// Octant reduction to [-pi/4, pi/4] and degree-7/8 polynomials (error ~1e-6).
    RangeReduced,
    /// WGSL's `sin`/`cos` on the wrapped angle (WGSL promises 2^-11 absolute error).
    Native,
}

impl SinCos {
    /// The shader's mode number (`SINCOS_*` in `sincos.wgsl`).
    pub fn index(self) -> u32 {
        match self {
            SinCos::SeedTaylor => 0,
            SinCos::RangeReduced => 1,
            SinCos::Native => 2,
        }
    }

    /// All modes.
    pub const ALL: [SinCos; 3] = [SinCos::SeedTaylor, SinCos::RangeReduced, SinCos::Native];
}

/// One damped travelling wave, e.g. a stone dropped into the water at `start_time`:
/// `height = amplitude * exp(-spatial_damping * d - temporal_damping * age)
///           * sin(wavenumber * d - angular_frequency * age + phase)`,
/// `d` the distance from `position` in the water's plane, `age = time - start_time`.
///
/// This is also a wave of an object's `waves: [..]` in a scene file: every field may be
/// omitted and takes its [`Default`]; values are checked where they are written.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WaveSource {
    /// Centre in the water entity's object xz plane (world units when its transform is a
    /// translation).
    #[serde(deserialize_with = "checked::finite_vec2")]
    pub position: Vec2,
    /// Peak height, world units.
    #[serde(deserialize_with = "checked::finite")]
    pub amplitude: f32,
    /// Radians per unit distance (k > 0).
    #[serde(deserialize_with = "checked::positive")]
    pub wavenumber: f32,
    /// Radians per second (omega; phase speed omega / k).
    #[serde(deserialize_with = "checked::finite")]
    pub angular_frequency: f32,
    /// Phase at d = 0, age = 0, radians.
    #[serde(deserialize_with = "checked::finite")]
    pub phase: f32,
    /// Amplitude decay per unit distance (>= 0).
    #[serde(deserialize_with = "checked::non_negative")]
    pub spatial_damping: f32,
    /// Amplitude decay per second of age (>= 0).
    #[serde(deserialize_with = "checked::non_negative")]
    pub temporal_damping: f32,
    /// Scene time the wave started, seconds (f64: phases stay exact at large times); in a
    /// file at most [`crate::Time::MAX_SECONDS`] from 0, like the scene's time.
    #[serde(deserialize_with = "checked::time")]
    pub start_time: f64,
}

impl Default for WaveSource {
    fn default() -> Self {
        Self {
            position: Vec2::ZERO,
            amplitude: 0.1,
            wavenumber: 6.0,
            angular_frequency: 4.0,
            phase: 0.0,
            spatial_damping: 0.3,
            temporal_damping: 0.2,
            start_time: 0.0,
        }
    }
}

impl WaveSource {
    /// The amplitude after `age` seconds (f64).
    pub fn amplitude_at(&self, time: f64) -> f64 {
        let age = (time - self.start_time).max(0.0);
        self.amplitude as f64 * (-(self.temporal_damping as f64) * age).exp()
    }

    /// The source's phase at `time`, `phase - omega * age`, wrapped into [-pi, pi) in f64
    /// before it reaches f32: the picture at t = 1e6 s is as accurate as at t = 1 s.
    pub fn phase_at(&self, time: f64) -> f64 {
        let age = (time - self.start_time).max(0.0);
        let p = self.phase as f64 - self.angular_frequency as f64 * age;
        (p + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
    }
}

/// The waves on a water entity (drawn with [`crate::ShaderProgram::WATER`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WaterWaves {
    /// Active sources, oldest first. [`WaterWaves::add`] keeps at most
    /// [`WaterWaves::MAX_SOURCES`]; a list filled past that directly is drawn by its newest
    /// ones ([`WaterWaves::drawn`]).
    pub sources: Vec<WaveSource>,
}

impl WaterWaves {
    /// Sources a surface keeps; adding more drops the oldest.
    pub const MAX_SOURCES: usize = 32;

    /// Adds a source, dropping the oldest beyond [`WaterWaves::MAX_SOURCES`].
    pub fn add(&mut self, source: WaveSource) {
        self.sources.push(source);
        self.sources.drain(..self.excess());
    }

    /// How many of the oldest sources are past [`WaterWaves::MAX_SOURCES`].
    fn excess(&self) -> usize {
        self.sources.len().saturating_sub(Self::MAX_SOURCES)
    }

    /// The sources that are drawn: the newest [`WaterWaves::MAX_SOURCES`] (all of them
    /// when there are no more), what the GPU path and the f64 reference both sum.
    pub fn drawn(&self) -> &[WaveSource] {
        &self.sources[self.excess()..]
    }

    /// Drops sources whose amplitude at `time` is below `threshold` everywhere.
    pub fn prune(&mut self, time: f64, threshold: f64) {
        self.sources.retain(|s| s.amplitude_at(time) >= threshold);
    }

    /// Largest possible displacement at `time` (sum of the drawn sources' amplitudes, world
    /// units): culling bounds grow by it.
    pub fn max_displacement(&self, time: f64) -> f32 {
        self.drawn()
            .iter()
            .map(|s| s.amplitude_at(time).abs())
            .sum::<f64>() as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_is_wrapped_in_f64() {
        let s = WaveSource {
            angular_frequency: 3.0,
            phase: 0.5,
            ..Default::default()
        };
        for t in [1.0, 1e6, 1e9] {
            let p = s.phase_at(t);
            assert!((-std::f64::consts::PI..std::f64::consts::PI).contains(&p));
            let exact = (0.5 - 3.0 * t).sin();
            assert!((p.sin() - exact).abs() < 1e-6, "t = {t}");
        }
        let mut w = WaterWaves::default();
        for i in 0..40 {
            w.add(WaveSource {
                start_time: i as f64,
                ..Default::default()
            });
        }
        assert_eq!(w.sources.len(), WaterWaves::MAX_SOURCES);
        assert_eq!(w.sources[0].start_time, 8.0);
    }

    /// `prune` keeps a source whose amplitude at `time` is at least the threshold: 0.5
    /// undamped (exactly 0.5 at any time) stays, 1.0 damped by 1/s for 2 s (0.135) goes.
    #[test]
    fn prune_drops_the_sources_below_the_threshold() {
        let mut w = WaterWaves::default();
        for (amplitude, temporal_damping) in [(0.5, 0.0), (1.0, 1.0), (0.25, 0.0)] {
            w.add(WaveSource {
                amplitude,
                temporal_damping,
                ..Default::default()
            });
        }
        w.prune(2.0, 0.5);
        let kept: Vec<f32> = w.sources.iter().map(|s| s.amplitude).collect();
        assert_eq!(kept, [0.5]);
    }

    /// `sources` is public: a list a game filled past the limit is cut to the newest 32
    /// by the next `add` (40 + 1 sources: the first 9 go).
    #[test]
    fn adding_to_an_overfull_list_keeps_the_newest() {
        let source = |t: f64| WaveSource {
            start_time: t,
            ..Default::default()
        };
        let mut w = WaterWaves {
            sources: (0..40).map(|i| source(i as f64)).collect(),
        };
        // drawn before the add: the newest 32 (8..=39), as `add` would keep
        assert_eq!(w.drawn().len(), WaterWaves::MAX_SOURCES);
        assert_eq!(w.drawn()[0].start_time, 8.0);
        w.add(source(40.0));
        assert_eq!(w.sources.len(), WaterWaves::MAX_SOURCES);
        assert_eq!(w.drawn(), &w.sources[..]);
        assert_eq!(w.sources[0].start_time, 9.0);
        assert_eq!(w.sources[31].start_time, 40.0);
    }
}
