//! A sheet of every D3D9 texture operation: one cell per `D3DTOP_*` (DISABLE aside), each
//! a quad whose stage 1 runs that op as COLOROP and ALPHAOP on arg1 = TEXTURE (a colour
//! wheel whose alpha falls off towards the edge), arg2 = CURRENT (stage 0: the arrow
//! texture modulated by a diffuse gradient whose alpha runs left to right) and, for
//! MULTIPLYADD and LERP, arg0 = TFACTOR (0.5 grey, alpha 0.5). The bump ops use a V8U8
//! ripple map at stage 1, which moves stage 2's colour wheel. Each cell is labelled with its
//! op (the overlay text).
//!
//! ```text
//! cargo run -p engine --example texture_ops -- [OUT.png]
//! ```

use engine::glam::{Vec2, Vec3, Vec4};
use engine::overlay::{Font, OverlayText};
use engine::stage_ops::OP_TABLE;
use engine::{
    load_texture, ArgSource, Camera, FrameRequest, Mesh, MeshData, Renderer, SamplerStates, Scene,
    StageOps, Texture, TextureArg, TextureFilter, TextureLoadOptions, TextureOp, Textures, Vertex,
};

/// The sheet's size in pixels and its grid.
pub const SIZE: (u32, u32) = (600, 520);
const COLUMNS: u32 = 5;
const ROWS: u32 = 5;

/// A 64x64 colour wheel: hue around the centre, alpha 1 at the centre falling to 0.
fn wheel() -> Texture {
    let mut data = Vec::with_capacity(64 * 64 * 4);
    for y in 0..64 {
        for x in 0..64 {
            let (dx, dy) = (x as f32 - 31.5, y as f32 - 31.5);
            let hue = dy.atan2(dx) / std::f32::consts::TAU + 0.5;
            // the hue's r, g, b: |6 h + k (mod 6) - 3| - 1, clamped
            let c = |k: f32| ((((hue * 6.0 + k) % 6.0) - 3.0).abs() - 1.0).clamp(0.0, 1.0) * 255.0;
            let r = (dx * dx + dy * dy).sqrt() / 32.0;
            let alpha = (1.0 - r).clamp(0.0, 1.0) * 255.0;
            data.extend([c(0.0), c(4.0), c(2.0), alpha].map(|v| v as u8));
        }
    }
    Texture::from_rgba8(64, 64, data).expect("a 64x64 texture")
}

/// Cell `i`'s quad in normalised device coordinates (identity camera), below its label.
fn cell(i: u32) -> MeshData {
    let (cx, cy) = ((i % COLUMNS) as f32, (i / COLUMNS) as f32);
    let (w, h) = (2.0 / COLUMNS as f32, 2.0 / ROWS as f32);
    let (x0, x1) = (-1.0 + cx * w + 0.06 * w, -1.0 + (cx + 1.0) * w - 0.06 * w);
    let (y1, y0) = (1.0 - cy * h - 0.2 * h, 1.0 - (cy + 1.0) * h + 0.04 * h);
    let v = |x: f32, y: f32, u: f32, tv: f32| Vertex {
        texcoord: Vec2::new(u, tv),
        // red to blue, alpha 0 to 1 across
        color1: Vec4::new(1.0 - u * 0.7, 0.8, 0.3 + 0.7 * u, u),
        ..Vertex::new(Vec3::new(x, y, 0.5), Vec3::ZERO)
    };
    let vertices = vec![
        v(x0, y0, 0.0, 1.0),
        v(x0, y1, 0.0, 0.0),
        v(x1, y0, 1.0, 1.0),
        v(x1, y1, 1.0, 0.0),
    ];
    MeshData::new(vertices, engine::mesh::strip_to_list(4), true, false)
}

/// The stages of a cell running `op`.
fn stages(op: TextureOp, arrow: &Texture, wheel: &Texture, ripples: &Texture) -> Textures {
    let linear = SamplerStates {
        mag_filter: TextureFilter::Linear,
        min_filter: TextureFilter::Linear,
        ..SamplerStates::default()
    };
    let arg = TextureArg::new;
    let mut t = Textures::default();
    t.set(0, arrow.clone(), linear);
    let mut s1 = StageOps::default_for(1)
        .color(op, arg(ArgSource::Texture), arg(ArgSource::Current))
        .alpha(op, arg(ArgSource::Texture), arg(ArgSource::Current));
    s1.color_args[0] = arg(ArgSource::TFactor);
    s1.alpha_args[0] = arg(ArgSource::TFactor);
    if op.is_bump() {
        s1.bump_env.matrix = [0.15, 0.0, 0.0, 0.15];
        s1.bump_env.lscale = 0.5;
        s1.bump_env.loffset = 0.5;
        t.set(1, ripples.clone(), linear);
        t.set(2, wheel.clone(), linear);
        t.set_ops(
            2,
            StageOps::default_for(2).color(
                TextureOp::Modulate,
                arg(ArgSource::Texture),
                arg(ArgSource::Current),
            ),
        );
        for s in 1..3 {
            t.stages[s].as_mut().expect("bound").texcoord_index = 0;
        }
    } else {
        t.set(1, wheel.clone(), linear);
        t.stages[1].as_mut().expect("bound").texcoord_index = 0;
    }
    t.set_ops(1, s1);
    t
}

/// The sheet and its labels; `assets` is the assets folder.
pub fn build(assets: &std::path::Path) -> Result<(Scene, OverlayText), Box<dyn std::error::Error>> {
    let mut scene = Scene::new();
    // identity view and projection: the cells are laid out in device coordinates
    let identity = engine::d3d_from_mat4(&engine::glam::Mat4::IDENTITY);
    scene.world.spawn((Camera::from_d3d(&identity, &identity),));
    scene.clear_color = Vec4::new(0.12, 0.12, 0.14, 1.0);
    scene.states.lighting = false;
    scene.states.texture_factor = Vec4::new(0.5, 0.5, 0.5, 0.5);
    let options = TextureLoadOptions::default();
    let arrow = Texture::new(load_texture(&assets.join("textures/arrow.png"), options)?);
    let ripples = Texture::new(load_texture(
        &assets.join("textures/water_dudv.dds"),
        options,
    )?);
    let wheel = wheel();
    let mut labels = OverlayText::default();
    let (cw, ch) = (SIZE.0 as f32 / COLUMNS as f32, SIZE.1 as f32 / ROWS as f32);
    for (i, row) in OP_TABLE[1..].iter().enumerate() {
        let i = i as u32;
        scene
            .world
            .spawn((Mesh::new(cell(i)), stages(row.op, &arrow, &wheel, &ripples)));
        let (x, y) = (
            (i % COLUMNS) as f32 * cw + 6.0,
            (i / COLUMNS) as f32 * ch + 6.0,
        );
        let name = (row
            .name
            .replace("MODULATE", "MOD")
            .replace("TEXTURE", "TEX"))
        .replace("_ADDCOLOR", "_ADDC")
        .replace("_ADDALPHA", "_ADDA");
        labels.line(name, (x, y), 1.0, [1.0, 1.0, 0.85, 1.0]);
    }
    Ok((scene, labels))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "texture_ops.png".into());
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let (scene, labels) = build(&assets)?;
    let font = Font::load(assets.join("fonts/font5x7.png"))?;
    let mut renderer = Renderer::headless()?;
    let request = FrameRequest {
        overlay: Some((&font, &labels)),
        read_back: true,
        ..FrameRequest::default()
    };
    let image = renderer
        .render_frame(&scene, SIZE.0, SIZE.1, request)?
        .ok_or("no image read back")?;
    engine::image_io::save_png(&image, std::path::Path::new(&out))?;
    println!("wrote {out}: {} ops", OP_TABLE.len() - 1);
    Ok(())
}
