//! The textured example scenes (texture stage chains included: light map, DOT3, bump-env),
//! 8-bit GPU images against the f64 raster extended with texturing and the f64 combiner
//! (`scene_tests::raster_texture`): within 1 LSB away from silhouettes; pixels at
//! POINT texel edges and at mip switches are excluded and counted (printed).

use scene_tests::raster::rasterize;
use scene_tests::{renderer, root};

#[test]
fn textured_scenes_match_the_f64_raster_within_one_lsb() {
    let Some(mut r) = renderer() else { return };
    println!(
        "| scene | compared | excluded (texel edge, mip switch) | silhouette | max LSB | rms LSB |"
    );
    println!("|---|---|---|---|---|---|");
    for name in [
        "textured_cube",
        "textured_floor",
        "address_modes",
        "dds_checker",
        "light_map",
        "dot3_bump",
        "bump_water",
        "fog_floor",
        "pretransformed",
        "foliage",
    ] {
        let path = root().join("assets/scenes").join(format!("{name}.ron"));
        let loaded = engine::load_scene_file(&path).unwrap();
        let (w, h) = loaded.size.unwrap();
        assert!(
            scene_tests::raster_texture::raster_covers(&loaded.scene),
            "{name}: the raster covers its stages"
        );
        let img = r.render(&loaded.scene, w, h).unwrap();
        let diff = rasterize(&loaded.scene, w as usize, h as usize).compare(&img);
        println!(
            "| {name} | {} | {} | {} | {} | {:.3} |",
            diff.compared, diff.excluded, diff.silhouette, diff.max_lsb, diff.rms_lsb
        );
        assert!(diff.compared > (w * h / 3) as usize, "{name}: {diff:?}");
        assert!(diff.max_lsb <= 1, "{name}: {diff:?}");
    }
}
