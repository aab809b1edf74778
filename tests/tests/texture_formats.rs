//! Texture formats on the GPU: BC1/2/3 sampled compressed (lavapipe has
//! TEXTURE_COMPRESSION_BC) against the CPU decode path (`texpresso`, what adapters without
//! BC take) within 1 LSB; the signed bump formats and float textures read back as the f64
//! sampler's view of their storage says.

use engine::glam::Vec2;
use engine::texture::{MipLevel, TexelFormat, Texture};
use engine::{
    load_scene_str, load_texture, Mesh, MeshData, SamplerStates, TextureData, TextureLoadOptions,
    Textures,
};
use scene_tests::{renderer, root};

/// The screen-sized quad shifted by -0.5 pixel: texel (x, y) lands on pixel (x, y).
fn texel_quad(n: u32) -> Mesh {
    Mesh::new(texel_quad_data(n))
}

fn texel_quad_data(n: u32) -> MeshData {
    scene_tests::screen_quad(Vec2::ZERO, Vec2::ONE, -0.5, n)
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

/// A texture larger than the device allows is an error naming it, not a wgpu panic.
#[test]
fn a_texture_past_the_device_limit_is_an_error_naming_it() {
    let Some(r) = renderer() else { return };
    let gpu = r.gpu;
    let mut limits = gpu.adapter.limits();
    limits.max_texture_dimension_2d = 64;
    let gpu = engine::GpuContext::from_adapter_with_limits(gpu.adapter.clone(), limits).unwrap();
    let mut r = engine::Renderer::new(gpu);
    let level = MipLevel {
        width: 128,
        height: 16,
        data: vec![200; 128 * 16 * 4],
    };
    let big = Texture::new(
        TextureData::from_levels(
            TexelFormat::Rgba8Unorm,
            vec![level],
            "big_banner.png",
            "png",
        )
        .unwrap(),
    );
    let mut scene = load_scene_str("(states: (lighting: false, cull_mode: None))", "limits.ron")
        .unwrap()
        .scene;
    scene.world.spawn((
        texel_quad(16),
        Textures::single(big, SamplerStates::default()),
    ));
    let e = r.render(&scene, 16, 16).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("big_banner.png") && text.contains("64"),
        "{text}"
    );
}

/// Stage `k` reads the texture-coordinate set `texcoord_index` names: set 0 from the vertex
/// stream, set 1 and 2 from the mesh's extra sets, a set the mesh lacks as (0, 0, 0, 1);
/// stage 1 is bound and probed too (its value reaches the G-buffer's texture probe).
#[test]
fn stages_read_the_texture_coordinate_set_they_name() {
    use engine::glam::Vec4;
    use engine::TexcoordSet;
    let Some(mut r) = renderer() else { return };
    let n = 8;
    let base = texel_quad_data(n);
    let sets = [
        Vec4::new(0.25, 0.75, 0.5, 1.0),
        Vec4::new(0.125, 0.375, 0.0, 1.0),
    ];
    let count = base.vertices.len();
    let mut mesh = base;
    for s in sets {
        mesh = mesh
            .with_texcoord_set(TexcoordSet {
                components: 2,
                values: vec![s; count],
            })
            .unwrap();
    }
    let mesh = Mesh::new(mesh);
    let texture = Texture::from_rgba8(4, 4, [90u8, 160, 230, 255].repeat(16)).unwrap();
    for (index, want) in [
        (1u32, sets[0]),
        (2, sets[1]),
        // a set the mesh lacks: nothing, w included (no transform: D3D9 fills no w)
        (5, Vec4::ZERO),
    ] {
        let mut scene = load_scene_str("(states: (lighting: false, cull_mode: None))", "sets.ron")
            .unwrap()
            .scene;
        let mut textures = Textures::default();
        textures.set(0, texture.clone(), SamplerStates::default());
        textures.set(1, texture.clone(), SamplerStates::default());
        textures.stages[0].as_mut().unwrap().texcoord_index = index;
        scene.world.spawn((mesh.clone(), textures));
        let g = r.gbuffer(&scene, n, n).unwrap();
        // without a transform the components a two-component set lacks read 0, w included
        // (Wine's test_texture_transform_flags, DISABLE)
        let want2 = Vec4::new(want.x, want.y, 0.0, 0.0);
        for i in 0..(n * n) as usize {
            assert_eq!(
                g.texcoord[0][i],
                if index == 5 { want } else { want2 },
                "set {index}"
            );
            // stage 1 reads its own set 1
            assert_eq!(g.texcoord[1][i], Vec4::new(sets[0].x, sets[0].y, 0.0, 0.0));
            assert!(
                (g.sample[1][i] - Vec4::new(90.0, 160.0, 230.0, 255.0) / 255.0)
                    .abs()
                    .max_element()
                    < 1e-6
            );
        }
    }
}

/// States D3D9 refuses, set from Rust, and a texture edited after it was built: errors
/// naming the entity and stage, or the texture, never a panic or a wgpu validation error.
#[test]
fn bad_states_and_edited_textures_from_rust_are_errors() {
    let Some(mut r) = renderer() else { return };
    let texture = Texture::from_rgba8(4, 4, vec![128; 64]).unwrap();
    let scene_with = |textures: Textures| {
        let mut scene = load_scene_str("(states: (lighting: false, cull_mode: None))", "bad.ron")
            .unwrap()
            .scene;
        let e = scene.world.spawn((texel_quad(4), textures));
        (scene, e)
    };
    for (states, needle) in [
        (
            SamplerStates {
                max_anisotropy: 0,
                ..Default::default()
            },
            "max_anisotropy",
        ),
        (
            SamplerStates {
                max_anisotropy: 70_000,
                ..Default::default()
            },
            "max_anisotropy",
        ),
        (
            SamplerStates {
                mag_filter: engine::TextureFilter::None,
                ..Default::default()
            },
            "mag_filter",
        ),
        (
            SamplerStates {
                mip_lod_bias: f32::NAN,
                ..Default::default()
            },
            "mip_lod_bias",
        ),
        (
            SamplerStates {
                border_color: engine::glam::Vec4::splat(2.0),
                ..Default::default()
            },
            "border_color",
        ),
    ] {
        let mut textures = Textures::default();
        textures.set(2, texture.clone(), states);
        let (scene, e) = scene_with(textures);
        let err = r.render(&scene, 4, 4).unwrap_err().to_string();
        assert!(
            err.contains(needle) && err.contains(&format!("{e:?}")) && err.contains("stage 2"),
            "{err}"
        );
    }
    let mut edited = TextureData::from_rgba8(4, 4, vec![7; 64]).unwrap();
    edited.levels[1].data.truncate(3);
    let (scene, _) = scene_with(Textures::single(
        Texture::new(edited),
        SamplerStates::default(),
    ));
    let err = r.render(&scene, 4, 4).unwrap_err().to_string();
    assert!(err.contains("mip level 1"), "{err}");
    // a texture with every level removed: an error when drawn, nothing at all when culled
    let mut emptied = TextureData::from_rgba8(4, 4, vec![7; 64]).unwrap();
    emptied.levels.clear();
    let emptied = Texture::new(emptied);
    let (scene, _) = scene_with(Textures::single(emptied.clone(), SamplerStates::default()));
    let err = r.render(&scene, 4, 4).unwrap_err().to_string();
    assert!(err.contains("no mip levels"), "{err}");
    let (mut scene, e) = scene_with(Textures::single(emptied, SamplerStates::default()));
    let far = engine::Transform::from_translation(engine::glam::Vec3::new(1e4, 0.0, 0.0));
    let _ = scene.world.insert_one(e, far);
    r.render(&scene, 4, 4).unwrap();
    // the renderer is still usable
    let (scene, _) = scene_with(Textures::single(texture, SamplerStates::default()));
    r.render(&scene, 4, 4).unwrap();
}
