//! The scene file format is the components' own serde form: full blocks round-trip to the
//! components built in Rust, unknown fields and cross-field errors are located.

use glam::{Vec2, Vec3, Vec4};

use super::locate::{line_col, Locator, Step};
use super::{load_scene_str, LoadedScene, SceneError};
use crate::light::{Light, LightKind};
use crate::material::{Material, MaterialSource};
use crate::render_states::{CompareFunc, CullMode, LightingMode, RenderStates, ShadeMode};
use crate::water::{WaterWaves, WaveSource};

fn load(src: &str) -> LoadedScene {
    load_scene_str(src, "t.ron").unwrap_or_else(|e| panic!("{e}\n{src}"))
}

fn err(src: &str) -> SceneError {
    match load_scene_str(src, "t.ron") {
        Ok(_) => panic!("scene should not load:\n{src}"),
        Err(e) => e,
    }
}

/// The components of type `T` in spawn order.
fn all<T: hecs::Component + Copy>(loaded: &LoadedScene) -> Vec<T> {
    let mut found: Vec<(hecs::Entity, T)> = loaded
        .scene
        .world
        .query::<(hecs::Entity, &T)>()
        .iter()
        .map(|(e, c)| (e, *c))
        .collect();
    found.sort_by_key(|(e, _)| e.id());
    found.into_iter().map(|(_, c)| c).collect()
}

/// A light with every field away from its default.
fn full_light() -> Light {
    Light {
        kind: LightKind::Spot,
        diffuse: Vec4::new(0.5, 0.25, 0.125, 0.75),
        specular: Vec4::new(1.0, 0.5, 0.0, 1.0),
        ambient: Vec4::new(0.1, 0.2, 0.3, 0.4),
        position: Vec3::new(1.0, -2.0, 3.5),
        direction: Vec3::new(0.0, -1.0, 0.25),
        range: 20.0,
        falloff: 1.5,
        attenuation0: 0.5,
        attenuation1: 0.1,
        attenuation2: 0.01,
        theta: 0.5,
        phi: 1.1,
        casts_shadows: true,
    }
}

const FULL_LIGHT: &str = "(kind: Spot, diffuse: (0.5, 0.25, 0.125, 0.75),
    specular: (1.0, 0.5, 0.0, 1.0), ambient: (0.1, 0.2, 0.3, 0.4),
    position: (1.0, -2.0, 3.5), direction: (0.0, -1.0, 0.25), range: 20.0, falloff: 1.5,
    attenuation0: 0.5, attenuation1: 0.1, attenuation2: 0.01, theta: 0.5, phi: 1.1,
    casts_shadows: true)";

/// Render states with every field away from its default.
fn full_states() -> RenderStates {
    RenderStates {
        lighting: false,
        ambient: Vec4::new(0.05, 0.1, 0.15, 1.0),
        specular_enable: true,
        local_viewer: false,
        color_vertex: false,
        normalize_normals: true,
        diffuse_source: MaterialSource::Material,
        specular_source: MaterialSource::Color1,
        ambient_source: MaterialSource::Color2,
        emissive_source: MaterialSource::Color1,
        cull_mode: CullMode::Cw,
        z_enable: false,
        z_write: false,
        z_func: CompareFunc::Greater,
        shade_mode: ShadeMode::Flat,
        lighting_mode: LightingMode::PerPixel,
        texture_factor: Vec4::new(0.25, 0.5, 0.75, 0.125),
        fog_enable: true,
        fog_color: Vec4::new(0.1, 0.2, 0.3, 1.0),
        fog_vertex_mode: crate::fog::FogMode::Exp,
        fog_table_mode: crate::fog::FogMode::Linear,
        fog_start: 2.0,
        fog_end: 40.0,
        fog_density: 0.05,
        range_fog_enable: true,
        sort_blended: true,
        points: crate::points::PointStates {
            size: 8.0,
            size_min: 2.0,
            size_max: 32.0,
            sprite_enable: true,
            scale_enable: true,
            scale_a: 0.5,
            scale_b: 0.25,
            scale_c: 0.125,
        },
        shadows: crate::shadow::ShadowSettings {
            map_size: 2048,
            depth_bias: 0.001,
            normal_offset: 2.0,
            filter: crate::shadow::ShadowFilter::Pcf { size: 5 },
        },
    }
}

const FULL_STATES: &str = "(lighting: false, ambient: (0.05, 0.1, 0.15, 1.0),
    specular_enable: true, local_viewer: false, color_vertex: false, normalize_normals: true,
    diffuse_source: Material, specular_source: Color1, ambient_source: Color2,
    emissive_source: Color1, cull_mode: Cw, z_enable: false, z_write: false, z_func: Greater,
    shade_mode: Flat, lighting_mode: PerPixel, texture_factor: (0.25, 0.5, 0.75, 0.125),
    fog_enable: true, fog_color: (0.1, 0.2, 0.3, 1.0), fog_vertex_mode: Exp, fog_table_mode: Linear,
    fog_start: 2.0, fog_end: 40.0, fog_density: 0.05, range_fog_enable: true,
    sort_blended: true, points: (size: 8.0, size_min: 2.0, size_max: 32.0, sprite_enable: true,
    scale_enable: true, scale_a: 0.5, scale_b: 0.25, scale_c: 0.125),
    shadows: (map_size: 2048, depth_bias: 0.001, normal_offset: 2.0, filter: Pcf(size: 5)))";

#[test]
fn every_field_given_equals_the_component_built_in_rust() {
    let src = format!("(states: {FULL_STATES},\n lights: [{FULL_LIGHT}])");
    let loaded = load(&src);
    assert_eq!(loaded.scene.states, full_states());
    assert_ne!(
        full_states(),
        RenderStates::default(),
        "every field differs"
    );
    assert_eq!(all::<Light>(&loaded), vec![full_light()]);
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
}

#[test]
fn material_and_waves_every_field_given() {
    let src = "(objects: [(mesh: WaterGrid(cells: 4, size: 2.0), program: Water,
        material: (diffuse: (0.1, 0.2, 0.3, 0.4), ambient: (0.5, 0.6, 0.7, 0.8),
                   specular: (0.9, 1.0, 1.1, 1.2), emissive: (1.3, 1.4, 1.5, 1.6), power: 40.0),
        waves: [(position: (2.5, -1.0), amplitude: 0.08, wavenumber: 8.0,
                 angular_frequency: 6.0, phase: 1.0, spatial_damping: 0.4,
                 temporal_damping: 0.1, start_time: 1.5)])])";
    let loaded = load(src);
    let material = Material {
        diffuse: Vec4::new(0.1, 0.2, 0.3, 0.4),
        ambient: Vec4::new(0.5, 0.6, 0.7, 0.8),
        specular: Vec4::new(0.9, 1.0, 1.1, 1.2),
        emissive: Vec4::new(1.3, 1.4, 1.5, 1.6),
        power: 40.0,
    };
    assert_eq!(all::<Material>(&loaded), vec![material]);
    let wave = WaveSource {
        position: Vec2::new(2.5, -1.0),
        amplitude: 0.08,
        wavenumber: 8.0,
        angular_frequency: 6.0,
        phase: 1.0,
        spatial_damping: 0.4,
        temporal_damping: 0.1,
        start_time: 1.5,
    };
    let waves: Vec<WaterWaves> = loaded
        .scene
        .world
        .query::<&WaterWaves>()
        .iter()
        .cloned()
        .collect();
    assert_eq!(
        waves,
        vec![WaterWaves {
            sources: vec![wave]
        }]
    );
}

#[test]
fn omitted_fields_take_the_component_defaults() {
    let loaded = load("(lights: [()], objects: [(mesh: Cube(size: 1.0), waves: [()])])");
    assert_eq!(loaded.scene.states, RenderStates::default());
    assert_eq!(all::<Light>(&loaded), vec![Light::default()]);
    assert_eq!(all::<Material>(&loaded), vec![Material::default()]);
    let waves = loaded
        .scene
        .world
        .query::<&WaterWaves>()
        .iter()
        .next()
        .cloned();
    assert_eq!(waves.unwrap().sources, vec![WaveSource::default()]);
}

#[test]
fn serialized_components_load_back_unchanged() {
    // The derives cover every field: what a component serializes to is a file block.
    let light = ron::to_string(&full_light()).unwrap();
    let states = ron::to_string(&full_states()).unwrap();
    let material = Material {
        power: 3.0,
        ..Material::default()
    };
    let material = ron::to_string(&material).unwrap();
    let src = format!(
        "(states: {states}, lights: [{light}], objects: [(mesh: Cube(size: 1.0), material: {material})])"
    );
    let loaded = load(&src);
    assert_eq!(loaded.scene.states, full_states());
    assert_eq!(all::<Light>(&loaded), vec![full_light()]);
    assert_eq!(all::<Material>(&loaded)[0].power, 3.0);
}

#[test]
fn unknown_fields_are_located_errors() {
    for (src, line, column, name) in [
        (
            "(\n  lights: [(kind: Spot,\n    rnage: 1.0)],\n)",
            3,
            10,
            "rnage",
        ),
        (
            "(\n  states: (ambient: (0.0, 0.0, 0.0, 1.0), lightning: true),\n)",
            2,
            52,
            "lightning",
        ),
        (
            "(objects: [(mesh: Cube(size: 1.0),\n  material: (powr: 2.0))])",
            2,
            18,
            "powr",
        ),
        (
            "(objects: [(mesh: Cube(size: 1.0),\n waves: [(), (amp: 2.0)])])",
            2,
            18,
            "amp",
        ),
    ] {
        // RON reports an unknown field just after its name.
        let e = err(src);
        assert_eq!((e.line, e.column), (line, column), "{e}");
        assert!(e.message.contains(name), "{e}");
    }
}

#[test]
fn theta_above_phi_points_at_theta() {
    let at = |src: &str| {
        let e = err(src);
        assert_eq!(e.field, "lights[1].theta", "{e}");
        assert!(e.message.contains("must not exceed phi"), "{e}");
        (e.line, e.column)
    };
    let ok = "(kind: Spot, range: 1.0, theta: 0.1, phi: 0.2)";
    // theta before phi, on one line.
    let src = format!("(lights: [{ok}, (kind: Spot, range: 1.0, theta: 1.0, phi: 0.5)])");
    assert_eq!(at(&src), (1, 84));
    // theta after phi.
    let src = format!("(lights: [{ok}, (kind: Spot, phi: 0.5, range: 1.0, theta: 1.0)])");
    assert_eq!(at(&src), (1, 94));
    // Over several lines, with `theta` in a comment and a string before the field itself.
    let src = format!(
        "(\n  // theta: 0.0\n  lights: [\n    {ok},\n    (\n      kind: Spot, /* theta: */\n      phi: 0.5,\n      range: 1.0,\n      theta: 1.0,\n    ),\n  ],\n  objects: [(mesh: Gltf(path: \"theta: 3\"))],\n)"
    );
    assert_eq!(at(&src), (9, 7));
}

#[test]
fn camera_cross_field_errors_point_at_the_field() {
    let e = err("(camera: LookAt(eye: (0.0, 0.0, -1.0), target: (0.0, 0.0, 0.0),\n  near: 5.0, far: 2.0),\n // far: 1.0\n lights: [])");
    assert_eq!(e.field, "camera.far");
    assert_eq!((e.line, e.column), (2, 14), "{e}");
    // `far` defaulted (100): the error points at the camera.
    let e = err("(lights: [],\n camera: Ortho(eye: (0.0, 0.0, -1.0), target: (0.0, 0.0, 0.0),\n  height: 2.0, near: 150.0))");
    assert_eq!(e.field, "camera.far");
    assert_eq!((e.line, e.column), (2, 2), "{e}");
    let e = err("(camera: LookAt(eye: (0.0, 0.0, -1.0), target: (0.0, 0.0, -1.0)))");
    assert_eq!(
        (e.field.as_str(), e.line, e.column),
        ("camera.target", 1, 40)
    );
}

#[test]
fn mesh_errors_point_into_the_mesh() {
    let src = "(objects: [\n  (mesh: Cube(size: 1.0), color1: (1.0, 1.0, 1.0, 1.0)),\n  (mesh: Vertices(positions: [(0.0, 0.0, 0.0)],\n     color1: []), color1: (1.0, 1.0, 1.0, 1.0)),\n])";
    let e = err(src);
    assert_eq!(e.field, "objects[1].color1");
    assert_eq!((e.line, e.column), (4, 6), "{e}");
    let e = err("(objects: [(mesh: Sphere(radius: 1.0, rings: 1, segments: 8))])");
    assert_eq!(
        (e.field.as_str(), e.line, e.column),
        ("objects[0].mesh", 1, 13)
    );
}

#[test]
fn locator_walks_tokens() {
    let src = "#![enable(implicit_some)]\n(a: [(b: 1), Named(r#b: \"x)\", c: r#\"(b: 2\"#), (b: 'x', d: 3)], b: 4)";
    let loc = Locator::new(src);
    let at = |path: &[Step]| line_col(src, loc.locate(path));
    assert_eq!(at(&[Step::Field("b")]), (2, 64));
    assert_eq!(at(&[Step::Field("a"), Step::Index(1)]), (2, 14));
    assert_eq!(
        at(&[Step::Field("a"), Step::Index(1), Step::Field("c")]),
        (2, 31)
    );
    assert_eq!(
        at(&[Step::Field("a"), Step::Index(2), Step::Field("d")]),
        (2, 56)
    );
    // Not written: the deepest step that is.
    assert_eq!(
        at(&[Step::Field("a"), Step::Index(0), Step::Field("z")]),
        (2, 6)
    );
    assert_eq!(at(&[Step::Field("a"), Step::Index(7)]), (2, 2));
    assert_eq!(at(&[Step::Field("zz")]), (2, 1));
    // block comments, nested, end where their last `*/` does: the comma written in one
    // (just before it) separates no elements
    let src = "(a: [1, /* 2, /* 3, */ 4,*/ 5], b: 6)";
    let loc = Locator::new(src);
    let at = |path: &[Step]| line_col(src, loc.locate(path));
    assert_eq!(at(&[Step::Field("a"), Step::Index(1)]), (1, 29));
    assert_eq!(at(&[Step::Field("b")]), (1, 33));
}
