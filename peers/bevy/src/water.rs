//! Water for the Bevy peer: `StandardMaterial` extended with a vertex shader that displaces
//! the flat grid by the description's waves (`water.wgsl`), on the GPU as the engine does.

use bevy::pbr::{ExtendedMaterial, MaterialExtension};
use bevy::prelude::*;
use bevy::render::render_resource::{AsBindGroup, ShaderType};
use bevy::shader::ShaderRef;

use peer_scene::PeerWave;

/// The shader's handle (loaded by [`WaterPlugin`]).
pub const WATER_SHADER: Handle<Shader> =
    bevy::asset::uuid_handle!("6c3a8e52-5b0f-4a5e-9d58-1f0e2b7c9a41");

/// Most waves the shader takes: the description's limit (`water.wgsl` sizes its arrays
/// with the same number, checked below).
pub const MAX_WAVES: usize = peer_scene::LIMITS.waves_per_water;
const _: () = assert!(MAX_WAVES == 32, "water.wgsl's arrays hold 32 waves");

/// The waves, as `water.wgsl`'s `Water` uniform.
#[derive(Clone, Debug, ShaderType, Reflect)]
pub struct WaterUniform {
    a: [Vec4; MAX_WAVES],
    b: [Vec4; MAX_WAVES],
    count: UVec4,
}

/// The material extension.
#[derive(Asset, AsBindGroup, Reflect, Debug, Clone)]
pub struct Water {
    #[uniform(100)]
    waves: WaterUniform,
}

impl Water {
    /// From the description's waves (object space, left-handed: z is mirrored here).
    pub fn new(waves: &[PeerWave]) -> Self {
        let mut u = WaterUniform {
            a: [Vec4::ZERO; MAX_WAVES],
            b: [Vec4::ZERO; MAX_WAVES],
            count: UVec4::new(waves.len().min(MAX_WAVES) as u32, 0, 0, 0),
        };
        for (k, w) in waves.iter().take(MAX_WAVES).enumerate() {
            u.a[k] = Vec4::new(w.position[0], -w.position[1], w.amplitude, w.wavenumber);
            u.b[k] = Vec4::new(w.phase, w.spatial_damping, 0.0, 0.0);
        }
        Self { waves: u }
    }
}

impl MaterialExtension for Water {
    fn vertex_shader() -> ShaderRef {
        ShaderRef::Handle(WATER_SHADER)
    }
}

/// The extended material type.
pub type WaterMaterial = ExtendedMaterial<StandardMaterial, Water>;

/// Loads the shader and registers the material.
pub struct WaterPlugin;

impl Plugin for WaterPlugin {
    fn build(&self, app: &mut App) {
        bevy::asset::load_internal_asset!(app, WATER_SHADER, "water.wgsl", Shader::from_wgsl);
        app.add_plugins(MaterialPlugin::<WaterMaterial>::default());
    }
}
