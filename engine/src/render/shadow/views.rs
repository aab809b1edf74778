//! The shadow views: each planned light's casters extracted from its camera and prepared
//! with their own vertex programs for the depth-only pass ([`PassKind::Shadow`]), with their
//! own frame bindings and batcher (as render targets' views); and the graph passes that
//! draw them into the layers of the shadow array, which the main pass reads.

use crate::error::RenderError;
use crate::render::frame::extract::{extract_view_into, ExtractedFrame};
use crate::render::frame::prepared::PreparedFrame;
use crate::render::frame::raw::ShadowRaw;
use crate::render::graph::{RenderGraph, TextureHandle};
use crate::render::passes::targets::ViewSlot;
use crate::render::renderer::Renderer;
use crate::render::shaders::pipelines::{PassKind, PipelineKey};
use crate::scene::Scene;

use super::plan::{self, PlannedShadow};
use super::ShadowMaps;
use crate::shadow::MAX_SHADOWED_LIGHTS;

/// One kept shadow map: its layer and its prepared casters.
pub(crate) struct PreparedShadow {
    layer: u32,
    prepared: PreparedFrame,
}

/// The maps a frame keeps: each light's index in the frame's lights and its block.
pub(crate) type Assignments = Vec<(usize, ShadowRaw)>;

impl Renderer {
    /// Plans and prepares the shadow maps of `main`'s casting lights; returns the kept
    /// ones and what the main frame's lights read (apply with [`assign_shadows`]). A light
    /// whose frustum holds no caster after culling is dropped here.
    pub(crate) fn prepare_shadows(
        &mut self,
        scene: &Scene,
        main: &ExtractedFrame,
    ) -> Result<(Vec<PreparedShadow>, Assignments), RenderError> {
        self.stats.shadow_maps = 0;
        let Some(camera) = crate::camera::Camera::active(&scene.world) else {
            return Ok((Vec::new(), Vec::new()));
        };
        let settings = scene.states.shadows;
        let aspect = main.width as f32 / main.height.max(1) as f32;
        let planned = plan::plan(scene, &camera, aspect, &settings);
        if planned.is_empty() {
            return Ok((Vec::new(), Vec::new()));
        }
        settings
            .check()
            .map_err(|e| RenderError::ShadowMaps(e.to_string()))?;
        let mut kept = Vec::new();
        let mut assignments = Vec::new();
        for (k, p) in planned.iter().enumerate() {
            if kept.len() == MAX_SHADOWED_LIGHTS {
                break;
            }
            let Some(light) = main.lights.iter().position(|l| l.entity == p.light) else {
                continue;
            };
            if !plan::is_finite(p) {
                continue;
            }
            if self.shadow_views.len() <= k {
                self.shadow_views.push(ViewSlot::default());
            }
            let mut slot = std::mem::take(&mut self.shadow_views[k]);
            let prepared = self.prepare_shadow_view(scene, p, settings.map_size, &mut slot);
            self.shadow_views[k] = slot;
            let prepared = prepared?;
            if prepared.draws.is_empty() {
                continue;
            }
            let layer = kept.len() as u32;
            assignments.push((light, ShadowRaw { layer, ..p.raw }));
            kept.push(PreparedShadow { layer, prepared });
        }
        if !kept.is_empty() {
            self.shadow_maps
                .ensure(&self.gpu.device, settings.map_size, kept.len() as u32)?;
        }
        self.stats.shadow_maps = kept.len();
        Ok((kept, assignments))
    }

    /// Extracts and prepares one light's casters into `slot` (depth only, no pixel
    /// centre offset: the map's texels are where the receivers look them up).
    fn prepare_shadow_view(
        &mut self,
        scene: &Scene,
        p: &PlannedShadow,
        size: u32,
        slot: &mut ViewSlot,
    ) -> Result<PreparedFrame, RenderError> {
        let frame = slot.frame_mut();
        extract_view_into(scene, &p.camera, (size, size), false, frame)?;
        // screen-space meshes and point sprites cast nothing
        let meshes = &frame.meshes;
        frame.objects.retain(|o| {
            let m = &meshes[o.mesh as usize];
            o.shadow_flags.casts_shadow && !m.pretransformed && !m.points
        });
        frame.shadows.clear();
        slot.ensure_bindings(&self.gpu.device);
        self.swap_view_state(slot);
        let prepared = self.prepare(
            scene,
            slot.frame_ref(),
            &[PassKind::Shadow],
            PipelineKey::for_shadow,
            None,
        );
        self.swap_view_state(slot);
        prepared
    }
}

/// Writes the kept maps' assignments into the main frame's lights and shadow blocks.
pub(crate) fn assign_shadows(main: &mut ExtractedFrame, assignments: &Assignments) {
    main.shadows.clear();
    for (k, (light, raw)) in assignments.iter().enumerate() {
        main.lights[*light].shadow = k as u32 + 1;
        main.shadows.push(*raw);
    }
}

/// Declares one depth pass per kept map, each writing its layer of the shadow array (an
/// imported resource per layer); returns the written versions, for the main pass to read.
pub(crate) fn shadow_passes<'a>(
    graph: &mut RenderGraph<'a>,
    maps: &'a ShadowMaps,
    shadows: &'a [PreparedShadow],
) -> Vec<TextureHandle> {
    let mut out = Vec::with_capacity(shadows.len());
    for s in shadows {
        let Some((texture, view)) = maps.layer(s.layer) else {
            continue;
        };
        let map = graph.import_texture("shadow map", Some(texture), view);
        let mut p = graph.add_pass("shadow map");
        let map = p.write(map);
        p.record(move |ctx| {
            let mut pass = ctx.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow map"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: ctx.resources.view(map),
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
            s.prepared.record(&mut pass, 0, true);
        });
        out.push(map);
    }
    out
}
