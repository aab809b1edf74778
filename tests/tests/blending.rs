//! The transparent phase and the draw states beyond Wine's tables: blended entities after
//! the opaque ones, sorted back to front with `sort_blended`, batched when adjacent;
//! order-dependent opaque draws in entity order; random blend states, every 8-bit alpha
//! test and extreme depth biases against the f64 raster; scene-file `draw` states and their
//! errors (the alpha-tested foliage scene is in `texture_raster.rs`).

use engine::glam::{Vec3, Vec4};
use engine::{
    BlendFactor, BlendOp, Camera, DrawStates, Mesh, MeshData, Projection, Scene, Transform, Vertex,
};
use scene_tests::raster::rasterize;
use scene_tests::renderer;

const W: u32 = 160;
const H: u32 = 120;

fn quad(c: Vec4) -> Mesh {
    let v = |x: f32, y: f32| Vertex {
        color1: c,
        ..Vertex::new(Vec3::new(x, y, 0.0), Vec3::ZERO)
    };
    let vertices = vec![v(-1.0, -1.0), v(-1.0, 1.0), v(1.0, -1.0), v(1.0, 1.0)];
    Mesh::new(MeshData::new(
        vertices,
        engine::mesh::strip_to_list(4),
        true,
        false,
    ))
}

fn base_scene(sort: bool) -> Scene {
    let mut s = Scene::new();
    s.states.lighting = false;
    s.states.cull_mode = engine::CullMode::None;
    s.states.sort_blended = sort;
    s.clear_color = Vec4::new(0.2, 0.2, 0.2, 1.0);
    s.world.spawn((Camera::look_at(
        Vec3::new(0.0, 0.0, -6.0),
        Vec3::ZERO,
        Vec3::Y,
        Projection::Perspective {
            fov_y: 0.8,
            near: 0.5,
            far: 50.0,
        },
    ),));
    s
}

/// Three overlapping translucent quads at depths 0, 1, 2 (offset so each overlaps the
/// next), spawned in `order` (indices into near-to-far).
fn three_quads(sort: bool, order: [usize; 3]) -> Scene {
    let mut s = base_scene(sort);
    let colours = [
        Vec4::new(1.0, 0.1, 0.1, 0.5),
        Vec4::new(0.1, 1.0, 0.1, 0.5),
        Vec4::new(0.1, 0.2, 1.0, 0.5),
    ];
    let draw = DrawStates {
        alpha_blend_enable: true,
        src_blend: BlendFactor::SrcAlpha,
        dest_blend: BlendFactor::InvSrcAlpha,
        ..DrawStates::default()
    };
    for i in order {
        let at = Vec3::new(-0.5 + 0.5 * i as f32, 0.3 - 0.3 * i as f32, i as f32);
        s.world.spawn((
            quad(colours[i]),
            draw,
            Transform::from_scale_rotation_translation(
                Vec3::splat(1.0),
                engine::glam::Quat::IDENTITY,
                at,
            ),
        ));
    }
    s
}

#[test]
fn sorted_blending_draws_back_to_front_whatever_the_spawn_order() {
    let Some(mut r) = renderer() else { return };
    // the reference: spawned back to front (far first), entity order = right order
    let reference = r.render(&three_quads(false, [2, 1, 0]), W, H).unwrap();
    for order in [[0, 1, 2], [1, 0, 2], [2, 0, 1], [0, 2, 1]] {
        let sorted = r.render(&three_quads(true, order), W, H).unwrap();
        assert_eq!(sorted, reference, "sorted, spawned {order:?}");
        assert!(
            r.stats().passes.contains(&"transparent"),
            "{:?}",
            r.stats().passes
        );
    }
    // unsorted, near first: a different picture (the far quads blend over the near)
    let unsorted = r.render(&three_quads(false, [0, 1, 2]), W, H).unwrap();
    assert_ne!(unsorted, reference);
    // and each matches the f64 raster, which draws the transparent phase the same way
    for s in [three_quads(true, [0, 2, 1]), three_quads(false, [0, 1, 2])] {
        let img = r.render(&s, W, H).unwrap();
        let diff = rasterize(&s, W as usize, H as usize).compare(&img);
        assert!(diff.compared > 4000 && diff.max_lsb <= 1, "{diff:?}");
    }
}

#[test]
fn blended_entities_draw_after_opaque_ones_submitted_later() {
    let Some(mut r) = renderer() else { return };
    // a translucent quad in front, spawned before an opaque one behind it: the opaque one
    // is drawn first, so the translucent one blends over it (not over the clear colour)
    let mut s = base_scene(false);
    let draw = DrawStates {
        alpha_blend_enable: true,
        src_blend: BlendFactor::SrcAlpha,
        dest_blend: BlendFactor::InvSrcAlpha,
        ..DrawStates::default()
    };
    s.world.spawn((quad(Vec4::new(1.0, 0.0, 0.0, 0.5)), draw));
    s.world.spawn((
        quad(Vec4::new(0.0, 0.0, 1.0, 1.0)),
        Transform::from_scale_rotation_translation(
            Vec3::splat(2.0),
            engine::glam::Quat::IDENTITY,
            Vec3::new(0.0, 0.0, 3.0),
        ),
    ));
    let img = r.render(&s, W, H).unwrap();
    let p = img.get_pixel(W / 2, H / 2).0;
    assert!(p[0] > 120 && p[2] > 120, "red over blue: {p:?}");
    let diff = rasterize(&s, W as usize, H as usize).compare(&img);
    assert!(diff.max_lsb <= 1, "{diff:?}");
}

/// Random blend states (every factor and op, separate alpha, colour writes, BLENDFACTOR)
/// of two overlapping quads over the clear colour (with alpha 0.4): the GPU within 1 LSB
/// of the f64 raster blending in 8-bit steps (the raster blends the target's stored 8-bit
/// value, as the GPU does).
#[test]
fn random_blend_states_match_the_f64_raster() {
    let Some(mut r) = renderer() else { return };
    use BlendFactor as F;
    let factors = [
        F::Zero,
        F::One,
        F::SrcColor,
        F::InvSrcColor,
        F::SrcAlpha,
        F::InvSrcAlpha,
        F::DestAlpha,
        F::InvDestAlpha,
        F::DestColor,
        F::InvDestColor,
        F::SrcAlphaSat,
        F::BlendFactor,
        F::InvBlendFactor,
    ];
    let ops = [
        BlendOp::Add,
        BlendOp::Subtract,
        BlendOp::RevSubtract,
        BlendOp::Min,
        BlendOp::Max,
    ];
    let mut seed = 0x2026_1215_u64;
    let mut next = |n: usize| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 33) % n as u64) as usize
    };
    let mut worst = 0;
    for case in 0..24 {
        let mut s = base_scene(false);
        s.clear_color = Vec4::new(0.3, 0.6, 0.2, 0.4);
        let states = |next: &mut dyn FnMut(usize) -> usize| DrawStates {
            alpha_blend_enable: true,
            src_blend: factors[next(factors.len())],
            dest_blend: factors[next(factors.len())],
            blend_op: ops[next(ops.len())],
            separate_alpha_blend_enable: next(2) == 1,
            src_blend_alpha: factors[next(factors.len())],
            dest_blend_alpha: factors[next(factors.len())],
            blend_op_alpha: ops[next(ops.len())],
            blend_factor: Vec4::new(0.25, 0.5, 0.75, 0.6),
            color_write_enable: [0xf, 0xf, 0x7, 0xb][next(4)],
            ..DrawStates::default()
        };
        let a = states(&mut next);
        let b = states(&mut next);
        s.world.spawn((quad(Vec4::new(0.9, 0.3, 0.15, 0.7)), a));
        s.world.spawn((
            quad(Vec4::new(0.2, 0.4, 0.95, 0.35)),
            b,
            Transform::from_scale_rotation_translation(
                Vec3::splat(1.0),
                engine::glam::Quat::IDENTITY,
                Vec3::new(0.6, -0.4, -0.5),
            ),
        ));
        let img = r.render(&s, W, H).unwrap();
        let reference = rasterize(&s, W as usize, H as usize);
        let diff = reference.compare(&img);
        assert!(
            diff.compared > 4000 && diff.max_lsb <= 1,
            "case {case} {a:?} {b:?}: {diff:?}"
        );
        // and the alpha the target keeps (separate alpha, the alpha write bit)
        let alpha = reference.alpha_lsb(&img);
        assert!(alpha <= 1, "case {case} {a:?} {b:?}: alpha {alpha} LSB");
        worst = worst.max(diff.max_lsb);
    }
    println!("24 random blend cases: worst {worst} LSB");
}

#[test]
fn scene_file_draw_states_load_and_bad_ones_name_their_field() {
    let ok = "(\n  objects: [(mesh: Cube(size: 1.0),\n    draw: (alpha_blend_enable: true, src_blend: SrcAlpha,\n      dest_blend: InvSrcAlpha, stencil: (func: Equal), cull_mode: Some(None)))],\n)\n";
    let loaded = engine::load_scene_str(ok, "ok.ron").unwrap();
    let mut q = loaded.scene.world.query::<&DrawStates>();
    let d = *q.iter().next().unwrap();
    assert!(d.alpha_blend_enable && d.src_blend == BlendFactor::SrcAlpha);
    assert_eq!(d.stencil.func, engine::CompareFunc::Equal);
    for (draw, needle) in [
        ("blend_factor: (2.0, 0.0, 0.0, 1.0)", "blend_factor"),
        ("color_write_enable: 16", "color_write_enable"),
        ("dest_blend: BothSrcAlpha", "dest_blend"),
        ("src_blend: Sideways", "Sideways"),
    ] {
        let src = format!("(\n  objects: [(mesh: Cube(size: 1.0),\n    draw: ({draw}))],\n)\n");
        let e = engine::load_scene_str(&src, "bad.ron").err().unwrap();
        assert_eq!(e.line, 3, "{draw}: {e}");
        assert!(e.to_string().contains(needle), "{draw}: {e}");
    }
    // D3D9 Clear's Z and Stencil
    let src = "(\n  clear_depth: 0.5,\n  clear_stencil: 8,\n)\n";
    let loaded = engine::load_scene_str(src, "clear.ron").unwrap();
    assert_eq!(
        (loaded.scene.clear_depth, loaded.scene.clear_stencil),
        (0.5, 8)
    );
    let e = engine::load_scene_str("(\n  clear_depth: 1.5,\n)\n", "clear.ron")
        .err()
        .unwrap();
    assert!(e.line == 2 && e.to_string().contains("clear_depth"), "{e}");
}

/// The alpha test over every 8-bit alpha: a 256-pixel-wide ramp whose column `i` has alpha
/// exactly `i / 255` (pre-transformed, one texel-free colour per column pair), tested with
/// every function at references 0, 1, 127, 128, 254, 255 and 0x1ff (masked to 0xff): each
/// column is kept exactly when `i FUNC ref`.
#[test]
fn the_alpha_test_decides_every_8_bit_alpha_exactly() {
    let Some(mut r) = renderer() else { return };
    use engine::CompareFunc::*;
    // 256 one-pixel columns, each a quad of constant alpha i / 255
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    for i in 0..256u32 {
        let a = i as f32 / 255.0;
        let base = vertices.len() as u32;
        for (dx, dy) in [(0.0, 0.0), (1.0, 0.0), (1.0, 4.0), (0.0, 4.0)] {
            vertices.push(engine::PretransformedVertex {
                position: Vec4::new(i as f32 - 0.5 + dx, -0.5 + dy, 0.5, 1.0),
                color1: Vec4::new(1.0, 1.0, 1.0, a),
                ..Default::default()
            });
        }
        indices.extend([0, 1, 2, 0, 2, 3].map(|k| base + k));
    }
    let ramp = Mesh::new(MeshData::pretransformed(&vertices, indices, true, false));
    for func in [
        Never,
        Less,
        Equal,
        LessEqual,
        Greater,
        NotEqual,
        GreaterEqual,
        Always,
    ] {
        for reference in [0u32, 1, 127, 128, 254, 255, 0x1ff] {
            let mut s = Scene::new();
            s.states.lighting = false;
            s.world.spawn((Camera::default(),));
            let d = DrawStates {
                alpha_test_enable: true,
                alpha_func: func,
                alpha_ref: reference,
                ..DrawStates::default()
            };
            s.world.spawn((ramp.clone(), d));
            let img = r.render(&s, 256, 4).unwrap();
            for i in 0..256u32 {
                let kept = img.get_pixel(i, 1).0[0] == 255;
                let want = engine::reference::blend::alpha_passes(
                    func,
                    (reference & 0xff) as u8,
                    f64::from(i) / 255.0,
                );
                assert_eq!(kept, want, "{func:?} ref {reference:#x}: alpha {i}");
            }
        }
    }
}

/// Depth bias at the extremes (±1e30 constant and slope, tiny and huge slopes): the biased
/// depth saturates to [0, 1], no NaN reaches the depth test, and the image matches the f64
/// raster (which clamps the same way).
#[test]
fn extreme_depth_biases_clamp_and_match_the_raster() {
    let Some(mut r) = renderer() else { return };
    for (bias, slope) in [
        (1e30f32, 0.0f32),
        (-1e30, 0.0),
        (0.0, 1e30),
        (0.0, -1e30),
        (1e-30, 1e-30),
        (-0.3, 50.0),
    ] {
        let mut s = base_scene(false);
        // an opaque quad behind, then the biased one tilted in depth in front of it
        s.world.spawn((
            quad(Vec4::new(0.1, 0.2, 0.9, 1.0)),
            Transform::from_scale_rotation_translation(
                Vec3::splat(2.0),
                engine::glam::Quat::IDENTITY,
                Vec3::new(0.0, 0.0, 2.0),
            ),
        ));
        let d = DrawStates {
            depth_bias: bias,
            slope_scale_depth_bias: slope,
            ..DrawStates::default()
        };
        s.world.spawn((
            quad(Vec4::new(0.9, 0.4, 0.1, 1.0)),
            d,
            Transform::from_scale_rotation_translation(
                Vec3::splat(1.0),
                engine::glam::Quat::from_rotation_y(0.8),
                Vec3::ZERO,
            ),
        ));
        let img = r.render(&s, W, H).unwrap();
        let diff = rasterize(&s, W as usize, H as usize).compare(&img);
        assert!(
            diff.compared > 4000 && diff.max_lsb <= 1,
            "bias {bias}, slope {slope}: {diff:?}"
        );
    }
}

/// Blended entities that share a pipeline and a mesh batch into one instanced draw in
/// entity order (and with sorting on, when the sorted order keeps them adjacent).
#[test]
fn consecutive_blended_entities_batch() {
    let Some(mut r) = renderer() else { return };
    for sort in [false, true] {
        let mut s = base_scene(sort);
        let mesh = quad(Vec4::new(1.0, 0.5, 0.2, 0.3));
        let draw = DrawStates {
            alpha_blend_enable: true,
            src_blend: BlendFactor::SrcAlpha,
            dest_blend: BlendFactor::One,
            ..DrawStates::default()
        };
        for k in 0..50 {
            let at = Vec3::new(-1.5 + 0.06 * k as f32, 0.0, 5.0 - 0.1 * k as f32);
            s.world.spawn((
                mesh.clone(),
                draw,
                Transform::from_scale_rotation_translation(
                    Vec3::splat(0.3),
                    engine::glam::Quat::IDENTITY,
                    at,
                ),
            ));
        }
        r.render(&s, W, H).unwrap();
        assert_eq!(r.stats().instances, 50, "sorted {sort}");
        assert_eq!(r.stats().draws, 1, "sorted {sort}: one instanced draw");
    }
}

/// Two entities of one mesh whose draw states give one pipeline (an own ZWRITEENABLE equal
/// to the scene's) share a bucket without losing either: both drawn.
#[test]
fn equal_pipelines_from_different_draw_states_share_a_bucket() {
    let Some(mut r) = renderer() else { return };
    let mut s = base_scene(false);
    let mesh = quad(Vec4::new(0.9, 0.9, 0.2, 1.0));
    for (x, d) in [
        (-1.2, DrawStates::default()),
        (
            1.2,
            DrawStates {
                z_write_enable: Some(true),
                ..DrawStates::default()
            },
        ),
    ] {
        s.world.spawn((
            mesh.clone(),
            d,
            Transform::from_scale_rotation_translation(
                Vec3::splat(0.8),
                engine::glam::Quat::IDENTITY,
                Vec3::new(x, 0.0, 0.0),
            ),
        ));
    }
    let img = r.render(&s, W, H).unwrap();
    assert_eq!(r.stats().instances, 2);
    let diff = rasterize(&s, W as usize, H as usize).compare(&img);
    assert!(diff.compared > 4000 && diff.max_lsb <= 1, "{diff:?}");
}

/// Opaque stencil draws keep their entity order with ZENABLE on and batching: INCR (A),
/// a test for stencil == 1 (T), INCR again with A's states (A'). Grouped, A' would join A
/// before T and T would see 2. Every RenderOptions combination gives the same picture.
#[test]
fn order_dependent_opaque_draws_keep_entity_order() {
    let Some(mut r) = renderer() else { return };
    let mut s = base_scene(false);
    let incr = DrawStates {
        stencil_enable: true,
        stencil: engine::StencilFace {
            pass: engine::StencilOp::Incr,
            ..Default::default()
        },
        color_write_enable: 0,
        ..DrawStates::default()
    };
    let test = DrawStates {
        stencil_enable: true,
        stencil_ref: 1,
        stencil: engine::StencilFace {
            func: engine::CompareFunc::Equal,
            ..Default::default()
        },
        ..DrawStates::default()
    };
    let mesh = quad(Vec4::new(0.2, 0.9, 0.3, 1.0));
    let near = |z: f32| {
        Transform::from_scale_rotation_translation(
            Vec3::ONE,
            engine::glam::Quat::IDENTITY,
            Vec3::new(0.0, 0.0, z),
        )
    };
    s.world.spawn((mesh.clone(), incr, near(1.0)));
    s.world.spawn((mesh.clone(), test, near(0.5)));
    s.world.spawn((mesh.clone(), incr, near(0.0)));
    let mut images = Vec::new();
    for options in [
        engine::RenderOptions::OPTIMISED,
        engine::RenderOptions::NAIVE,
    ] {
        r.options = options;
        images.push(r.render(&s, W, H).unwrap());
    }
    r.options = engine::RenderOptions::default();
    assert_eq!(images[0], images[1]);
    let p = images[0].get_pixel(W / 2, H / 2).0;
    assert!(p[1] > 200, "the test passed with stencil 1: {p:?}");
}

/// The f64 biased depth against D3D9's formula worked by hand: z + DEPTHBIAS +
/// SLOPESCALEDEPTHBIAS * max(|dz/dx|, |dz/dy|), saturated.
#[test]
fn the_reference_biased_depth_adds_the_constant_and_the_steeper_slope() {
    let states = |bias: f32, slope: f32| DrawStates {
        depth_bias: bias,
        slope_scale_depth_bias: slope,
        ..DrawStates::default()
    };
    // (bias, slope scale, z, dz/dx, dz/dy, want); the steeper slope is |dz/dy| = 0.03 first
    for (bias, slope, z, dx, dy, want) in [
        (0.125, 2.0, 0.5, 0.01, -0.03, 0.5 + 0.125 + 2.0 * 0.03),
        (0.0, 4.0, 0.25, -0.0625, 0.03125, 0.25 + 4.0 * 0.0625),
        (-0.125, 0.0, 0.75, 0.5, 0.5, 0.625),
        (0.25, 0.0, 0.875, 0.0, 0.0, 1.0),
        (-0.25, 0.0, 0.125, 0.0, 0.0, 0.0),
    ] {
        let got = engine::reference::blend::biased_depth(&states(bias, slope), z, dx, dy);
        assert!(
            (got - want).abs() < 1e-12,
            "bias {bias}, slope {slope}, z {z}: {got} != {want}"
        );
    }
}
