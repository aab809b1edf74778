//! Texture formats on the GPU: BC1/2/3 sampled compressed (lavapipe has
//! TEXTURE_COMPRESSION_BC) against the CPU decode path (`texpresso`, what adapters without
//! BC take) within 1 LSB; the signed bump formats and float textures read back as the f64
//! sampler's view of their storage says.

use engine::glam::{Vec2, Vec3};
use engine::texture::{MipLevel, TexelFormat, Texture};
use engine::{
    load_scene_str, load_texture, Mesh, MeshData, SamplerStates, TextureData, TextureLoadOptions,
    Textures, Vertex,
};
use scene_tests::{renderer, root};

/// The screen-sized quad shifted by -0.5 pixel: texel (x, y) lands on pixel (x, y).
fn texel_quad(n: u32) -> Mesh {
    let s = 1.0 / n as f32;
    let v = |x: f32, y: f32, u: f32, tv: f32| Vertex {
        texcoord: Vec2::new(u, tv),
        ..Vertex::new(Vec3::new(x - s, y + s, 0.5), Vec3::ZERO)
    };
    let vertices = vec![
        v(-1.0, -1.0, 0.0, 1.0),
        v(-1.0, 1.0, 0.0, 0.0),
        v(1.0, -1.0, 1.0, 1.0),
        v(1.0, 1.0, 1.0, 0.0),
    ];
    Mesh::new(MeshData::new(
        vertices,
        engine::mesh::strip_to_list(4),
        false,
        false,
    ))
}

fn draw(r: &mut engine::Renderer, texture: &Texture) -> image::RgbaImage {
    let mut scene = load_scene_str(
        "(states: (lighting: false, cull_mode: None))",
        "formats.ron",
    )
    .unwrap()
    .scene;
    let n = texture.width();
    scene.world.spawn((
        texel_quad(n),
        Textures::single(texture.clone(), SamplerStates::default()),
    ));
    r.render(&scene, n, texture.height()).unwrap()
}

fn random_blocks(bytes: usize, seed: u32) -> Vec<u8> {
    let mut x = seed | 1;
    (0..bytes)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            x as u8
        })
        .collect()
}

#[test]
fn bc_textures_sample_the_same_compressed_and_decoded_on_the_cpu() {
    let Some(mut r) = renderer() else { return };
    let mut textures = vec![Texture::new(
        load_texture(
            &root().join("assets/textures/checker_dxt1.dds"),
            TextureLoadOptions::default(),
        )
        .unwrap(),
    )];
    for (format, block) in [
        (TexelFormat::Bc1, 8),
        (TexelFormat::Bc2, 16),
        (TexelFormat::Bc3, 16),
    ] {
        let level = MipLevel {
            width: 64,
            height: 64,
            data: random_blocks(16 * 16 * block, block as u32 * 7 + 1),
        };
        textures.push(Texture::new(
            TextureData::from_levels(format, vec![level], "random blocks", format!("{format:?}"))
                .unwrap(),
        ));
    }
    for texture in &textures {
        r.set_cpu_texture_decode(false);
        let gpu = draw(&mut r, texture);
        r.set_cpu_texture_decode(true);
        let cpu = draw(&mut r, texture);
        let worst = scene_tests::max_lsb_diff(&gpu, &cpu, 3);
        println!(
            "{}: compressed against CPU-decoded, max {worst} LSB",
            texture.source_format
        );
        assert!(worst <= 1, "{}: {worst} LSB", texture.source_format);
        // and the CPU decode is what reaches the screen on that path, exactly
        let decoded = texture.decoded().unwrap();
        for (x, y, p) in cpu.enumerate_pixels() {
            let i = ((y * texture.width() + x) * 4) as usize;
            assert_eq!(p.0[..3], decoded.levels[0].data[i..i + 3], "({x}, {y})");
        }
    }
    r.set_cpu_texture_decode(false);
}

#[test]
fn signed_and_float_texels_reach_the_stage_as_stored() {
    let Some(mut r) = renderer() else { return };
    // V8U8-like SNORM texels (U, V, 1, 1): the stage saturates, so negative reads as 0
    let snorm = [
        [127u8, 0x81, 127, 127],
        [64, 0, 127, 127],
        [0, 127, 127, 127],
        [0x80, 32, 127, 127],
    ];
    let level = MipLevel {
        width: 2,
        height: 2,
        data: snorm.concat(),
    };
    let t = Texture::new(
        TextureData::from_levels(TexelFormat::Rgba8Snorm, vec![level], "pixels", "v8u8").unwrap(),
    );
    let img = draw(&mut r, &t);
    for (x, y, p) in img.enumerate_pixels() {
        let v = engine::texture::texel_value(t.format, &t.levels[0], x, y);
        for c in 0..3 {
            let want = (v[c].clamp(0.0, 1.0) * 255.0).round();
            assert!(
                (f64::from(p.0[c]) - want).abs() <= 1.0,
                "snorm ({x}, {y}) channel {c}"
            );
        }
    }
    // floats beyond 1 saturate in the stage; in-range values arrive to 8 bits
    let floats = vec![
        0.25f32, 0.5, 0.75, 1.0, 2.0, -1.0, 0.1, 1.0, 0.0, 0.3, 0.6, 1.0, 0.9, 0.8, 0.7, 1.0,
    ];
    let t = Texture::new(TextureData::from_rgba32f_levels(2, 2, floats.clone(), 1).unwrap());
    let img = draw(&mut r, &t);
    for (x, y, p) in img.enumerate_pixels() {
        let i = ((y * 2 + x) * 4) as usize;
        for c in 0..3 {
            let want = (f64::from(floats[i + c]).clamp(0.0, 1.0) * 255.0).round();
            assert!(
                (f64::from(p.0[c]) - want).abs() <= 1.0,
                "float ({x}, {y}) channel {c}"
            );
        }
    }
}
