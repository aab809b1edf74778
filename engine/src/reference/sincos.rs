//! The water programs' sin/cos modes (`render/sincos.wgsl`) mirrored in f32 on the CPU, and
//! the seed's formulas in f64, so each mode's error bound is measured, not assumed.

use crate::water::SinCos;

/// Shader: `wrap_pi` in f32.
pub fn wrap_pi(theta: f32) -> f32 {
    use std::f32::consts::PI;
    let t = (theta + PI) * (0.5 / PI);
    (t - t.floor()) * (2.0 * PI) - PI
}

/// Shader: `sincos(mode, theta)` in f32 (up to the GPU's own rounding and fused ops).
pub fn sincos_f32(mode: SinCos, theta: f32) -> (f32, f32) {
    match mode {
        SinCos::SeedTaylor => {
            let x = wrap_pi(theta);
            let x2 = x * x;
            let s = x - x * x2 / 6.0 + x * x2 * x2 / 120.0 - x * x2 * x2 * x2 / 5040.0;
            let c = 1.0 - x2 / 2.0 + x2 * x2 / 24.0 - x2 * x2 * x2 / 720.0;
            (s, c)
        }
        SinCos::RangeReduced => {
            let q = (theta * std::f32::consts::FRAC_2_PI).round();
            let r = (theta - q * 1.5703125) - q * 4.837_868e-4;
            let r2 = r * r;
            let s = r * (1.0 + r2 * (-1.0 / 6.0 + r2 * (1.0 / 120.0 + r2 * (-1.0 / 5040.0))));
            let c =
                1.0 + r2 * (-0.5 + r2 * (1.0 / 24.0 + r2 * (-1.0 / 720.0 + r2 * (1.0 / 40320.0))));
            match (q - 4.0 * (q * 0.25).floor()) as i32 {
                1 => (c, -s),
                2 => (-s, -c),
                3 => (-c, s),
                _ => (s, c),
            }
        }
        SinCos::Native => {
            let x = wrap_pi(theta);
            (x.sin(), x.cos())
        }
    }
}

/// The seed's sin/cos in f64: wrap into [-pi, pi), four Taylor terms.
pub fn seed_sincos_f64(theta: f64) -> (f64, f64) {
    use std::f64::consts::PI;
    let x = ((theta + PI) / (2.0 * PI)).rem_euclid(1.0) * 2.0 * PI - PI;
    let x2 = x * x;
    (
        x - x * x2 / 6.0 + x * x2 * x2 / 120.0 - x * x2 * x2 * x2 / 5040.0,
        1.0 - x2 / 2.0 + x2 * x2 / 24.0 - x2 * x2 * x2 / 720.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Max |mode - exact| over theta in [-pi, pi) for sin and cos.
    fn measured(mode: SinCos) -> (f64, f64) {
        let (mut es, mut ec) = (0.0f64, 0.0f64);
        for i in 0..200_000 {
            let theta = -std::f32::consts::PI + i as f32 * (2.0 * std::f32::consts::PI / 200_000.0);
            let (s, c) = sincos_f32(mode, theta);
            let t = theta as f64;
            es = es.max((s as f64 - t.sin()).abs());
            ec = ec.max((c as f64 - t.cos()).abs());
        }
        (es, ec)
    }

    #[test]
    fn each_mode_meets_its_measured_bound() {
        let (s, c) = measured(SinCos::SeedTaylor);
        // The measurement: 0.0752 (sin) and 0.211 (cos), at +-pi.
        assert!((0.0751..0.0753).contains(&s), "seed sin {s}");
        assert!((0.2110..0.2116).contains(&c), "seed cos {c}");
        let (s, c) = measured(SinCos::RangeReduced);
        assert!(s < 1e-6 && c < 1e-6, "reduced {s} {c}");
        let (s, c) = measured(SinCos::Native);
        assert!(s < 1e-6 && c < 1e-6, "native on the CPU {s} {c}");
        // On [-pi/2, pi/2] the seed's series is far better: 1.6e-4 / 8.9e-4.
        let (mut es, mut ec) = (0.0f64, 0.0f64);
        for i in 0..=100_000 {
            let t = -std::f64::consts::FRAC_PI_2 + i as f64 * std::f64::consts::PI / 100_000.0;
            let (s, c) = seed_sincos_f64(t);
            es = es.max((s - t.sin()).abs());
            ec = ec.max((c - t.cos()).abs());
        }
        assert!(
            (1.5e-4..1.7e-4).contains(&es) && (8.8e-4..9.0e-4).contains(&ec),
            "{es} {ec}"
        );
    }
}
