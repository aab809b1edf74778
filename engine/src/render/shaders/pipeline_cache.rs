//! `PipelineCache`: shader modules and render pipelines, built on first use.
//!
//! Modules are keyed by the hash of their composed WGSL (prelude + program body, after the
//! variant's preprocessing), not by a scene's [`crate::ProgramId`]: two scenes whose user
//! programs share an id draw with their own shaders, equal programs (and variants that
//! compose to the same text, such as an unlit program under different feature sets) share
//! one module and one pipeline per state, and entries no frame has used for a while can be
//! evicted ([`PipelineCache::evict_unused`]).
//!
//! Three maps: [`PipelineKey`] (program source hash + variant + pass + states) to its
//! pipeline (the per-draw fast path); `(program source, variant)` to the composed text's
//! hash (composing and hashing happen once per pair); and the composed hash to the
//! validated module, with the pipelines built from it per pass and states.

use rustc_hash::{FxHashMap, FxHashSet};

use crate::error::RenderError;
use crate::program_library::{ProgramLibrary, SourceHash};
use crate::render::shaders::pipelines::{build_pipeline, entry_points, PipelineKey};
use crate::render::shaders::{self, Variant};

/// Frames (`Renderer::render_frame` calls) an entry may go unused before
/// [`PipelineCache::begin_frame`] evicts it (one minute at 60 frames per second).
pub const EVICT_AFTER_FRAMES: u64 = 3600;
/// How often (in frames) [`PipelineCache::begin_frame`] looks for unused entries.
const EVICT_EVERY_FRAMES: u64 = 600;

struct CachedPipeline {
    pipeline: wgpu::RenderPipeline,
    /// The shared key: `program` is the composed module's hash, `variant` the default.
    shared: PipelineKey,
    last_used: u64,
}

struct CachedModule {
    module: wgpu::ShaderModule,
    /// The module's entry points (a pass needs its pair).
    entry_points: Vec<String>,
}

/// Caches shader modules by composed source and pipelines by [`PipelineKey`].
#[derive(Default)]
pub struct PipelineCache {
    frame: u64,
    by_key: FxHashMap<PipelineKey, CachedPipeline>,
    composed: FxHashMap<(SourceHash, Variant), SourceHash>,
    modules: FxHashMap<SourceHash, CachedModule>,
    shared: FxHashMap<PipelineKey, wgpu::RenderPipeline>,
}

impl PipelineCache {
    /// Number of distinct pipelines built and still cached.
    pub fn len(&self) -> usize {
        self.shared.len()
    }

    /// True when no pipeline is cached.
    pub fn is_empty(&self) -> bool {
        self.shared.is_empty()
    }

    /// Number of shader modules cached (one per distinct composed source).
    pub fn module_count(&self) -> usize {
        self.modules.len()
    }

    /// Starts a frame: entries used from now on count as used in this frame. Every
    /// `EVICT_EVERY_FRAMES` frames, entries unused for [`EVICT_AFTER_FRAMES`] are dropped.
    pub fn begin_frame(&mut self) {
        self.frame += 1;
        if self.frame.is_multiple_of(EVICT_EVERY_FRAMES) {
            self.evict_unused(EVICT_AFTER_FRAMES);
        }
    }

    /// Drops the pipelines no frame used in the last `max_age` frames (0: all but those of
    /// the current frame), then the modules and composed-source entries nothing uses any
    /// more. Returns the number of modules dropped.
    pub fn evict_unused(&mut self, max_age: u64) -> usize {
        let frame = self.frame;
        self.by_key
            .retain(|_, p| frame.saturating_sub(p.last_used) <= max_age);
        let shared: FxHashSet<PipelineKey> = self.by_key.values().map(|p| p.shared).collect();
        self.shared.retain(|k, _| shared.contains(k));
        let used: FxHashSet<SourceHash> = shared.iter().map(|k| k.program).collect();
        let before = self.modules.len();
        self.modules.retain(|h, _| used.contains(h));
        self.composed.retain(|_, h| used.contains(h));
        before - self.modules.len()
    }

    /// The pipeline for `key`, built on first use; `programs` is the library of the scene
    /// being drawn (it holds the source whose hash `key.program` is).
    pub fn get(
        &mut self,
        device: &wgpu::Device,
        layout: &wgpu::PipelineLayout,
        programs: &ProgramLibrary,
        key: PipelineKey,
    ) -> Result<wgpu::RenderPipeline, RenderError> {
        if let Some(p) = self.by_key.get_mut(&key) {
            p.last_used = self.frame;
            return Ok(p.pipeline.clone());
        }
        let module_hash = self.module(device, programs, key.program, key.variant)?;
        // one pipeline whatever the per-draw dynamic values (stencil reference, blend
        // constant): draws set them
        let shared = PipelineKey {
            program: module_hash,
            variant: Variant::default(),
            draw: key.draw.without_dynamic(),
            ..key
        };
        let pipeline = match self.shared.get(&shared) {
            Some(p) => p.clone(),
            None => {
                let module = &self.modules[&module_hash];
                let (vs, fs) = entry_points(key.pass);
                if ![vs, fs]
                    .iter()
                    .all(|e| module.entry_points.iter().any(|m| m == e))
                {
                    let name = programs.by_hash(key.program).map(|s| s.name.clone());
                    return Err(RenderError::MissingEntryPoints {
                        program: name.unwrap_or_default(),
                        variant: key.variant.name(),
                        entry_points: format!("{vs}/{fs}"),
                    });
                }
                let label = format!("module {:016x} {:?}", module_hash.0, key.pass);
                let p = build_pipeline(device, layout, &module.module, key, &label);
                self.shared.insert(shared, p.clone());
                p
            }
        };
        let cached = CachedPipeline {
            pipeline: pipeline.clone(),
            shared,
            last_used: self.frame,
        };
        self.by_key.insert(key, cached);
        Ok(pipeline)
    }

    /// The composed module of (program, variant): composed, hashed and validated once.
    fn module(
        &mut self,
        device: &wgpu::Device,
        programs: &ProgramLibrary,
        program: SourceHash,
        variant: Variant,
    ) -> Result<SourceHash, RenderError> {
        if let Some(h) = self.composed.get(&(program, variant)) {
            return Ok(*h);
        }
        let source = programs
            .by_hash(program)
            .ok_or(RenderError::UnknownProgramSource(program.0))?;
        let text = shaders::compose_program(source, variant)?;
        let hash = SourceHash::of(&text);
        if let std::collections::hash_map::Entry::Vacant(slot) = self.modules.entry(hash) {
            let naga = shaders::validate_composed(source, variant, &text)?;
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(&format!("{} {}", source.name, variant.name())),
                source: wgpu::ShaderSource::Wgsl(text.into()),
            });
            let entry_points = naga.entry_points.iter().map(|e| e.name.clone()).collect();
            slot.insert(CachedModule {
                module,
                entry_points,
            });
        }
        self.composed.insert((program, variant), hash);
        Ok(hash)
    }
}
