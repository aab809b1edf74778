//! Exact f32 outputs for tests: the vertex probe (one texel per vertex) and the float pass
//! both it and the G-buffer use (two Rgba32Float targets read back to the CPU).

use glam::Vec4;

use crate::error::RenderError;
use crate::render::extract::extract;
use crate::render::graph::{PassDesc, RenderGraph};
use crate::render::pipelines::{PassKind, DEPTH_FORMAT, PROBE_FORMAT};
use crate::render::prepare::PreparedFrame;
use crate::render::readback::{Readback, ReadbackBuffer};
use crate::render::renderer::Renderer;
use crate::render::targets::TargetDesc;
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

/// How a float pass draws.
pub(crate) struct FloatPass<'a> {
    pub label: &'static str,
    pub width: u32,
    pub height: u32,
    pub prepared: &'a PreparedFrame,
    /// Index into the pass kinds `prepare` was given.
    pub kind: usize,
    /// Triangles with the scene's depth test (G-buffer) or points without (probe).
    pub triangles: bool,
    /// Clear value of both targets.
    pub clear: wgpu::Color,
}

impl Renderer {
    /// Draws `pass` into two Rgba32Float targets and reads both back.
    pub(crate) fn float_pass(&mut self, pass: FloatPass<'_>) -> Result<[Readback; 2], RenderError> {
        let device = self.gpu.device.clone();
        let (width, height) = (pass.width, pass.height);
        let targets: Vec<_> = ["float0", "float1"]
            .into_iter()
            .map(|name| {
                self.targets.get(
                    &device,
                    TargetDesc {
                        name,
                        width,
                        height,
                        format: PROBE_FORMAT,
                    },
                )
            })
            .collect();
        let depth = pass.triangles.then(|| {
            self.targets.get(
                &device,
                TargetDesc {
                    name: "float_depth",
                    width,
                    height,
                    format: DEPTH_FORMAT,
                },
            )
        });
        let readbacks = [
            ReadbackBuffer::new(&device, width, height, 16),
            ReadbackBuffer::new(&device, width, height, 16),
        ];
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some(pass.label),
        });
        let mut graph: RenderGraph<wgpu::CommandEncoder> = RenderGraph::new();
        graph.add_pass(
            PassDesc {
                name: pass.label,
                reads: vec![],
                writes: vec!["float0", "float1"],
            },
            |encoder| {
                let attachments: Vec<_> = targets
                    .iter()
                    .map(|(_, view)| {
                        Some(wgpu::RenderPassColorAttachment {
                            view,
                            depth_slice: None,
                            resolve_target: None,
                            ops: wgpu::Operations {
                                load: wgpu::LoadOp::Clear(pass.clear),
                                store: wgpu::StoreOp::Store,
                            },
                        })
                    })
                    .collect();
                let depth_attachment =
                    depth
                        .as_ref()
                        .map(|(_, view)| wgpu::RenderPassDepthStencilAttachment {
                            view,
                            depth_ops: Some(wgpu::Operations {
                                load: wgpu::LoadOp::Clear(1.0),
                                store: wgpu::StoreOp::Store,
                            }),
                            stencil_ops: None,
                        });
                let mut render_pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some(pass.label),
                    color_attachments: &attachments,
                    depth_stencil_attachment: depth_attachment,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.prepared
                    .record(&mut render_pass, pass.kind, pass.triangles);
            },
        );
        graph.add_pass(
            PassDesc {
                name: "float_readback",
                reads: vec!["float0", "float1"],
                writes: vec!["float_data"],
            },
            |encoder| {
                for (rb, (tex, _)) in readbacks.iter().zip(&targets) {
                    rb.record(encoder, tex);
                }
            },
        );
        graph.execute(&mut encoder, &["float_data"])?;
        self.gpu.queue.submit([encoder.finish()]);
        let [a, b] = readbacks;
        Ok([a.finish(&device)?, b.finish(&device)?])
    }

    /// Runs `entity`'s vertex stage over every vertex of its mesh and returns the exact f32
    /// outputs (a point list into two Rgba32Float targets, one texel per vertex).
    pub fn probe_vertices(
        &mut self,
        scene: &Scene,
        entity: hecs::Entity,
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
        self.check_size(width, height)?;
        let scope = self
            .gpu
            .device
            .push_error_scope(wgpu::ErrorFilter::Validation);
        let frame = extract(scene, width, height, false)?;
        let prepared = self.prepare(scene, &frame, &[PassKind::Probe], |k| k, Some(entity))?;
        let [a, b] = self.float_pass(FloatPass {
            label: "probe",
            width,
            height,
            prepared: &prepared,
            kind: 0,
            triangles: false,
            clear: wgpu::Color::TRANSPARENT,
        })?;
        if let Some(err) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Validation(err.to_string()));
        }
        Ok((0..count as usize)
            .map(|i| ProbedVertex {
                color0: texel(&a, i),
                color1: texel(&b, i),
            })
            .collect())
    }
}
