//! Per-entity vertex-shader constants (`ShaderConstants`, D3D9's SetVertexShaderConstantF
//! before each draw): entities of one program with their own constants batch into one
//! instanced draw, their values per instance; the picture is the one separately registered
//! programs with those values compiled in draw (0 LSB), and the f64 raster's (<= 1 LSB);
//! a `def` wins over an entity's value, a binding over both; a changed value is picked up
//! on the next frame.

use engine::glam::{Mat4, Vec3};
use engine::vs_asm::wgsl::VsBindings;
use engine::{Camera, Mesh, RenderOptions, Scene, ShaderConstants, Transform};
use scene_tests::renderer;

/// An offset (c8, per entity), a colour (c9, per entity) and a specular (c10, host).
const TINT: &str = "vs_1_1\ndcl_position v0\nadd r0, v0, c8\nm4x4 oPos, r0, c0\n\
                    mov oD0, c9\nmov oD1, c10\n";

/// Host constants: no offset, grey, a little blue specular.
fn host() -> [[f32; 4]; 96] {
    let mut c = [[0.0; 4]; 96];
    c[9] = [0.5, 0.5, 0.5, 1.0];
    c[10] = [0.0, 0.0, 0.25, 0.0];
    c
}

fn bindings() -> VsBindings {
    VsBindings {
        world_view_projection: Some(0),
        ..VsBindings::default()
    }
}

/// Entity `k`'s offset and colour.
fn values(k: usize) -> ([f32; 4], [f32; 4]) {
    let (x, y) = ((k % 5) as f32, (k / 5) as f32);
    (
        [x * 0.7 - 1.4, y * 0.6 - 0.9, 0.0, 0.0],
        [0.2 * x, 0.25 * y, 1.0 - 0.15 * x, 1.0],
    )
}

/// 20 quads with their own constants and 2 with the host's, one shared mesh; with
/// `compiled`, each quad's values are instead its own program's host constants.
fn scene(compiled: bool) -> (Scene, Vec<engine::hecs::Entity>) {
    let mut s = Scene::new();
    s.states.specular_enable = true;
    s.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 0.0, -4.0),
        Vec3::ZERO,
        Vec3::Y,
        45f32.to_radians(),
        0.1,
        100.0,
    ),));
    let quad = Mesh::new(engine::primitives::grid(1, 1, 0.5, 0.5));
    let shared = s
        .programs
        .register_vertex_assembly("tint.vsh", TINT, &host(), bindings())
        .unwrap();
    let mut entities = Vec::new();
    for k in 0..20 {
        let (offset, colour) = values(k);
        let e = if compiled {
            let mut c = host();
            (c[8], c[9]) = (offset, colour);
            let own = s
                .programs
                .register_vertex_assembly("tint.vsh", TINT, &c, bindings())
                .unwrap();
            s.world.spawn((quad.clone(), own))
        } else {
            let constants = ShaderConstants::new()
                .with(8, offset)
                .and_then(|c| c.with(9, colour))
                .unwrap();
            s.world.spawn((quad.clone(), shared, constants))
        };
        entities.push(e);
    }
    for x in [-2.2, 2.2] {
        let t = Transform::from_translation(Vec3::new(x, 1.2, 0.0));
        s.world.spawn((quad.clone(), shared, t));
    }
    (s, entities)
}

#[test]
fn entities_with_their_own_constants_batch_and_draw_what_compiled_constants_draw() {
    let Some(mut r) = renderer() else { return };
    r.options = RenderOptions::OPTIMISED;
    let (per_entity, _) = scene(false);
    let img = r.render(&per_entity, 160, 120).unwrap();
    // one instanced draw for the 20 with constants, one for the 2 without
    assert_eq!((r.stats().draws, r.stats().instances), (2, 22));
    let (compiled, _) = scene(true);
    let want = r.render(&compiled, 160, 120).unwrap();
    assert_eq!(scene_tests::max_lsb_diff(&img, &want, 4), 0);
    let diff = scene_tests::raster::rasterize(&per_entity, 160, 120).compare(&img);
    assert!(diff.compared > 10_000 && diff.max_lsb <= 1, "{diff:?}");
}

#[test]
fn a_changed_constant_is_drawn_next_frame_and_defs_and_bindings_win() {
    let Some(mut r) = renderer() else { return };
    let (mut s, entities) = scene(false);
    r.render(&s, 160, 120).unwrap();
    let moved = ShaderConstants::from_values(&[(8, [0.3, 0.2, 0.0, 0.0]), (9, [1.0; 4])]).unwrap();
    s.world.insert_one(entities[7], moved).unwrap();
    let second = r.render(&s, 160, 120).unwrap();
    let fresh = renderer().unwrap().render(&s, 160, 120).unwrap();
    assert_eq!(scene_tests::max_lsb_diff(&second, &fresh, 4), 0);

    // a def of c9 and the world-view-projection binding of c0..c3 override the entity's
    let text = TINT.replace("dcl_position v0\n", "dcl_position v0\ndef c9, 0, 1, 0, 1\n");
    let mut s = Scene::new();
    let id = engine::d3d_from_mat4(&Mat4::IDENTITY);
    s.world.spawn((Camera::from_d3d(&id, &id),));
    let p = s
        .programs
        .register_vertex_assembly("def.vsh", &text, &host(), bindings())
        .unwrap();
    let constants =
        ShaderConstants::from_values(&[(9, [1.0, 0.0, 0.0, 1.0]), (0, [9.0; 4])]).unwrap();
    s.world.spawn((
        Mesh::new(engine::primitives::grid(1, 1, 4.0, 4.0)),
        p,
        constants,
    ));
    let img = r.render(&s, 32, 24).unwrap();
    assert_eq!(scene_tests::pixel(&img, 16, 12), 0x00ff00, "def c9 wins");
    let asm = s.programs.get(p.0).unwrap().vertex_asm.clone().unwrap();
    let c = asm.constant_file(
        s.world
            .get::<&ShaderConstants>(scene_tests::drawn_entities(&s)[0])
            .ok()
            .as_deref(),
        &engine::vs_asm::bindings::BoundValues {
            clip_from_object: engine::glam::DMat4::IDENTITY,
            ..Default::default()
        },
    );
    assert_eq!((c[9], c[0]), ([0.0, 1.0, 0.0, 1.0], [1.0, 0.0, 0.0, 0.0]));
}

#[test]
fn a_vertex_shader_moving_its_mesh_into_view_is_not_culled() {
    let Some(mut r) = renderer() else { return };
    let (mut s, _) = scene(false);
    // far behind the camera: its mesh bounds are outside the frustum, its oPos inside
    let far = ShaderConstants::from_values(&[(8, [0.0, 0.0, 0.0, 0.0]), (9, [1.0; 4])]).unwrap();
    let quad = Mesh::new(engine::primitives::grid(1, 1, 0.5, 0.5));
    let p = s
        .programs
        .register_vertex_assembly(
            "back.vsh",
            &TINT.replace("add r0, v0, c8", "add r0, v0, c11"),
            &{
                let mut c = host();
                c[11] = [0.0, 0.0, 100.0, 0.0];
                c
            },
            bindings(),
        )
        .unwrap();
    let t = Transform::from_translation(Vec3::new(0.0, 0.0, -100.0));
    s.world.spawn((quad, p, far, t));
    r.options = RenderOptions::OPTIMISED;
    let img = r.render(&s, 160, 120).unwrap();
    assert_eq!(r.stats().frustum_culled, 0);
    assert_eq!(scene_tests::pixel(&img, 80, 60) & 0xffffff, 0xffffff);
}

/// Two programs with different constant-block layouts in one frame: one addressing its
/// constants relatively (its block is all 96 registers; an entity's own colour table entry
/// and selector) and reading the time binding's y from the entity, one reading three
/// registers directly; every entity draws its own values (the raster, <= 1 LSB).
#[test]
fn relative_reads_time_bindings_and_two_layouts_read_each_entitys_block() {
    let Some(mut r) = renderer() else { return };
    let relative = "vs_1_1\ndcl_position v0\nadd r0, v0, c8\nm4x4 oPos, r0, c0\n\
                    mov a0.x, c20.x\nmov r1, c[a0.x + 10]\nmul oD0, r1, c4.y\n";
    let (mut s, _) = scene(false);
    let mut c = host();
    for k in 0..4 {
        c[10 + k] = [0.25 * k as f32, 1.0 - 0.25 * k as f32, 0.5, 1.0];
    }
    c[4] = [0.0, 1.0, 0.0, 0.0];
    let bindings = VsBindings {
        world_view_projection: Some(0),
        time: Some(4),
        ..VsBindings::default()
    };
    let p = s
        .programs
        .register_vertex_assembly("relative.vsh", relative, &c, bindings)
        .unwrap();
    let quad = Mesh::new(engine::primitives::grid(1, 1, 0.5, 0.5));
    for k in 0..4 {
        let mut constants = ShaderConstants::from_values(&[
            (8, [k as f32 * 0.7 - 1.05, 1.3, 0.0, 0.0]),
            (20, [k as f32, 0.0, 0.0, 0.0]),
            (4, [99.0, 0.5 + 0.15 * k as f32, 0.0, 0.0]),
        ])
        .unwrap();
        if k == 2 {
            // its own entry in the colour table
            constants.set(12, [1.0, 0.0, 1.0, 1.0]).unwrap();
        }
        s.world.spawn((quad.clone(), p, constants));
    }
    s.time.set_seconds(3.0).unwrap();
    r.options = RenderOptions::OPTIMISED;
    let img = r.render(&s, 160, 120).unwrap();
    // the tint program's own batch, its 2 without constants, the relative program's batch
    assert_eq!(r.stats().draws, 3);
    let diff = scene_tests::raster::rasterize(&s, 160, 120).compare(&img);
    assert!(diff.compared > 10_000 && diff.max_lsb <= 1, "{diff:?}");
}
