//! Glows: the lanterns' and lamps' light halos, D3D9 style. Each is a quad of `glow.png`
//! (white, alpha = brightness) facing the camera, its colour the material's emissive (the
//! lit colour of an otherwise black material), blended additively (SRCBLEND SRCALPHA,
//! DESTBLEND ONE) in the transparent phase without depth writes, so overlapping glows add
//! up in any order and never hide what lies behind them.

use std::path::Path;

use engine::glam::{Quat, Vec3, Vec4};
use engine::{
    BlendFactor, DrawStates, Material, Mesh, MeshData, SamplerStates, Scene, Texture,
    TextureLoadOptions, Textures, Transform, Vertex,
};

/// The halo quad, its texture and the rotation that faces the camera.
#[derive(Clone)]
pub struct Glows {
    mesh: Mesh,
    textures: Textures,
    facing: Quat,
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
    /// Loads `textures/glow.png` from `assets`; the quads face a camera at `eye` looking at
    /// `target` (the game's camera does not move).
    pub fn load(assets: &Path, eye: Vec3, target: Vec3) -> Result<Self, String> {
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
        })
    }

    /// The transform of a glow of `size` (world units across) at `at`.
    pub fn transform(&self, at: Vec3, size: f32) -> Transform {
        Transform::from_scale_rotation_translation(Vec3::splat(size), self.facing, at)
    }

    /// Spawns a glow of `colour` (linear, unbounded: its brightness) and `size` at `at`.
    pub fn spawn(&self, scene: &mut Scene, at: Vec3, size: f32, colour: Vec4) -> hecs::Entity {
        let material = Material {
            emissive: colour,
            ..Material::default()
        };
        scene.world.spawn((
            self.mesh.clone(),
            self.textures.clone(),
            material,
            self.transform(at, size),
            glow_states(),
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
