//! Shadow maps: time against error for map sizes 256..4096 and each filter, on the box on
//! the floor under the low sun (`scene_tests::shadow_scenes`); error is the mean
//! |S_gpu - S_ref| of the shadow factor against the f64 ray cast over every floor pixel
//! (edges included: what a bigger map or a wider filter buys). And the cost of shadowing
//! itself: the scene without casting lights, and a casting light whose pass is culled (it
//! reaches no receiver) against the same light not casting. Timing as the other GPU
//! benches: median of 30 frames until `device.poll` reports the GPU finished, rows
//! round-robin over 3 rounds.
//!
//! `cargo bench -p scene-tests --bench shadows` (writes target/bench/shadows.md and
//! shadows.png).

use engine::{Renderer, Scene, ShadowFilter, ShadowSettings};
use scene_tests::shadow_scenes::{compare, not_casting, scene, spot, sun, H, W};
use scene_tests::{interleaved_frame_ms, plot, BenchReport};

/// The picture size of the timed frames (the error is measured at the tests' size).
const SIZE: (u32, u32) = (640, 360);

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let light = sun(35.0);
    let filters = [
        ShadowFilter::Hardware2x2,
        ShadowFilter::Tent4,
        ShadowFilter::Pcf { size: 3 },
        ShadowFilter::Pcf { size: 5 },
    ];
    let mut rows: Vec<(String, ShadowFilter, Scene)> = Vec::new();
    for filter in filters {
        for size in [256, 512, 1024, 2048, 4096] {
            let settings = ShadowSettings {
                map_size: size,
                filter,
                ..ShadowSettings::default()
            };
            rows.push((format!("{filter:?} {size}"), filter, scene(light, settings)));
        }
    }
    let plain = scene(not_casting(light), ShadowSettings::default());
    let mut culled_light = spot();
    culled_light.position.z = 200.0;
    let culled = scene(culled_light, ShadowSettings::default());
    let culled_plain = scene(not_casting(culled_light), ShadowSettings::default());
    let mut scenes: Vec<&Scene> = rows.iter().map(|(_, _, s)| s).collect();
    scenes.push(&plain);
    scenes.push(&culled_plain);
    scenes.push(&culled);
    let times = interleaved_frame_ms(&mut r, &scenes, SIZE.0, SIZE.1);
    let base = times[rows.len()];
    let lit = r.render(&plain, W, H).unwrap();
    let mut report = BenchReport::default();
    report.line(format!("adapter: {}\n", r.gpu.describe()));
    report.line(format!(
        "{}x{} frames; error at {W}x{H} against the f64 ray cast\n",
        SIZE.0, SIZE.1
    ));
    report.line("| map, filter | GPU frame ms | vs no shadows | mean abs S error | disagreeing px outside a 3.5-texel band |".into());
    report.line("|---|---|---|---|---|".into());
    let mut series: Vec<plot::Series> = filters
        .iter()
        .enumerate()
        .map(|(k, f)| plot::Series {
            label: format!("{f:?}"),
            colour: plot::PALETTE[k % plot::PALETTE.len()],
            filled: true,
            points: Vec::new(),
        })
        .collect();
    for (i, (name, filter, s)) in rows.iter().enumerate() {
        let img = r.render(s, W, H).unwrap();
        let texel = 2.0 * 8.0 / f64::from(s.states.shadows.map_size);
        let c = compare(s, (&img, &lit), &light, texel * 3.5);
        let ms = times[i];
        report.line(format!(
            "| {name} | {ms:.3} | {:.2}x | {:.5} | {} of {} |",
            ms / base,
            c.mean_error,
            c.disagree,
            c.compared
        ));
        let k = filters.iter().position(|f| f == filter).unwrap_or(0);
        series[k].points.push((ms, c.mean_error.max(1e-5)));
    }
    report.line(format!(
        "| the sun, not casting | {base:.3} | 1.00x | - | - |"
    ));
    let (unlit, c) = (times[rows.len() + 1], times[rows.len() + 2]);
    report.line(format!(
        "| a far spot, not casting | {unlit:.3} | 1.00x (own base) | - | - |"
    ));
    report.line(format!(
        "| the same spot casting, pass culled | {c:.3} | {:.2}x (vs the row above) | - | - |",
        c / unlit
    ));
    report.save("shadows.md");
    save_plot(&r.gpu.describe(), &series);
}

/// The Pareto plot of every filter's sizes: GPU frame time against the mean error.
fn save_plot(adapter: &str, series: &[plot::Series]) {
    let title = format!(
        "shadows, box on a floor at {}x{}: shadow-factor error against GPU frame time\n{}",
        SIZE.0, SIZE.1, adapter
    );
    let labels = plot::Labels {
        title: &title,
        x: "GPU frame time (ms)",
        y: "mean |S - S_ray cast| per floor pixel",
    };
    let path = BenchReport::dir().join("shadows.png");
    plot::save_pareto_plot(&labels, series, &path).unwrap();
    println!("plot: {}", path.display());
}
