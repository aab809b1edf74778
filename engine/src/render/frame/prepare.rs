//! Prepare: batch the extracted frame, make its meshes resident, build the GPU forms of the
//! frame (the `raw` structs are made here and nowhere else), and upload only what changed
//! since the last frame.
//!
//! Data flows one way: extract -> batch -> prepare. The batch is read, never edited: the
//! GPU instance array is built from its instances plus the mesh slot of each draw.
//!
//! Change detection: every storage array of bind group 0 (`frame_bindings`) keeps a CPU
//! mirror of what its buffer holds; each frame's array is compared with the mirror element
//! by element, and only the differing runs are written (`storage_array`). An entity whose
//! `Transform` or `Material` changed re-uploads its own instance; the batcher keeps each
//! bucket's instance range in place across frames (see `batch::buckets`), so adding an
//! entity at a bucket's end writes one slot and removing one shifts only the rest of its
//! bucket; a moving camera re-uploads nothing but the frame block and the lights
//! (instances are in world space unless the view is not rigid). Meshes upload once.

use std::time::Instant;

use crate::error::RenderError;
use crate::program_library::SourceHash;
use crate::render::frame::batch::{Batch, RenderOptions};
use crate::render::frame::bindings::FrameBindings;
use crate::render::frame::extract::ExtractedFrame;
use crate::render::renderer::Renderer;
use crate::render::resources::mesh_cache::MeshTooLarge;
use crate::render::shaders::pipelines::{PassKind, PipelineKey};
use crate::render_states::ShadeMode;
use crate::scene::Scene;

use crate::render::frame::prepared::{PreparedDraw, PreparedFrame};
use crate::shader_program::ProgramKind;

impl Renderer {
    /// Batches and uploads `frame`, returning its draws with a pipeline for each of
    /// `passes` (each draw's main key with the pass set, then `key_for`); `only` keeps just that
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
        let unlit_pretransformed = std::cell::Cell::new(None);
        let raw_points = std::cell::Cell::new(None);
        let batch = batcher.batch(frame, options, |id, features| {
            let program = id.program.0;
            let hash = scene.programs.hash(program).unwrap_or_else(|| {
                unknown.set(Some(program.0));
                SourceHash(0)
            });
            let kind = scene.programs.get(program).map(|s| s.kind);
            if id.pretransformed && kind != Some(ProgramKind::Lit) {
                let name = scene.programs.get(program).map(|s| s.name.clone());
                unlit_pretransformed.set(Some(name.unwrap_or_default()));
            }
            if id.points && kind == Some(ProgramKind::Raw) {
                let name = scene.programs.get(program).map(|s| s.name.clone());
                raw_points.set(Some(name.unwrap_or_default()));
            }
            PipelineKey::of_group(hash, kind, id, features, frame)
        });
        let result = match (
            unknown.get(),
            unlit_pretransformed.take(),
            raw_points.take(),
        ) {
            (Some(id), _, _) => Err(RenderError::UnknownProgram(id)),
            (None, Some(id), _) => Err(RenderError::PretransformedProgram(id)),
            (None, None, Some(id)) => Err(RenderError::PointListProgram(id)),
            (None, None, None) => {
                self.upload_batch(scene, frame, batch, (passes, key_for), only, t0)
            }
        };
        self.stats.derived_recomputed = batcher.recomputed;
        self.batcher = batcher;
        result
    }

    /// The entity of each instance slot of the last prepared frame (`Entity::DANGLING` for
    /// unused slots): what a G-buffer's instance ids refer to.
    pub(crate) fn instance_entities(&self) -> &[hecs::Entity] {
        &self.batcher.last().entities
    }

    /// The second half of [`Renderer::prepare`]: meshes, uploads, bind group, pipelines.
    fn upload_batch(
        &mut self,
        scene: &Scene,
        frame: &ExtractedFrame,
        b: &Batch,
        (passes, key_for): (&[PassKind], fn(PipelineKey) -> PipelineKey),
        only: Option<hecs::Entity>,
        t0: Instant,
    ) -> Result<PreparedFrame, RenderError> {
        let t1 = Instant::now();
        let (mut draws, mut rebind) = self.resident_draws(frame, b)?;
        let FrameBindings {
            frame: uniform,
            arrays,
        } = &mut self.bindings;
        let staging = &mut self.staging;
        staging.build(frame, b, |d| draws[d].slot);
        let queue = &self.gpu.queue;
        queue.write_buffer(uniform, 0, bytemuck::bytes_of(&staging.frame));
        let uploads = arrays.upload(&self.gpu.device, queue, staging.arrays(b));
        rebind |= uploads.any_grew();
        // a group built before the shared mesh buffers were re-packed (by this view or
        // another: render targets' views share them) binds stale buffers
        let relocations = self.meshes.relocations();
        let (shadow_view, shadow_sampler, shadow_key) =
            self.shadow_maps.binding(self.bind_shadow_maps);
        let built_for = (relocations, shadow_key);
        let bind_group = match &self.bind_group {
            Some((group, built)) if !rebind && *built == built_for => group.clone(),
            _ => {
                let group = self.bindings.bind_group(
                    &self.gpu.device,
                    &self.layouts.frame,
                    &self.meshes.texcoords.buffer,
                    (shadow_view, shadow_sampler),
                );
                self.bind_group = Some((group.clone(), built_for));
                group
            }
        };
        let (pipelines, transparent_start) =
            self.select_draws(scene, b, &mut draws, (passes, key_for), only)?;
        let t2 = Instant::now();
        self.stats.instances = b.drawn;
        self.stats.instances_uploaded = uploads.instances.written;
        self.stats.frustum_culled = b.frustum_culled;
        self.stats.light_refs = b.light_refs;
        self.stats.batch_seconds = (t1 - t0).as_secs_f64();
        self.stats.upload_seconds = (t2 - t1).as_secs_f64();
        Ok(PreparedFrame {
            draws,
            transparent_start,
            pipelines,
            passes: passes.len(),
            bind_group,
            vertex_buffer: self.meshes.vertices.buffer.clone(),
            index_buffer: self.meshes.indices.buffer.clone(),
        })
    }

    /// Makes the meshes of `b`'s draws resident; returns every draw with its mesh slot
    /// (flat shading's index copy when the states ask for it), and whether the shared
    /// buffers were replaced (the bind group must be rebuilt).
    fn resident_draws(
        &mut self,
        frame: &ExtractedFrame,
        b: &Batch,
    ) -> Result<(Vec<PreparedDraw>, bool), RenderError> {
        let device = &self.gpu.device;
        let queue = &self.gpu.queue;
        let mut rebind = self.meshes.prune(queue);
        self.textures.prune();
        let mut set_groups: Vec<Option<wgpu::BindGroup>> = vec![None; frame.texture_sets.len()];
        rebind |= self
            .meshes
            .ensure(device, queue, b.draws.iter().map(|d| &d.mesh))
            .map_err(|e| mesh_too_large(frame, e))?;
        let flat = frame.states.shade_mode == ShadeMode::Flat;
        let draws = b
            .draws
            .iter()
            .map(|d| {
                let mut slot = self
                    .meshes
                    .slot(&d.mesh)
                    .ok_or(RenderError::Internal("mesh not resident after upload"))?;
                if flat {
                    slot.first_index = slot.flat_first_index;
                }
                let set = d.texture_set as usize;
                if set != 0 && set_groups[set].is_none() {
                    set_groups[set] = Some(self.textures.bind_group(
                        device,
                        queue,
                        &frame.texture_sets[set],
                    )?);
                }
                Ok(PreparedDraw {
                    slot,
                    instances: d.instances.clone(),
                    textures: set_groups[set].clone(),
                    stencil_reference: d.key.draw.stencil.map_or(0, |s| u32::from(s.reference)),
                    blend_constant: d.key.draw.blend_constant(),
                })
            })
            .collect::<Result<Vec<_>, RenderError>>()?;
        Ok((draws, rebind))
    }

    /// Keeps the draws to record (with `only`, just that entity's instance) and returns
    /// their pipelines, one per pass kind each, and how many kept draws are opaque (the
    /// transparent phase's first draw).
    fn select_draws(
        &mut self,
        scene: &Scene,
        b: &Batch,
        draws: &mut Vec<PreparedDraw>,
        (passes, key_for): (&[PassKind], fn(PipelineKey) -> PipelineKey),
        only: Option<hecs::Entity>,
    ) -> Result<(Vec<wgpu::RenderPipeline>, usize), RenderError> {
        let device = self.gpu.device.clone();
        let mut pipelines = Vec::with_capacity(draws.len() * passes.len());
        let (mut kept, mut opaque) = (0, 0);
        for (i, d) in b.draws.iter().enumerate() {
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
            for &pass in passes {
                // `key_for` sees the pass (a debug view keys its passes apart)
                let key = key_for(PipelineKey { pass, ..d.key });
                pipelines.push(
                    self.pipelines.get(
                        &device,
                        self.layouts.for_texturing(
                            &device,
                            &mut self.textures,
                            key.variant.texturing,
                        ),
                        &scene.programs,
                        key,
                    )?,
                );
            }
            draws.swap(kept, i);
            draws[kept].instances = instances;
            if i < b.transparent_start {
                opaque = kept + 1;
            }
            kept += 1;
        }
        draws.truncate(kept);
        Ok((pipelines, opaque))
    }
}

/// The error for a mesh that does not fit the shared buffers, naming an entity drawing it.
fn mesh_too_large(frame: &ExtractedFrame, e: MeshTooLarge) -> RenderError {
    let entity = frame
        .objects
        .iter()
        .find(|o| frame.meshes[o.mesh as usize].id() == e.mesh)
        .map_or_else(|| format!("mesh {}", e.mesh), |o| format!("{:?}", o.entity));
    RenderError::MeshTooLarge {
        entity,
        vertices: e.vertices,
        indices: e.indices,
        buffer: e.buffer,
        needed: e.needed,
        limit: e.limit,
    }
}
