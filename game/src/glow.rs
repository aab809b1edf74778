//! Glows: the lanterns' and lamps' light halos, D3D9 style. Each is a quad of `glow.png`
//! (white, alpha = brightness) facing the camera, drawn by a vs_1_1 vertex shader
//! (`assets/shaders/glow_flicker.vsh`) whose colour flickers at each glow's own rate and
//! phase (its `ShaderConstants`: all glows are one instanced draw), blended additively
//! (SRCBLEND SRCALPHA, DESTBLEND ONE) in the transparent phase without depth writes, so
//! overlapping glows add up in any order and never hide what lies behind them.

use std::path::Path;

use engine::glam::{Quat, Vec3, Vec4};
use engine::vs_asm::wgsl::VsBindings;
use engine::{
    BlendFactor, DrawStates, Mesh, MeshData, SamplerStates, Scene, ShaderConstants, ShaderProgram,
    Texture, TextureLoadOptions, Textures, Transform, Vertex,
};

/// How much a glow's brightness swings (0: steady, 1: from 1/2 to 3/2).
const FLICKER_DEPTH: f32 = 0.35;

/// The halo quad, its texture, the rotation that faces the camera and the flicker program
/// (registered in the level's scene).
#[derive(Clone)]
pub struct Glows {
    mesh: Mesh,
    textures: Textures,
    facing: Quat,
    program: ShaderProgram,
}

/// The flicker constants of a glow at `at`, the `n`th spawned: its colour, and a rate (1.5
/// to 3.5 Hz) and phase from its position and number (the same in every run).
pub fn flicker_constants(at: Vec3, n: u32, colour: Vec4) -> ShaderConstants {
    let seed = (at.x * 12.9898 + at.z * 78.233 + n as f32 * 3.7).sin() * 43758.545;
    let fract = seed - seed.floor();
    let rate = 1.5 + 2.0 * fract;
    // scaled so the brightest moment of the wave is `colour` (oD0 saturates above 1)
    let values = [
        (8, (colour / (1.0 + FLICKER_DEPTH / 2.0)).to_array()),
        (9, [rate, fract, FLICKER_DEPTH, 1.0 - FLICKER_DEPTH / 2.0]),
    ];
    // registers 8 and 9 and finite values: cannot fail
    ShaderConstants::from_values(&values).unwrap_or_default()
}

/// The additive, depth-tested, not depth-writing draw states of a glow.
pub fn glow_states() -> DrawStates {
    DrawStates {
        alpha_blend_enable: true,
        src_blend: BlendFactor::SrcAlpha,
        dest_blend: BlendFactor::One,
        z_write_enable: Some(false),
        cull_mode: Some(engine::CullMode::None),
        ..DrawStates::default()
    }
}

impl Glows {
    /// Loads `textures/glow.png` and `shaders/glow_flicker.vsh` from `assets` (the program
    /// registered in `scene`); the quads face a camera at `eye` looking at `target` (the
    /// game's camera does not move).
    pub fn load(assets: &Path, scene: &mut Scene, eye: Vec3, target: Vec3) -> Result<Self, String> {
        let vsh = assets.join("shaders/glow_flicker.vsh");
        let text = std::fs::read_to_string(&vsh).map_err(|e| format!("{}: {e}", vsh.display()))?;
        let mut constants = [[0.0f32; 4]; 96];
        constants[10] = [2.0, -1.0, 1.0, 0.0];
        let bindings = VsBindings {
            world_view_projection: Some(0),
            time: Some(4),
            ..VsBindings::default()
        };
        let program = scene
            .programs
            .register_vertex_assembly(&vsh.display().to_string(), &text, &constants, bindings)
            .map_err(|e| e.to_string())?;
        let path = assets.join("textures/glow.png");
        let data = engine::load_texture(&path, TextureLoadOptions::default())
            .map_err(|e| e.to_string())?;
        let textures = Textures::single(Texture::new(data), SamplerStates::trilinear());
        let v = |x: f32, y: f32, u: f32, w: f32| Vertex {
            texcoord: engine::glam::Vec2::new(u, w),
            ..Vertex::new(Vec3::new(x, y, 0.0), Vec3::NEG_Z)
        };
        let vertices = vec![
            v(-0.5, -0.5, 0.0, 1.0),
            v(-0.5, 0.5, 0.0, 0.0),
            v(0.5, -0.5, 1.0, 1.0),
            v(0.5, 0.5, 1.0, 0.0),
        ];
        let mesh = Mesh::new(MeshData::new(
            vertices,
            engine::mesh::strip_to_list(4),
            false,
            false,
        ));
        // the quad's -z face towards the eye: its plane parallel to the view plane
        let forward = (target - eye).normalize();
        let facing = Quat::from_mat3(&engine::glam::Mat3::from_cols(
            Vec3::Y.cross(forward).normalize(),
            forward.cross(Vec3::Y.cross(forward).normalize()),
            forward,
        ));
        Ok(Self {
            mesh,
            textures,
            facing,
            program,
        })
    }

    /// The transform of a glow of `size` (world units across) at `at`.
    pub fn transform(&self, at: Vec3, size: f32) -> Transform {
        Transform::from_scale_rotation_translation(Vec3::splat(size), self.facing, at)
    }

    /// Spawns a glow of `colour` (linear, saturated per vertex: its brightness) and `size`
    /// at `at`, flickering at a rate and phase of its own.
    pub fn spawn(&self, scene: &mut Scene, at: Vec3, size: f32, colour: Vec4) -> hecs::Entity {
        scene.world.spawn((
            self.mesh.clone(),
            self.textures.clone(),
            self.program,
            flicker_constants(at, scene.world.len(), colour),
            self.transform(at, size),
            glow_states(),
            // light halos cast no shadow and are not shadowed
            engine::ShadowFlags {
                casts_shadow: false,
                receives_shadow: false,
            },
        ))
    }
}

/// Removes every glow of `scene` (the entities that blend).
pub fn remove_all(scene: &mut Scene) {
    let glows: Vec<hecs::Entity> = scene
        .world
        .query::<(hecs::Entity, &DrawStates)>()
        .iter()
        .filter(|(_, d)| d.alpha_blend_enable)
        .map(|(e, _)| e)
        .collect();
    for e in glows {
        let _ = scene.world.despawn(e);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assets() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
    }

    /// The flicker program's brightness, through the f64 interpreter over a second of
    /// time, swings between (1 - depth / 2) and (1 + depth / 2) of colour / (1 + depth / 2),
    /// so its peak is the glow's colour, never clipped; each glow at its own rate.
    #[test]
    fn glows_flicker_within_their_depth_at_rates_of_their_own() {
        let mut scene = Scene::new();
        let glows = Glows::load(
            &assets(),
            &mut scene,
            Vec3::new(0.0, 5.0, -20.0),
            Vec3::ZERO,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let asm = scene
            .programs
            .get(glows.program.0)
            .and_then(|p| p.vertex_asm.clone())
            .unwrap();
        let colour = Vec4::new(1.0, 0.85, 0.5, 1.0);
        let mut rates = Vec::new();
        for (n, at) in [Vec3::new(3.0, 1.0, 4.0), Vec3::ZERO, Vec3::ZERO]
            .iter()
            .enumerate()
        {
            let constants = flicker_constants(*at, n as u32, colour);
            let [rate, phase, depth, _] = constants.get(9).unwrap();
            assert!(
                (1.5..=3.5).contains(&rate) && (0.0..1.0).contains(&phase),
                "{rate} {phase}"
            );
            assert_eq!(depth, FLICKER_DEPTH);
            rates.push(rate);
            let (mut lo, mut hi) = (f64::MAX, f64::MIN);
            for k in 0..200 {
                let values = engine::vs_asm::bindings::BoundValues {
                    time: k as f64 * 0.005,
                    ..Default::default()
                };
                let c = asm.constant_file(Some(&constants), &values);
                let v = [[0.0, 0.0, 0.0, 1.0]; 16];
                let out = engine::reference::vs_interp::run_with_constants(&asm.program, &v, &c);
                // relative to the colour at the peak (never clipped)
                let b =
                    out.color[0][0] / f64::from(colour.x) * (1.0 + f64::from(FLICKER_DEPTH) / 2.0);
                (lo, hi) = (lo.min(b), hi.max(b));
                assert_eq!(out.fog, 1.0, "glows are not fogged");
            }
            let d = f64::from(FLICKER_DEPTH);
            assert!(
                lo >= 1.0 - d / 2.0 - 1e-9 && hi <= 1.0 + d / 2.0 + 1e-9,
                "{lo} {hi}"
            );
            assert!(
                hi - lo > 0.9 * d,
                "a second of flicker spans the depth: {lo} {hi}"
            );
        }
        assert!(
            rates[1] != rates[2],
            "glows spawned at one place flicker apart"
        );
    }
}
