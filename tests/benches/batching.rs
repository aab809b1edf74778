//! Batching, specialisation and culling against the naive path, on the three bench scenes.
//!
//! Per scene and configuration: draws per frame, GPU frame time (median of 25 frames, each
//! timed until `device.poll` reports the GPU finished, after 3 warm-up frames), engine CPU
//! time per frame (extract + batch + upload, median), and the max pixel difference from the
//! naive path. Then: the optimised frame against a bare wgpu loop that records the same
//! buffers with the same pipelines (no ECS, no graph), and the engine's ECS systems against
//! a raw hecs query loop that writes the same instance data.
//!
//! `cargo bench -p scene-tests --bench batching` (also writes target/bench/batching.md).

use std::collections::HashMap;
use std::time::Instant;

use engine::glam::Mat4;
use engine::render::bench::FrameStaging;
use engine::render::bench::InstanceRaw;
use engine::render::bench::{extract_into, normal_matrix, packed_sources};
use engine::wgpu;
use engine::{Material, Mesh, RenderOptions, Renderer, Scene, Transform};
use scene_tests::bench_scenes;

const W: u32 = 640;
const H: u32 = 360;
const FRAMES: usize = 25;

use scene_tests::median;

fn max_diff(a: &image::RgbaImage, b: &image::RgbaImage) -> u8 {
    scene_tests::max_lsb_diff(a, b, 4)
}

/// A bare wgpu loop: the engine's last prepared frame recorded straight into a pass, one
/// frame, ms.
fn bare_frame_ms(r: &mut Renderer) -> f64 {
    let device = r.gpu.device.clone();
    let queue = r.gpu.queue.clone();
    let (frame, color, depth) = r.last_frame(W, H).expect("a frame was rendered");
    let once = || {
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("bare"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &color,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            frame.record(&mut pass, 0, true);
        }
        queue.submit([encoder.finish()]);
        device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    };
    let t = Instant::now();
    once();
    t.elapsed().as_secs_f64() * 1e3
}

/// A raw hecs loop writing the same per-instance data (matrices, normal matrix, flags,
/// sources, material index), no grouping or culling. One run, ms.
fn raw_loop_ms(scene: &Scene, out: &mut Vec<InstanceRaw>) -> f64 {
    let states = scene.states;
    {
        let t = Instant::now();
        out.clear();
        let mut materials: HashMap<[u32; 17], u32> = HashMap::new();
        for (mesh, transform, material) in
            scene.world.query::<(&Mesh, &Transform, &Material)>().iter()
        {
            let m = transform.world_from_object;
            let mut bits = [0u32; 17];
            for (slot, c) in [
                material.diffuse,
                material.ambient,
                material.specular,
                material.emissive,
            ]
            .iter()
            .enumerate()
            {
                for (k, v) in c.to_array().iter().enumerate() {
                    bits[slot * 4 + k] = v.to_bits();
                }
            }
            bits[16] = material.power.to_bits();
            let next = materials.len() as u32;
            let index = *materials.entry(bits).or_insert(next);
            out.push(InstanceRaw {
                world_from_object: m.to_cols_array_2d(),
                normal_from_object: Mat4::from_mat3(normal_matrix(&m)).to_cols_array_2d(),
                material: index,
                flags: mesh.has_color1 as u32 | (mesh.has_color2 as u32) << 1,
                sources: packed_sources(&states, mesh.has_color1, mesh.has_color2),
                light_offset: 0,
                light_count: 0,
                id: out.len() as u32,
                base_vertex: 0,
                sincos: 0,
                wave_offset: 0,
                wave_count: 0,
                stage_offset: 0,
                texcoord_base: 0,
                texcoord_sets: 0,
                texcoord_dims: 2,
                constant_offset: 0,
                _pad: 0,
            });
        }
        std::hint::black_box(&out);
        t.elapsed().as_secs_f64() * 1e3
    }
}

/// Engine ECS systems alone (extract + batch, and the GPU forms of their output: instance,
/// light, material arrays), one run, ms.
fn systems_ms(
    scene: &Scene,
    (batcher, staging): (&mut engine::render::bench::Batcher, &mut FrameStaging),
    frame: &mut engine::render::bench::ExtractedFrame,
    options: RenderOptions,
) -> f64 {
    let t = Instant::now();
    extract_into(scene, W, H, true, frame).unwrap();
    let frame = &*frame;
    let b = batcher.batch(frame, options, |id, f| {
        let hash = scene
            .programs
            .hash(id.program.0)
            .unwrap_or(engine::SourceHash(0));
        let kind = scene.programs.get(id.program.0).map(|s| s.kind);
        engine::render::bench::PipelineKey::of_group(hash, kind, id, f, frame)
    });
    staging.build(frame, b, |_| Default::default());
    std::hint::black_box(&staging);
    t.elapsed().as_secs_f64() * 1e3
}

fn main() {
    let mut r = Renderer::headless().expect("a wgpu adapter (lavapipe) is needed");
    let mut report = scene_tests::BenchReport::default();
    let mut line = |s: String| report.line(s);
    line(format!(
        "adapter: {}; {W}x{H}; medians of {FRAMES} frames\n",
        r.gpu.describe()
    ));
    let alone = |f: fn(&mut RenderOptions)| {
        let mut o = RenderOptions::NAIVE;
        f(&mut o);
        o
    };
    let configs = [
        ("naive", RenderOptions::NAIVE),
        ("batching only", alone(|o| o.batching = true)),
        ("specialisation only", alone(|o| o.specialisation = true)),
        ("light culling only", alone(|o| o.light_culling = true)),
        ("frustum culling only", alone(|o| o.frustum_culling = true)),
        ("optimised (all)", RenderOptions::OPTIMISED),
    ];
    let mut baselines = Vec::new();
    let mut quiet = Vec::new();
    for (name, scene) in bench_scenes::all(1.0) {
        line(format!("\n### {name}\n"));
        line("| path | draws/frame | frame ms | engine CPU ms | speed-up | max diff vs naive (LSB) |".into());
        line("|---|---|---|---|---|---|".into());
        // One renderer per configuration on the same device, frames taken round-robin, so
        // the machine's drift spreads over all configurations alike.
        let mut renderers: Vec<Renderer> = configs
            .iter()
            .map(|(_, options)| {
                let mut rr = Renderer::new(r.gpu.clone());
                rr.options = *options;
                rr
            })
            .collect();
        let images: Vec<image::RgbaImage> = renderers
            .iter_mut()
            .map(|rr| rr.render(&scene, W, H).unwrap())
            .collect();
        let draws: Vec<usize> = renderers.iter().map(|rr| rr.stats().draws).collect();
        let mut frame_t = vec![Vec::new(); configs.len()];
        let mut cpu_t = vec![Vec::new(); configs.len()];
        for round in 0..FRAMES + 3 {
            for (k, rr) in renderers.iter_mut().enumerate() {
                let t = Instant::now();
                rr.render_and_wait(&scene, W, H).unwrap();
                let ms = t.elapsed().as_secs_f64() * 1e3;
                let s = rr.stats();
                if round >= 3 {
                    frame_t[k].push(ms);
                    cpu_t[k].push((s.extract_seconds + s.batch_seconds + s.upload_seconds) * 1e3);
                }
            }
        }
        let naive_ms = median(frame_t[0].clone());
        for (k, (what, _)) in configs.iter().enumerate() {
            let frame_ms = median(frame_t[k].clone());
            line(format!(
                "| {what} | {} | {frame_ms:.2} | {:.2} | {:.2}x | {} |",
                draws[k],
                median(cpu_t[k].clone()),
                naive_ms / frame_ms,
                max_diff(&images[0], &images[k])
            ));
        }
        // Interleaved (engine, bare, engine, ...) so drift on this noisy machine cancels.
        r.options = RenderOptions::OPTIMISED;
        let (mut engine_t, mut bare_t, mut sys_t, mut raw_t) = (vec![], vec![], vec![], vec![]);
        let mut same_work_t = vec![];
        let same_work = RenderOptions {
            light_culling: false,
            frustum_culling: false,
            ..RenderOptions::OPTIMISED
        };
        let mut batcher = engine::render::bench::Batcher::default();
        let mut staging = FrameStaging::default();
        let mut raw_out = Vec::new();
        let mut frame = Default::default();
        for i in 0..FRAMES + 3 {
            let t = Instant::now();
            r.render_and_wait(&scene, W, H).unwrap();
            let e = t.elapsed().as_secs_f64() * 1e3;
            let b = bare_frame_ms(&mut r);
            let s = systems_ms(
                &scene,
                (&mut batcher, &mut staging),
                &mut frame,
                RenderOptions::OPTIMISED,
            );
            let s2 = systems_ms(&scene, (&mut batcher, &mut staging), &mut frame, same_work);
            let w = raw_loop_ms(&scene, &mut raw_out);
            if i >= 3 {
                same_work_t.push(s2);
                engine_t.push(e);
                bare_t.push(b);
                sys_t.push(s);
                raw_t.push(w);
            }
        }
        // The ECS side again in a quiet CPU-only loop (no GPU frames between: warm caches).
        let (mut quiet_sys, mut quiet_raw) = (vec![], vec![]);
        for _ in 0..60 {
            quiet_sys.push(systems_ms(
                &scene,
                (&mut batcher, &mut staging),
                &mut frame,
                same_work,
            ));
            quiet_raw.push(raw_loop_ms(&scene, &mut raw_out));
        }
        quiet.push((name, median(quiet_sys), median(quiet_raw)));
        baselines.push((
            name,
            median(engine_t),
            median(bare_t),
            median(sys_t),
            median(same_work_t),
            median(raw_t),
        ));
    }
    line("\n### Against bare wgpu and a raw hecs loop\n".into());
    line("Engine systems = extract + batch (CPU). \"Same work\" leaves out light and frustum culling, which the raw loop does not do.\n".into());
    line("| scene | engine frame ms | bare wgpu ms | ratio (target <= 1.10) | raw hecs loop ms | systems, same work ms | ratio (target <= 1.5) | systems, all optimisations ms | ratio |".into());
    line("|---|---|---|---|---|---|---|---|---|".into());
    for (name, engine_ms, bare, systems, same, raw) in baselines {
        line(format!(
            "| {name} | {engine_ms:.2} | {bare:.2} | {:.3} | {raw:.3} | {same:.3} | {:.2} | {systems:.3} | {:.2} |",
            engine_ms / bare,
            same / raw,
            systems / raw
        ));
    }
    line("\nThe same-work ECS comparison in a quiet CPU-only loop (60 alternating runs, warm caches):\n".into());
    line("| scene | systems, same work ms | raw hecs loop ms | ratio (target <= 1.5) |".into());
    line("|---|---|---|---|".into());
    for (name, sys, raw) in quiet {
        line(format!(
            "| {name} | {sys:.3} | {raw:.3} | {:.2} |",
            sys / raw
        ));
    }
    report.save("batching.md");
}
