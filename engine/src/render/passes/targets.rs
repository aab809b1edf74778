//! Render targets' views ([`crate::RenderTarget`]): which target cameras a frame needs (a
//! stage of something the main view draws samples their texture), each view extracted from
//! its camera and prepared with its own frame bindings and batcher (both views' data live
//! in one submit), and the graph pass that draws it into the target's texture, which the
//! main pass then reads (the graph orders them by that read).

use glam::Vec4;
use rustc_hash::FxHashSet;

use crate::camera::Camera;
use crate::error::RenderError;
use crate::render::frame::batch::Batcher;
use crate::render::frame::bindings::FrameBindings;
use crate::render::frame::extract::{extract_view_into, ExtractedFrame};
use crate::render::frame::prepared::PreparedFrame;
use crate::render::graph::{RenderGraph, TextureHandle};
use crate::render::passes::main::{begin_pass, clear_color};
use crate::render::renderer::Renderer;
use crate::render::resources::targets::TargetDesc;
use crate::render::resources::texture_cache::TextureCache;
use crate::render::shaders::pipelines::{PassKind, PipelineKey};
use crate::render_target::RenderTarget;
use crate::scene::Scene;

/// A frame's prepared views: the kept shadow maps, the render targets, the main view.
pub(crate) type PreparedViews = (
    Vec<crate::render::shadow::views::PreparedShadow>,
    Vec<PreparedTarget>,
    PreparedFrame,
);

/// One target view, prepared.
pub(crate) struct PreparedTarget {
    /// The target texture's id.
    texture: u64,
    width: u32,
    height: u32,
    clear: Vec4,
    prepared: PreparedFrame,
}

/// What one target view keeps across frames: its frame bindings and group-0 bind group,
/// its batcher (per-entity data and instance slots are per view) and extraction scratch.
#[derive(Default)]
pub(crate) struct ViewSlot {
    bindings: Option<FrameBindings>,
    bind_group: Option<(wgpu::BindGroup, (usize, u64))>,
    batcher: Batcher,
    frame: ExtractedFrame,
}

impl ViewSlot {
    /// The view's extracted frame, to fill.
    pub(crate) fn frame_mut(&mut self) -> &mut ExtractedFrame {
        &mut self.frame
    }

    /// The view's extracted frame.
    pub(crate) fn frame_ref(&self) -> &ExtractedFrame {
        &self.frame
    }

    /// Creates the view's frame bindings on first use.
    pub(crate) fn ensure_bindings(&mut self, device: &wgpu::Device) {
        self.bindings
            .get_or_insert_with(|| FrameBindings::new(device));
    }
}

impl Renderer {
    /// Prepares the target views `main` samples, then the main view itself with pipelines
    /// for `passes` (`PassKind::Main` first; a debug view adds its own). The views share
    /// the mesh buffers: if preparing the main view re-packed them (a compaction moves
    /// slots in place), the target views are prepared again so their draws see the new
    /// slots (their meshes are then resident and packed: nothing moves again).
    pub(crate) fn prepare_views(
        &mut self,
        scene: &Scene,
        main: &mut ExtractedFrame,
        (passes, key_for): (&[PassKind], fn(PipelineKey) -> PipelineKey),
    ) -> Result<PreparedViews, RenderError> {
        // the shadow views first: the main frame's lights learn their maps
        let relocations = self.meshes.relocations();
        self.bind_shadow_maps = false;
        let (mut shadows, assignments) = self.prepare_shadows(scene, main)?;
        crate::render::shadow::views::assign_shadows(main, &assignments);
        let mut targets = self.prepare_targets(scene, main)?;
        // only the main view binds the shadow array (the shadow passes write it)
        self.bind_shadow_maps = true;
        let prepared = self.prepare(scene, main, passes, key_for, None);
        self.bind_shadow_maps = false;
        let prepared = prepared?;
        if self.meshes.relocations() != relocations {
            // the views prepared before a re-pack draw stale slots: again (the main view's
            // statistics kept)
            let stats = self.stats.clone();
            if !targets.is_empty() {
                targets = self.prepare_targets(scene, main)?;
            }
            if !shadows.is_empty() {
                shadows = self.prepare_shadows(scene, main)?.0;
            }
            self.stats = stats;
        }
        Ok((shadows, targets, prepared))
    }

    /// Prepares the view of every target camera whose texture `main` samples (entity
    /// order; of cameras sharing a target the first draws it); the others cost nothing.
    fn prepare_targets(
        &mut self,
        scene: &Scene,
        main: &ExtractedFrame,
    ) -> Result<Vec<PreparedTarget>, RenderError> {
        let sampled: FxHashSet<u64> = main
            .texture_sets
            .iter()
            .flat_map(|s| s.stages.iter())
            .filter(|st| st.texture.is_render_target())
            .map(|st| st.texture.id())
            .collect();
        if sampled.is_empty() {
            return Ok(Vec::new());
        }
        let mut cameras: Vec<(hecs::Entity, Camera, RenderTarget)> = scene
            .world
            .query::<(hecs::Entity, &Camera, &RenderTarget)>()
            .iter()
            .filter(|(_, _, t)| sampled.contains(&t.texture().id()))
            .map(|(e, c, t)| (e, *c, t.clone()))
            .collect();
        cameras.sort_by_key(|(e, _, _)| e.id());
        let mut drawn = FxHashSet::default();
        cameras.retain(|(_, _, t)| drawn.insert(t.texture().id()));
        let mut out = Vec::with_capacity(cameras.len());
        for (k, (_, camera, target)) in cameras.iter().enumerate() {
            if self.views.len() <= k {
                self.views.push(ViewSlot::default());
            }
            let mut slot = std::mem::take(&mut self.views[k]);
            let result = self.prepare_view(scene, camera, target, &mut slot);
            self.views[k] = slot;
            out.push(result?);
        }
        self.stats.target_views = out.len();
        Ok(out)
    }

    /// Extracts and prepares one target view with `slot`'s bindings and batcher.
    fn prepare_view(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        target: &RenderTarget,
        slot: &mut ViewSlot,
    ) -> Result<PreparedTarget, RenderError> {
        let data = target.texture().data();
        self.textures
            .ensure_target(&self.gpu.device, &self.gpu.queue, data)?;
        let size = (data.width(), data.height());
        extract_view_into(scene, camera, size, true, &mut slot.frame)?;
        if camera.view_from_world.determinant() < 0.0 {
            // a mirrored view (a reflection) turns every triangle's winding around: flip
            // CULLMODE for it, as D3D9 games do when they draw a reflection
            slot.frame.states.cull_mode = slot.frame.states.cull_mode.flipped();
            slot.frame.mirrored = true;
        }
        slot.frame.target_alpha = target.has_alpha();
        // what samples this target is not drawn into it
        let (sets, id) = (&slot.frame.texture_sets, data.id());
        slot.frame.objects.retain(|o| {
            !sets[o.texture_set as usize]
                .stages
                .iter()
                .any(|s| s.texture.id() == id)
        });
        slot.bindings
            .get_or_insert_with(|| FrameBindings::new(&self.gpu.device));
        // the view's bindings and batcher in, the main view's out, and back after
        self.swap_view_state(slot);
        let prepared = self.prepare(scene, &slot.frame, &[PassKind::Main], |k| k, None);
        self.swap_view_state(slot);
        Ok(PreparedTarget {
            texture: id,
            width: size.0,
            height: size.1,
            clear: match target.has_alpha() {
                true => target.clear_color.clamp(Vec4::ZERO, Vec4::ONE),
                false => target.clear_color.clamp(Vec4::ZERO, Vec4::ONE).with_w(1.0),
            },
            prepared: prepared?,
        })
    }
}

impl Renderer {
    /// Exchanges the renderer's frame bindings, group-0 bind group and batcher with
    /// `slot`'s (twice restores them).
    pub(crate) fn swap_view_state(&mut self, slot: &mut ViewSlot) {
        if let Some(bindings) = slot.bindings.as_mut() {
            std::mem::swap(&mut self.bindings, bindings);
        }
        std::mem::swap(&mut self.bind_group, &mut slot.bind_group);
        std::mem::swap(&mut self.batcher, &mut slot.batcher);
    }
}

/// Declares one pass per prepared target view drawing into the target's texture (an
/// imported graph resource) with a `depth` format depth-stencil target; returns the written
/// versions, for the main pass to read.
pub(crate) fn target_passes<'a>(
    graph: &mut RenderGraph<'a>,
    textures: &'a TextureCache,
    targets: &'a [PreparedTarget],
    depth: wgpu::TextureFormat,
) -> Vec<TextureHandle> {
    let mut out = Vec::with_capacity(targets.len());
    for t in targets {
        let Some((texture, view)) = textures.gpu_texture(t.texture) else {
            continue;
        };
        let color = graph.import_texture("target texture", Some(texture), view);
        let depth = graph.create_texture(TargetDesc::new("target depth", t.width, t.height, depth));
        let mut p = graph.add_pass("render target");
        let color = p.write(color);
        let depth = p.write(depth);
        p.record(move |ctx| {
            let clear = clear_color(t.clear);
            let mut pass = begin_pass(ctx, "render target", &[color], Some(depth), (clear, 0, 1.0));
            t.prepared.record(&mut pass, 0, true);
        });
        out.push(color);
    }
    out
}
