//! Pre-transformed (`D3DFVF_XYZRHW`) meshes beside ordinary ones: screen-space vertices are
//! neither transformed, lit nor frustum culled, in every lighting mode and with the
//! specialised or the run-time shader, and match the f64 raster within 1 LSB; a program
//! that is not lit refuses them with a clear error.

use engine::glam::{Vec3, Vec4};
use engine::{
    Camera, Light, LightingMode, Material, Mesh, MeshData, PretransformedVertex, Projection,
    RenderError, Scene, ShaderProgram,
};
use scene_tests::renderer;

const W: u32 = 160;
const H: u32 = 120;

/// A screen triangle with a colour gradient, rhw 1 to 0.25 (perspective-correct colours),
/// specular from a separate stream.
fn screen_triangle() -> Mesh {
    let v = |x: f32, y: f32, rhw: f32, c: Vec4| PretransformedVertex {
        position: Vec4::new(x, y, 0.5, rhw),
        color1: c,
        color2: Vec4::new(0.2, 0.1, 0.0, 1.0),
        ..Default::default()
    };
    let vertices = [
        v(10.0, 10.0, 1.0, Vec4::new(1.0, 0.0, 0.0, 1.0)),
        v(150.0, 30.0, 0.25, Vec4::new(0.0, 1.0, 0.0, 1.0)),
        v(40.0, 110.0, 0.5, Vec4::new(0.0, 0.0, 1.5, 1.0)),
    ];
    Mesh::new(MeshData::pretransformed(
        &vertices,
        vec![0, 1, 2],
        true,
        true,
    ))
}

/// A lit scene (a directional light, specular on) whose camera looks away from the origin,
/// with an ordinary cube behind the camera and the screen triangle.
fn scene(mode: LightingMode) -> Scene {
    let mut s = Scene::new();
    s.states.lighting_mode = mode;
    s.states.specular_enable = true;
    s.states.cull_mode = engine::CullMode::None;
    s.world.spawn((Camera::look_at(
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::new(0.0, 0.0, 10.0),
        Vec3::Y,
        Projection::Perspective {
            fov_y: 1.0,
            near: 0.5,
            far: 100.0,
        },
    ),));
    s.world
        .spawn((Light::directional(Vec3::new(0.0, 0.0, 1.0), Vec4::ONE),));
    s.world.spawn((
        Mesh::new(engine::primitives::cube(1.0)),
        Material::default(),
    ));
    s.world.spawn((screen_triangle(), Material::default()));
    s
}

#[test]
fn pretransformed_vertices_skip_transform_lighting_and_culling() {
    let Some(mut r) = renderer() else { return };
    for mode in [LightingMode::PerVertex, LightingMode::PerPixel] {
        for specialise in [true, false] {
            r.options.specialisation = specialise;
            let s = scene(mode);
            let img = r.render(&s, W, H).unwrap();
            let case = format!("{mode:?}, specialised {specialise}");
            // the cube behind the camera is culled, the screen triangle is not
            assert_eq!(r.stats().frustum_culled, 1, "{case}");
            assert_eq!(r.stats().instances, 1, "{case}");
            let diff = scene_tests::raster::rasterize(&s, W as usize, H as usize).compare(&img);
            assert!(
                diff.compared > 4000 && diff.max_lsb <= 1,
                "{case}: {diff:?}"
            );
            // unlit: the diffuse vertex colour at the first corner, saturated
            let p = img.get_pixel(12, 12).0;
            assert!(p[0] > 230 && p[1] < 40 && p[2] < 40, "{case}: {p:?}");
        }
    }
}

#[test]
fn a_program_that_is_not_lit_refuses_pretransformed_meshes() {
    let Some(mut r) = renderer() else { return };
    let mut s = scene(LightingMode::PerVertex);
    s.world.spawn((screen_triangle(), ShaderProgram::UNLIT));
    match r.render(&s, W, H) {
        Err(e @ RenderError::PretransformedProgram(_)) => {
            let shown = e.to_string();
            assert!(
                shown.contains("pre-transformed") && shown.contains("lit"),
                "{shown}"
            );
        }
        other => panic!("expected PretransformedProgram, got {other:?}"),
    }
}
