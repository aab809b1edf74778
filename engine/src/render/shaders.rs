//! WGSL sources, variant composition and CPU-side validation with naga.
//!
//! A program's module is `interface.wgsl + lighting.wgsl + body`, with the `@COLOR_INTERP`
//! placeholder replaced per shade mode. Every variant is parsed and validated with naga on
//! the CPU, so a broken shader fails without a GPU.

use crate::error::ShaderError;
use crate::render_states::ShadeMode;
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

fn prelude_lines() -> u32 {
    (INTERFACE_WGSL.lines().count() + LIGHTING_WGSL.lines().count()) as u32
}

/// Short name of a variant for labels and errors.
pub fn variant_name(mode: ShadeMode) -> &'static str {
    match mode {
        ShadeMode::Gouraud => "gouraud",
        ShadeMode::Flat => "flat",
    }
}

/// The complete WGSL module of a program variant.
pub fn compose(body: &str, mode: ShadeMode) -> String {
    let interp = match mode {
        ShadeMode::Gouraud => "@interpolate(perspective, center)",
        ShadeMode::Flat => "@interpolate(flat)",
    };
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
    out
}

/// Parses and validates one variant; on error the line refers to the program body.
pub fn validate_variant(
    source: &ProgramSource,
    mode: ShadeMode,
) -> Result<naga::Module, ShaderError> {
    let text = compose(&source.wgsl, mode);
    let err = |line: u32, column: u32, message: String| {
        let prelude = prelude_lines();
        ShaderError {
            program: source.name.clone(),
            variant: variant_name(mode).into(),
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
    for mode in SHADE_MODES {
        validate_variant(source, mode)?;
    }
    Ok(())
}

/// Whether a validated module has the probe entry points (`vs_probe`, `fs_probe`).
pub fn has_probe(module: &naga::Module) -> bool {
    ["vs_probe", "fs_probe"]
        .iter()
        .all(|name| module.entry_points.iter().any(|ep| ep.name == *name))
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
            for mode in SHADE_MODES {
                let module = validate_variant(source, mode).unwrap_or_else(|e| panic!("{e}"));
                assert!(
                    has_probe(&module),
                    "{} lacks probe entry points",
                    source.name
                );
                count += 1;
            }
        }
        assert_eq!(count, 4);
    }

    #[test]
    fn uniform_structs_match_their_rust_twins() {
        use crate::render::raw::{DrawRaw, FrameRaw, LightRaw};
        let module = validate_variant(
            ProgramLibrary::new()
                .get(crate::ShaderProgram::FIXED_FUNCTION.0)
                .unwrap(),
            ShadeMode::Gouraud,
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
}
