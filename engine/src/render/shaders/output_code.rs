//! The output code of a variant: the `D3D9_ALPHA_*` and `D3D9_*_BIAS` constants
//! `output.wgsl` reads (the `ALPHA_TEST` and `DEPTH_BIAS` features decide whether its
//! discard and depth output exist at all).

use super::Variant;
use crate::render_states::CompareFunc;

/// The code of a compare function in `output.wgsl` (D3DCMPFUNC - 1).
pub fn compare_code(f: CompareFunc) -> u32 {
    match f {
        CompareFunc::Never => 0,
        CompareFunc::Less => 1,
        CompareFunc::Equal => 2,
        CompareFunc::LessEqual => 3,
        CompareFunc::Greater => 4,
        CompareFunc::NotEqual => 5,
        CompareFunc::GreaterEqual => 6,
        CompareFunc::Always => 7,
    }
}

/// The constants of `variant`'s alpha test (ALWAYS, 0 without) and depth bias (0 without).
pub fn output_constants(variant: Variant) -> String {
    let (func, reference) = variant.alpha_test.unwrap_or((CompareFunc::Always, 0));
    let (bias, slope) = variant.depth_bias.unwrap_or((0, 0));
    // Rust's shortest round-trip form with WGSL's f32 suffix: parsed straight to the same
    // f32 (the states are checked finite)
    let lit = |bits: u32| format!("{:?}f", f32::from_bits(bits));
    format!(
        "\n// this variant's alpha test and depth bias\nconst D3D9_ALPHA_FUNC: u32 = {}u;\n\
         const D3D9_ALPHA_REF: u32 = {reference}u;\n\
         const D3D9_DEPTH_BIAS: f32 = {};\nconst D3D9_SLOPE_BIAS: f32 = {};\n",
        compare_code(func),
        lit(bias),
        lit(slope)
    )
}
