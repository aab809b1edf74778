//! The description is the engine's scene: exported, written, parsed and imported back, each
//! shared scene renders the same picture as the scene it came from.

use super::*;

/// How many channels may differ between the original and the round-tripped scene, as a
/// fraction. The camera is rebuilt from eye, forward and up (a look-at whose basis can
/// differ from the original's in the last bit), so a pixel on an edge may flip; nothing
/// else may differ.
const MAX_DIFFERENT_FRACTION: f64 = 1e-3;

/// Renders both at 160x90 and checks they agree (see [`MAX_DIFFERENT_FRACTION`]).
fn assert_same(r: &mut Renderer, what: &str, original: &engine::Scene, imported: &engine::Scene) {
    let a = r.render(original, 160, 90).unwrap();
    let b = r.render(imported, 160, 90).unwrap();
    let differ = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .filter(|(x, y)| x != y)
        .count();
    let fraction = differ as f64 / a.as_raw().len() as f64;
    assert!(
        fraction <= MAX_DIFFERENT_FRACTION,
        "{what}: {differ} channels differ ({fraction:.2e})"
    );
    assert!(
        a.pixels().any(|p| p.0[..3] != [0, 0, 0]),
        "{what}: the picture is black"
    );
}

/// The description survives RON unchanged and imports into an engine scene.
fn round_trip(d: &PeerScene) -> engine::Scene {
    let parsed = PeerScene::parse(&d.to_ron()).unwrap();
    assert_eq!(&parsed, d, "{}: RON round trip", d.name);
    import::build(&parsed).unwrap()
}

#[test]
fn cube_scenes_round_trip_to_the_same_pictures() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    use scene_tests::bench_scenes::{cubes_one_directional_eight_local, cubes_point_lights};
    for (name, mut original) in [
        ("cubes_9_lights", cubes_one_directional_eight_local(400)),
        ("cubes_64_point", cubes_point_lights(400)),
    ] {
        let mut imported = round_trip(&export::describe(name, &original).unwrap());
        for mode in [LightingMode::PerVertex, LightingMode::PerPixel] {
            original.states.lighting_mode = mode;
            imported.states.lighting_mode = mode;
            assert_same(&mut r, &format!("{name} {mode:?}"), &original, &imported);
        }
    }
}

#[test]
fn level_one_round_trips_to_the_same_picture() {
    use engine::app::Game;
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    // 10 s: boats and lanterns are out, the swell has moved
    let level = played_level_one(&repository_assets(), 600).unwrap();
    let d = export::describe("level1", level.scene()).unwrap();
    assert!(
        d.objects.iter().any(|o| o.water.is_some()),
        "the water is described"
    );
    let imported = round_trip(&d);
    assert_same(&mut r, "level1", level.scene(), &imported);
}

#[test]
fn unsupported_scenes_are_refused_by_name() {
    let mut scene = scene_tests::bench_scenes::cubes_point_lights(4);
    scene.states.cull_mode = engine::CullMode::None;
    let e = export::describe("x", &scene).unwrap_err().to_string();
    assert!(e.contains("render states"), "{e}");
}
