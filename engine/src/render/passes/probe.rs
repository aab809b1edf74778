//! Exact f32 outputs for tests: the vertex probe (one texel per vertex) and the float pass
//! both it and the G-buffer use (two Rgba32Float targets read back to the CPU).

use glam::Vec4;

use crate::error::RenderError;
use crate::render::frame::extract::extract;
use crate::render::frame::prepared::PreparedFrame;
use crate::render::graph::RenderGraph;
use crate::render::limits::{ErrorScopes, TargetKind};
use crate::render::passes::main::begin_pass;
use crate::render::passes::readback::{readback_pass, Readback, ReadbackBuffer};
use crate::render::renderer::Renderer;
use crate::render::resources::targets::TargetDesc;
use crate::render::shaders::pipelines::{depth_format, PassKind, PROBE_FORMAT};
use crate::scene::Scene;

/// The lit colours of one vertex, exactly as the vertex stage output them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbedVertex {
    /// Diffuse output colour0 (saturated).
    pub color0: Vec4,
    /// Specular output colour1 (saturated).
    pub color1: Vec4,
}

/// Texel `i` of an Rgba32Float readback.
pub(crate) fn texel(readback: &Readback, i: usize) -> Vec4 {
    let f: [f32; 4] = bytemuck::pod_read_unaligned(&readback.data[i * 16..i * 16 + 16]);
    Vec4::from_array(f)
}

/// How one float pass draws.
pub(crate) struct FloatPass {
    /// Pass name; its two targets are `{label}.0` / `{label}.1` in dumps.
    pub label: &'static str,
    /// The two colour targets' names (also their readback slots).
    pub targets: [&'static str; 2],
    /// Index into the pass kinds `prepare` was given.
    pub kind: usize,
    /// Triangles with the scene's depth test (G-buffer) or points without (probe).
    pub triangles: bool,
    /// Clear value of both targets.
    pub clear: wgpu::Color,
}

impl Renderer {
    /// Draws each of `passes` into two Rgba32Float targets and reads them all back: one
    /// graph (the passes share one depth target, written in turn), one submit.
    pub(crate) fn float_frame(
        &mut self,
        (width, height): (u32, u32),
        (prepared, shadows): (
            &PreparedFrame,
            &[crate::render::shadow::views::PreparedShadow],
        ),
        passes: &[FloatPass],
    ) -> Result<Vec<[Readback; 2]>, RenderError> {
        let device = self.gpu.device.clone();
        self.targets.begin_frame();
        self.readbacks.begin_frame();
        let readbacks: Vec<[ReadbackBuffer; 2]> = passes
            .iter()
            .map(|p| {
                p.targets
                    .map(|slot| self.readbacks.get(&device, slot, width, height, 16))
            })
            .collect();
        let target = |name, format| TargetDesc::new(name, width, height, format);
        let mut graph = RenderGraph::new();
        let maps =
            crate::render::shadow::views::shadow_passes(&mut graph, &self.shadow_maps, shadows);
        let mut depth = graph.create_texture(target("float_depth", depth_format(&device)));
        let mut outputs = Vec::new();
        for (pass, rbs) in passes.iter().zip(&readbacks) {
            let [a, b] = pass
                .targets
                .map(|name| graph.create_texture(target(name, PROBE_FORMAT)));
            let mut p = graph.add_pass(pass.label);
            for &m in &maps {
                p.read(m);
            }
            let colors = [p.write(a), p.write(b)];
            let depth_used = pass.triangles.then(|| p.write(depth));
            if let Some(d) = depth_used {
                depth = d;
            }
            let (kind, triangles, clear, label) =
                (pass.kind, pass.triangles, pass.clear, pass.label);
            p.record(move |ctx| {
                let mut rp = begin_pass(ctx, label, &colors, depth_used, (clear, 0, 1.0));
                prepared.record(&mut rp, kind, triangles);
            });
            for (color, rb) in colors.into_iter().zip(rbs) {
                let sink = readback_pass(&mut graph, "float_readback", "float_data", color, rb);
                outputs.push(sink.into());
            }
        }
        if self.keep_graph_dump {
            self.graph_dump = Some(graph.dump(&outputs)?);
        }
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("float frame"),
        });
        graph.execute(&device, &mut self.targets, &mut encoder, &outputs)?;
        self.gpu.queue.submit([encoder.finish()]);
        readbacks
            .iter()
            .map(|[a, b]| Ok([a.finish(&device)?, b.finish(&device)?]))
            .collect()
    }

    /// Runs `entity`'s vertex stage over every vertex of its mesh and returns the exact f32
    /// outputs (a point list into two Rgba32Float targets, one texel per vertex).
    pub fn probe_vertices(
        &mut self,
        scene: &Scene,
        entity: hecs::Entity,
    ) -> Result<Vec<ProbedVertex>, RenderError> {
        self.probe_pass(scene, entity, PassKind::Probe)
    }

    /// Runs `entity`'s vertex stage over every vertex of its mesh and returns texture stage
    /// 0's and 1's coordinates per vertex exactly as it computed them (after generation
    /// and the texture transform, before interpolation and the projective divide; zeros
    /// for a stage past the entity's last one) in `color0` / `color1`. Lit programs only.
    pub fn probe_texcoords(
        &mut self,
        scene: &Scene,
        entity: hecs::Entity,
    ) -> Result<Vec<ProbedVertex>, RenderError> {
        self.probe_pass(scene, entity, PassKind::ProbeTexcoords)
    }

    fn probe_pass(
        &mut self,
        scene: &Scene,
        entity: hecs::Entity,
        kind: PassKind,
    ) -> Result<Vec<ProbedVertex>, RenderError> {
        let count = scene
            .world
            .get::<&crate::mesh::Mesh>(entity)
            .map(|m| m.vertices.len() as u32)
            .map_err(|_| RenderError::MissingMesh(format!("{entity:?}")))?;
        if count == 0 {
            return Ok(Vec::new());
        }
        let width = count.min(1024);
        let height = count.div_ceil(width);
        self.check_size(TargetKind::Probe, width, height)?;
        let scopes = ErrorScopes::push(&self.gpu.device);
        // a frame like any other: pipelines unused for a while are evicted (bounded memory
        // however many probes run)
        self.pipelines.begin_frame();
        let frame = extract(scene, width, height, false)?;
        let prepared = self.prepare(scene, &frame, &[kind], |k| k, Some(entity))?;
        let probe = FloatPass {
            label: "probe",
            targets: ["probe.0", "probe.1"],
            kind: 0,
            triangles: false,
            clear: wgpu::Color::TRANSPARENT,
        };
        let out = self.float_frame((width, height), (&prepared, &[]), &[probe]);
        scopes.pop()?;
        let [a, b] = out?
            .pop()
            .ok_or(RenderError::Internal("the probe pass did not run"))?;
        Ok((0..count as usize)
            .map(|i| ProbedVertex {
                color0: texel(&a, i),
                color1: texel(&b, i),
            })
            .collect())
    }
}
