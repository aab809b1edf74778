//! WGSL sources of the engine's programs, their variants, composition and CPU-side
//! validation with naga.
//!
//! A program's module is `interface.wgsl + lighting.wgsl + sincos.wgsl + body`, specialised
//! per [`Variant`] ([`compose`]). Every variant is parsed and validated with naga on the CPU
//! ([`validate_variant`]), so a broken shader fails without a GPU.

use crate::shader_program::ProgramKind;

pub mod chain_samples;
pub mod combiner;
mod compose;
pub mod draw_key;
pub mod fog_code;
pub mod output_code;
pub mod pipeline_cache;
pub mod pipelines;
pub mod simple_pipeline;
pub mod texturing;
mod validate;
mod variant;

pub use compose::{compose, prelude_lines, preprocess, PreprocessError};
pub use validate::{
    compose_program, has_entry_points, has_probe, validate_composed, validate_program,
    validate_variant, validate_wgsl, GBUFFER_ENTRY_POINTS, PROBE_ENTRY_POINTS,
};
pub use variant::{
    feature_names, variant_name, FeatureFlag, Features, Variant, FEATURE_TABLE, LIGHTING_MODES,
    SHADE_MODES,
};

/// The shared interface: bindings, uniform structs, vertex input.
pub const INTERFACE_WGSL: &str = include_str!("interface.wgsl");
/// D3D9 fixed-function lighting helpers.
pub const LIGHTING_WGSL: &str = include_str!("lighting.wgsl");
/// Shadow-map lookups (`SHADOWS`).
pub const SHADOW_WGSL: &str = include_str!("shadow.wgsl");
/// sin/cos modes of the water programs (part of the prelude).
pub const SINCOS_WGSL: &str = include_str!("sincos.wgsl");
/// The manual texture sampler (BORDER with any colour, MIRRORONCE; part of the prelude).
pub const SAMPLING_WGSL: &str = include_str!("sampling.wgsl");
/// Texture-coordinate generation, transform and projection (`texcoord.wgsl`).
pub const TEXCOORD_WGSL: &str = include_str!("texcoord.wgsl");
/// The bump-environment helpers of the texture stages' combiner (`combiner.wgsl`).
pub const COMBINER_WGSL: &str = include_str!("combiner.wgsl");
/// D3D9 fog (`fog.wgsl`).
pub const FOG_WGSL: &str = include_str!("fog.wgsl");
/// The alpha test and depth bias (`output.wgsl`).
pub const OUTPUT_WGSL: &str = include_str!("output.wgsl");
/// D3D9 point lists: the POINTS variant's corner spread, sizes and sprite coordinates.
pub const POINTS_WGSL: &str = include_str!("points.wgsl");
/// The engine prelude, in the order [`compose`] joins it (one newline between files).
pub const PRELUDE: [&str; 10] = [
    INTERFACE_WGSL,
    LIGHTING_WGSL,
    SHADOW_WGSL,
    SINCOS_WGSL,
    SAMPLING_WGSL,
    TEXCOORD_WGSL,
    COMBINER_WGSL,
    FOG_WGSL,
    OUTPUT_WGSL,
    POINTS_WGSL,
];
/// The Ripple.vsh program body.
pub const RIPPLE_WGSL: &str = include_str!("ripple.wgsl");
/// The lit water program body.
pub const WATER_WGSL: &str = include_str!("water.wgsl");
/// The fixed-function program body.
pub const FIXED_FUNCTION_WGSL: &str = include_str!("fixed_function.wgsl");
/// The unlit vertex-colour program body.
pub const UNLIT_WGSL: &str = include_str!("unlit.wgsl");

/// Entry points of lit programs ([`ProgramKind::Lit`]).
pub const LIT_TEMPLATE_WGSL: &str = include_str!("templates/lit.wgsl");
/// Test-only entry points of lit programs (vertex probe, G-buffer).
pub const LIT_TEST_TEMPLATE_WGSL: &str = include_str!("templates/lit_test.wgsl");
/// Entry points of unlit programs ([`ProgramKind::Unlit`]).
pub const UNLIT_TEMPLATE_WGSL: &str = include_str!("templates/unlit.wgsl");
/// Test-only entry point of unlit programs (vertex probe).
pub const UNLIT_TEST_TEMPLATE_WGSL: &str = include_str!("templates/unlit_test.wgsl");
/// Entry points of vertex-shader programs ([`ProgramKind::VertexShader`]).
pub const SHADED_TEMPLATE_WGSL: &str = include_str!("templates/shaded.wgsl");
/// Test-only entry points of vertex-shader programs (vertex and texture-coordinate probes).
pub const SHADED_TEST_TEMPLATE_WGSL: &str = include_str!("templates/shaded_test.wgsl");
/// The vertex probe's fragment stage, shared by lit and unlit programs.
pub const PROBE_TEMPLATE_WGSL: &str = include_str!("templates/probe.wgsl");
/// The debug views' entry points every program has (`render::debug`).
pub const DEBUG_TEMPLATE_WGSL: &str = include_str!("templates/debug.wgsl");
/// The debug data pass of the programs that light nothing.
pub const DEBUG_ANY_TEMPLATE_WGSL: &str = include_str!("templates/debug_any.wgsl");

/// What the engine appends to a body of each kind: (file name, WGSL), production entry
/// points first, then the test-only ones.
pub fn templates(kind: ProgramKind) -> &'static [(&'static str, &'static str)] {
    match kind {
        ProgramKind::Lit => &[
            ("debug.wgsl", DEBUG_TEMPLATE_WGSL),
            ("lit.wgsl", LIT_TEMPLATE_WGSL),
            ("lit_test.wgsl", LIT_TEST_TEMPLATE_WGSL),
            ("probe.wgsl", PROBE_TEMPLATE_WGSL),
        ],
        ProgramKind::Unlit => &[
            ("debug.wgsl", DEBUG_TEMPLATE_WGSL),
            ("debug_any.wgsl", DEBUG_ANY_TEMPLATE_WGSL),
            ("unlit.wgsl", UNLIT_TEMPLATE_WGSL),
            ("unlit_test.wgsl", UNLIT_TEST_TEMPLATE_WGSL),
            ("probe.wgsl", PROBE_TEMPLATE_WGSL),
        ],
        ProgramKind::VertexShader => &[
            ("debug.wgsl", DEBUG_TEMPLATE_WGSL),
            ("debug_any.wgsl", DEBUG_ANY_TEMPLATE_WGSL),
            ("shaded.wgsl", SHADED_TEMPLATE_WGSL),
            ("shaded_test.wgsl", SHADED_TEST_TEMPLATE_WGSL),
            ("probe.wgsl", PROBE_TEMPLATE_WGSL),
        ],
        ProgramKind::Raw => &[
            ("debug.wgsl", DEBUG_TEMPLATE_WGSL),
            ("debug_any.wgsl", DEBUG_ANY_TEMPLATE_WGSL),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::program_library::ProgramLibrary;
    use crate::render_states::{LightingMode, ShadeMode};

    #[test]
    fn every_builtin_program_variant_validates() {
        let library = ProgramLibrary::new();
        let mut count = 0;
        for (_, source) in library.iter() {
            for variant in Variant::all() {
                let module = validate_variant(source, variant).unwrap_or_else(|e| panic!("{e}"));
                assert!(
                    has_probe(&module),
                    "{} lacks probe entry points",
                    source.name
                );
                if source.name == "fixed_function" && variant.lighting == LightingMode::PerPixel {
                    assert!(has_entry_points(&module, &GBUFFER_ENTRY_POINTS));
                }
                count += 1;
            }
        }
        assert_eq!(count, 16);
    }

    #[test]
    fn every_textured_variant_of_every_lit_program_validates() {
        let library = ProgramLibrary::new();
        let mut count = 0;
        for (_, source) in library.iter() {
            for variant in Variant::textured_samples() {
                validate_variant(source, variant)
                    .unwrap_or_else(|e| panic!("{} {}: {e}", source.name, variant.name()));
                count += 1;
            }
        }
        assert!(count >= 4 * 8 * 6 * 4, "{count}");
    }

    #[test]
    fn every_fog_source_of_every_lit_program_validates() {
        let library = ProgramLibrary::new();
        let textured = chain_samples::combiner_texturings()[3];
        let mut count = 0;
        for (_, source) in library.iter() {
            for fog in fog_code::all_fog_sources() {
                for base in Variant::all() {
                    for (texturing, pretransformed) in [
                        (Default::default(), false),
                        (textured, false),
                        (Default::default(), true),
                        (textured, true),
                    ] {
                        let v = Variant {
                            fog,
                            texturing,
                            pretransformed,
                            ..base
                        };
                        validate_variant(source, v)
                            .unwrap_or_else(|e| panic!("{} {}: {e}", source.name, v.name()));
                        count += 1;
                    }
                }
            }
        }
        assert!(count >= 17 * 16, "{count}");
        // without fog there is no fog code in the pixel stage
        let src = library.get(crate::ShaderProgram::FIXED_FUNCTION.0).unwrap();
        let plain = compose(src, Variant::default()).unwrap();
        assert!(plain.contains("const D3D9_FOG_KIND: u32 = 0u;") && !plain.contains("input.fog"));
    }

    /// Point lists in every program and form: per vertex and per pixel, textured (sprite
    /// coordinates), pre-transformed.
    #[test]
    fn every_points_variant_validates() {
        let library = ProgramLibrary::new();
        let textured = chain_samples::combiner_texturings()[3];
        let mut count = 0;
        for (_, source) in library.iter() {
            for base in Variant::all() {
                for (texturing, pretransformed) in [
                    (Default::default(), false),
                    (textured, false),
                    (textured, true),
                ] {
                    let v = Variant {
                        points: true,
                        texturing,
                        pretransformed,
                        ..base
                    };
                    validate_variant(source, v)
                        .unwrap_or_else(|e| panic!("{} {}: {e}", source.name, v.name()));
                    count += 1;
                }
            }
        }
        assert_eq!(count, 4 * 4 * 3);
    }

    #[test]
    fn every_alpha_test_and_depth_bias_variant_validates_and_off_costs_nothing() {
        use crate::render_states::CompareFunc;
        let library = ProgramLibrary::new();
        let funcs = [
            CompareFunc::Never,
            CompareFunc::Less,
            CompareFunc::Equal,
            CompareFunc::LessEqual,
            CompareFunc::Greater,
            CompareFunc::NotEqual,
            CompareFunc::GreaterEqual,
        ];
        let mut count = 0;
        for (_, source) in library.iter() {
            for base in Variant::all() {
                for alpha_test in funcs.iter().map(|&f| Some((f, 0x80))).chain([None]) {
                    for depth_bias in [None, Some(((-0.25f32).to_bits(), 1e-3f32.to_bits()))] {
                        let v = Variant {
                            alpha_test,
                            depth_bias,
                            ..base
                        };
                        validate_variant(source, v)
                            .unwrap_or_else(|e| panic!("{} {}: {e}", source.name, v.name()));
                        count += 1;
                    }
                }
            }
        }
        assert!(count >= 4 * 4 * 8 * 2, "{count}");
        // off: no discard and no depth output in the module, so early depth stays
        let src = library.get(crate::ShaderProgram::FIXED_FUNCTION.0).unwrap();
        let plain = compose(src, Variant::default()).unwrap();
        assert!(!plain.contains("discard;") && !plain.contains("@builtin(frag_depth)"));
        let tested = compose(
            src,
            Variant {
                alpha_test: Some((CompareFunc::Equal, 0x80)),
                depth_bias: Some((0.5f32.to_bits(), 0)),
                ..Variant::default()
            },
        )
        .unwrap();
        assert!(tested.contains("discard;") && tested.contains("@builtin(frag_depth)"));
        assert!(tested.contains("const D3D9_ALPHA_FUNC: u32 = 2u;"));
        assert!(tested.contains("const D3D9_DEPTH_BIAS: f32 = 0.5f;"));
    }

    #[test]
    fn every_combiner_op_argument_and_position_validates() {
        let library = ProgramLibrary::new();
        let source = library.get(crate::ShaderProgram::FIXED_FUNCTION.0).unwrap();
        let variants = chain_samples::combiner_samples();
        let start = std::time::Instant::now();
        for v in &variants {
            validate_variant(source, *v).unwrap_or_else(|e| panic!("{}: {e}", v.name()));
        }
        println!(
            "{} combiner variants validated in {:.1} s",
            variants.len(),
            start.elapsed().as_secs_f64()
        );
        // 25 ops + 28 argument forms + 14 bump positions + 1 untextured + 9 run-time, x 2
        assert_eq!(variants.len(), 2 * (25 + 28 + 14 + 1 + 9));
        // specialised: an op not in the chain has no code; the run-time form has them all
        let t = chain_samples::combiner_texturings();
        let modulate = compose(
            source,
            Variant {
                texturing: t[4],
                ..Variant::default()
            },
        )
        .unwrap();
        assert!(modulate.contains("COLOROP MODULATE4X"));
        assert!(!modulate.contains("a1.rgb + a2.rgb - 0.5"));
        let uber = compose(
            source,
            Variant {
                texturing: *t.last().unwrap(),
                ..Variant::default()
            },
        )
        .unwrap();
        assert!(uber.contains("a1.rgb + a2.rgb - 0.5") && uber.contains("fn dynamic_arg"));
    }

    #[test]
    fn uniform_structs_match_their_rust_twins() {
        use crate::render::frame::raw::{FrameRaw, InstanceRaw, LightRaw, MaterialRaw};
        let module = validate_variant(
            ProgramLibrary::new()
                .get(crate::ShaderProgram::FIXED_FUNCTION.0)
                .unwrap(),
            Variant::default(),
        )
        .unwrap();
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        let size_of = |name: &str| {
            let (handle, _) = module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(name))
                .unwrap();
            layouter[handle].size as usize
        };
        assert_eq!(size_of("Frame"), std::mem::size_of::<FrameRaw>());
        assert_eq!(size_of("Instance"), std::mem::size_of::<InstanceRaw>());
        assert_eq!(size_of("MaterialData"), std::mem::size_of::<MaterialRaw>());
        assert_eq!(size_of("Light"), std::mem::size_of::<LightRaw>());
        assert_eq!(
            size_of("StageParams"),
            std::mem::size_of::<crate::render::frame::raw::StageParamsRaw>()
        );
    }

    #[test]
    fn preprocessor_keeps_line_numbers_and_reports_errors() {
        let pp = |text: &str, lighting| {
            preprocess(
                text,
                Variant {
                    shade: ShadeMode::Gouraud,
                    lighting,
                    features: Features::ALL,
                    texturing: Default::default(),
                    fog: Default::default(),
                    pretransformed: false,
                    alpha_test: None,
                    depth_bias: None,
                    entity_constants: false,
                    points: false,
                    shadows: false,
                },
            )
        };
        let text = "a\n#if PER_PIXEL\nb\n#else\nc\n#endif\n#if !PER_PIXEL\nd\n#endif\n";
        assert_eq!(
            pp(text, LightingMode::PerPixel).unwrap(),
            "a\n\nb\n\n\n\n\n\n\n"
        );
        assert_eq!(
            pp(text, LightingMode::PerVertex).unwrap(),
            "a\n\n\n\nc\n\n\nd\n\n"
        );
        let nested = "#if PER_PIXEL\n#if FLAT\nx\n#else\ny\n#endif\n#endif\n";
        assert_eq!(
            pp(nested, LightingMode::PerVertex).unwrap(),
            "\n\n\n\n\n\n\n"
        );
        assert_eq!(
            pp(nested, LightingMode::PerPixel).unwrap(),
            "\n\n\n\ny\n\n\n"
        );
        let e = pp("x\n#if SHINY\n#endif", LightingMode::PerVertex).unwrap_err();
        assert_eq!(e.line, 2);
        assert!(e.message.contains("SHINY"), "{}", e.message);
        assert_eq!(
            pp("#if FLAT\n", LightingMode::PerVertex).unwrap_err().line,
            1
        );
        assert_eq!(pp("\n#endif", LightingMode::PerVertex).unwrap_err().line, 2);
        assert_eq!(
            pp("#pragma x", LightingMode::PerVertex).unwrap_err().line,
            1
        );
    }

    #[test]
    fn every_reachable_fixed_function_variant_validates() {
        let library = ProgramLibrary::new();
        let source = library.get(crate::ShaderProgram::FIXED_FUNCTION.0).unwrap();
        let variants = Variant::reachable_fixed_function();
        let start = std::time::Instant::now();
        for v in &variants {
            validate_variant(source, *v).unwrap_or_else(|e| panic!("{}: {e}", v.name()));
        }
        println!(
            "{} fixed-function variants validated in {:.1} s",
            variants.len(),
            start.elapsed().as_secs_f64()
        );
        // 2 shade x 2 lighting x (all-features + 7 lit feature sets x sources + unlit colours)
        assert!(variants.len() > 1000, "{}", variants.len());
        // Specialisation removes code: no specular or spot text when off.
        let lean = Variant {
            features: Features {
                lit: true,
                specular: false,
                attenuation: false,
                spot: false,
                dynamic: false,
                color1: false,
                color2: false,
                sources: 0,
            },
            ..Variant::default()
        };
        let text = compose(source, lean).unwrap();
        let body = &text[text.find("fn d3d9_light_vertex").unwrap()..];
        let body = &body[..body.find("fn view_position").unwrap()];
        assert!(!body.contains("spot_factor(") && !body.contains("pow(n_dot_h"));
        assert!(!body.contains("attenuation(light"));
        let full = compose(source, Variant::default()).unwrap();
        assert!(full.contains("scale = scale * spot_factor(light, l)"));
    }
}
