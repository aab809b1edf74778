//! The pixel shader examples (`assets/scenes/psh_*.ron`) against the f64 raster driving the
//! ps interpreter through the reference sampler: a ps_1_1 DOT3 bump map after the
//! fixed-function vertex stage, a ps_1_4 two-phase dependent read, texbem water. Each is
//! within 1 LSB wherever it is compared, on most of the picture; and the pixel shader really
//! draws: the same scene without it (the fixed-function stages) differs.

use engine::load_scene_file;
use scene_tests::{raster, renderer, root};

#[test]
fn the_pixel_shader_examples_match_the_f64_raster() {
    let Some(mut r) = renderer() else { return };
    for (name, min_compared) in [
        ("psh_dot3", 25_000),
        ("psh_two_phase", 20_000),
        ("psh_texbem_water", 20_000),
    ] {
        let path = root().join(format!("assets/scenes/{name}.ron"));
        let loaded = load_scene_file(&path).unwrap();
        let (w, h) = loaded.size.unwrap();
        let mut scene = loaded.scene;
        let img = r.render(&scene, w, h).unwrap();
        let diff = raster::rasterize(&scene, w as usize, h as usize).compare(&img);
        assert!(
            diff.compared > min_compared && diff.max_lsb <= 1,
            "{name}: {diff:?}"
        );
        let programs: Vec<engine::hecs::Entity> = scene
            .world
            .query::<(engine::hecs::Entity, &engine::ShaderProgram)>()
            .iter()
            .map(|(e, _)| e)
            .collect();
        for e in programs {
            scene
                .world
                .insert_one(e, engine::ShaderProgram::FIXED_FUNCTION)
                .unwrap();
        }
        let fixed = r.render(&scene, w, h).unwrap();
        assert!(
            scene_tests::max_lsb_diff(&img, &fixed, 3) >= 40,
            "{name}: the pixel shader changes the picture"
        );
    }
}
