//! `Renderer`: uploads an extracted frame and runs the render graph (main pass, readback).

use std::sync::Arc;

use glam::Vec4;

use crate::error::RenderError;
use crate::render::extract::{extract, ExtractedFrame};
use crate::render::gpu::GpuContext;
use crate::render::graph::{PassDesc, RenderGraph};
use crate::render::mesh_cache::{GpuMesh, MeshCache};
use crate::render::pipelines::{
    Layouts, PipelineCache, PipelineKey, COLOR_FORMAT, DEPTH_FORMAT, PROBE_FORMAT,
};
use crate::render::raw::{DrawRaw, FrameRaw, LightRaw};
use crate::render::readback::ReadbackBuffer;
use crate::render::targets::{TargetDesc, TargetPool};
use crate::scene::Scene;

/// Byte stride between per-draw uniform blocks (DrawRaw rounded up to the 256-byte
/// dynamic-offset alignment).
const DRAW_STRIDE: u64 = 512;

/// What the last frame did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// Draw calls recorded.
    pub draws: usize,
    /// Lights uploaded.
    pub lights: usize,
    /// Graph passes that ran, in order.
    pub passes: Vec<&'static str>,
}

/// The lit colours of one vertex, exactly as the vertex stage output them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbedVertex {
    /// Diffuse output colour0 (saturated).
    pub color0: Vec4,
    /// Specular output colour1 (saturated).
    pub color1: Vec4,
}

struct GrowBuffer {
    buffer: wgpu::Buffer,
    capacity: u64,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl GrowBuffer {
    fn new(
        device: &wgpu::Device,
        label: &'static str,
        capacity: u64,
        usage: wgpu::BufferUsages,
    ) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: capacity,
            usage,
            mapped_at_creation: false,
        });
        Self {
            buffer,
            capacity,
            usage,
            label,
        }
    }

    /// Makes room for `size` bytes; returns true when the buffer was replaced.
    fn reserve(&mut self, device: &wgpu::Device, size: u64) -> bool {
        if size <= self.capacity {
            return false;
        }
        *self = Self::new(device, self.label, size.next_power_of_two(), self.usage);
        true
    }
}

/// Renders scenes headless into images (and probes vertex outputs for tests).
pub struct Renderer {
    /// The device this renderer draws with.
    pub gpu: GpuContext,
    layouts: Layouts,
    pipelines: PipelineCache,
    meshes: MeshCache,
    targets: TargetPool,
    frame: wgpu::Buffer,
    lights: GrowBuffer,
    draws: GrowBuffer,
    frame_group: Option<wgpu::BindGroup>,
    draw_group: Option<wgpu::BindGroup>,
    stats: FrameStats,
}

struct PreparedDraw {
    mesh: Arc<GpuMesh>,
    pipeline: wgpu::RenderPipeline,
    offset: u32,
}

/// Uploaded draws with the bind groups they are recorded with.
struct Prepared {
    draws: Vec<PreparedDraw>,
    frame_group: wgpu::BindGroup,
    draw_group: wgpu::BindGroup,
}

impl Prepared {
    /// Records every draw: indexed triangles for the main pass, all vertices as points for
    /// the probe.
    fn record(&self, pass: &mut wgpu::RenderPass<'_>, indexed: bool) {
        pass.set_bind_group(0, &self.frame_group, &[]);
        for d in &self.draws {
            pass.set_pipeline(&d.pipeline);
            pass.set_bind_group(1, &self.draw_group, &[d.offset]);
            pass.set_vertex_buffer(0, d.mesh.vertices.slice(..));
            if indexed {
                pass.set_index_buffer(d.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..d.mesh.index_count, 0, 0..1);
            } else {
                pass.draw(0..d.mesh.vertex_count, 0..1);
            }
        }
    }
}

impl Renderer {
    /// A renderer on the given device.
    pub fn new(gpu: GpuContext) -> Self {
        let device = &gpu.device;
        let layouts = Layouts::new(device);
        let frame = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame"),
            size: std::mem::size_of::<FrameRaw>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let lights = GrowBuffer::new(device, "lights", 8 * 112, wgpu::BufferUsages::STORAGE);
        let draws = GrowBuffer::new(
            device,
            "draws",
            64 * DRAW_STRIDE,
            wgpu::BufferUsages::UNIFORM,
        );
        Self {
            gpu,
            layouts,
            pipelines: PipelineCache::default(),
            meshes: MeshCache::default(),
            targets: TargetPool::default(),
            frame,
            lights,
            draws,
            frame_group: None,
            draw_group: None,
            stats: FrameStats::default(),
        }
    }

    /// A renderer on a new headless device (see [`GpuContext::headless`]).
    pub fn headless() -> Result<Self, RenderError> {
        Ok(Self::new(GpuContext::headless()?))
    }

    /// Statistics of the last render.
    pub fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// Total texture allocations of transient targets (flat when frames reuse them).
    pub fn target_allocations(&self) -> usize {
        self.targets.allocations()
    }

    /// Total mesh uploads.
    pub fn mesh_uploads(&self) -> usize {
        self.meshes.uploads()
    }

    fn check_size(&self, width: u32, height: u32) -> Result<(), RenderError> {
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::BadSize { width, height, max });
        }
        Ok(())
    }

    /// Uploads frame, lights and draws, returning the prepared draws (all when `only` is None).
    fn prepare(
        &mut self,
        scene: &Scene,
        frame: &ExtractedFrame,
        probe: bool,
        only: Option<hecs::Entity>,
    ) -> Result<Prepared, RenderError> {
        let device = &self.gpu.device;
        let queue = &self.gpu.queue;
        queue.write_buffer(&self.frame, 0, bytemuck::bytes_of(&frame.frame));
        let light_bytes: &[u8] = bytemuck::cast_slice(&frame.lights);
        let mut regroup = self.lights.reserve(
            device,
            light_bytes.len().max(std::mem::size_of::<LightRaw>()) as u64,
        );
        if !light_bytes.is_empty() {
            queue.write_buffer(&self.lights.buffer, 0, light_bytes);
        }
        regroup |= self
            .draws
            .reserve(device, (frame.draws.len().max(1) as u64) * DRAW_STRIDE);
        if regroup || self.frame_group.is_none() {
            self.frame_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("frame"),
                layout: &self.layouts.frame,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: self.frame.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: self.lights.buffer.as_entire_binding(),
                    },
                ],
            }));
            self.draw_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("draw"),
                layout: &self.layouts.draw,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &self.draws.buffer,
                        offset: 0,
                        size: wgpu::BufferSize::new(std::mem::size_of::<DrawRaw>() as u64),
                    }),
                }],
            }));
        }
        let mut staged = vec![0u8; frame.draws.len() * DRAW_STRIDE as usize];
        let mut prepared = Vec::new();
        for (i, draw) in frame.draws.iter().enumerate() {
            let start = i * DRAW_STRIDE as usize;
            staged[start..start + std::mem::size_of::<DrawRaw>()]
                .copy_from_slice(bytemuck::bytes_of(&draw.raw));
            if only.is_some_and(|e| e != draw.entity) {
                continue;
            }
            let key = PipelineKey {
                probe,
                ..PipelineKey::main(draw.program.0, &frame.states)
            };
            let pipeline = self
                .pipelines
                .get(device, &self.layouts, &scene.programs, key)?;
            prepared.push(PreparedDraw {
                mesh: self.meshes.get(device, &draw.mesh),
                pipeline,
                offset: start as u32,
            });
        }
        if !staged.is_empty() {
            queue.write_buffer(&self.draws.buffer, 0, &staged);
        }
        self.meshes.prune();
        let (Some(frame_group), Some(draw_group)) =
            (self.frame_group.clone(), self.draw_group.clone())
        else {
            unreachable!("bind groups are created above whenever missing");
        };
        Ok(Prepared {
            draws: prepared,
            frame_group,
            draw_group,
        })
    }

    /// Renders `scene` into a `width x height` RGBA8 image (UNORM, no sRGB encode).
    pub fn render(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<image::RgbaImage, RenderError> {
        self.check_size(width, height)?;
        let scope = self
            .gpu
            .device
            .push_error_scope(wgpu::ErrorFilter::Validation);
        let frame = extract(scene, width, height, true)?;
        let prepared = self.prepare(scene, &frame, false, None)?;
        let device = self.gpu.device.clone();
        let (color_tex, color_view) = self.targets.get(
            &device,
            TargetDesc {
                name: "color",
                width,
                height,
                format: COLOR_FORMAT,
            },
        );
        let (_, depth_view) = self.targets.get(
            &device,
            TargetDesc {
                name: "depth",
                width,
                height,
                format: DEPTH_FORMAT,
            },
        );
        let readback = ReadbackBuffer::new(&device, width, height, 4);
        let clear = frame.clear_color.clamp(Vec4::ZERO, Vec4::ONE);

        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        let mut graph: RenderGraph<wgpu::CommandEncoder> = RenderGraph::new();
        graph.add_pass(
            PassDesc {
                name: "main",
                reads: vec![],
                writes: vec!["color", "depth"],
            },
            |encoder| {
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("main"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &color_view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color {
                                r: clear.x as f64,
                                g: clear.y as f64,
                                b: clear.z as f64,
                                a: clear.w as f64,
                            }),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                        view: &depth_view,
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
                prepared.record(&mut pass, true);
            },
        );
        graph.add_pass(
            PassDesc {
                name: "readback",
                reads: vec!["color"],
                writes: vec!["image"],
            },
            |encoder| readback.record(encoder, &color_tex),
        );
        let passes = graph
            .execute(&mut encoder, &["image"])
            .map_err(|e| RenderError::Gpu(e.to_string()))?;
        self.gpu.queue.submit([encoder.finish()]);
        let pixels = readback.finish(&device)?;
        if let Some(err) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(err.to_string()));
        }
        self.stats = FrameStats {
            draws: frame.draws.len(),
            lights: frame.lights.len(),
            passes,
        };
        image::RgbaImage::from_raw(width, height, pixels.data)
            .ok_or_else(|| RenderError::Gpu("readback size mismatch".into()))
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
            .map_err(|_| RenderError::Gpu("probed entity has no Mesh".into()))?;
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
        let prepared = self.prepare(scene, &frame, true, Some(entity))?;
        let device = self.gpu.device.clone();
        let targets: Vec<_> = ["probe_color0", "probe_color1"]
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
        let readbacks = [
            ReadbackBuffer::new(&device, width, height, 16),
            ReadbackBuffer::new(&device, width, height, 16),
        ];
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("probe"),
        });
        let mut graph: RenderGraph<wgpu::CommandEncoder> = RenderGraph::new();
        graph.add_pass(
            PassDesc {
                name: "probe",
                reads: vec![],
                writes: vec!["probe_color0", "probe_color1"],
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
                                load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                                store: wgpu::StoreOp::Store,
                            },
                        })
                    })
                    .collect();
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("probe"),
                    color_attachments: &attachments,
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                prepared.record(&mut pass, false);
            },
        );
        graph.add_pass(
            PassDesc {
                name: "probe_readback",
                reads: vec!["probe_color0", "probe_color1"],
                writes: vec!["probe_data"],
            },
            |encoder| {
                for (rb, (tex, _)) in readbacks.iter().zip(&targets) {
                    rb.record(encoder, tex);
                }
            },
        );
        graph
            .execute(&mut encoder, &["probe_data"])
            .map_err(|e| RenderError::Gpu(e.to_string()))?;
        self.gpu.queue.submit([encoder.finish()]);
        let [a, b] = readbacks;
        let (a, b) = (a.finish(&device)?, b.finish(&device)?);
        if let Some(err) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(err.to_string()));
        }
        let texels = |data: &[u8], i: usize| -> Vec4 {
            let f: [f32; 4] = bytemuck::pod_read_unaligned(&data[i * 16..i * 16 + 16]);
            Vec4::from_array(f)
        };
        Ok((0..count as usize)
            .map(|i| ProbedVertex {
                color0: texels(&a.data, i),
                color1: texels(&b.data, i),
            })
            .collect())
    }
}
