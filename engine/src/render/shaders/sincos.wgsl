// sin/cos for the water programs, three ways (Instance.sincos selects); mirrored in f32 by
// reference/sincos.rs, whose tests measure each mode's error bound.

const PI: f32 = 3.14159265;
const TWO_PI: f32 = 6.28318531;
const INV_TWO_PI: f32 = 0.159154943;
const TWO_OVER_PI: f32 = 0.636619772;
// pi/2 split so q * PIO2_HI is exact for |q| < 2^16 (Cody-Waite; PIO2_HI has 8 bits)
const PIO2_HI: f32 = 1.5703125;
const PIO2_LO: f32 = 4.83826794e-4;

const SINCOS_SEED: u32 = 0u;
const SINCOS_REDUCED: u32 = 1u;
const SINCOS_NATIVE: u32 = 2u;

// Ripple.vsh: theta wrapped (not clamped) into [-pi, pi): (theta + pi) / 2pi, frc, * 2pi - pi.
fn wrap_pi(theta: f32) -> f32 {
    let t = (theta + PI) * INV_TWO_PI;
    return fract(t) * TWO_PI - PI;
}

// Ripple.vsh: the first four Taylor terms as dp4 of the powers with c10 / c11.
fn sincos_seed(theta: f32) -> vec2<f32> {
    let x = wrap_pi(theta);
    let x2 = x * x;
    let odd = vec4<f32>(x, x * x2, x * x2 * x2, x * x2 * x2 * x2);
    let even = vec4<f32>(1.0, x2, x2 * x2, x2 * x2 * x2);
    let c10 = vec4<f32>(1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0);
    let c11 = vec4<f32>(1.0, -1.0 / 2.0, 1.0 / 24.0, -1.0 / 720.0);
    return vec2<f32>(dot(odd, c10), dot(even, c11));
}

// Octant reduction to [-pi/4, pi/4], then degree-7 / degree-8 Taylor polynomials (their
// truncation error there is 3.1e-7 / 2.5e-8), then the quadrant's rotation.
fn sincos_reduced(theta: f32) -> vec2<f32> {
    let q = round(theta * TWO_OVER_PI);
    let r = (theta - q * PIO2_HI) - q * PIO2_LO;
    let r2 = r * r;
    let s = r * (1.0 + r2 * (-1.0 / 6.0 + r2 * (1.0 / 120.0 + r2 * (-1.0 / 5040.0))));
    let c = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24.0 + r2 * (-1.0 / 720.0 + r2 * (1.0 / 40320.0))));
    let quadrant = i32(q - 4.0 * floor(q * 0.25));
    if (quadrant == 1) {
        return vec2<f32>(c, -s);
    }
    if (quadrant == 2) {
        return vec2<f32>(-s, -c);
    }
    if (quadrant == 3) {
        return vec2<f32>(-c, s);
    }
    return vec2<f32>(s, c);
}

// WGSL's sin/cos, inside [-pi, pi) where WGSL promises 2^-11 absolute error.
fn sincos_native(theta: f32) -> vec2<f32> {
    let x = wrap_pi(theta);
    return vec2<f32>(sin(x), cos(x));
}

fn sincos(mode: u32, theta: f32) -> vec2<f32> {
    if (mode == SINCOS_REDUCED) {
        return sincos_reduced(theta);
    }
    if (mode == SINCOS_NATIVE) {
        return sincos_native(theta);
    }
    return sincos_seed(theta);
}
