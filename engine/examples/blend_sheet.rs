//! A sheet of D3D9's blend modes: one labelled tile each, the same three overlapping
//! translucent discs (red, green, blue; alpha 0.6) over a striped backdrop whose stripes
//! carry alpha 1 and 0.25 (so the DESTALPHA modes show), blended with that tile's states.
//!
//! ```text
//! cargo run -p engine --example blend_sheet -- [OUT.png]
//! ```

use engine::glam::{Vec3, Vec4};
use engine::overlay::{Font, OverlayText};
use engine::{
    BlendFactor as F, BlendOp, Camera, DrawStates, FrameRequest, Mesh, MeshData, Renderer, Scene,
    Transform, Vertex,
};

/// One tile's size in pixels; the sheet is 4 x 3 tiles.
pub const TILE: (u32, u32) = (200, 150);
/// The sheet's size in pixels.
pub const SIZE: (u32, u32) = (TILE.0 * 4, TILE.1 * 3);

/// Each tile's label and (SRCBLEND, DESTBLEND, BLENDOP).
pub const TILES: [(&str, F, F, BlendOp); 12] = [
    (
        "SRCALPHA INVSRCALPHA",
        F::SrcAlpha,
        F::InvSrcAlpha,
        BlendOp::Add,
    ),
    ("ONE ONE (ADDITIVE)", F::One, F::One, BlendOp::Add),
    ("SRCALPHA ONE", F::SrcAlpha, F::One, BlendOp::Add),
    ("DESTCOLOR ZERO", F::DestColor, F::Zero, BlendOp::Add),
    ("ZERO SRCCOLOR", F::Zero, F::SrcColor, BlendOp::Add),
    ("INVDESTCOLOR ZERO", F::InvDestColor, F::Zero, BlendOp::Add),
    (
        "DESTALPHA INVDESTALPHA",
        F::DestAlpha,
        F::InvDestAlpha,
        BlendOp::Add,
    ),
    ("BOTHSRCALPHA", F::BothSrcAlpha, F::Zero, BlendOp::Add),
    ("ONE ONE REVSUBTRACT", F::One, F::One, BlendOp::RevSubtract),
    (
        "SRCALPHA ONE SUBTRACT",
        F::SrcAlpha,
        F::One,
        BlendOp::Subtract,
    ),
    ("MIN", F::One, F::One, BlendOp::Min),
    ("MAX", F::One, F::One, BlendOp::Max),
];

/// A z = `z` quad of `size` at (`x`, `y`) in colour `c`.
fn quad(x: f32, y: f32, (w, h): (f32, f32), z: f32, c: Vec4) -> Mesh {
    let v = |px: f32, py: f32| Vertex {
        color1: c,
        ..Vertex::new(Vec3::new(px, py, z), Vec3::ZERO)
    };
    let vertices = vec![v(x, y), v(x, y + h), v(x + w, y), v(x + w, y + h)];
    Mesh::new(MeshData::new(
        vertices,
        engine::mesh::strip_to_list(4),
        true,
        false,
    ))
}

/// A disc (a 32-gon fan) of `radius` at (`x`, `y`), depth `z`, colour `c`.
fn disc(x: f32, y: f32, radius: f32, z: f32, c: Vec4) -> Mesh {
    let n = 32;
    let mut vertices = vec![Vertex {
        color1: c,
        ..Vertex::new(Vec3::new(x, y, z), Vec3::ZERO)
    }];
    let mut indices = Vec::new();
    for k in 0..n {
        let a = k as f32 / n as f32 * std::f32::consts::TAU;
        vertices.push(Vertex {
            color1: c,
            ..Vertex::new(
                Vec3::new(x + radius * a.cos(), y + radius * a.sin(), z),
                Vec3::ZERO,
            )
        });
        // clockwise on screen (y up, so decreasing angle)
        indices.extend([0, 1 + (k + 1) % n, 1 + k]);
    }
    Mesh::new(MeshData::new(vertices, indices, true, false))
}

/// Tile `i`'s scene: an orthographic view of [-1.33, 1.33] x [-1, 1], the backdrop stripes
/// (opaque), then the three discs blended with tile `i`'s states, back to front.
pub fn build_scene(i: usize) -> Scene {
    let (_, src, dst, op) = TILES[i];
    let mut scene = Scene::new();
    scene.states.lighting = false;
    scene.states.cull_mode = engine::CullMode::None;
    scene.clear_color = Vec4::new(0.1, 0.1, 0.12, 1.0);
    let aspect = TILE.0 as f32 / TILE.1 as f32;
    scene.world.spawn((Camera::look_at(
        Vec3::new(0.0, 0.0, -5.0),
        Vec3::ZERO,
        Vec3::Y,
        engine::Projection::Orthographic {
            height: 2.0,
            near: 0.1,
            far: 10.0,
        },
    ),));
    // the backdrop: light and dark stripes, alpha 1 and 0.25 alternating
    let stripes = 8;
    let w = 2.0 * aspect / stripes as f32;
    for k in 0..stripes {
        let light = k % 2 == 0;
        let c = if light {
            Vec4::new(0.85, 0.85, 0.8, 1.0)
        } else {
            Vec4::new(0.3, 0.32, 0.35, 0.25)
        };
        let x = -aspect + k as f32 * w;
        scene.world.spawn((quad(x, -1.0, (w, 2.0), 1.0, c),));
    }
    let draw = DrawStates {
        alpha_blend_enable: true,
        src_blend: src,
        dest_blend: dst,
        blend_op: op,
        ..DrawStates::default()
    };
    let a = 0.6;
    for (k, (x, y, c)) in [
        (-0.3, 0.15, Vec4::new(1.0, 0.15, 0.1, a)),
        (0.3, 0.15, Vec4::new(0.1, 0.9, 0.2, a)),
        (0.0, -0.35, Vec4::new(0.15, 0.3, 1.0, a)),
    ]
    .into_iter()
    .enumerate()
    {
        let z = 0.5 - 0.1 * k as f32;
        scene
            .world
            .spawn((disc(x, y, 0.5, z, c), draw, Transform::default()));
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
        let (x, y) = ((i as u32 % 4) * TILE.0, (i as u32 / 4) * TILE.1);
        image::imageops::replace(&mut sheet, &tile, i64::from(x), i64::from(y));
    }
    Ok(sheet)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "blend_sheet.png".into());
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let font = Font::load(assets.join("fonts/font5x7.png"))?;
    let mut renderer = Renderer::headless()?;
    let sheet = render_sheet(&mut renderer, &font)?;
    engine::image_io::save_png(&sheet, std::path::Path::new(&out))?;
    println!("wrote {out}: {} blend modes", TILES.len());
    Ok(())
}
