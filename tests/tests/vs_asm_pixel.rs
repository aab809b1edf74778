//! The fixed-function pixel stage after a vs_1_1 vertex shader, as D3D9 runs it: texture
//! stages read oT[TEXCOORDINDEX], SPECULARENABLE adds oD1, fog takes oFog as its factor
//! (table fog: from z). `assets/scenes/vsh_stages.ron` (a DirectX 8 program with its
//! declaration: scrolling texture coordinates, a specular, shader-computed fog) against
//! the f64 raster driving the interpreter, through the reference sampler, combiner and fog.

use engine::load_scene_file;
use scene_tests::{raster, renderer, root};

#[test]
fn a_vertex_shader_feeds_the_texture_stages_specular_and_fog() {
    let Some(mut r) = renderer() else { return };
    let path = root().join("assets/scenes/vsh_stages.ron");
    let mut scene = load_scene_file(&path).unwrap().scene;
    for t in [0.0, 2.5, 40.0] {
        scene.time.set_seconds(t).unwrap();
        let img = r.render(&scene, 320, 240).unwrap();
        let diff = raster::rasterize(&scene, 320, 240).compare(&img);
        assert!(
            diff.compared > 30_000 && diff.max_lsb <= 1,
            "t = {t}: {diff:?}"
        );
    }
    // the specular and the fog both act: without them the picture changes
    scene.time.set_seconds(2.5).unwrap();
    let with = r.render(&scene, 320, 240).unwrap();
    scene.states.specular_enable = false;
    let plain = r.render(&scene, 320, 240).unwrap();
    assert!(scene_tests::max_lsb_diff(&with, &plain, 3) >= 20);
    scene.states.fog_enable = false;
    let clear = r.render(&scene, 320, 240).unwrap();
    assert!(scene_tests::max_lsb_diff(&plain, &clear, 3) >= 60);
}
