//! Keeps `engine/examples/minimal_lit.rs` working: builds its scene, runs its system, renders
//! it, and checks what the example promises (one shared sphere upload, the spot light
//! follows the time resource) and its golden image.

#[path = "../../engine/examples/minimal_lit.rs"]
mod example;

use engine::golden::{self, Tolerance};
use engine::Light;
use scene_tests::{renderer, root};

#[test]
fn minimal_lit_example_renders_with_shared_meshes_and_time() {
    let Some(mut r) = renderer() else { return };
    let mut scene = example::build_scene();
    example::update(&mut scene, 2.0); // a quarter turn of the 8 s circle
    let light = scene
        .world
        .query::<&Light>()
        .iter()
        .next()
        .copied()
        .unwrap();
    assert!((light.position.x).abs() < 1e-5 && (light.position.z - 2.0).abs() < 1e-5);
    assert_eq!(scene.time.seconds, 2.0);

    let image = r.render(&scene, 320, 240).unwrap();
    assert_eq!(
        r.stats().draws,
        2,
        "25 spheres in one instanced draw, plus the floor"
    );
    assert_eq!(r.stats().instances, 26);
    assert_eq!(
        r.mesh_uploads(),
        2,
        "25 spheres share one upload, plus the floor"
    );
    let path = root().join("tests/golden/example_minimal_lit.png");
    let report = golden::check(
        &image,
        path,
        Tolerance::with_outlier_fraction(2, 0.001, 320, 240),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    println!("{report}");

    // Another frame later: the light moved, nothing is uploaded again.
    example::update(&mut scene, 4.0);
    let later = r.render(&scene, 320, 240).unwrap();
    assert_eq!(r.mesh_uploads(), 2);
    assert_ne!(image, later, "the light moved");
}
