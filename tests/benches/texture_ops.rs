//! Texture stage operations: GPU frame time of chains of 1, 2, 4 and 8 active stages, each
//! compiled as its own specialised pipeline and through the one run-time ("uber") shader
//! that decodes the chain from the stage blocks, on a quad filling a 640x360 target
//! (every stage bilinear-samples its own 64x64 texture). Per row also: the time of the
//! first frame over a warm one (building the pipeline: WGSL -> naga -> SPIR-V -> the
//! driver's compiler), and the combiner's error against the f64 mirror
//! (`reference::combiner`, through the G-buffer's combined colour: max |gpu - f64|).
//!
//! Timing as the textures bench: median of 30 frames, each timed until `device.poll`
//! reports the GPU finished, rows round-robin over 3 rounds, the median round kept.
//!
//! `cargo bench -p scene-tests --bench texture_ops` (writes target/bench/texture_ops.md and
//! target/bench/texture_ops.png).

use std::time::Instant;

use engine::glam::{DVec2, DVec4, Vec2, Vec3, Vec4};
use engine::reference::combiner::{combine, CombinerInput};
use engine::{
    load_scene_str, ArgSource, Mesh, MeshData, Renderer, SamplerStates, Scene, StageStates,
    Texture, TextureArg, TextureFilter, TextureOp, Textures, Vertex,
};
use scene_tests::plot::{save_pareto_plot, Labels, Series};
use scene_tests::{gpu_frame_ms, median, random_rgba8};

const W: u32 = 640;
const H: u32 = 360;

/// The ops the stages cycle through (each reads its texture and CURRENT).
const OPS: [TextureOp; 8] = [
    TextureOp::Modulate,
    TextureOp::AddSigned,
    TextureOp::Lerp,
    TextureOp::Modulate2x,
    TextureOp::BlendTextureAlpha,
    TextureOp::AddSmooth,
    TextureOp::MultiplyAdd,
    TextureOp::Subtract,
];

/// A scene of one full-target quad with `n` active stages (a distinct chain per `salt`, so
/// each cold measurement builds a new pipeline).
fn scene(n: usize, textures: &[Texture], salt: usize) -> Scene {
    let mut scene = load_scene_str(
        "(states: (lighting: false, z_enable: false, cull_mode: None, \
         texture_factor: (0.4, 0.6, 0.8, 0.5)))",
        "texture_ops_bench.ron",
    )
    .unwrap()
    .scene;
    let arg = TextureArg::new;
    let mut ops = StageStates::default();
    let linear = SamplerStates {
        mag_filter: TextureFilter::Linear,
        min_filter: TextureFilter::Linear,
        ..SamplerStates::default()
    };
    let mut t = Textures::default();
    for s in 0..n {
        let op = OPS[(s + salt) % OPS.len()];
        let o = &mut ops.0[s];
        *o = o
            .color(op, arg(ArgSource::Texture), arg(ArgSource::Current))
            .alpha(
                TextureOp::Modulate,
                arg(ArgSource::Texture),
                arg(ArgSource::Current),
            );
        o.color_args[0] = arg(ArgSource::Diffuse);
        t.set(s, textures[s].clone(), linear);
        t.stages[s].as_mut().expect("bound").texcoord_index = 0;
    }
    for o in ops.0.iter_mut().skip(n) {
        o.color_op = TextureOp::Disable;
    }
    t.ops = ops;
    let v = |x: f32, y: f32, u: f32, tv: f32| Vertex {
        texcoord: Vec2::new(u, tv),
        color1: Vec4::new(0.9, 0.7 + 0.2 * u, 0.5, 0.8),
        ..Vertex::new(Vec3::new(x, y, 0.5), Vec3::ZERO)
    };
    let quad = MeshData::new(
        vec![
            v(-1.0, -1.0, 0.0, 3.0),
            v(-1.0, 1.0, 0.0, 0.0),
            v(1.0, -1.0, 5.0, 3.0),
            v(1.0, 1.0, 5.0, 0.0),
        ],
        engine::mesh::strip_to_list(4),
        true,
        false,
    );
    scene.world.spawn((Mesh::new(quad), t));
    scene
}

/// Max |gpu - f64| of the combined colour over the frame (G-buffer readback).
fn combiner_error(r: &mut Renderer, scene: &Scene) -> f64 {
    let g = r.gbuffer(scene, W / 4, H / 4).unwrap();
    let mut worst = 0.0f64;
    for p in 0..g.output.len() {
        let Some(e) = g.entity[p] else { continue };
        let t = scene.world.get::<&Textures>(e).unwrap();
        let chain = t.chain();
        let input = CombinerInput::new(g.lit0[p].as_dvec4(), g.lit1[p].as_dvec4(), &scene.states);
        // stages 2.. are not in the G-buffer: only chains of up to 2 stages are checked
        if t.stage_count() > 2 {
            return f64::NAN;
        }
        let mut texel = |s: usize, _: DVec2| -> DVec4 { g.sample[s][p].as_dvec4() };
        let want = combine(&chain, t.stage_count(), &t.ops, &input, &mut texel);
        worst = worst.max((g.output[p].as_dvec4() - want).abs().max_element());
    }
    worst
}

/// Per row: the first frame of a chain not seen before less a warm frame of it (ms).
fn build_ms(r: &mut Renderer, rows: &[(usize, bool)], textures: &[Texture]) -> Vec<f64> {
    let mut out = Vec::new();
    for (k, &(n, specialised)) in rows.iter().enumerate() {
        r.options.specialisation = specialised;
        let s = scene(n, textures, 100 + k);
        let start = Instant::now();
        r.render_and_wait(&s, W, H).unwrap();
        let cold = start.elapsed().as_secs_f64() * 1e3;
        let start = Instant::now();
        r.render_and_wait(&s, W, H).unwrap();
        let warm = start.elapsed().as_secs_f64() * 1e3;
        out.push(cold - warm);
    }
    out
}

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let adapter = r.gpu.describe();
    let textures: Vec<Texture> = (0..8)
        .map(|k| Texture::from_rgba8(64, 64, random_rgba8(64 * 64, 40 + k)).unwrap())
        .collect();
    let counts = [1usize, 2, 4, 8];
    let rows: Vec<(usize, bool)> = counts
        .iter()
        .flat_map(|&n| [(n, true), (n, false)])
        .collect();
    let compile = build_ms(&mut r, &rows, &textures);
    let scenes: Vec<Scene> = rows.iter().map(|&(n, _)| scene(n, &textures, 0)).collect();
    let mut times = vec![Vec::new(); rows.len()];
    for _round in 0..3 {
        for (i, s) in scenes.iter().enumerate() {
            r.options.specialisation = rows[i].1;
            times[i].push(gpu_frame_ms(&mut r, s, W, H));
        }
    }
    let mut report = scene_tests::BenchReport::default();
    let mut line = |s: String| report.line(s);
    line(format!("adapter: {adapter}\n"));
    line(format!(
        "one quad filling {W}x{H}, every active stage bilinear-samples a 64x64 texture; \
         ops cycle MODULATE, ADDSIGNED, LERP, MODULATE2X, BLENDTEXTUREALPHA, ADDSMOOTH, \
         MULTIPLYADD, SUBTRACT\n"
    ));
    line("| active stages | shader | GPU frame ms | run-time / specialised | first frame - warm frame ms (pipeline build) | max combiner err vs f64 |".into());
    line("|---|---|---|---|---|---|".into());
    let mut series = Vec::new();
    for (i, &(n, specialised)) in rows.iter().enumerate() {
        let ms = median(times[i].clone());
        let base = median(times[i & !1].clone());
        r.options.specialisation = specialised;
        let err = combiner_error(&mut r, &scenes[i]);
        let err_text = if err.is_nan() {
            "n/a (G-buffer holds stages 0-1)".to_string()
        } else {
            format!("{err:.2e}")
        };
        let shader = if specialised {
            "specialised"
        } else {
            "run-time"
        };
        line(format!(
            "| {n} | {shader} | {ms:.3} | {:.2}x | {:.1} | {err_text} |",
            ms / base,
            compile[i]
        ));
        series.push(Series {
            label: format!("{n} stage{}, {shader}", if n > 1 { "s" } else { "" }),
            colour: [[30, 90, 200], [200, 60, 40], [40, 150, 60], [150, 60, 170]][i / 2],
            filled: specialised,
            points: vec![(ms, compile[i].max(0.01))],
        });
    }
    report.save("texture_ops.md");
    let path = scene_tests::BenchReport::dir().join("texture_ops.png");
    let title = format!(
        "Texture stage chains {W}x{H}: pipeline build time against GPU frame time\n{adapter}"
    );
    let labels = Labels {
        title: &title,
        x: "GPU frame time (ms)",
        y: "first frame - warm frame (ms): building the pipeline",
    };
    save_pareto_plot(&labels, &series, &path).unwrap();
    println!("plot: {}", path.display());
}
