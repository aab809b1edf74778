//! The full numerical stress suite: ten times the test command's configurations (lighting
//! over 1,000,000 vertices, water and Ripple.vsh over 240 scenes each), the error table and
//! time per configuration, written to `target/bench/stress.txt`.
//!
//! `cargo bench -p scene-tests --bench stress` (release). `STRESS_SCALE=N` multiplies the
//! scene counts.

use std::time::Instant;

use scene_tests::stress::water::WaterStats;
use scene_tests::stress::{lighting, Stats};
use scene_tests::{renderer, BenchReport};

fn main() {
    let scale: u64 = std::env::var("STRESS_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let mut r = renderer().expect("a GPU adapter");
    let mut report = BenchReport::default();
    report.line(format!("adapter: {}", r.gpu.describe()));
    let start = Instant::now();
    let (stats, rejected) = lighting::run_scenes(&mut r, 100_000..100_000 + 1320 * scale);
    let light_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let n = 240 * scale;
    let water = WaterStats::run_scenes(&mut r, 200_000..200_000 + n, 300_000..300_000 + n);
    let water_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let mut sampling = Stats::default();
    scene_tests::progress::each(
        "stress: sampling",
        400_000..400_000 + 1600 * scale,
        |seed| {
            scene_tests::stress::sampling::run(&mut r, seed, &mut sampling);
        },
    );
    let sampling_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let mut texcoords = Stats::default();
    scene_tests::progress::each(
        "stress: texcoords",
        500_000..500_000 + 600 * scale,
        |seed| {
            scene_tests::stress::texcoords::run(&mut r, seed, &mut texcoords);
        },
    );
    let texcoords_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let mut combiner = Stats::default();
    scene_tests::progress::each("stress: combiner", 600_000..600_000 + 60 * scale, |seed| {
        scene_tests::stress::combiner::run(&mut r, seed, &mut combiner);
    });
    let combiner_s = start.elapsed().as_secs_f64();
    let mut fog = Stats::default();
    scene_tests::progress::each("stress: fog", 700_000..700_000 + 200 * scale, |seed| {
        scene_tests::stress::fog::run(&mut r, seed, &mut fog);
    });
    let start = Instant::now();
    let mut pixel_shaders = Stats::default();
    scene_tests::progress::each(
        "stress: pixel shader",
        800_000..800_000 + 40 * scale,
        |seed| {
            scene_tests::stress::pixel_shader::run(&mut r, seed, &mut pixel_shaders);
        },
    );
    let ps_s = start.elapsed().as_secs_f64();
    let mut shadows = Stats::default();
    scene_tests::progress::each("stress: shadows", 900_000..900_000 + 100 * scale, |seed| {
        scene_tests::stress::shadows::run(&mut r, seed, &mut shadows);
    });
    report.line(Stats::header());
    report.line(stats.row("lighting (per vertex)"));
    report.line(stats.edge_line());
    for row in water.rows() {
        report.line(row);
    }
    report.line(sampling.row("texture sampling"));
    report.line(sampling.edge_line());
    report.line(texcoords.row("texture coordinates"));
    report.line(texcoords.edge_line());
    report.line(combiner.row("texture stage chains"));
    report.line(fog.row("fog"));
    report.line(pixel_shaders.row("pixel shaders"));
    report.line(pixel_shaders.edge_line());
    report.line(shadows.row("shadows"));
    report.line(format!(
        "time: pixel shaders {:.2} us per pixel ({ps_s:.1} s)",
        ps_s * 1e6 / pixel_shaders.cases.max(1) as f64
    ));
    report.line(format!(
        "time: texture stage chains {:.2} us per pixel ({combiner_s:.1} s)",
        combiner_s * 1e6 / combiner.cases.max(1) as f64
    ));
    report.line(format!(
        "time: texture coordinates {:.2} us per case ({texcoords_s:.1} s)",
        texcoords_s * 1e6 / texcoords.cases.max(1) as f64
    ));
    report.line(format!(
        "time: texture sampling {:.2} us per sample ({sampling_s:.1} s)",
        sampling_s * 1e6 / sampling.cases.max(1) as f64
    ));
    report.line(format!(
        "time: lighting {:.2} us per configuration ({light_s:.1} s), water + ripple {:.2} us per vertex ({water_s:.1} s); {} scenes refused",
        light_s * 1e6 / stats.cases.max(1) as f64,
        water_s * 1e6 / (water.surface.cases + water.model.cases).max(1) as f64,
        rejected.len()
    ));
    report.save("stress.txt");
    stats.assert_clean("lighting");
    water.assert_clean();
    sampling.assert_clean("texture sampling");
    texcoords.assert_clean("texture coordinates");
    combiner.assert_clean("texture stage chains");
    fog.assert_clean("fog");
    pixel_shaders.assert_clean("pixel shaders");
    assert!(rejected.is_empty(), "{rejected:#?}");
}
