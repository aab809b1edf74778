//! The main frame's graph: main (the opaque phase) -> transparent (the blended draws, when
//! there are any) -> a debug view's passes (when one is on) -> overlay (when there is
//! text) -> readback and/or present, and the
//! render-pass helpers every engine pass begins with.

use glam::Vec4;

use crate::error::RenderError;
use crate::overlay::{OverlayPass, PreparedOverlay};
use crate::render::frame::prepared::PreparedFrame;
use crate::render::graph::{PassContext, RenderGraph, Resource, TextureHandle};
use crate::render::passes::debug::{debug_graph, DebugFrame};
use crate::render::passes::present::PresentPass;
use crate::render::passes::readback::{readback_pass, ReadbackBuffer};
use crate::render::resources::targets::TargetDesc;
use crate::render::shaders::pipelines::{depth_format, COLOR_FORMAT};

/// What the main frame's graph is built from.
pub(crate) struct MainFrame<'a, 'e> {
    pub(crate) device: &'a wgpu::Device,
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) clear: Vec4,
    /// The stencil clear value.
    pub(crate) clear_stencil: u8,
    /// The depth clear value.
    pub(crate) clear_depth: f32,
    pub(crate) prepared: &'a PreparedFrame,
    pub(crate) overlay: Option<(&'a PreparedOverlay, &'a OverlayPass)>,
    pub(crate) readback: Option<&'a ReadbackBuffer>,
    pub(crate) present: Option<(
        &'a wgpu::TextureView,
        wgpu::TextureFormat,
        &'a mut PresentPass,
    )>,
    pub(crate) present_error: &'e mut Option<RenderError>,
    /// The render targets the main view samples (their passes run first).
    pub(crate) sampled_targets: Vec<TextureHandle>,
    /// A debug view's passes, after the lit picture (`passes::debug`).
    pub(crate) debug: Option<DebugFrame<'a>>,
}

/// Declares the main frame: main -> overlay (if any) -> readback and/or present. Returns
/// the outputs the request asks for (the colour target itself when nothing else).
pub(crate) fn main_graph<'a>(graph: &mut RenderGraph<'a>, f: MainFrame<'a, 'a>) -> Vec<Resource> {
    let [color, depth] = main_targets(f.device, f.width, f.height).map(|d| graph.create_texture(d));
    let mut main = graph.add_pass("main");
    for &t in &f.sampled_targets {
        main.read(t);
    }
    let color = main.write(color);
    let depth = main.write(depth);
    let (clear, prepared) = (f.clear, f.prepared);
    let (stencil, z) = (u32::from(f.clear_stencil), f.clear_depth);
    main.record(move |ctx| {
        let clear = (clear_color(clear), stencil, z);
        let mut pass = begin_pass(ctx, "main", &[color], Some(depth), clear);
        prepared.record_range(&mut pass, 0, true, prepared.opaque());
    });
    let mut color_out = color;
    if !prepared.transparent().is_empty() {
        // the transparent phase: blends over the opaque picture, tests against its depth
        let mut p = graph.add_pass("transparent");
        color_out = p.modify(color);
        let depth = p.modify(depth);
        p.record(move |ctx| {
            let mut pass = continue_pass(ctx, "transparent", color_out, depth);
            prepared.record_range(&mut pass, 0, true, prepared.transparent());
        });
    }
    if let Some(debug) = f.debug {
        color_out = debug_graph(graph, debug, color_out);
    }
    if let Some((overlay, pass)) = f.overlay {
        let mut p = graph.add_pass("overlay");
        color_out = p.modify(color_out);
        p.record(move |ctx| pass.record(ctx.encoder, ctx.view(color_out), overlay));
    }
    let mut outputs = Vec::new();
    if let Some(rb) = f.readback {
        outputs.push(readback_pass(graph, "readback", "image", color_out, rb).into());
    }
    if let Some((view, format, present)) = f.present {
        let surface = graph.import_texture("surface", None, view);
        let mut p = graph.add_pass("present");
        p.read(color_out);
        let surface = p.write(surface);
        let (device, error) = (f.device, f.present_error);
        p.record(move |ctx| {
            let source = ctx.view(color_out).clone();
            if let Err(e) = present.record(device, ctx.encoder, &source, ctx.view(surface), format)
            {
                *error = Some(e);
            }
        });
        outputs.push(surface.into());
    }
    if outputs.is_empty() {
        outputs.push(color_out.into());
    }
    outputs
}

/// The main pass's colour and depth targets at `width x height` (the frame's graph and
/// [`crate::Renderer::last_frame`] take the same ones from the pool).
pub(crate) fn main_targets(device: &wgpu::Device, width: u32, height: u32) -> [TargetDesc; 2] {
    [
        TargetDesc::new("color", width, height, COLOR_FORMAT),
        TargetDesc::new("depth", width, height, depth_format(device)),
    ]
}

/// The clear colour of the main pass.
pub(crate) fn clear_color(c: Vec4) -> wgpu::Color {
    wgpu::Color {
        r: c.x as f64,
        g: c.y as f64,
        b: c.z as f64,
        a: c.w as f64,
    }
}

/// Begins a render pass that keeps what `color` and `depth` (and its stencil) hold.
pub(crate) fn continue_pass<'p>(
    ctx: &'p mut PassContext<'_>,
    label: &'static str,
    color: TextureHandle,
    depth: TextureHandle,
) -> wgpu::RenderPass<'p> {
    let res = ctx.resources;
    let keep = wgpu::StoreOp::Store;
    let color_attachment = wgpu::RenderPassColorAttachment {
        view: res.view(color),
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: wgpu::LoadOp::Load,
            store: keep,
        },
    };
    let depth_stencil_attachment = Some(wgpu::RenderPassDepthStencilAttachment {
        view: res.view(depth),
        depth_ops: Some(wgpu::Operations {
            load: wgpu::LoadOp::Load,
            store: keep,
        }),
        stencil_ops: Some(wgpu::Operations {
            load: wgpu::LoadOp::Load,
            store: keep,
        }),
    });
    ctx.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(color_attachment)],
        depth_stencil_attachment,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Begins a render pass that clears `colors` to `clear.0`, `depth`'s stencil to `clear.1`
/// and its depth to `clear.2`.
pub(crate) fn begin_pass<'p>(
    ctx: &'p mut PassContext<'_>,
    label: &'static str,
    colors: &[TextureHandle],
    depth: Option<TextureHandle>,
    (clear, stencil, z): (wgpu::Color, u32, f32),
) -> wgpu::RenderPass<'p> {
    let res = ctx.resources;
    let attachments: Vec<_> = colors
        .iter()
        .map(|&c| {
            Some(wgpu::RenderPassColorAttachment {
                view: res.view(c),
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })
        })
        .collect();
    let depth_stencil_attachment = depth.map(|d| wgpu::RenderPassDepthStencilAttachment {
        view: res.view(d),
        depth_ops: Some(wgpu::Operations {
            load: wgpu::LoadOp::Clear(z),
            store: wgpu::StoreOp::Store,
        }),
        stencil_ops: Some(wgpu::Operations {
            load: wgpu::LoadOp::Clear(stencil),
            store: wgpu::StoreOp::Store,
        }),
    });
    ctx.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &attachments,
        depth_stencil_attachment,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}
