//! glTF import: handedness and winding conversion, node transforms, computed normals, and
//! clear errors for broken files.

use engine::glam::{Vec3, Vec4};
use engine::{
    load_gltf, load_scene_str, Camera, Light, LightKind, Material, Mesh, MeshData, Scene, Transform,
};
use scene_tests::{renderer, root};

#[path = "gltf/built.rs"]
mod built;
#[path = "gltf/malformed.rs"]
mod malformed;

fn cube_path() -> std::path::PathBuf {
    root().join("assets/meshes/cube.gltf")
}

fn lit_scene(mesh: MeshData, eye: Vec3) -> Scene {
    let mut scene = Scene::new();
    scene.world.spawn((Camera::look_at_perspective(
        eye,
        Vec3::ZERO,
        Vec3::Y,
        50f32.to_radians(),
        0.1,
        100.0,
    ),));
    scene.world.spawn((Light {
        kind: LightKind::Directional,
        diffuse: Vec4::ONE,
        direction: Vec3::new(-0.3, -0.5, 0.8),
        ..Default::default()
    },));
    scene.world.spawn((
        Mesh::new(mesh),
        Material {
            diffuse: Vec4::new(0.8, 0.7, 0.6, 1.0),
            ambient: Vec4::ONE,
            ..Default::default()
        },
        Transform::default(),
    ));
    scene.states.ambient = Vec4::splat(0.2);
    scene.states.color_vertex = false; // light the material, not the face colours
    scene
}

#[test]
fn gltf_cube_shows_the_same_faces_as_the_builtin_cube() {
    let Some(mut r) = renderer() else { return };
    for eye in [
        Vec3::new(2.0, 2.0, -3.0),
        Vec3::new(-2.5, -1.5, 2.0),
        Vec3::new(0.5, 3.0, 1.0),
    ] {
        let gltf = load_gltf(cube_path()).unwrap().merged();
        let a = r.render(&lit_scene(gltf, eye), 96, 96).unwrap();
        let b = r
            .render(&lit_scene(engine::primitives::cube(1.0), eye), 96, 96)
            .unwrap();
        // Same faces, same normals: only the diagonal split of each face may differ, which
        // cannot change flat-normal lighting, so the images agree to 1 LSB.
        let worst = scene_tests::max_lsb_diff(&a, &b, 3);
        let lit = a.pixels().filter(|p| p.0[0] > 10).count();
        println!("eye {eye}: max diff {worst} LSB, {lit} cube pixels");
        assert!(worst <= 1, "eye {eye}: {worst} LSB");
        assert!(lit > 500, "the cube is visible");
    }
}

#[test]
fn gltf_faces_keep_their_place_after_the_z_mirror() {
    let Some(mut r) = renderer() else { return };
    // glTF's viewer looks along -z at the +z face (red). The engine's camera looks along +z
    // from -z: after mirroring, it must see the same red face; +x (blue) stays at +x.
    for (eye, want) in [
        (Vec3::new(0.0, 0.0, -3.0), [255, 0, 0]),
        (Vec3::new(0.0, 0.0, 3.0), [0, 255, 0]),
        (Vec3::new(3.0, 0.0, 0.0), [0, 0, 255]),
        (Vec3::new(0.0, 3.0, 0.01), [255, 255, 255]),
    ] {
        let mut scene = lit_scene(load_gltf(cube_path()).unwrap().merged(), eye);
        scene.states.lighting = false;
        let img = r.render(&scene, 64, 64).unwrap();
        assert_eq!(img.get_pixel(32, 32).0[..3], want, "from {eye}");
    }
}

#[test]
fn glb_nodes_carry_transforms_and_get_computed_normals() {
    let model = load_gltf(root().join("assets/meshes/nodes.glb")).unwrap();
    assert_eq!(model.parts.len(), 2);
    let translations: Vec<Vec3> = model
        .parts
        .iter()
        .map(|p| p.world_from_object.w_axis.truncate())
        .collect();
    assert!(translations.contains(&Vec3::new(2.0, 0.0, 0.0)));
    assert!(
        translations.contains(&Vec3::new(2.0, 0.0, -3.0)),
        "child: z mirrored"
    );
    for part in &model.parts {
        assert!(!part.mesh.has_color1);
        for v in &part.mesh.vertices {
            // Each face has its own 4 vertices: the computed normal is the outward face normal.
            assert!((v.normal.length() - 1.0).abs() < 1e-6);
            assert!(v.normal.dot(v.position) > 0.0, "outward at {}", v.position);
            assert_eq!(v.normal.abs().max_element(), 1.0);
        }
    }
    let merged = model.merged();
    assert_eq!(merged.vertices.len(), 48);
    assert_eq!(merged.indices.len(), 72);
}

fn broken(name: &str, edit: impl Fn(&mut serde_json_lite::Doc)) -> std::path::PathBuf {
    let text = std::fs::read_to_string(cube_path()).unwrap();
    let mut doc = serde_json_lite::Doc(text);
    edit(&mut doc);
    let dir = std::env::temp_dir().join(format!("engine-gltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, doc.0).unwrap();
    path
}

/// Text edits on the generated cube file (no JSON crate needed for these few changes).
mod serde_json_lite {
    pub struct Doc(pub String);
    impl Doc {
        pub fn replace(&mut self, from: &str, to: &str) {
            assert!(self.0.contains(from), "{from} not in cube.gltf");
            self.0 = self.0.replacen(from, to, 1);
        }
    }
}

#[test]
fn broken_gltf_files_are_clear_errors() {
    let missing = root().join("assets/meshes/no-such-mesh.gltf");
    let e = load_gltf(&missing).unwrap_err().to_string();
    assert!(
        e.contains("no-such-mesh.gltf") && e.contains("cannot read"),
        "{e}"
    );

    let truncated = broken("truncated.gltf", |d| {
        d.replace(
            "\"byteLength\": 1032,\n   \"uri\"",
            "\"byteLength\": 9000,\n   \"uri\"",
        )
    });
    let e = load_gltf(&truncated).unwrap_err().to_string();
    assert!(
        e.contains("truncated.gltf") && e.contains("truncated"),
        "{e}"
    );

    let bad_accessor = broken("bad_accessor.gltf", |d| {
        d.replace("\"count\": 24", "\"count\": 2400")
    });
    let e = load_gltf(&bad_accessor).unwrap_err().to_string();
    assert!(
        e.contains("bad_accessor.gltf") && e.contains("accessor 0") && e.contains("buffer view"),
        "{e}"
    );

    let not_json = broken("not_json.gltf", |d| d.replace("{", "{{"));
    let e = load_gltf(&not_json).unwrap_err().to_string();
    assert!(
        e.contains("not_json.gltf") && e.contains("not valid glTF"),
        "{e}"
    );

    let points = broken("points.gltf", |d| {
        d.replace("\"indices\": 3", "\"indices\": 3, \"mode\": 0")
    });
    let e = load_gltf(&points).unwrap_err().to_string();
    assert!(e.contains("not supported"), "{e}");

    // Through a scene file: the error names the scene file, line and field.
    let scene = "(\n camera: LookAt(eye: (0, 0, -3), target: (0, 0, 0)),\n objects: [\n  (mesh: Gltf(path: \"nope.glb\")),\n ],\n)";
    let e = load_scene_str(scene, root().join("assets/scenes/x.ron"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("x.ron:4") && e.contains("objects[0].mesh") && e.contains("nope.glb"),
        "{e}"
    );
}
