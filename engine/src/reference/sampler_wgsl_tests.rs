//! naga check of the f64 sampler's WGSL twin (`render/shaders/sampling.wgsl`): it validates
//! and its constants are the Rust ones.

use super::*;

/// `sampling.wgsl` with a fragment entry point that calls it as a pipeline would (MIRRORONCE
/// both ways, LINEAR filters: its modes as constants), parsed and validated with naga's
/// default flags and capabilities.
fn wgsl_module() -> Result<naga::Module, String> {
    let harness = "@group(1) @binding(0) var t: texture_2d<f32>;
@group(0) @binding(0) var<storage, read> params: array<StageParams>;
@fragment fn fs(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    return sample_manual(t, uv, dpdx(uv), dpdy(uv), params[0], 0x44u, 0x222u);
}";
    let text = format!(
        "{}\n{harness}\n",
        include_str!("../render/shaders/sampling.wgsl")
    );
    let module = naga::front::wgsl::parse_str(&text).map_err(|e| e.emit_to_string(&text))?;
    let flags = naga::valid::ValidationFlags::default();
    naga::valid::Validator::new(flags, naga::valid::Capabilities::default())
        .validate(&module)
        .map_err(|e| e.emit_to_string(&text))?;
    Ok(module)
}

#[test]
fn wgsl_validates_and_its_constants_match() {
    let module = wgsl_module().unwrap_or_else(|e| panic!("sampling.wgsl: {e}"));
    let value = |name: &str| {
        let c = module
            .constants
            .iter()
            .find(|(_, c)| c.name.as_deref() == Some(name));
        c.map(|(_, c)| module.global_expressions[c.init].clone())
    };
    let u32_of = |name: &str| match value(name) {
        Some(naga::Expression::Literal(naga::Literal::U32(v))) => Some(v),
        _ => None,
    };
    let names = ["WRAP", "MIRROR", "CLAMP", "BORDER", "MIRRORONCE"];
    for (name, mode) in names.iter().zip(TextureAddress::ALL) {
        assert_eq!(
            u32_of(&format!("ADDRESS_{name}")),
            Some(mode.code()),
            "{name}"
        );
    }
    let filters = [
        ("FILTER_NONE", TextureFilter::None),
        ("FILTER_POINT", TextureFilter::Point),
        ("FILTER_LINEAR", TextureFilter::Linear),
        ("FILTER_ANISOTROPIC", TextureFilter::Anisotropic),
    ];
    for (name, filter) in filters {
        assert_eq!(u32_of(name), Some(filter.code()), "{name}");
    }
    for (name, want) in [
        ("LOD_ZERO_FOOTPRINT", LOD_ZERO_FOOTPRINT),
        ("LOD_INFINITE_FOOTPRINT", LOD_INFINITE_FOOTPRINT),
    ] {
        let got = match value(name) {
            Some(naga::Expression::Literal(naga::Literal::F32(v))) => Some(f64::from(v)),
            _ => None,
        };
        assert_eq!(got, Some(want), "{name}");
    }
}
