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
/// The fixed-function program body.
pub const FIXED_FUNCTION_WGSL: &str = include_str!("fixed_function.wgsl");
/// The unlit vertex-colour program body.
pub const UNLIT_WGSL: &str = include_str!("unlit.wgsl");

/// Every shade mode a program is built for.
pub const SHADE_MODES: [ShadeMode; 2] = [ShadeMode::Gouraud, ShadeMode::Flat];
/// Every lighting mode a program is built for.
pub const LIGHTING_MODES: [LightingMode; 2] = [LightingMode::PerVertex, LightingMode::PerPixel];

/// One compiled form of a program: everything that changes its WGSL text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Variant {
    /// Interpolation of the vertex outputs.
    pub shade: ShadeMode,
    /// Per-vertex or per-pixel lighting (`#if PER_PIXEL` in program bodies).
    pub lighting: LightingMode,
}

impl Variant {
    /// Every variant, in a fixed order.
    pub fn all() -> impl Iterator<Item = Variant> {
        SHADE_MODES.into_iter().flat_map(|shade| {
            LIGHTING_MODES
                .into_iter()
                .map(move |lighting| Variant { shade, lighting })
        })
    }

    /// Whether feature `name` is on in this variant (unknown names are an error).
    pub fn feature(&self, name: &str) -> Option<bool> {
        match name {
            "PER_PIXEL" => Some(self.lighting == LightingMode::PerPixel),
            "FLAT" => Some(self.shade == ShadeMode::Flat),
            _ => None,
        }
    }

    /// Short name for labels and errors, e.g. `gouraud/per-pixel`.
    pub fn name(&self) -> String {
        format!(
            "{}/{}",
            variant_name(self.shade),
            match self.lighting {
                LightingMode::PerVertex => "per-vertex",
                LightingMode::PerPixel => "per-pixel",
            }
        )
    }
}

fn prelude_lines() -> u32 {
    (INTERFACE_WGSL.lines().count() + LIGHTING_WGSL.lines().count()) as u32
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
    let body = preprocess(body, variant)?;
    let mut out =
        String::with_capacity(INTERFACE_WGSL.len() + LIGHTING_WGSL.len() + body.len() + 2);
    out.push_str(INTERFACE_WGSL);
    if !INTERFACE_WGSL.ends_with('\n') {
        out.push('\n');
    }
    out.push_str(LIGHTING_WGSL);
    if !LIGHTING_WGSL.ends_with('\n') {
        out.push('\n');
    }
    out.push_str(&body.replace("@COLOR_INTERP", interp));
    Ok(out)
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
        assert_eq!(count, 8);
    }

    #[test]
    fn uniform_structs_match_their_rust_twins() {
        use crate::render::raw::{DrawRaw, FrameRaw, LightRaw};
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
        assert_eq!(size_of("Draw"), std::mem::size_of::<DrawRaw>());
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
}
