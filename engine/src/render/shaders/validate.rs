//! CPU-side validation with naga: every program variant and engine pass shader is parsed
//! and validated without a GPU, with errors located in the program's own source.

use super::compose::{compose, prelude_lines};
use super::variant::Variant;
use crate::error::ShaderError;
use crate::shader_program::ProgramSource;

/// Parses and validates one variant; on error the line refers to the program body.
pub fn validate_variant(
    source: &ProgramSource,
    variant: Variant,
) -> Result<naga::Module, ShaderError> {
    let text = compose_program(source, variant)?;
    validate_composed(source, variant, &text)
}

/// [`compose`] with a preprocessor error reported as a [`ShaderError`] of the program.
pub fn compose_program(source: &ProgramSource, variant: Variant) -> Result<String, ShaderError> {
    compose(source, variant).map_err(|e| ShaderError {
        program: source.name.clone(),
        variant: variant.name(),
        line: e.line,
        column: 1,
        message: e.message,
    })
}

/// Parses and validates `text`, the composed module of `source` in `variant` (see
/// [`compose`]); on error the line refers to the program body.
pub fn validate_composed(
    source: &ProgramSource,
    variant: Variant,
    text: &str,
) -> Result<naga::Module, ShaderError> {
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
    let module = naga::front::wgsl::parse_str(text).map_err(|e| {
        let (line, column) = e
            .location(text)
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
            .location(text)
            .map(|l| (l.line_number, l.line_position))
            .unwrap_or((0, 0));
        err(line, column, e.emit_to_string(text))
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
/// Entry points of the six G-buffer passes (per-pixel variants): lighting inputs (0, 1),
/// lit colours (2), texture stage 0 and 1 coordinates and samples (3, 4), the texture
/// stages' combined colour (5).
pub const GBUFFER_ENTRY_POINTS: [&str; 6] = [
    "fs_gbuffer0",
    "fs_gbuffer1",
    "fs_gbuffer2",
    "fs_gbuffer3",
    "fs_gbuffer4",
    "fs_gbuffer5",
];

/// Whether a validated module has the probe entry points (`vs_probe`, `fs_probe`).
pub fn has_probe(module: &naga::Module) -> bool {
    has_entry_points(module, &PROBE_ENTRY_POINTS)
}
