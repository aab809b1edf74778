//! WGSL sources, variant composition and CPU-side validation with naga.
//!
//! A program's module is `interface.wgsl + lighting.wgsl + body`, specialised per
//! [`Variant`]: the `@COLOR_INTERP` placeholder becomes the shade mode's interpolation, and
//! `#if FEATURE` / `#if !FEATURE` / `#else` / `#endif` lines keep or drop the lines between
//! them (dropped lines become empty, so line numbers in errors stay those of the source).
//! Every variant is parsed and validated with naga on the CPU, so a broken shader fails
//! without a GPU.

use crate::error::ShaderError;
use crate::render_states::{LightingMode, ShadeMode};
use crate::shader_program::ProgramSource;

/// The shared interface: bindings, uniform structs, vertex input.
pub const INTERFACE_WGSL: &str = include_str!("interface.wgsl");
/// D3D9 fixed-function lighting helpers.
pub const LIGHTING_WGSL: &str = include_str!("lighting.wgsl");
/// sin/cos modes of the water programs (part of the prelude).
pub const SINCOS_WGSL: &str = include_str!("sincos.wgsl");
/// The Ripple.vsh program body.
pub const RIPPLE_WGSL: &str = include_str!("ripple.wgsl");
/// The lit water program body.
pub const WATER_WGSL: &str = include_str!("water.wgsl");
/// The fixed-function program body.
pub const FIXED_FUNCTION_WGSL: &str = include_str!("fixed_function.wgsl");
/// The unlit vertex-colour program body.
pub const UNLIT_WGSL: &str = include_str!("unlit.wgsl");

/// Every shade mode a program is built for.
pub const SHADE_MODES: [ShadeMode; 2] = [ShadeMode::Gouraud, ShadeMode::Flat];
/// Every lighting mode a program is built for.
pub const LIGHTING_MODES: [LightingMode; 2] = [LightingMode::PerVertex, LightingMode::PerPixel];

/// Which code a pipeline's shader contains (specialisation). [`Features::ALL`] is the
/// unspecialised shader: every code path, with colours and sources read at run time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Features {
    /// `LIT`: the lighting code (else colours pass through, as LIGHTING off).
    pub lit: bool,
    /// `SPECULAR`: the specular term.
    pub specular: bool,
    /// `ATTENUATION`: point/spot light vectors, distance and attenuation.
    pub attenuation: bool,
    /// `SPOT`: the spot factor.
    pub spot: bool,
    /// `DYNAMIC`: vertex colour presence and material sources read per instance at run time.
    pub dynamic: bool,
    /// `COLOR1` (when not dynamic): the mesh has colour1.
    pub color1: bool,
    /// `COLOR2` (when not dynamic): the mesh has colour2.
    pub color2: bool,
    /// Packed material sources (when not dynamic), 2 bits each as `Instance.sources`.
    pub sources: u32,
}

impl Features {
    /// Every feature, resolved at run time.
    pub const ALL: Features = Features {
        lit: true,
        specular: true,
        attenuation: true,
        spot: true,
        dynamic: true,
        color1: false,
        color2: false,
        sources: 0,
    };

    /// The canonical form: fields that cannot change the code are zeroed, so equal code
    /// has equal keys.
    pub fn normalized(mut self) -> Self {
        if self.dynamic {
            self.color1 = false;
            self.color2 = false;
            self.sources = 0;
        }
        if !self.lit {
            self.specular = false;
            self.attenuation = false;
            self.spot = false;
            self.sources = 0;
        }
        if !self.attenuation {
            self.spot = false; // a spot light implies attenuation code
        }
        self
    }
}

impl Default for Features {
    fn default() -> Self {
        Self::ALL
    }
}

/// One compiled form of a program: everything that changes its WGSL text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Variant {
    /// Interpolation of the vertex outputs.
    pub shade: ShadeMode,
    /// Per-vertex or per-pixel lighting (`#if PER_PIXEL` in program bodies).
    pub lighting: LightingMode,
    /// Specialisation features.
    pub features: Features,
}

impl Variant {
    /// Every shade x lighting mode with all features: the variants any program is built in.
    pub fn all() -> impl Iterator<Item = Variant> {
        SHADE_MODES.into_iter().flat_map(|shade| {
            LIGHTING_MODES.into_iter().map(move |lighting| Variant {
                shade,
                lighting,
                features: Features::ALL,
            })
        })
    }

    /// Every variant the fixed-function program can be specialised to: [`Variant::all`]
    /// plus each reachable feature set (spot implies attenuation; sources only name
    /// colours the mesh has; nothing else matters when unlit).
    pub fn reachable_fixed_function() -> Vec<Variant> {
        let mut out: Vec<Variant> = Self::all().collect();
        let mut feature_sets = std::collections::HashSet::new();
        for lit in [false, true] {
            for specular in [false, true] {
                for (attenuation, spot) in [(false, false), (true, false), (true, true)] {
                    for (color1, color2) in
                        [(false, false), (true, false), (false, true), (true, true)]
                    {
                        let choices: Vec<u32> = [(0, true), (1, color1), (2, color2)]
                            .iter()
                            .filter(|(_, ok)| *ok)
                            .map(|(v, _)| *v)
                            .collect();
                        for code in 0..choices.len().pow(4) {
                            let mut sources = 0;
                            let mut c = code;
                            for slot in 0..4 {
                                sources |= choices[c % choices.len()] << (2 * slot);
                                c /= choices.len();
                            }
                            feature_sets.insert(
                                Features {
                                    lit,
                                    specular,
                                    attenuation,
                                    spot,
                                    dynamic: false,
                                    color1,
                                    color2,
                                    sources,
                                }
                                .normalized(),
                            );
                        }
                    }
                }
            }
        }
        for features in feature_sets {
            for base in Self::all() {
                out.push(Variant { features, ..base });
            }
        }
        out
    }

    /// Whether feature `name` is on in this variant (unknown names are an error).
    pub fn feature(&self, name: &str) -> Option<bool> {
        let f = &self.features;
        Some(match name {
            "PER_PIXEL" => self.lighting == LightingMode::PerPixel,
            "FLAT" => self.shade == ShadeMode::Flat,
            "LIT" => f.lit,
            "SPECULAR" => f.specular,
            "ATTENUATION" => f.attenuation,
            "SPOT" => f.spot,
            "DYNAMIC" => f.dynamic,
            "COLOR1" => f.color1,
            "COLOR2" => f.color2,
            _ => return None,
        })
    }

    /// Short name for labels and errors, e.g. `gouraud/per-pixel`.
    pub fn name(&self) -> String {
        let f = &self.features;
        let mut name = format!(
            "{}/{}",
            variant_name(self.shade),
            match self.lighting {
                LightingMode::PerVertex => "per-vertex",
                LightingMode::PerPixel => "per-pixel",
            }
        );
        if *f != Features::ALL {
            for (on, tag) in [
                (f.lit, "lit"),
                (f.specular, "spec"),
                (f.attenuation, "atten"),
                (f.spot, "spot"),
                (f.color1, "c1"),
                (f.color2, "c2"),
            ] {
                if on {
                    name.push('+');
                    name.push_str(tag);
                }
            }
            name.push_str(&format!("/src{:02x}", f.sources));
        }
        name
    }
}

fn prelude_lines() -> u32 {
    // preprocess() ends every line with a newline; the prelude is joined with one more.
    (INTERFACE_WGSL.lines().count()
        + 1
        + LIGHTING_WGSL.lines().count()
        + 1
        + SINCOS_WGSL.lines().count()) as u32
}

/// Short name of a shade mode.
pub fn variant_name(mode: ShadeMode) -> &'static str {
    match mode {
        ShadeMode::Gouraud => "gouraud",
        ShadeMode::Flat => "flat",
    }
}

/// A preprocessor error: 1-based line in the text given to [`preprocess`] and a message.
#[derive(Debug, PartialEq)]
pub struct PreprocessError {
    /// 1-based line.
    pub line: u32,
    /// What is wrong.
    pub message: String,
}

/// Applies `#if` / `#else` / `#endif` for `variant`; dropped and directive lines become
/// empty so the output has the input's line numbers.
pub fn preprocess(text: &str, variant: Variant) -> Result<String, PreprocessError> {
    // Each open block: (line it opened on, this branch kept, some enclosing block drops).
    let mut stack: Vec<(u32, bool, bool)> = Vec::new();
    let mut out = String::with_capacity(text.len());
    for (i, line) in text.lines().enumerate() {
        let n = i as u32 + 1;
        let err = |message: String| PreprocessError { line: n, message };
        let dropping = stack.iter().any(|(_, keep, _)| !keep);
        let trimmed = line.trim();
        if let Some(rest) = trimmed.strip_prefix("#if") {
            let cond = rest.trim();
            let (negate, name) = match cond.strip_prefix('!') {
                Some(name) => (true, name.trim()),
                None => (false, cond),
            };
            let on = variant.feature(name).ok_or_else(|| {
                err(format!(
                    "unknown shader feature `{name}` (known: PER_PIXEL, FLAT)"
                ))
            })?;
            stack.push((n, on != negate, dropping));
        } else if trimmed == "#else" {
            let top = stack
                .last_mut()
                .ok_or_else(|| err("`#else` without `#if`".into()))?;
            top.1 = !top.1;
        } else if trimmed == "#endif" {
            stack
                .pop()
                .ok_or_else(|| err("`#endif` without `#if`".into()))?;
        } else if trimmed.starts_with('#') {
            return Err(err(format!("unknown directive `{trimmed}`")));
        } else if !dropping {
            out.push_str(line);
        }
        out.push('\n');
    }
    if let Some((line, _, _)) = stack.last() {
        return Err(PreprocessError {
            line: *line,
            message: "`#if` without `#endif`".into(),
        });
    }
    Ok(out)
}

/// The complete WGSL module of a program variant.
pub fn compose(body: &str, variant: Variant) -> Result<String, PreprocessError> {
    let interp = match variant.shade {
        ShadeMode::Gouraud => "@interpolate(perspective, center)",
        ShadeMode::Flat => "@interpolate(flat)",
    };
    let prelude = preprocess(
        &format!("{INTERFACE_WGSL}\n{LIGHTING_WGSL}\n{SINCOS_WGSL}"),
        variant,
    )
    .map_err(|e| PreprocessError {
        line: 0,
        message: format!("engine prelude line {}: {}", e.line, e.message),
    })?;
    let body = preprocess(body, variant)?;
    let mut out = String::with_capacity(prelude.len() + body.len());
    out.push_str(&prelude);
    out.push_str(&body);
    let sources = if variant.features.dynamic {
        "inst.sources".to_string()
    } else {
        format!("{}u", variant.features.sources)
    };
    Ok(out
        .replace("@COLOR_INTERP", interp)
        .replace("@SOURCES", &sources))
}

/// Parses and validates one variant; on error the line refers to the program body.
pub fn validate_variant(
    source: &ProgramSource,
    variant: Variant,
) -> Result<naga::Module, ShaderError> {
    let text = compose(&source.wgsl, variant).map_err(|e| ShaderError {
        program: source.name.clone(),
        variant: variant.name(),
        line: e.line,
        column: 1,
        message: e.message,
    })?;
    let err = |line: u32, column: u32, message: String| {
        let prelude = prelude_lines();
        ShaderError {
            program: source.name.clone(),
            variant: variant.name(),
            line: line.saturating_sub(prelude),
            column,
            message,
        }
    };
    let module = naga::front::wgsl::parse_str(&text).map_err(|e| {
        let (line, column) = e
            .location(&text)
            .map(|l| (l.line_number, l.line_position))
            .unwrap_or((0, 0));
        err(line, column, e.message().to_string())
    })?;
    let mut validator = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    );
    validator.validate(&module).map_err(|e| {
        let (line, column) = e
            .location(&text)
            .map(|l| (l.line_number, l.line_position))
            .unwrap_or((0, 0));
        err(line, column, e.emit_to_string(&text))
    })?;
    for entry in ["vs_main", "fs_main"] {
        if !module.entry_points.iter().any(|ep| ep.name == entry) {
            return Err(err(0, 0, format!("missing entry point `{entry}`")));
        }
    }
    Ok(module)
}

/// Parses and validates a standalone WGSL module (engine passes such as the overlay and
/// present shaders); the error is naga's report with the source line.
pub fn validate_wgsl(text: &str) -> Result<naga::Module, String> {
    let module = naga::front::wgsl::parse_str(text).map_err(|e| e.emit_to_string(text))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(text))?;
    Ok(module)
}

/// What [`simple_pipeline`] builds: a pass shader with `vs_main` / `fs_main`, one bind
/// group of one entry, no depth, one colour target.
pub struct SimplePipeline<'a> {
    /// Label of the module, layouts and pipeline; also names the shader in errors.
    pub label: &'a str,
    /// The standalone WGSL module.
    pub wgsl: &'a str,
    /// The one entry of bind group 0.
    pub entry: wgpu::BindGroupLayoutEntry,
    /// Vertex buffers.
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    /// The colour target.
    pub target: wgpu::ColorTargetState,
}

/// Validates `desc.wgsl` with naga, then builds its pipeline and bind group layout (the
/// engine's overlay and present passes).
pub fn simple_pipeline(
    device: &wgpu::Device,
    desc: SimplePipeline<'_>,
) -> Result<(wgpu::RenderPipeline, wgpu::BindGroupLayout), crate::error::RenderError> {
    validate_wgsl(desc.wgsl)
        .map_err(|e| crate::error::RenderError::Gpu(format!("{} shader: {e}", desc.label)))?;
    let label = Some(desc.label);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label,
        source: wgpu::ShaderSource::Wgsl(desc.wgsl.into()),
    });
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label,
        entries: &[desc.entry],
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label,
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label,
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: desc.buffers,
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(desc.target)],
        }),
        multiview_mask: None,
        cache: None,
    });
    Ok((pipeline, layout))
}

/// Validates every variant of a program.
pub fn validate_program(source: &ProgramSource) -> Result<(), ShaderError> {
    for variant in Variant::all() {
        validate_variant(source, variant)?;
    }
    Ok(())
}

/// Whether a validated module has all the named entry points.
pub fn has_entry_points(module: &naga::Module, names: &[&str]) -> bool {
    names
        .iter()
        .all(|name| module.entry_points.iter().any(|ep| ep.name == *name))
}

/// Entry points of the vertex probe.
pub const PROBE_ENTRY_POINTS: [&str; 2] = ["vs_probe", "fs_probe"];
/// Entry points of the three G-buffer passes (per-pixel variants).
pub const GBUFFER_ENTRY_POINTS: [&str; 3] = ["fs_gbuffer0", "fs_gbuffer1", "fs_gbuffer2"];

/// Whether a validated module has the probe entry points (`vs_probe`, `fs_probe`).
pub fn has_probe(module: &naga::Module) -> bool {
    has_entry_points(module, &PROBE_ENTRY_POINTS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shader_program::ProgramLibrary;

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
    fn uniform_structs_match_their_rust_twins() {
        use crate::render::raw::{FrameRaw, InstanceRaw, LightRaw, MaterialRaw};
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
        let text = compose(&source.wgsl, lean).unwrap();
        let body = &text[text.find("fn d3d9_light_vertex").unwrap()..];
        let body = &body[..body.find("fn view_position").unwrap()];
        assert!(!body.contains("spot_factor(") && !body.contains("pow(n_dot_h"));
        assert!(!body.contains("attenuation(light"));
        let full = compose(&source.wgsl, Variant::default()).unwrap();
        assert!(full.contains("scale = scale * spot_factor(light, l)"));
    }
}
