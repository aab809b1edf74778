//! Texture-coordinate generation and cube maps: GPU frame time of each generation mode and
//! of a cube lookup against a plain 2D lookup of set 0, on a sphere filling a 640x360
//! target (every pixel samples, trilinear), with the error of the vertex coordinates
//! against the f64 reference (`reference::texcoord`, read through the texture-coordinate
//! probe: max |gpu - f64| over the sphere's vertices).
//!
//! Timing as the textures bench: median of 30 frames, each timed until `device.poll`
//! reports the GPU finished, rows round-robin over 3 rounds, the median round kept.
//!
//! A second table: render-to-texture's cost per target size, on the security-camera
//! example (`engine/examples/security_camera.rs`, 640x480 main view), against the same
//! frame with nothing sampling the target (its view then neither prepared nor drawn).
//!
//! `cargo bench -p scene-tests --bench texcoords` (writes target/bench/texcoords.md).

#[path = "../../engine/examples/security_camera.rs"]
#[allow(dead_code)] // reason: only build_scene is used here
mod security_camera;

use engine::glam::{Mat4, Vec3};
use engine::reference::texcoord::texcoord_entity;
use engine::texture::{load_cube_faces, Texture};
use engine::{
    load_texture, Camera, Mesh, Renderer, SamplerStates, Scene, StageCoords, TexCoordGen,
    TextureTransform, Textures, TransformCount,
};
use scene_tests::{gpu_frame_ms, median, root};

const W: u32 = 640;
const H: u32 = 360;

fn scene(texture: &Texture, coords: StageCoords) -> (Scene, engine::hecs::Entity) {
    let mut scene = Scene::new();
    scene.states.lighting = false;
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 0.0, -2.2),
        Vec3::ZERO,
        Vec3::Y,
        60f32.to_radians(),
        0.1,
        100.0,
    ),));
    let mut t = Textures::single(texture.clone(), SamplerStates::trilinear());
    t.set_coords(0, coords);
    let e = scene
        .world
        .spawn((Mesh::new(engine::primitives::uv_sphere(1.0, 48, 96)), t));
    (scene, e)
}

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let tex = |name: &str| root().join("assets/textures").join(name);
    let flat = Texture::new(load_texture(&tex("tiles.png"), Default::default()).unwrap());
    let faces = ["px", "nx", "py", "ny", "pz", "nz"].map(|f| tex(&format!("sky_{f}.png")));
    let cube = Texture::new(
        load_cube_faces(&faces.each_ref().map(|p| p.as_path()), Default::default()).unwrap(),
    );
    // camera-space x, y in [-1, 1] -> u, v in [0, 1] (COUNT2)
    let half = Mat4::from_cols_array(&[
        0.5, 0.0, 0.0, 0.0, 0.0, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.0, 1.0,
    ]);
    let with = |generate, matrix: Mat4, count| StageCoords {
        generate,
        transform: TextureTransform::new(matrix, count),
    };
    use TexCoordGen::*;
    let rows: Vec<(&str, &Texture, StageCoords)> = vec![
        ("2D, set 0 (pass-through)", &flat, StageCoords::default()),
        (
            "2D, set 0, COUNT2 matrix",
            &flat,
            with(PassThru, half, TransformCount::Count2),
        ),
        (
            "2D, CAMERASPACENORMAL, COUNT2",
            &flat,
            with(CameraSpaceNormal, half, TransformCount::Count2),
        ),
        (
            "2D, CAMERASPACEPOSITION, COUNT2",
            &flat,
            with(CameraSpacePosition, half, TransformCount::Count2),
        ),
        (
            "2D, REFLECTIONVECTOR",
            &flat,
            with(
                CameraSpaceReflectionVector,
                Mat4::IDENTITY,
                TransformCount::Disable,
            ),
        ),
        (
            "2D, SPHEREMAP",
            &flat,
            with(SphereMap, Mat4::IDENTITY, TransformCount::Disable),
        ),
        (
            "2D, set 0, COUNT4 PROJECTED",
            &flat,
            StageCoords {
                generate: PassThru,
                transform: TextureTransform::new(Mat4::IDENTITY, TransformCount::Count4)
                    .projected(),
            },
        ),
        (
            "cube, REFLECTIONVECTOR",
            &cube,
            with(
                CameraSpaceReflectionVector,
                Mat4::IDENTITY,
                TransformCount::Disable,
            ),
        ),
        (
            "cube, REFLECTIONVECTOR, COUNT3 matrix",
            &cube,
            with(
                CameraSpaceReflectionVector,
                Mat4::from_rotation_y(0.7),
                TransformCount::Count3,
            ),
        ),
    ];
    let scenes: Vec<_> = rows.iter().map(|(_, t, c)| scene(t, *c)).collect();
    let mut times = vec![Vec::new(); rows.len()];
    for _round in 0..3 {
        for (i, (s, _)) in scenes.iter().enumerate() {
            times[i].push(gpu_frame_ms(&mut r, s, W, H));
        }
    }
    let mut report = scene_tests::BenchReport::default();
    let mut line = |s: String| report.line(s);
    line(format!("adapter: {}\n", r.gpu.describe()));
    line(format!(
        "uv sphere 48x96 filling {W}x{H}, trilinear, lighting off\n"
    ));
    line("| coordinates | GPU frame ms | vs 2D set 0 | max vertex coord err vs f64 |".into());
    line("|---|---|---|---|".into());
    let base = median(times[0].clone());
    for (i, (name, _, _)) in rows.iter().enumerate() {
        let ms = median(times[i].clone());
        let (s, e) = &scenes[i];
        let gpu = r.probe_texcoords(s, *e).unwrap();
        let reference = texcoord_entity(s, *e).unwrap();
        let err = gpu
            .iter()
            .zip(&reference)
            .map(|(g, f)| (g.color0.as_dvec4() - f[0]).abs().max_element())
            .fold(0.0, f64::max);
        line(format!(
            "| {name} | {ms:.3} | {:.2}x | {err:.2e} |",
            ms / base
        ));
    }
    line(String::new());
    line("security_camera example, main view 640x480\n".into());
    line("| render target | GPU frame ms | vs no target view |".into());
    line("|---|---|---|".into());
    let sizes = [
        None,
        Some((160, 120)),
        Some((320, 240)),
        Some((640, 480)),
        Some((1280, 960)),
    ];
    let scenes: Vec<Scene> = sizes.iter().map(|s| target_scene(*s)).collect();
    let mut times = vec![Vec::new(); sizes.len()];
    for _round in 0..3 {
        for (i, s) in scenes.iter().enumerate() {
            times[i].push(gpu_frame_ms(&mut r, s, 640, 480));
        }
    }
    let base = median(times[0].clone());
    for (i, size) in sizes.iter().enumerate() {
        let ms = median(times[i].clone());
        let name = size.map_or("none sampled (culled)".to_string(), |(w, h)| {
            format!("{w}x{h}")
        });
        line(format!("| {name} | {ms:.3} | {:.2}x |", ms / base));
    }
    report.save("texcoords.md");
}

/// The security-camera scene with a `size` target (None: the monitor samples nothing).
fn target_scene(size: Option<(u32, u32)>) -> Scene {
    let mut scene = security_camera::build_scene();
    let monitor = scene
        .world
        .query::<(engine::hecs::Entity, &Textures)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    let camera = scene
        .world
        .query::<(engine::hecs::Entity, &engine::RenderTarget)>()
        .iter()
        .map(|(e, _)| e)
        .next()
        .unwrap();
    match size {
        None => {
            scene.world.remove_one::<Textures>(monitor).unwrap();
        }
        Some((w, h)) => {
            let target = engine::RenderTarget::new(w, h).unwrap();
            let t = Textures::single(target.texture().clone(), SamplerStates::trilinear());
            scene.world.insert_one(monitor, t).unwrap();
            scene.world.insert_one(camera, target).unwrap();
        }
    }
    scene
}
