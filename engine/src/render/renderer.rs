//! `Renderer`: uploads an extracted frame and runs the render graph (main pass, readback).

use std::sync::Arc;

use glam::Vec4;

use crate::error::RenderError;
use crate::render::extract::{extract, ExtractedFrame};
use crate::render::gpu::GpuContext;
use crate::render::graph::{PassDesc, RenderGraph};
use crate::render::grow_buffer::GrowBuffer;
use crate::render::mesh_cache::{GpuMesh, MeshCache};
use crate::render::pipelines::{
    Layouts, PassKind, PipelineCache, PipelineKey, COLOR_FORMAT, DEPTH_FORMAT,
};
use crate::render::raw::{DrawRaw, FrameRaw, LightRaw};
use crate::render::readback::ReadbackBuffer;
use crate::render::targets::{TargetDesc, TargetPool};
use crate::scene::Scene;

/// Byte stride between per-draw uniform blocks (DrawRaw rounded up to the 256-byte
/// dynamic-offset alignment).
pub(crate) const DRAW_STRIDE: u64 = 512;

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

/// Renders scenes headless into images (and probes vertex outputs for tests).
pub struct Renderer {
    /// The device this renderer draws with.
    pub gpu: GpuContext,
    layouts: Layouts,
    pub(crate) pipelines: PipelineCache,
    meshes: MeshCache,
    pub(crate) targets: TargetPool,
    frame: wgpu::Buffer,
    lights: GrowBuffer,
    draws: GrowBuffer,
    frame_group: Option<wgpu::BindGroup>,
    draw_group: Option<wgpu::BindGroup>,
    pub(crate) stats: FrameStats,
}

struct PreparedDraw {
    mesh: Arc<GpuMesh>,
    /// One pipeline per pass kind asked of `prepare`, in that order.
    pipelines: Vec<wgpu::RenderPipeline>,
    offset: u32,
}

/// Uploaded draws with the bind groups they are recorded with.
pub(crate) struct Prepared {
    draws: Vec<PreparedDraw>,
    frame_group: wgpu::BindGroup,
    draw_group: wgpu::BindGroup,
}

impl Prepared {
    /// Records every draw with its pipeline for pass kind number `kind`: indexed triangles,
    /// or all vertices as points when `indexed` is false (the probe).
    pub(crate) fn record(&self, pass: &mut wgpu::RenderPass<'_>, kind: usize, indexed: bool) {
        pass.set_bind_group(0, &self.frame_group, &[]);
        for d in &self.draws {
            pass.set_pipeline(&d.pipelines[kind]);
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

    pub(crate) fn check_size(&self, width: u32, height: u32) -> Result<(), RenderError> {
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::BadSize { width, height, max });
        }
        Ok(())
    }

    /// Uploads frame, lights and draws, returning the prepared draws (all when `only` is
    /// None) with a pipeline for each of `passes`, made from the draw's main key by `key_for`.
    pub(crate) fn prepare(
        &mut self,
        scene: &Scene,
        frame: &ExtractedFrame,
        passes: &[PassKind],
        key_for: fn(PipelineKey) -> PipelineKey,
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
            let main = key_for(PipelineKey::main(draw.program.0, &frame.states));
            let pipelines = passes
                .iter()
                .map(|&pass| {
                    self.pipelines.get(
                        device,
                        &self.layouts,
                        &scene.programs,
                        PipelineKey { pass, ..main },
                    )
                })
                .collect::<Result<Vec<_>, _>>()?;
            prepared.push(PreparedDraw {
                mesh: self.meshes.get(device, &draw.mesh),
                pipelines,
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
        self.run_frame(scene, width, height, true)?
            .ok_or_else(|| RenderError::Gpu("the readback pass did not run".into()))
    }

    /// Renders `scene` into the offscreen target without reading it back, and returns once
    /// the GPU has finished (`device.poll` waits): the frame to time in benchmarks.
    pub fn render_and_wait(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        self.run_frame(scene, width, height, false).map(|_| ())
    }

    fn run_frame(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        read_back: bool,
    ) -> Result<Option<image::RgbaImage>, RenderError> {
        self.check_size(width, height)?;
        let scope = self
            .gpu
            .device
            .push_error_scope(wgpu::ErrorFilter::Validation);
        let frame = extract(scene, width, height, true)?;
        let prepared = self.prepare(scene, &frame, &[PassKind::Main], |k| k, None)?;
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
        let readback = read_back.then(|| ReadbackBuffer::new(&device, width, height, 4));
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
                prepared.record(&mut pass, 0, true);
            },
        );
        graph.add_pass(
            PassDesc {
                name: "readback",
                reads: vec!["color"],
                writes: vec!["image"],
            },
            |encoder| {
                if let Some(rb) = &readback {
                    rb.record(encoder, &color_tex);
                }
            },
        );
        let outputs: &[&str] = if read_back { &["image"] } else { &["color"] };
        let passes = graph
            .execute(&mut encoder, outputs)
            .map_err(|e| RenderError::Gpu(e.to_string()))?;
        self.gpu.queue.submit([encoder.finish()]);
        let pixels = if let Some(rb) = readback {
            Some(rb.finish(&device)?)
        } else {
            device
                .poll(wgpu::PollType::wait_indefinitely())
                .map_err(|e| RenderError::Gpu(e.to_string()))?;
            None
        };
        if let Some(err) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(err.to_string()));
        }
        self.stats = FrameStats {
            draws: frame.draws.len(),
            lights: frame.lights.len(),
            passes,
        };
        pixels
            .map(|p| {
                image::RgbaImage::from_raw(width, height, p.data)
                    .ok_or_else(|| RenderError::Gpu("readback size mismatch".into()))
            })
            .transpose()
    }
}
