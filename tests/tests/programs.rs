//! Two shader programs in one scene (fixed function + unlit), and a user WGSL program,
//! proving `ShaderProgram` is open.

use engine::glam::{Vec3, Vec4};
use engine::{load_scene_file, Camera, Material, Mesh, Scene, ShaderProgram, Transform};
use scene_tests::{pixel, renderer, root};

#[test]
fn fixed_function_and_unlit_in_one_scene() {
    let Some(mut r) = renderer() else { return };
    let loaded = load_scene_file(root().join("assets/scenes/two_programs.ron")).unwrap();
    let img = r.render(&loaded.scene, 320, 240).unwrap();
    assert_eq!(r.stats().draws, 2);
    // The unlit quad's centre: colour1 (1, 0.5, 0) exactly, 0.5 -> 128 (round to nearest).
    let quad_centre = {
        let cam = engine::Camera::active(&loaded.scene.world).unwrap();
        let clip = cam.clip_from_view(320.0 / 240.0)
            * cam.view_matrix()
            * Vec3::new(1.3, 0.0, 0.0).extend(1.0);
        let ndc = clip.truncate() / clip.w;
        (
            ((ndc.x + 1.0) * 160.0).round() as u32,
            ((1.0 - ndc.y) * 120.0).round() as u32,
        )
    };
    assert_eq!(pixel(&img, quad_centre.0, quad_centre.1), 0xff8000);
    // The lit sphere is somewhere bluish, and never the unlit colour.
    let lit = pixel(&img, 80, 120);
    assert!(
        lit & 0xff > 0x20 && lit != 0xff8000,
        "sphere pixel 0x{lit:06x}"
    );
}

#[test]
fn custom_wgsl_program_draws() {
    let Some(mut r) = renderer() else { return };
    let mut scene = Scene::new();
    scene.world.spawn((Camera::default(),));
    let body = r#"
struct VertexOutput { @builtin(position) position: vec4<f32>, @location(0) @interpolate(flat) instance: u32 };
@vertex fn vs_main(input: VertexInput) -> VertexOutput {
    return VertexOutput(d3d9_pixel_center(clip_position(input.instance, input.position)), input.instance);
}
@fragment fn fs_main(input: VertexOutput) -> @location(0) vec4<f32> {
    return vec4<f32>(0.0, 1.0, 1.0, 1.0) * material_of(input.instance).emissive.x;
}
"#;
    let program = scene.programs.register_wgsl("cyan", body).unwrap();
    let quad = engine::primitives::grid(1, 1, 2.0, 2.0);
    let material = Material {
        emissive: Vec4::ONE,
        ..Default::default()
    };
    scene.world.spawn((
        Mesh::new(quad),
        material,
        Transform::from_translation(Vec3::new(0.0, 0.0, 0.5)),
        program,
    ));
    let img = r.render(&scene, 32, 32).unwrap();
    assert_eq!(pixel(&img, 16, 16), 0x00ffff);
    assert_ne!(program, ShaderProgram::FIXED_FUNCTION);
}

/// A scene with one quad drawn by a user program that writes `rgb` (WGSL literal).
fn solid_colour_scene(rgb: &str) -> Scene {
    let mut scene = Scene::new();
    scene.world.spawn((Camera::default(),));
    let body = format!(
        r#"
struct VertexOutput {{ @builtin(position) position: vec4<f32> }};
@vertex fn vs_main(input: VertexInput) -> VertexOutput {{
    return VertexOutput(d3d9_pixel_center(clip_position(input.instance, input.position)));
}}
@fragment fn fs_main(input: VertexOutput) -> @location(0) vec4<f32> {{
    return vec4<f32>({rgb}, 1.0);
}}
"#
    );
    let program = scene.programs.register_wgsl("solid", &body).unwrap();
    scene.world.spawn((
        Mesh::new(engine::primitives::grid(1, 1, 2.0, 2.0)),
        Transform::from_translation(Vec3::new(0.0, 0.0, 0.5)),
        program,
    ));
    scene
}

/// Regression: modules were cached by (ProgramId, variant), and ids are per scene, so the
/// second scene's program (the same id, other source) drew with the first one's shader.
#[test]
fn two_scenes_with_their_own_programs_on_one_renderer() {
    let Some(mut r) = renderer() else { return };
    let red = solid_colour_scene("1.0, 0.0, 0.0");
    let green = solid_colour_scene("0.0, 1.0, 0.0");
    for _ in 0..2 {
        assert_eq!(pixel(&r.render(&red, 32, 32).unwrap(), 16, 16), 0xff0000);
        assert_eq!(pixel(&r.render(&green, 32, 32).unwrap(), 16, 16), 0x00ff00);
    }
    // Equal programs share one module: a third scene with the red source adds none.
    let modules = r.shader_module_count();
    let red_again = solid_colour_scene("1.0, 0.0, 0.0");
    assert_eq!(
        pixel(&r.render(&red_again, 32, 32).unwrap(), 16, 16),
        0xff0000
    );
    assert_eq!(r.shader_module_count(), modules);
    // Dropping a scene lets its modules go: after frames of the red scene only, evicting
    // what the last frame did not use drops the green module.
    drop(green);
    assert_eq!(r.evict_unused_shaders(0), 1);
    assert_eq!(r.shader_module_count(), modules - 1);
    assert_eq!(pixel(&r.render(&red, 32, 32).unwrap(), 16, 16), 0xff0000);
}

#[test]
fn broken_wgsl_is_a_clear_error_with_its_line() {
    let mut scene = Scene::new();
    let body = "@vertex fn vs_main(input: VertexInput) -> @builtin(position) vec4<f32> {\n    return vec4<f32>(input.nope, 1.0);\n}\n@fragment fn fs_main() -> @location(0) vec4<f32> { return vec4<f32>(1.0); }\n";
    let err = scene
        .programs
        .register_wgsl("broken.wgsl", body)
        .unwrap_err();
    let text = err.to_string();
    assert!(text.contains("broken.wgsl"), "{text}");
    assert_eq!(err.line, 2, "{text}");
}

/// A user body of `ProgramKind::Lit` gets the engine's entry points (per vertex, per pixel,
/// probe, G-buffer). One that lights the mesh as it is draws exactly the unspecialised
/// fixed-function picture.
#[test]
fn a_user_lit_program_gets_the_engine_entry_points() {
    let Some(mut r) = renderer() else { return };
    let mut loaded = load_scene_file(root().join("assets/scenes/spot.ron")).unwrap();
    let fixed = r.render(&loaded.scene, 96, 72).unwrap();
    let body = "
fn object_surface(input: VertexInput) -> ObjectSurface {
    return ObjectSurface(input.position, input.normal);
}
fn probe_color1(input: VertexInput, s: ObjectSurface, l: LitVertex) -> vec4<f32> {
    return l.color1;
}
";
    let program = loaded
        .scene
        .programs
        .register("my_lit", engine::ProgramKind::Lit, body)
        .unwrap();
    let entities: Vec<hecs::Entity> = loaded
        .scene
        .world
        .query::<(hecs::Entity, &Mesh)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    for e in entities {
        loaded.scene.world.insert_one(e, program).unwrap();
    }
    r.options.specialisation = false; // a user program runs with every feature
    let mine = r.render(&loaded.scene, 96, 72).unwrap();
    r.options = Default::default();
    let unspecialised = {
        let mut s = load_scene_file(root().join("assets/scenes/spot.ron")).unwrap();
        s.scene.states.lighting_mode = loaded.scene.states.lighting_mode;
        let mut rr = engine::Renderer::new(r.gpu.clone());
        rr.options.specialisation = false;
        rr.render(&s.scene, 96, 72).unwrap()
    };
    assert_eq!(
        mine.as_raw(),
        unspecialised.as_raw(),
        "the fixed-function picture"
    );
    assert!(scene_tests::max_lsb_diff(&mine, &fixed, 4) <= 1);
    // per pixel and the G-buffer too
    loaded.scene.states.lighting_mode = engine::LightingMode::PerPixel;
    let g = r.gbuffer(&loaded.scene, 32, 24).unwrap();
    assert!(
        g.entity.iter().any(|e| e.is_some()),
        "the G-buffer sees the user program"
    );
}
