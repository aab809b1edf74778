//! The per-entity data programs read beside the instance (extract phase): a water
//! entity's wave sources at the frame's time and a vertex shader's constant block
//! (`ShaderConstants`), appended to the frame's arrays with the offsets the instance keeps.

use crate::render::frame::extract::ExtractedWave;
use crate::scene::Scene;
use crate::shader_program::ShaderProgram;
use crate::water::WaterWaves;

/// Appends the constant block of an entity drawn by `program` with `constants` (a vertex
/// shader only: other programs ignore the component) and returns where it starts.
pub(super) fn entity_constants(
    scene: &Scene,
    program: ShaderProgram,
    constants: &crate::ShaderConstants,
    out: &mut Vec<[f32; 4]>,
) -> Option<u32> {
    let asm = scene.programs.get(program.0)?.vertex_asm.as_ref()?;
    let offset = out.len() as u32;
    out.extend(asm.entity_block(constants));
    Some(offset)
}

/// Appends the (at most [`WaterWaves::MAX_SOURCES`]) wave sources of a water entity at
/// `time`; returns their offset, their count and how far they displace the surface.
pub(super) fn extract_waves(
    water: &WaterWaves,
    time: f64,
    waves: &mut Vec<ExtractedWave>,
) -> (u32, u32, f32) {
    let offset = waves.len() as u32;
    waves.extend(
        water
            .sources
            .iter()
            .take(WaterWaves::MAX_SOURCES)
            .map(|s| ExtractedWave {
                position: s.position,
                amplitude: s.amplitude_at(time) as f32,
                wavenumber: s.wavenumber,
                phase: s.phase_at(time) as f32,
                spatial_damping: s.spatial_damping,
            }),
    );
    (
        offset,
        waves.len() as u32 - offset,
        water.max_displacement(time),
    )
}
