//! The water programs' sin/cos modes (`render/shaders/sincos.wgsl`) mirrored in f32 on the CPU, and
//! the seed's formulas in f64, so each mode's error bound is measured, not assumed.

use crate::water::SinCos;

/// `PI` of `sincos.wgsl`.
pub const PI: f32 = std::f32::consts::PI;
/// `TWO_PI` of `sincos.wgsl`.
pub const TWO_PI: f32 = std::f32::consts::TAU;
/// `INV_TWO_PI` of `sincos.wgsl`.
pub const INV_TWO_PI: f32 = 0.159_154_94; // 1/(2 pi) rounded to f32
/// `TWO_OVER_PI` of `sincos.wgsl`.
pub const TWO_OVER_PI: f32 = std::f32::consts::FRAC_2_PI;
/// `PIO2_HI` of `sincos.wgsl`: pi/2 to 8 significant bits, so `q * PIO2_HI` is exact for
/// |q| < 2^16.
pub const PIO2_HI: f32 = 1.570_312_5;
/// `PIO2_LO` of `sincos.wgsl`: pi/2 - `PIO2_HI`, rounded to f32.
pub const PIO2_LO: f32 = 4.838_268e-4;

/// Every `const` of `sincos.wgsl` with its mirror here (a test checks that the WGSL values
/// are these, bit for bit).
pub const WGSL_CONSTANTS: [(&str, f32); 6] = [
    ("PI", PI),
    ("TWO_PI", TWO_PI),
    ("INV_TWO_PI", INV_TWO_PI),
    ("TWO_OVER_PI", TWO_OVER_PI),
    ("PIO2_HI", PIO2_HI),
    ("PIO2_LO", PIO2_LO),
];

/// Shader: `wrap_pi` in f32.
pub fn wrap_pi(theta: f32) -> f32 {
    let t = (theta + PI) * INV_TWO_PI;
    (t - t.floor()) * TWO_PI - PI
}

/// Shader: the Cody-Waite reduction of `sincos_reduced`: the quadrant count `q` (an
/// integer) and `r = theta - q * pi/2` in f32.
pub fn reduce(theta: f32) -> (f32, f32) {
    let q = (theta * TWO_OVER_PI).round();
    (q, (theta - q * PIO2_HI) - q * PIO2_LO)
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
            let (q, r) = reduce(theta);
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

    #[test]
    fn constants_are_the_wgsl_ones_bit_for_bit() {
        let module = naga::front::wgsl::parse_str(crate::render::shaders::SINCOS_WGSL).unwrap();
        let mut seen = 0;
        for (_, c) in module.constants.iter() {
            let name = c.name.as_deref().unwrap_or("");
            let naga::Expression::Literal(naga::Literal::F32(wgsl)) =
                module.global_expressions[c.init]
            else {
                continue;
            };
            let (_, mirror) = WGSL_CONSTANTS
                .iter()
                .find(|(n, _)| *n == name)
                .unwrap_or_else(|| panic!("sincos.wgsl const {name} has no mirror"));
            assert_eq!(
                wgsl.to_bits(),
                mirror.to_bits(),
                "{name}: {wgsl} vs {mirror}"
            );
            seen += 1;
        }
        assert_eq!(seen, WGSL_CONSTANTS.len());
        // and the split is pi/2 to f32 precision: the true value of pi/2 - PIO2_HI
        let lo = std::f64::consts::FRAC_PI_2 - PIO2_HI as f64;
        assert!((lo - PIO2_LO as f64).abs() <= lo * f32::EPSILON as f64 / 2.0);
    }

    #[test]
    fn reduced_argument_matches_f64() {
        // r = (theta - q*HI) - q*LO: theta - q*HI is exact (q*HI is exact and, for
        // |theta| >= 2, within a factor 2 of theta: Sterbenz); rounding q*LO costs
        // <= |q| * LO * 2^-24, representing pi/2 as HI + LO <= |q| * 2^-36 (half an ulp of
        // LO), the final subtraction <= |r| * 2^-24. A wrong LO by d adds |q| * d.
        let mut worst = 0.0f64;
        for i in 0..2_000_000 {
            let theta = -6000.0 + i as f32 * 0.006_000_3;
            let (q, r) = reduce(theta);
            let exact = theta as f64 - q as f64 * std::f64::consts::FRAC_PI_2;
            let q = q.abs() as f64;
            let bound = q * (PIO2_LO as f64 * 2f64.powi(-24) + 2f64.powi(-36))
                + (r.abs() as f64) * 2f64.powi(-24)
                + 1e-30;
            let err = (r as f64 - exact).abs();
            assert!(
                err <= bound,
                "theta {theta}: r {r} vs {exact} ({err:e} > {bound:e})"
            );
            worst = worst.max(err);
        }
        assert!(worst > 0.0);
    }

    /// `wrap_pi` lands in [-pi, pi] and moves theta by a whole number of turns, to f32
    /// rounding. t = (theta + pi) / (2 pi) carries three roundings relative to |t| (the
    /// sum, the product, 1/(2 pi) itself): 3 (|theta| + pi) 2^-24 rad scaled back by 2 pi;
    /// t - floor(t) is exact; then 2 pi's own rounding (1.8e-7), the product by it
    /// (2.4e-7) and the final - pi (1.2e-7) add under 2^-20 rad. The test allows
    /// 4 (|theta| + pi) 2^-24 + 2^-20 rad over |theta| <= 1000.
    #[test]
    fn wrap_pi_lands_in_one_turn_of_the_same_angle() {
        use std::f64::consts::{PI as PI64, TAU};
        let mut worst = 0.0f64;
        for i in 0..=20_000 {
            let theta = -1000.0 + i as f32 * 0.1;
            let x = wrap_pi(theta);
            assert!((-PI..=PI).contains(&x), "wrap_pi({theta}) = {x}");
            let exact = (theta as f64 + PI64).rem_euclid(TAU) - PI64;
            // the difference, itself wrapped: exact near -pi may come out near +pi
            let d = ((x as f64 - exact + PI64).rem_euclid(TAU) - PI64).abs();
            let bound = 4.0 * (theta.abs() as f64 + PI64) * 2f64.powi(-24) + 2f64.powi(-20);
            assert!(
                d <= bound,
                "wrap_pi({theta}) = {x}, exact {exact} ({d:e} > {bound:e})"
            );
            worst = worst.max(d / bound);
        }
        // measured: 0.54 of the bound at worst
        assert!(worst > 0.1 && worst < 0.75, "{worst}");
        // and the mirror's bits are the WGSL's operation order: each step rounded to f32
        // (worked apart from this code, in Python with struct's f32 rounding after each
        // operation): wrap_pi(10) = -2.566371 (0xc0243f6c), wrap_pi(3) = 3.0000002
        assert_eq!(wrap_pi(10.0).to_bits(), 0xc024_3f6c);
        assert_eq!(wrap_pi(3.0).to_bits(), 0x4040_0001);
    }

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
