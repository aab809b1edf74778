//! The full numerical stress suite: ten times the test command's configurations (lighting
//! over 1,000,000 vertices, water and Ripple.vsh over 240 scenes each), the error table and
//! time per configuration, written to `target/bench/stress.txt`.
//!
//! `cargo bench -p scene-tests --bench stress` (release). `STRESS_SCALE=N` multiplies the
//! scene counts.

use std::time::Instant;

use scene_tests::stress::{lighting, water, Stats};
use scene_tests::{renderer, BenchReport};

fn main() {
    let scale: u64 = std::env::var("STRESS_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let mut r = renderer().expect("a GPU adapter");
    let mut report = BenchReport::default();
    report.line(format!("adapter: {}", r.gpu.describe()));
    let mut stats = Stats::default();
    let mut rejected = Vec::new();
    let start = Instant::now();
    for seed in 0..1320 * scale {
        lighting::run(&mut r, 100_000 + seed, &mut stats, &mut rejected);
    }
    let light_s = start.elapsed().as_secs_f64();
    let (mut surface, mut lit) = (Stats::default(), Stats::default());
    let (mut model, mut design) = (Stats::default(), Stats::default());
    let start = Instant::now();
    for seed in 0..240 * scale {
        water::run_lit(&mut r, 200_000 + seed, &mut surface, &mut lit);
        water::run_ripple(&mut r, 300_000 + seed, &mut model, &mut design);
    }
    let water_s = start.elapsed().as_secs_f64();
    report.line(Stats::header());
    report.line(stats.row("lighting (per vertex)"));
    report.line(stats.edge_line());
    report.line(surface.row("water surface (lit programs)"));
    report.line(lit.row("water lit colour0"));
    report.line(model.row("ripple vs f32 listing"));
    report.line(design.row("ripple vs f64 (by design)"));
    report.line(format!(
        "time: lighting {:.2} us per configuration ({light_s:.1} s), water + ripple {:.2} us per vertex ({water_s:.1} s); {} scenes refused",
        light_s * 1e6 / stats.cases.max(1) as f64,
        water_s * 1e6 / (surface.cases + model.cases).max(1) as f64,
        rejected.len()
    ));
    report.save("stress.txt");
    for (name, s) in [
        ("lighting", &stats),
        ("lit water", &lit),
        ("ripple", &model),
    ] {
        s.assert_clean(name);
    }
    assert!(rejected.is_empty(), "{rejected:#?}");
}
