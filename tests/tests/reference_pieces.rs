//! Small pieces of the f64 reference that the GPU comparisons reach only through minutes of
//! tests (`vertex_reference`, `per_pixel`), checked here against values worked by hand: the
//! camera-space position's divide by w, the default texture stages' colour sums, the
//! per-pixel normal's renormalisation, the attenuation and specular terms, and the matrices
//! that size a camera-relative vertex's f32 error. No GPU.

use engine::glam::{DMat4, DVec3, DVec4, Mat4, Quat, Vec3, Vec4};
use engine::reference::lighting::{light_to_view, RefVertex};
use engine::reference::EntityInputs;
use engine::reference::{
    gpu_matrices, light_pixel, pixel_color, textured_pixel_color, view_position,
};
use engine::{Camera, Light, Material, RenderStates, Scene, ShaderProgram, Transform};

fn close(a: DVec4, b: DVec4) -> bool {
    (a - b).abs().max_element() < 1e-12
}

/// `view_from_object * (p, 1)`, divided by w unless w is 0.
#[test]
fn the_camera_space_position_divides_by_w_unless_it_is_zero() {
    let p = DVec3::new(1.0, 2.0, 3.0);
    let cases = [
        (
            DMat4::from_translation(DVec3::new(5.0, 0.0, 0.0)),
            DVec3::new(6.0, 2.0, 3.0),
        ),
        // (2x, 2y, 2z, 2): w = 2 divides back to p
        (DMat4::from_diagonal(DVec4::splat(2.0)), p),
        // (x, y, z, 0): w = 0 leaves xyz as they are
        (DMat4::from_diagonal(DVec4::new(1.0, 1.0, 1.0, 0.0)), p),
    ];
    for (m, want) in cases {
        let got = view_position(&m, p);
        assert!(
            (got - want).abs().max_element() < 1e-12,
            "{m:?}: {got:?}, want {want:?}"
        );
    }
}

/// rgb = saturate(colour0 + colour1) with SPECULARENABLE, else colour0's; alpha colour0's.
#[test]
fn the_default_stages_add_the_specular_colour_and_saturate() {
    let (c0, c1) = (
        DVec4::new(0.5, 0.25, 1.0, 0.3),
        DVec4::new(0.25, 0.5, 0.5, 0.9),
    );
    assert!(close(
        pixel_color(c0, c1, true),
        DVec4::new(0.75, 0.75, 1.0, 0.3)
    ));
    assert!(close(pixel_color(c0, c1, false), c0));
}

/// MODULATE(TEXTURE, saturated diffuse), alpha the texel's, then + specular, saturated.
#[test]
fn the_textured_default_stages_modulate_then_add_the_specular_colour() {
    let c0 = DVec4::new(2.0, 0.5, 0.5, 0.7);
    let c1 = DVec4::new(0.1, 0.1, 0.1, 1.0);
    let texel = DVec4::new(0.5, 0.5, 0.25, 0.6);
    // diffuse saturated to (1, 0.5, 0.5); times the texel (0.5, 0.25, 0.125); + 0.1
    let want = DVec4::new(0.6, 0.35, 0.225, 0.6);
    assert!(close(textured_pixel_color(c0, c1, texel, true), want));
    let unlit = DVec4::new(0.5, 0.25, 0.125, 0.6);
    assert!(close(textured_pixel_color(c0, c1, texel, false), unlit));
}

/// Per-pixel lighting renormalises the interpolated normal to the interpolated length of
/// the vertex normals: a directional light straight at a surface facing the camera
/// (N.L = 1 for a unit normal) gives diffuse 0.5 x 0.8 with an interpolated length 0.8,
/// whatever the length of the interpolated normal itself (here 0.5).
#[test]
fn per_pixel_lighting_takes_the_interpolated_normal_length() {
    let light = Light::directional(Vec3::Z, Vec4::ONE);
    let inputs = EntityInputs {
        program: ShaderProgram::FIXED_FUNCTION,
        material: Material {
            diffuse: Vec4::new(0.5, 0.5, 0.5, 1.0),
            ..Material::default()
        },
        lights: vec![light_to_view(&light, &DMat4::IDENTITY)],
        vertices: Vec::new(),
    };
    let vertex = RefVertex {
        position: DVec3::new(0.0, 0.0, 5.0),
        normal: DVec3::new(0.0, 0.0, -0.5),
        color1: DVec4::ONE,
        color2: DVec4::ZERO,
        has_color1: false,
        has_color2: false,
    };
    let (c0, _) = light_pixel(&inputs, &RenderStates::default(), &vertex, 0.8);
    assert!(close(c0, DVec4::new(0.4, 0.4, 0.4, 1.0)), "{c0:?}");
}

/// D3D9's fixed-function vertex stage runs for the built-in fixed-function program and for
/// a pixel shader registered without a vertex shader; the other built-ins (the unlit
/// program, the ripple and the lit water) have their own vertex code.
#[test]
fn the_fixed_function_vertex_stage_runs_for_the_built_in_and_pixel_shader_only_programs() {
    use engine::program_library::PsSource;
    use engine::reference::fixed_function_vertex;
    let mut scene = engine::Scene::new();
    let ps = PsSource {
        text: "ps_1_1\nmov r0, v0\n",
        constants: &[[0.0; 4]; 8],
    };
    let ps_only = scene
        .programs
        .register_assembly("ps only", None, Some(ps))
        .unwrap();
    for (program, want) in [
        (ShaderProgram::FIXED_FUNCTION, true),
        (ps_only, true),
        (ShaderProgram::UNLIT, false),
        (ShaderProgram::RIPPLE, false),
        (ShaderProgram::WATER, false),
    ] {
        assert_eq!(fixed_function_vertex(&scene, program), want, "{program:?}");
    }
    let water = scene.programs.get(ShaderProgram::WATER.0).unwrap();
    assert_eq!(
        water.kind,
        engine::ProgramKind::Lit,
        "the lit water is a Lit program"
    );
}

/// Attenuation 1 / (att0 + att1 d + att2 d^2) for d <= range, 0 beyond; a denominator
/// below f32's smallest normal gives FLT_MAX (the shader's guard against 1/0), one at
/// exactly that value its reciprocal.
#[test]
fn attenuation_matches_hand_worked_values() {
    use engine::reference::lighting::attenuation;
    let min = f64::from(f32::MIN_POSITIVE);
    let point = |att: [f32; 3]| {
        light_to_view(
            &Light::point(Vec3::ZERO, Vec4::ONE, 2.0, att),
            &DMat4::IDENTITY,
        )
    };
    let sun = light_to_view(&Light::directional(Vec3::Z, Vec4::ONE), &DMat4::IDENTITY);
    assert_eq!(attenuation(&sun, 1e30), 1.0);
    assert_eq!(attenuation(&point([1.0, 0.5, 0.25]), 2.0), 1.0 / 3.0);
    assert_eq!(attenuation(&point([1.0, 0.5, 0.25]), 2.0001), 0.0);
    assert_eq!(
        attenuation(&point([f32::MIN_POSITIVE, 0.0, 0.0]), 1.0),
        1.0 / min
    );
    assert_eq!(
        attenuation(&point([0.0, 0.0, 0.0]), 1.0),
        f64::from(f32::MAX)
    );
}

/// Colour1 of a vertex at (0, 0, 5) with `normal`, lit by `light` given a white specular
/// colour, on a white specular material of `power` (non-local viewer).
fn specular_colour(light: Light, power: f32, enable: bool, normal: DVec3) -> DVec4 {
    use engine::reference::lighting::light_vertex;
    let material = Material {
        specular: Vec4::ONE,
        power,
        ..Material::default()
    };
    let light = Light {
        specular: Vec4::ONE,
        ..light
    };
    let states = RenderStates {
        specular_enable: enable,
        local_viewer: false,
        ..RenderStates::default()
    };
    let vertex = RefVertex {
        position: DVec3::new(0.0, 0.0, 5.0),
        normal,
        color1: DVec4::ONE,
        color2: DVec4::ONE,
        has_color1: false,
        has_color2: false,
    };
    let lights = [light_to_view(&light, &DMat4::IDENTITY)];
    light_vertex(&vertex, &material, &states, &lights).1
}

/// The specular term by hand (non-local viewer, so H = normalize(L + (0, 0, -1))): off
/// without SPECULARENABLE; none where N.L = 0 even though N.H > 0; none where N.H = 0
/// even with power 0 (where pow(0, 0) would be 1); full where N = L = H.
#[test]
fn the_specular_term_is_gated_by_specularenable_n_dot_l_and_n_dot_h() {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    // (SPECULARENABLE, power, normal, light direction (L = -direction), colour1's rgb)
    for (enable, power, normal, direction, want) in [
        (true, 2.0, DVec3::NEG_Z, Vec3::Z, 1.0),
        (false, 2.0, DVec3::NEG_Z, Vec3::Z, 0.0),
        // L = +x: N.L = 0, N.H = 1/sqrt 2
        (true, 2.0, DVec3::NEG_Z, Vec3::NEG_X, 0.0),
        // N = (1, 0, 1)/sqrt 2, L = +x: N.L = 1/sqrt 2, H = (1, 0, -1)/sqrt 2, N.H = 0
        (true, 0.0, DVec3::new(s, 0.0, s), Vec3::NEG_X, 0.0),
    ] {
        let light = Light::directional(direction, Vec4::ZERO);
        let c1 = specular_colour(light, power, enable, normal);
        assert!(
            (c1.truncate() - DVec3::splat(want)).abs().max_element() < 1e-12,
            "SPECULARENABLE {enable}, power {power}, N {normal:?}, direction {direction:?}: {c1:?}"
        );
    }
}

/// The specular term carries the light's attenuation: a point light 5 away on the axis
/// with att0 = 2 (scale 1/2) straight at a surface facing the camera (N.H = 1): 0.5.
#[test]
fn the_specular_term_is_attenuated() {
    let light = Light::point(Vec3::ZERO, Vec4::ZERO, 10.0, [2.0, 0.0, 0.0]);
    let c1 = specular_colour(light, 3.0, true, DVec3::NEG_Z);
    assert!(close(c1, DVec4::new(0.5, 0.5, 0.5, 0.5)), "{c1:?}");
}

/// The matrices that size a vertex's f32 error (`gpu_matrices`) are the ones the GPU path
/// applies: for a camera 3,000 units out, the view and world relative to the render origin
/// (the 1,024-unit corner nearest the eye, here (3072, 0, -2048)), whose product is the f64
/// view * world to f32 rounding (translations ~1e2 then, so ~1e-5); for a non-rigid view,
/// the CPU's f32 product view * world (its translation 2 R eye, ~7e3, so ~1e-3) and an
/// identity view. 1e-2 holds both; the mutants this guards are off by 71 and 6,144.
#[test]
fn the_gpu_matrices_are_relative_to_the_render_origin_and_multiply_to_the_view() {
    let eye = Vec3::new(3000.5, 10.0, -2000.0);
    let world = Mat4::from_scale_rotation_translation(
        Vec3::new(2.0, 1.0, 0.5),
        Quat::from_rotation_y(0.3),
        Vec3::new(3001.0, 0.0, -1990.0),
    );
    let rigid = Camera::look_at_perspective(eye, eye + Vec3::Z, Vec3::Y, 1.0, 0.1, 100.0);
    let mut non_rigid = rigid;
    non_rigid.view_from_world = Mat4::from_scale(Vec3::splat(2.0)) * rigid.view_from_world;
    for (camera, relative) in [(rigid, true), (non_rigid, false)] {
        let mut scene = Scene::new();
        scene.world.spawn((camera,));
        let e = scene.world.spawn((Transform {
            world_from_object: world,
        },));
        let m = gpu_matrices(&scene, e).expect("a camera");
        let want = camera.view_from_world_f64() * world.as_dmat4();
        let got = m.frame_view * m.instance;
        let err = (got - want)
            .to_cols_array()
            .iter()
            .map(|d| d.abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-2, "relative {relative}: product off by {err}");
        if relative {
            let t = m.instance.w_axis.truncate();
            assert_eq!(t, DVec3::new(3001.0 - 3072.0, 0.0, -1990.0 + 2048.0));
        } else {
            assert_eq!(m.frame_view, DMat4::IDENTITY);
            assert_eq!(m.world, world.as_dmat4());
        }
    }
}
