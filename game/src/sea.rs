//! The sea's texture stages: D3D9's classic bump-mapped water. Stage 0 reads a V8U8 ripple
//! map (assets/textures/water_dudv.dds) and, through its BUMPENVMAT, moves stage 1's
//! coordinates (BUMPENVMAP); stage 1 adds the reflection it samples there (the night sky's
//! cube map on the open sea, the planar reflection target in the cove) to the lit colour:
//! MULTIPLYADD(CURRENT, TEXTURE, CONSTANT), so the beam's lit disc stays as bright as the
//! light makes it. The ripple map scrolls with time through stage 0's texture transform;
//! range fog ([`sea_fog`]) fades the far sea into the night.

use std::path::Path;

use engine::glam::{Mat4, Vec3, Vec4};
use engine::{
    load_texture, ArgSource, Scene, StageCoords, StageOps, Texture, TextureArg, TextureLoadOptions,
    TextureOp, TextureStage, TextureTransform, Textures, TransformCount,
};

/// Repeats of the ripple map across the sea.
const RIPPLE_TILES: f32 = 14.0;
/// The bump stage's BUMPENVMAT (a uniform scale: how far a ripple moves the reflection).
const BUMP_SCALE: f32 = 0.05;

/// The ripple map (trilinear, wrapping; its mips generated at load).
pub fn ripple_map(assets: &Path) -> Result<Texture, String> {
    let path = assets.join("textures/water_dudv.dds");
    let data = load_texture(&path, TextureLoadOptions::default()).map_err(|e| e.to_string())?;
    Ok(Texture::new(data))
}

/// Stage 0's coordinates at `time` seconds: the grid's (u, v) tiled and drifting.
fn ripple_coords(time: f64) -> StageCoords {
    let t = (time % 1000.0) as f32;
    let m = Mat4::from_scale(Vec3::new(RIPPLE_TILES, RIPPLE_TILES, 1.0));
    let drift = Mat4::from_translation(Vec3::new(0.011 * t, 0.007 * t, 0.0));
    StageCoords {
        transform: TextureTransform::new(drift * m, TransformCount::Count2),
        ..StageCoords::default()
    }
}

/// The sea's stages: the ripple map, then `reflection` (a stage with its texture, sampler
/// and coordinates) added to the lit colour, scaled by `strength`.
pub fn sea_textures(ripples: &Texture, reflection: &Textures, strength: Vec4) -> Textures {
    let mut t = reflection.clone();
    let stage = t.stages[0].take();
    let sampler = engine::SamplerStates::trilinear();
    t.set(0, ripples.clone(), sampler);
    t.set_coords(0, ripple_coords(0.0));
    t.stages[1] = stage.map(|s| TextureStage {
        texcoord_index: 1,
        ..s
    });
    let arg = TextureArg::new;
    let mut bump = StageOps::default_for(0);
    bump.color_op = TextureOp::BumpEnvMap;
    bump.bump_env.matrix = [BUMP_SCALE, 0.0, 0.0, BUMP_SCALE];
    let mut add = StageOps::default_for(1);
    add.color_op = TextureOp::MultiplyAdd;
    add.color_args = [
        arg(ArgSource::Current),
        arg(ArgSource::Texture),
        arg(ArgSource::Constant),
    ];
    add.constant = strength;
    t.set_ops(0, bump).set_ops(1, add);
    t
}

/// Scrolls the sea's ripple map to `time` (seconds).
pub fn animate(scene: &mut Scene, water: engine::hecs::Entity, time: f64) {
    if let Ok(mut t) = scene.world.get::<&mut Textures>(water) {
        t.set_coords(0, ripple_coords(time));
    }
}

/// The sea mist's colour (linear 0..1): the fog colour and the clear colour.
pub const MIST: Vec4 = Vec4::new(0.03, 0.035, 0.07, 1.0);

/// The night's sea mist: D3D9 range fog (vertex LINEAR from the eye distance, so the far
/// sea fades evenly across the wide view), its colour the sky's, which is also the clear
/// colour (the horizon dissolves into the night).
pub fn sea_fog(scene: &mut Scene) {
    let mist = MIST;
    scene.clear_color = mist;
    let s = &mut scene.states;
    s.fog_enable = true;
    s.fog_color = mist;
    s.fog_vertex_mode = engine::FogMode::Linear;
    s.range_fog_enable = true;
    s.fog_start = 28.0;
    s.fog_end = 80.0;
}
