//! The per-entity data programs read beside the instance (extract phase): a water
//! entity's wave sources at the frame's time and a vertex shader's constant block
//! (`ShaderConstants`), appended to the frame's arrays with the offsets the instance keeps.

use crate::render::frame::extract::ExtractedWave;
use crate::scene::Scene;
use crate::shader_program::ShaderProgram;
use crate::water::WaterWaves;

/// Appends the constant block of an entity drawn by `program` with `constants`: its
/// vertex shader's registers, then its pixel shader's c0..c7 (programs without an assembly
/// half ignore the component) and returns where it starts.
pub(super) fn entity_constants(
    scene: &Scene,
    program: ShaderProgram,
    constants: &crate::ShaderConstants,
    out: &mut Vec<[f32; 4]>,
) -> Option<u32> {
    let source = scene.programs.get(program.0)?;
    if source.vertex_asm.is_none() && source.pixel_asm.is_none() {
        return None;
    }
    let offset = out.len() as u32;
    if let Some(vs) = &source.vertex_asm {
        out.extend(vs.entity_block(constants));
    }
    if let Some(ps) = &source.pixel_asm {
        out.extend(ps.entity_block(constants));
    }
    Some(offset)
}

/// What `program` (with `water`'s waves at `time`, appended to `waves`) does to an
/// entity's data: its wave sources' offset and count, how far it moves the surface
/// (infinite for a vertex shader: its oPos is its own, never culled, every light kept), and
/// the texture stages its pixel shader reads.
pub(super) fn program_reach(
    scene: &Scene,
    program: ShaderProgram,
    water: Option<&WaterWaves>,
    time: f64,
    waves: &mut Vec<ExtractedWave>,
) -> (u32, u32, f32, u32) {
    let (wave_offset, wave_count, mut bounds_growth) = match water {
        Some(w) => extract_waves(w, time, waves),
        None => (0, 0, 0.0),
    };
    if program == ShaderProgram::RIPPLE {
        bounds_growth = bounds_growth.max(0.05); // Ripple.vsh's height scale c7.w
    }
    let source = scene.programs.get(program.0);
    let min_stages = source
        .and_then(|p| p.pixel_asm.as_ref())
        .map_or(0, |ps| u32::from(ps.program.stage_count()));
    if source.map(|p| p.kind) == Some(crate::ProgramKind::VertexShader) {
        bounds_growth = f32::INFINITY;
    }
    (wave_offset, wave_count, bounds_growth, min_stages)
}

/// Appends the drawn wave sources ([`WaterWaves::drawn`]) of a water entity at
/// `time`; returns their offset, their count and how far they displace the surface.
pub(super) fn extract_waves(
    water: &WaterWaves,
    time: f64,
    waves: &mut Vec<ExtractedWave>,
) -> (u32, u32, f32) {
    let offset = waves.len() as u32;
    waves.extend(water.drawn().iter().map(|s| ExtractedWave {
        position: s.position,
        amplitude: s.amplitude_at(time) as f32,
        wavenumber: s.wavenumber,
        phase: s.phase_at(time) as f32,
        spatial_damping: s.spatial_damping,
    }));
    (
        offset,
        waves.len() as u32 - offset,
        water.max_displacement(time),
    )
}
