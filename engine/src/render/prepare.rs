//! Prepare: batch the extracted frame, make its meshes resident, and upload only what
//! changed since the last frame.
//!
//! Change detection: every storage array of bind group 0 (`frame_bindings`) keeps a CPU
//! mirror of what its buffer holds; each frame's array is compared with the mirror element
//! by element, and only the differing runs are written (`storage_array`). An entity whose
//! `Transform` or `Material` changed re-uploads its own instance; the batcher keeps each
//! bucket's instance range in place across frames (see `batch::group_order`), so adding an
//! entity at a bucket's end writes one slot and removing one shifts only the rest of its
//! bucket; a moving camera re-uploads nothing but the frame uniform and the lights
//! (instances are in world space unless the view is not rigid). Meshes upload once.

use std::ops::Range;
use std::time::Instant;

use crate::error::RenderError;
use crate::program_library::SourceHash;
use crate::render::batch::{Batch, RenderOptions};
use crate::render::extract::ExtractedFrame;
use crate::render::frame_bindings::FrameArrayData;
use crate::render::mesh_cache::MeshSlot;
use crate::render::pipelines::{PassKind, PipelineKey};
use crate::render::renderer::Renderer;
use crate::scene::Scene;

/// One recorded draw: a pipeline per pass kind, the mesh slot, the instance range.
pub struct PreparedDraw {
    /// One pipeline per pass kind asked of `prepare`, in that order.
    pub pipelines: Vec<wgpu::RenderPipeline>,
    /// Where the mesh is in the shared buffers.
    pub slot: MeshSlot,
    /// Instances drawn.
    pub instances: Range<u32>,
}

/// A frame ready to record: everything a bare wgpu loop needs to draw it.
pub struct PreparedFrame {
    /// The draws, in order.
    pub draws: Vec<PreparedDraw>,
    /// Group 0 (frame, lights, instances, materials, light indices).
    pub bind_group: wgpu::BindGroup,
    /// The shared vertex buffer.
    pub vertex_buffer: wgpu::Buffer,
    /// The shared index buffer (u32).
    pub index_buffer: wgpu::Buffer,
    /// The entity of each instance.
    pub entities: Vec<hecs::Entity>,
}

impl PreparedFrame {
    /// Records every draw with its pipeline for pass kind number `kind`: indexed triangles,
    /// or all vertices as points when `indexed` is false (the probe).
    pub fn record(&self, pass: &mut wgpu::RenderPass<'_>, kind: usize, indexed: bool) {
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
        if indexed {
            pass.set_index_buffer(self.index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        }
        for d in &self.draws {
            pass.set_pipeline(&d.pipelines[kind]);
            let s = d.slot;
            if indexed {
                pass.draw_indexed(
                    s.first_index..s.first_index + s.index_count,
                    s.base_vertex as i32,
                    d.instances.clone(),
                );
            } else {
                pass.draw(
                    s.base_vertex..s.base_vertex + s.vertex_count,
                    d.instances.clone(),
                );
            }
        }
    }
}

impl Renderer {
    /// Batches and uploads `frame`, returning its draws with a pipeline for each of
    /// `passes` (made from each draw's main key by `key_for`); `only` keeps just that
    /// entity's instance (the vertex probe).
    pub(crate) fn prepare(
        &mut self,
        scene: &Scene,
        frame: &ExtractedFrame,
        passes: &[PassKind],
        key_for: fn(PipelineKey) -> PipelineKey,
        only: Option<hecs::Entity>,
    ) -> Result<PreparedFrame, RenderError> {
        let t0 = Instant::now();
        let options = if only.is_some() {
            RenderOptions {
                frustum_culling: false,
                ..self.options
            }
        } else {
            self.options
        };
        // The batcher's scratch is reused across frames; take it out while self is borrowed.
        let mut batcher = std::mem::take(&mut self.batcher);
        let unknown = std::cell::Cell::new(None);
        batcher.batch(frame, options, |program, features| {
            let hash = scene.programs.hash(program.0).unwrap_or_else(|| {
                unknown.set(Some(program.0 .0));
                SourceHash(0)
            });
            PipelineKey::main(hash, features, &frame.states)
        });
        let result = match unknown.get() {
            Some(id) => Err(RenderError::UnknownProgram(id)),
            None => self.upload_batch(scene, frame, batcher.last_mut(), passes, key_for, only, t0),
        };
        self.batcher = batcher;
        result
    }

    #[allow(clippy::too_many_arguments)] // reason: the private second half of `prepare`
    fn upload_batch(
        &mut self,
        scene: &Scene,
        frame: &ExtractedFrame,
        b: &mut Batch,
        passes: &[PassKind],
        key_for: fn(PipelineKey) -> PipelineKey,
        only: Option<hecs::Entity>,
        t0: Instant,
    ) -> Result<PreparedFrame, RenderError> {
        let t1 = Instant::now();
        let device = self.gpu.device.clone();
        let queue = self.gpu.queue.clone();
        let mut rebind = self.meshes.prune(&queue);
        rebind |= self
            .meshes
            .ensure(&device, &queue, b.draws.iter().map(|d| &d.mesh));
        let mut slots = Vec::with_capacity(b.draws.len());
        for d in &b.draws {
            let slot = self
                .meshes
                .slot(&d.mesh)
                .ok_or(RenderError::Internal("mesh not resident after upload"))?;
            for i in d.instances.clone() {
                b.instances[i as usize].base_vertex = slot.base_vertex;
            }
            let mut slot = slot;
            if frame.states.shade_mode == crate::render_states::ShadeMode::Flat {
                slot.first_index = slot.flat_first_index;
            }
            slots.push(slot);
        }
        let bindings = &mut self.bindings;
        queue.write_buffer(&bindings.frame, 0, bytemuck::bytes_of(&frame.frame));
        let uploads = bindings.arrays.upload(
            &device,
            &queue,
            FrameArrayData {
                lights: &frame.lights,
                instances: &b.instances,
                materials: &frame.materials,
                light_indices: &b.light_indices,
                waves: &frame.waves,
            },
        );
        rebind |= uploads.any_grew();
        let uploaded = uploads.instances.written;
        let bind_group = match &self.bind_group {
            Some(group) if !rebind => group.clone(),
            _ => {
                let group = bindings.bind_group(&device, &self.layouts.frame);
                self.bind_group = Some(group.clone());
                group
            }
        };

        let mut draws = Vec::new();
        for (d, slot) in b.draws.iter().zip(&slots) {
            let instances = match only {
                None => d.instances.clone(),
                Some(entity) => match d
                    .instances
                    .clone()
                    .find(|&i| b.entities[i as usize] == entity)
                {
                    Some(i) => i..i + 1,
                    None => continue,
                },
            };
            let main = key_for(d.key);
            let pipelines = passes
                .iter()
                .map(|&pass| {
                    self.pipelines.get(
                        &device,
                        &self.layouts,
                        &scene.programs,
                        PipelineKey { pass, ..main },
                    )
                })
                .collect::<Result<Vec<_>, _>>()?;
            draws.push(PreparedDraw {
                pipelines,
                slot: *slot,
                instances,
            });
        }
        let t2 = Instant::now();
        self.stats.instances = b.drawn;
        self.stats.instances_uploaded = uploaded;
        self.stats.frustum_culled = b.frustum_culled;
        self.stats.light_refs = b.light_refs;
        self.stats.batch_seconds = (t1 - t0).as_secs_f64();
        self.stats.upload_seconds = (t2 - t1).as_secs_f64();
        Ok(PreparedFrame {
            draws,
            bind_group,
            vertex_buffer: self.meshes.vertices.buffer.clone(),
            index_buffer: self.meshes.indices.buffer.clone(),
            entities: b.entities.clone(),
        })
    }
}
