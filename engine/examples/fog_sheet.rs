//! A sheet of D3D9's fog modes: the same avenue of pillars receding into the distance under
//! vertex fog (EXP, EXP2, LINEAR, LINEAR with RANGEFOGENABLE) and table fog (EXP2 and LINEAR
//! from w, the perspective projection's depth), one labelled tile each.
//!
//! ```text
//! cargo run -p engine --example fog_sheet -- [OUT.png]
//! ```

use engine::glam::{Quat, Vec3, Vec4};
use engine::overlay::{Font, OverlayText};
use engine::{
    primitives, Camera, FogMode, FrameRequest, Light, LightKind, Material, Mesh, Renderer, Scene,
    Transform,
};

/// One tile's size in pixels; the sheet is 3 x 2 tiles.
pub const TILE: (u32, u32) = (240, 150);
/// The sheet's size in pixels.
pub const SIZE: (u32, u32) = (TILE.0 * 3, TILE.1 * 2);

/// Each tile's label and fog: (vertex mode, table mode, RANGEFOGENABLE).
pub const TILES: [(&str, FogMode, FogMode, bool); 6] = [
    ("VERTEX EXP", FogMode::Exp, FogMode::None, false),
    ("VERTEX EXP2", FogMode::Exp2, FogMode::None, false),
    ("VERTEX LINEAR", FogMode::Linear, FogMode::None, false),
    ("VERTEX LINEAR RANGE", FogMode::Linear, FogMode::None, true),
    ("TABLE EXP2 (W)", FogMode::None, FogMode::Exp2, false),
    ("TABLE LINEAR (W)", FogMode::None, FogMode::Linear, false),
];

/// The avenue under tile `i`'s fog.
pub fn build_scene(i: usize) -> Scene {
    let (_, vertex, table, range) = TILES[i];
    let mut scene = Scene::new();
    let fog = Vec4::new(0.55, 0.6, 0.68, 1.0);
    scene.clear_color = fog;
    scene.states.ambient = Vec4::new(0.35, 0.35, 0.35, 1.0);
    scene.states.fog_enable = true;
    scene.states.fog_color = fog;
    scene.states.fog_vertex_mode = vertex;
    scene.states.fog_table_mode = table;
    scene.states.range_fog_enable = range;
    scene.states.fog_start = 4.0;
    scene.states.fog_end = 40.0;
    scene.states.fog_density = 0.06;
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 1.6, -2.0),
        Vec3::new(0.0, 1.2, 20.0),
        Vec3::Y,
        60f32.to_radians(),
        0.1,
        200.0,
    ),));
    scene.world.spawn((Light {
        kind: LightKind::Directional,
        diffuse: Vec4::new(0.9, 0.85, 0.75, 1.0),
        direction: Vec3::new(0.4, -0.8, 0.45).normalize(),
        ..Light::default()
    },));
    let stone = Material {
        diffuse: Vec4::new(0.75, 0.7, 0.62, 1.0),
        ambient: Vec4::new(0.75, 0.7, 0.62, 1.0),
        ..Material::default()
    };
    let grass = Material {
        diffuse: Vec4::new(0.25, 0.45, 0.2, 1.0),
        ambient: Vec4::new(0.25, 0.45, 0.2, 1.0),
        ..Material::default()
    };
    let pillar = Mesh::new(primitives::cube(1.0));
    for k in 0..12 {
        for side in [-2.5f32, 2.5] {
            scene.world.spawn((
                pillar.clone(),
                stone,
                Transform::from_scale_rotation_translation(
                    Vec3::new(0.6, 4.0, 0.6),
                    Quat::IDENTITY,
                    Vec3::new(side, 2.0, 2.0 + 4.0 * k as f32),
                ),
            ));
        }
    }
    // the ground, in tiles so vertex fog has vertices to vary over
    let tile = Mesh::new(primitives::cube(1.0));
    for k in 0..25 {
        for j in -2..=2 {
            scene.world.spawn((
                tile.clone(),
                grass,
                Transform::from_scale_rotation_translation(
                    Vec3::new(8.0, 0.1, 2.0),
                    Quat::IDENTITY,
                    Vec3::new(8.0 * j as f32, -0.05, 2.0 * k as f32),
                ),
            ));
        }
    }
    scene
}

/// Renders the sheet: each tile with its label (the overlay), side by side.
pub fn render_sheet(
    r: &mut Renderer,
    font: &Font,
) -> Result<image::RgbaImage, Box<dyn std::error::Error>> {
    let mut sheet = image::RgbaImage::new(SIZE.0, SIZE.1);
    for (i, (label, ..)) in TILES.iter().enumerate() {
        let mut text = OverlayText::default();
        text.line(*label, (6.0, 6.0), 1.0, [1.0, 1.0, 0.85, 1.0]);
        let request = FrameRequest {
            overlay: Some((font, &text)),
            read_back: true,
            ..FrameRequest::default()
        };
        let tile = r
            .render_frame(&build_scene(i), TILE.0, TILE.1, request)?
            .ok_or("no image read back")?;
        let (x, y) = ((i as u32 % 3) * TILE.0, (i as u32 / 3) * TILE.1);
        image::imageops::replace(&mut sheet, &tile, i64::from(x), i64::from(y));
    }
    Ok(sheet)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "fog_sheet.png".into());
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let font = Font::load(assets.join("fonts/font5x7.png"))?;
    let mut renderer = Renderer::headless()?;
    let sheet = render_sheet(&mut renderer, &font)?;
    engine::image_io::save_png(&sheet, std::path::Path::new(&out))?;
    println!("wrote {out}: {} fog modes", TILES.len());
    Ok(())
}
