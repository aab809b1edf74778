//! D3D9 point lists (game-facing, no wgpu types): the point render states and how big a
//! point is drawn. A point-list mesh (`MeshData::points`) draws each vertex as a
//! screen-aligned square of `size` pixels centred on it (D3D9's point rasterisation: the
//! pixels whose centres lie inside, by the top-left rule), as two triangles the engine
//! builds; points are never culled by CULLMODE. With `sprite_enable` every texture stage's
//! coordinate runs (0, 0) at the square's top-left to (1, 1) at its bottom-right.
//!
//! The size, as D3D9 computes it: a vertex shader's oPts (D3DRS_POINTSIZE when the shader
//! does not write it; never scaled: Wine's `test_pointsize`), else D3DRS_POINTSIZE, scaled
//! with POINTSCALEENABLE by
//! `viewport height * sqrt(1 / (A + B De + C De^2))` (De the eye distance; not for
//! pre-transformed vertices), then clamped to [POINTSIZE_MIN, min(POINTSIZE_MAX,
//! [`MAX_POINT_SIZE`])]. The WGSL is `render/shaders/points.wgsl`.

use serde::{Deserialize, Serialize};

/// The device's largest point (D3DCAPS9.MaxPointSize), pixels: the engine draws points as
/// triangles, so any size works; 256 is a D3D9-era hardware value.
pub const MAX_POINT_SIZE: f32 = 256.0;

/// D3D9's point render states (D3D9's defaults).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PointStates {
    /// `D3DRS_POINTSIZE` (default 1), pixels.
    pub size: f32,
    /// `D3DRS_POINTSIZE_MIN` (default 1), pixels.
    pub size_min: f32,
    /// `D3DRS_POINTSIZE_MAX` (default 64), pixels (and at most [`MAX_POINT_SIZE`]).
    pub size_max: f32,
    /// `D3DRS_POINTSPRITEENABLE` (default off): texture coordinates across the square.
    pub sprite_enable: bool,
    /// `D3DRS_POINTSCALEENABLE` (default off): the size scales with the eye distance.
    pub scale_enable: bool,
    /// `D3DRS_POINTSCALE_A` (default 1).
    pub scale_a: f32,
    /// `D3DRS_POINTSCALE_B` (default 0).
    pub scale_b: f32,
    /// `D3DRS_POINTSCALE_C` (default 0).
    pub scale_c: f32,
}

impl Default for PointStates {
    fn default() -> Self {
        Self {
            size: 1.0,
            size_min: 1.0,
            size_max: 64.0,
            sprite_enable: false,
            scale_enable: false,
            scale_a: 1.0,
            scale_b: 0.0,
            scale_c: 0.0,
        }
    }
}

impl PointStates {
    /// The drawn size of a point whose size before the clamp is `size` (oPts, or the state
    /// with its scale): clamped to [POINTSIZE_MIN, min(POINTSIZE_MAX, MAX_POINT_SIZE)], and
    /// 0 for a NaN (nothing drawn).
    pub fn clamped(&self, size: f64) -> f64 {
        let hi = f64::from(self.size_max.min(MAX_POINT_SIZE));
        let lo = f64::from(self.size_min).min(hi);
        if size.is_nan() {
            return 0.0;
        }
        size.clamp(lo, hi)
    }

    /// POINTSIZE with POINTSCALEENABLE's scale at eye distance `de` in a viewport
    /// `height` pixels high (unscaled when off), before the clamp.
    pub fn scaled(&self, de: f64, height: f64) -> f64 {
        let size = f64::from(self.size);
        if !self.scale_enable {
            return size;
        }
        let (a, b, c) = (
            f64::from(self.scale_a),
            f64::from(self.scale_b),
            f64::from(self.scale_c),
        );
        let q = a + b * de + c * de * de;
        if q <= 0.0 {
            return f64::from(MAX_POINT_SIZE);
        }
        size * height * (1.0 / q).sqrt()
    }

    /// The states checked: finite, non-negative sizes and scale factors.
    pub fn check(&self) -> Result<(), String> {
        for (name, v) in [
            ("size", self.size),
            ("size_min", self.size_min),
            ("size_max", self.size_max),
            ("scale_a", self.scale_a),
            ("scale_b", self.scale_b),
            ("scale_c", self.scale_c),
        ] {
            if !v.is_finite() || v < 0.0 {
                return Err(format!(
                    "points.{name} is {v}: point states are finite and >= 0"
                ));
            }
        }
        Ok(())
    }
}

/// Corner `k` (0..4) of a point's square: (x, y) in {-1, 1} (y up), in the vertex order
/// `MeshData::points` builds (top-left, top-right, bottom-left, bottom-right).
pub fn corner(k: usize) -> (f64, f64) {
    match k % 4 {
        0 => (-1.0, 1.0),
        1 => (1.0, 1.0),
        2 => (-1.0, -1.0),
        _ => (1.0, -1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_clamp_and_scale_as_d3d9() {
        let p = PointStates::default();
        assert_eq!(p.clamped(0.25), 1.0);
        assert_eq!(p.clamped(100.0), 64.0);
        assert_eq!(p.clamped(f64::NAN), 0.0);
        let big = PointStates {
            size_max: 1000.0,
            size_min: 300.0,
            ..p
        };
        assert_eq!(big.clamped(10.0), 256.0, "min past the cap: the cap");
        let scaled = PointStates {
            size: 2.0,
            scale_enable: true,
            scale_a: 0.0,
            scale_c: 1.0,
            ..p
        };
        // size * H * sqrt(1 / (C De^2)) = 2 * 480 / 10
        assert!((scaled.scaled(10.0, 480.0) - 96.0).abs() < 1e-12);
        assert!(PointStates { size: -1.0, ..p }.check().is_err());
    }
}
