//! Whole glTF scenes (`engine::load_gltf_scene`): a Blender-style file with a textured
//! quad, a camera, a point and a spot light renders exactly (0 LSB) as the same scene
//! written by hand with the documented D3D9 mapping (z mirrored, cones doubled, falloff 2,
//! att2 = 1, colour x intensity); the asymmetric texture shows glTF's UV origin is D3D9's;
//! broken files are errors naming the element.

use engine::glam::{Mat4, Quat, Vec2, Vec3, Vec4};
use engine::texture::Texture;
use engine::{
    load_gltf_scene, Camera, Light, LightKind, Material, Mesh, MeshData, Projection, SamplerStates,
    Scene, TextureAddress, TextureFilter, Textures, Transform, Vertex,
};
use scene_tests::renderer;

/// The 2x2 texture: red, green / blue, white (rows from the top).
const TEXELS: [u8; 16] = [
    255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
];

fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// The quad's buffer: 4 positions, 4 normals, 4 texcoords (f32), 6 u16 indices.
fn quad_buffer() -> Vec<u8> {
    let mut b = Vec::new();
    for p in [
        [-1.0f32, -1.0, 0.0],
        [1.0, -1.0, 0.0],
        [1.0, 1.0, 0.0],
        [-1.0, 1.0, 0.0],
    ] {
        b.extend(p.iter().flat_map(|x| x.to_le_bytes()));
    }
    for _ in 0..4 {
        b.extend([0.0f32, 0.0, 1.0].iter().flat_map(|x| x.to_le_bytes()));
    }
    for t in [[0.0f32, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]] {
        b.extend(t.iter().flat_map(|x| x.to_le_bytes()));
    }
    for i in [0u16, 1, 2, 0, 2, 3] {
        b.extend(i.to_le_bytes());
    }
    b
}

/// The glTF JSON; `image` is the image's `uri`, `extra` more root members.
fn gltf_json(image: &str, extra: &str, sampler: &str) -> String {
    let buffer = base64(&quad_buffer());
    format!(
        r#"{{
  "asset": {{"version": "2.0", "generator": "Blender-style test"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  {extra}
  "extensions": {{"KHR_lights_punctual": {{"lights": [
    {{"type": "point", "color": [1.0, 0.9, 0.8], "intensity": 5.0, "range": 20.0}},
    {{"type": "spot", "color": [0.6, 0.7, 1.0], "intensity": 8.0,
      "spot": {{"innerConeAngle": 0.3, "outerConeAngle": 0.6}}}}
  ]}}}},
  "scene": 0,
  "scenes": [{{"nodes": [0, 1, 2, 3]}}],
  "nodes": [
    {{"name": "Quad", "mesh": 0}},
    {{"name": "Camera", "camera": 0, "translation": [0.0, 0.0, 5.0]}},
    {{"name": "Point", "translation": [1.0, 2.0, 3.0], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "Spot", "translation": [0.0, 3.0, 0.5], "rotation": [-0.70710678, 0.0, 0.0, 0.70710678],
      "extensions": {{"KHR_lights_punctual": {{"light": 1}}}}}}
  ],
  "cameras": [{{"type": "perspective", "perspective": {{"yfov": 0.8, "znear": 0.1, "zfar": 100.0}}}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}}, "indices": 3, "material": 0}}]}}],
  "materials": [{{"pbrMetallicRoughness": {{"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "baseColorTexture": {{"index": 0}}}}}}],
  "textures": [{{"source": 0, "sampler": 0}}],
  "samplers": [{sampler}],
  "images": [{{"uri": "{image}"}}],
  "buffers": [{{"byteLength": 140, "uri": "data:application/octet-stream;base64,{buffer}"}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": 48}},
    {{"buffer": 0, "byteOffset": 48, "byteLength": 48}},
    {{"buffer": 0, "byteOffset": 96, "byteLength": 32}},
    {{"buffer": 0, "byteOffset": 128, "byteLength": 12}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"}},
    {{"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"}},
    {{"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}}
  ]
}}"#
    )
}

const NEAREST_CLAMP: &str =
    r#"{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}"#;

fn png_bytes() -> Vec<u8> {
    let img = image::RgbaImage::from_raw(2, 2, TEXELS.to_vec()).unwrap();
    engine::image_io::encode_png(&img).unwrap()
}

fn write_file(name: &str, json: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("gltf-scene-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("tex.png"), png_bytes()).unwrap();
    let path = dir.join("scene.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

/// The same scene by hand, with the documented mapping.
fn by_hand() -> Scene {
    let mut scene = Scene::new();
    scene.world.spawn((Camera {
        view_from_world: Mat4::from_translation(Vec3::new(0.0, 0.0, -5.0)).inverse(),
        origin: engine::glam::DVec3::ZERO,
        projection: Projection::Perspective {
            fov_y: 0.8,
            near: 0.1,
            far: 100.0,
        },
    },));
    scene.world.spawn((Light {
        kind: LightKind::Point,
        diffuse: Vec4::new(5.0, 4.5, 4.0, 1.0),
        specular: Vec4::new(5.0, 4.5, 4.0, 1.0),
        position: Vec3::new(1.0, 2.0, -3.0),
        direction: Vec3::Z,
        range: 20.0,
        attenuation2: 1.0,
        ..Default::default()
    },));
    let spot_colour = Vec3::new(0.6, 0.7, 1.0) * 8.0;
    // the JSON's 0.70710678 is this f32
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let rotation = Quat::from_xyzw(-h, 0.0, 0.0, h);
    let mirror = Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0));
    let world =
        mirror * Mat4::from_rotation_translation(rotation, Vec3::new(0.0, 3.0, 0.5)) * mirror;
    scene.world.spawn((Light {
        kind: LightKind::Spot,
        diffuse: spot_colour.extend(1.0),
        specular: spot_colour.extend(1.0),
        position: world.transform_point3(Vec3::ZERO),
        direction: world.transform_vector3(Vec3::Z).normalize(),
        range: f32::MAX,
        attenuation2: 1.0,
        theta: 0.6,
        phi: 1.2,
        falloff: 2.0,
        ..Default::default()
    },));
    // z mirrored (normals face -z) and each triangle's winding reversed
    let v = |x: f32, y: f32, u: f32, tv: f32| Vertex {
        texcoord: Vec2::new(u, tv),
        ..Vertex::new(Vec3::new(x, y, 0.0), Vec3::new(0.0, 0.0, -1.0))
    };
    let vertices = vec![
        v(-1.0, -1.0, 0.0, 1.0),
        v(1.0, -1.0, 1.0, 1.0),
        v(1.0, 1.0, 1.0, 0.0),
        v(-1.0, 1.0, 0.0, 0.0),
    ];
    let mesh = MeshData::new(vertices, vec![0, 2, 1, 0, 3, 2], false, false);
    let states = SamplerStates {
        mag_filter: TextureFilter::Point,
        min_filter: TextureFilter::Point,
        mip_filter: TextureFilter::None,
        ..SamplerStates::default()
    }
    .with_address(TextureAddress::Clamp);
    let mut s = states;
    s.address_w = TextureAddress::Wrap;
    let texture = Texture::from_rgba8(2, 2, TEXELS.to_vec()).unwrap();
    scene.world.spawn((
        Mesh::new(mesh),
        Transform::default(),
        Material {
            diffuse: Vec4::ONE,
            ambient: Vec4::ONE,
            emissive: Vec4::new(0.0, 0.0, 0.0, 1.0),
            ..Default::default()
        },
        Textures::single(texture, s),
    ));
    scene
}

#[test]
fn a_blender_style_scene_renders_as_the_same_scene_by_hand() {
    let Some(mut r) = renderer() else { return };
    let path = write_file("ok", &gltf_json("tex.png", "", NEAREST_CLAMP));
    let imported = load_gltf_scene(&path).unwrap();
    assert_eq!(
        (
            imported.objects.len(),
            imported.cameras.len(),
            imported.lights.len()
        ),
        (1, 1, 2)
    );
    let mut scene = Scene::new();
    imported.spawn(&mut scene.world);
    let a = r.render(&scene, 160, 120).unwrap();
    let b = r.render(&by_hand(), 160, 120).unwrap();
    assert_eq!(
        scene_tests::max_lsb_diff(&a, &b, 4),
        0,
        "imported and hand-built differ"
    );
    // glTF's UV origin is the image's top left: the quad's top-left quarter shows texel
    // (0, 0), red (lit, so a shade of it)
    let p = a.get_pixel(60, 40).0;
    assert!(p[0] > 2 * p[1].max(p[2]) && p[0] > 20, "top left {p:?}");
    let p = a.get_pixel(100, 80).0;
    assert!(
        p[0] > 20 && p[1] > 20 && p[2] > 20,
        "bottom right (white) {p:?}"
    );
}

#[test]
fn a_data_uri_image_loads_like_the_file() {
    let uri = format!("data:image/png;base64,{}", base64(&png_bytes()));
    let path = write_file("data", &gltf_json(&uri, "", NEAREST_CLAMP));
    let scene = load_gltf_scene(&path).unwrap();
    let t = scene.objects[0].textures.as_ref().unwrap().stages[0]
        .as_ref()
        .unwrap();
    assert_eq!(t.texture.levels[0].data, TEXELS.to_vec());
}

#[test]
fn broken_scenes_are_located_errors() {
    let e = load_gltf_scene(write_file(
        "missing",
        &gltf_json("nope.png", "", NEAREST_CLAMP),
    ))
    .unwrap_err();
    assert!(
        e.to_string().contains("image 0") && e.to_string().contains("nope.png"),
        "{e}"
    );
    let bad_sampler = r#"{"magFilter": 1234}"#;
    let e = load_gltf_scene(write_file(
        "sampler",
        &gltf_json("tex.png", "", bad_sampler),
    ))
    .unwrap_err();
    assert!(e.to_string().contains("not valid glTF"), "{e}");
    let required = r#""extensionsRequired": ["KHR_draco_mesh_compression"],"#;
    let e = load_gltf_scene(write_file(
        "required",
        &gltf_json("tex.png", required, NEAREST_CLAMP),
    ))
    .unwrap_err();
    assert!(e.to_string().contains("KHR_draco_mesh_compression"), "{e}");
}

/// `Gltf(path, scene: true)` in a scene file spawns the whole scene (the example
/// `assets/scenes/gltf_scene.ron`); a camera the scene file gives overrides the glTF's,
/// and the object's transform moves everything.
#[test]
fn scene_files_spawn_whole_gltf_scenes_and_may_override_the_camera() {
    let root = scene_tests::root();
    let file = root.join("assets/scenes/gltf_scene.ron");
    let loaded = engine::load_scene_file(&file).unwrap();
    let world = &loaded.scene.world;
    let count = |n: usize| n;
    assert_eq!(count(world.query::<&Camera>().iter().count()), 1);
    assert_eq!(world.query::<&Light>().iter().count(), 3);
    assert_eq!(world.query::<&Mesh>().iter().count(), 2);
    let gltf_camera = Camera::active(world).unwrap();
    let text = std::fs::read_to_string(&file).unwrap().replace(
        "objects: [",
        "camera: LookAt(eye: (0.0, 5.0, -8.0), target: (0.0, 0.0, 0.0)),\n    objects: [",
    );
    let overridden = engine::load_scene_str(&text, &file).unwrap().scene;
    let active = Camera::active(&overridden.world).unwrap();
    assert_ne!(
        active.view_matrix(),
        gltf_camera.view_matrix(),
        "the file's camera is active"
    );
    let moved = std::fs::read_to_string(&file).unwrap().replace(
        "scene: true)",
        "scene: true), transform: Trs(translation: (10.0, 0.0, 0.0))",
    );
    let moved = engine::load_scene_str(&moved, &file).unwrap().scene;
    let lights: Vec<Vec3> = moved
        .world
        .query::<&Light>()
        .iter()
        .map(|l| l.position)
        .collect();
    assert!(
        lights.iter().any(|p| (p.x - 12.0).abs() < 1e-5),
        "{lights:?}"
    );
}

/// An image in a buffer view (how .glb files embed them) loads like the file, and an
/// orthographic camera's `ymag` is half the view height.
#[test]
fn buffer_view_images_and_orthographic_cameras() {
    let mut buffer = quad_buffer();
    let png = png_bytes();
    let image_offset = buffer.len();
    buffer.extend(&png);
    let json = gltf_json("tex.png", "", NEAREST_CLAMP)
        .replace(
            r#""images": [{"uri": "tex.png"}]"#,
            r#""images": [{"bufferView": 4, "mimeType": "image/png"}]"#,
        )
        .replace(
            &format!(r#""byteLength": 140, "uri": "data:application/octet-stream;base64,{}""#, base64(&quad_buffer())),
            &format!(r#""byteLength": {}, "uri": "data:application/octet-stream;base64,{}""#, buffer.len(), base64(&buffer)),
        )
        .replace(
            r#"{"buffer": 0, "byteOffset": 128, "byteLength": 12}"#,
            &format!(
                r#"{{"buffer": 0, "byteOffset": 128, "byteLength": 12}}, {{"buffer": 0, "byteOffset": {image_offset}, "byteLength": {}}}"#,
                png.len()
            ),
        )
        .replace(
            r#"{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100.0}}"#,
            r#"{"type": "orthographic", "orthographic": {"xmag": 2.0, "ymag": 1.5, "znear": 0.1, "zfar": 50.0}}"#,
        );
    assert!(json.contains(r#""bufferView": 4"#) && json.contains("orthographic"));
    let scene = load_gltf_scene(write_file("view", &json)).unwrap();
    let t = scene.objects[0].textures.as_ref().unwrap().stages[0]
        .as_ref()
        .unwrap();
    assert_eq!(t.texture.levels[0].data, TEXELS.to_vec());
    assert_eq!(
        scene.cameras[0].projection,
        Projection::Orthographic {
            height: 3.0,
            near: 0.1,
            far: 50.0
        }
    );
}

#[test]
fn an_emissive_texture_is_added_by_the_texture_stages() {
    use engine::{ArgSource, TextureArg, TextureOp};
    let with = |emissive: &str| {
        let json = gltf_json("tex.png", "", NEAREST_CLAMP).replace(
            r#""baseColorTexture": {"index": 0}}}"#,
            &format!(r#""baseColorTexture": {{"index": 0}}}}, "emissiveTexture": {{"index": 0}}, {emissive}}}"#),
        );
        load_gltf_scene(write_file("emissive", &json)).unwrap()
    };
    // emissive <= 1: MULTIPLYADD(CURRENT, TEXTURE, CONSTANT = emissive), no material emissive
    let scene = with(r#""emissiveFactor": [0.5, 0.25, 1.0]"#);
    let o = &scene.objects[0];
    assert_eq!(o.material.emissive.truncate(), Vec3::ZERO);
    let t = o.textures.as_ref().unwrap();
    assert!(t.stages[1].is_some(), "the emissive texture is stage 1");
    let s1 = t.ops.0[1];
    assert_eq!(s1.color_op, TextureOp::MultiplyAdd);
    assert_eq!(
        s1.color_args,
        [ArgSource::Current, ArgSource::Texture, ArgSource::Constant].map(TextureArg::new)
    );
    assert_eq!(s1.constant, Vec4::new(0.5, 0.25, 1.0, 1.0));
    // a channel above 1 (emissive strength 3): MODULATE4X by emissive / 4 into TEMP, then ADD
    let scene = with(
        r#""emissiveFactor": [1.0, 0.5, 0.0], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 3.0}}"#,
    );
    let t = scene.objects[0].textures.as_ref().unwrap();
    assert_eq!(t.ops.0[1].color_op, TextureOp::Modulate4x);
    assert_eq!(t.ops.0[1].constant, Vec4::new(0.75, 0.375, 0.0, 1.0));
    assert_eq!(t.ops.0[1].result, engine::ResultArg::Temp);
    assert_eq!(t.ops.0[2].color_op, TextureOp::Add);
    assert_eq!(t.ops.0[2].color_args[2], TextureArg::new(ArgSource::Temp));
}
