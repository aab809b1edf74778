//! Texturing: GPU frame time against error for each filter mode and for 0/1/2/4 bound
//! stages, on the receding-floor scene (fill-bound: every pixel samples).
//!
//! Each row: GPU frame time (median of 30 frames, each timed until `device.poll` reports
//! the GPU finished, after 3 warm-up frames; rows are measured round-robin, 3 rounds, and
//! the median of the rounds is kept, since this machine's speed drifts between minutes),
//! and the 8-bit image's error against the f64 raster with texturing (max and RMS LSB, away
//! from silhouettes, texel edges and mip switches). Until the texture-stage operations land,
//! stages 1-3 are bound (D3D9's default COLOROP DISABLE there) but not sampled: their rows
//! measure the binding, not sampling.
//!
//! `cargo bench -p scene-tests --bench textures` (writes target/bench/textures.md and
//! target/bench/textures_pareto.png).

use engine::texture::Texture;
use engine::{
    load_texture, Renderer, SamplerStates, Scene, TextureAddress, TextureFilter, Textures,
};
use scene_tests::plot::{save_pareto_plot, Labels, Series};
use scene_tests::raster::rasterize;
use scene_tests::{gpu_frame_ms, median, root};

const W: u32 = 640;
const H: u32 = 360;

struct Config {
    name: &'static str,
    stages: usize,
    sampler: SamplerStates,
}

fn configs() -> Vec<Config> {
    let f = |mag, mip| SamplerStates {
        mag_filter: mag,
        min_filter: mag,
        mip_filter: mip,
        ..SamplerStates::default()
    };
    use TextureFilter::{Anisotropic, Linear, None, Point};
    let mut out = vec![
        Config {
            name: "untextured",
            stages: 0,
            sampler: f(Point, None),
        },
        Config {
            name: "point",
            stages: 1,
            sampler: f(Point, None),
        },
        Config {
            name: "bilinear",
            stages: 1,
            sampler: f(Linear, None),
        },
        Config {
            name: "point, point mips",
            stages: 1,
            sampler: f(Point, Point),
        },
        Config {
            name: "bilinear, point mips",
            stages: 1,
            sampler: f(Linear, Point),
        },
        Config {
            name: "trilinear",
            stages: 1,
            sampler: f(Linear, Linear),
        },
        Config {
            name: "anisotropic x8",
            stages: 1,
            sampler: SamplerStates {
                max_anisotropy: 8,
                ..f(Anisotropic, Linear)
            },
        },
        Config {
            name: "manual: mirroronce point",
            stages: 1,
            sampler: f(Point, None).with_address(TextureAddress::MirrorOnce),
        },
        Config {
            name: "manual: mirroronce trilinear",
            stages: 1,
            sampler: f(Linear, Linear).with_address(TextureAddress::MirrorOnce),
        },
    ];
    for stages in [2, 4] {
        out.push(Config {
            name: if stages == 2 {
                "trilinear, 2 stages bound"
            } else {
                "trilinear, 4 stages bound"
            },
            stages,
            sampler: f(Linear, Linear),
        });
    }
    out
}

fn scene(texture: &Texture, c: &Config) -> Scene {
    let path = root().join("assets/scenes/textured_floor.ron");
    let mut scene = engine::load_scene_file(&path).unwrap().scene;
    let entities: Vec<engine::hecs::Entity> = scene
        .world
        .query::<(engine::hecs::Entity, &Textures)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    for e in entities {
        if c.stages == 0 {
            let _ = scene.world.remove_one::<Textures>(e);
            continue;
        }
        let mut t = Textures::default();
        for s in 0..c.stages {
            t.set(s, texture.clone(), c.sampler);
        }
        let _ = scene.world.insert_one(e, t);
    }
    scene
}

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let texture = Texture::new(
        load_texture(
            &root().join("assets/textures/tiles.png"),
            Default::default(),
        )
        .unwrap(),
    );
    let configs = configs();
    let scenes: Vec<Scene> = configs.iter().map(|c| scene(&texture, c)).collect();
    let mut times = vec![Vec::new(); configs.len()];
    for _round in 0..3 {
        for (i, s) in scenes.iter().enumerate() {
            times[i].push(gpu_frame_ms(&mut r, s, W, H));
        }
    }
    let mut report = scene_tests::BenchReport::default();
    let mut line = |s: String| report.line(s);
    let adapter = r.gpu.describe();
    line(format!("adapter: {adapter}\n"));
    line(format!(
        "textured_floor.ron at {W}x{H}, tiles.png 128x128 (8 levels)\n"
    ));
    line("| sampling | stages | GPU frame ms | vs untextured | max err (LSB) | RMS err (LSB) | excluded px |".into());
    line("|---|---|---|---|---|---|---|".into());
    let mut points = Vec::new();
    let base = median(times[0].clone());
    for (i, c) in configs.iter().enumerate() {
        let ms = median(times[i].clone());
        let image = r.render(&scenes[i], W, H).unwrap();
        let d = rasterize(&scenes[i], W as usize, H as usize).compare(&image);
        line(format!(
            "| {} | {} | {ms:.3} | {:.2}x | {} | {:.4} | {} |",
            c.name,
            c.stages,
            ms / base,
            d.max_lsb,
            d.rms_lsb,
            d.excluded
        ));
        points.push((c.name, ms, d.rms_lsb.max(1e-3)));
    }
    report.save("textures.md");
    let path = scene_tests::BenchReport::dir().join("textures_pareto.png");
    let palette = [
        [90, 90, 90],
        [0, 90, 200],
        [0, 160, 60],
        [200, 120, 0],
        [150, 0, 150],
        [220, 0, 0],
        [0, 150, 150],
        [120, 80, 40],
        [60, 60, 160],
        [160, 160, 0],
        [0, 0, 0],
    ];
    let series: Vec<Series> = points
        .iter()
        .enumerate()
        .map(|(k, (name, ms, rms))| Series {
            label: name.to_string(),
            colour: palette[k % palette.len()],
            filled: !name.starts_with("manual"),
            points: vec![(*ms, *rms)],
        })
        .collect();
    let title = format!("Texture sampling {W}x{H}: RMS error against GPU frame time\n{adapter}");
    let labels = Labels {
        title: &title,
        x: "GPU frame time (ms)",
        y: "RMS error vs f64 raster (8-bit LSB, floor 0.001)",
    };
    save_pareto_plot(&labels, &series, &path).unwrap();
    println!("plot: {}", path.display());
}
