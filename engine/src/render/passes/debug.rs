//! The debug views' passes (`crate::debug_view`): geometry passes over the frame's draws
//! (the data pass: normals, depth, lights; the two lit pictures of the difference view;
//! the wireframe's lines), then a full-screen compose pass into a new colour target that
//! the overlay, readback and present passes take instead of the lit picture. A view that
//! does not read the lit picture leaves the main pass (and the shadow and target passes
//! only it reads) without a reader: the graph culls them.

use glam::{Mat4, Vec4};

use crate::debug_view::DebugView;
use crate::error::RenderError;
use crate::render::frame::prepared::PreparedFrame;
use crate::render::graph::{RenderGraph, TextureHandle};
use crate::render::passes::main::{begin_pass, clear_color, continue_pass};
use crate::render::resources::targets::TargetDesc;
use crate::render::shaders::pipelines::{
    depth_format, DebugPass, PassKind, COLOR_FORMAT, PROBE_FORMAT,
};
use crate::render_states::LightingMode;

/// The compose shader.
pub const DEBUG_WGSL: &str = include_str!("debug.wgsl");

/// The compose pass's uniform block (`Params` in `debug.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct DebugParamsRaw {
    view_from_clip: [[f32; 4]; 4],
    near: f32,
    far: f32,
    view: u32,
    edges: u32,
}

impl DebugParamsRaw {
    /// The block of `view` for a camera with `clip_from_view`; `edges`: the wireframe finds
    /// edges itself (no line rasterisation).
    pub(crate) fn new(view: DebugView, clip_from_view: Mat4, edges: bool) -> Self {
        let inverse = clip_from_view.inverse();
        let view_from_clip = if inverse.is_finite() {
            inverse
        } else {
            Mat4::IDENTITY
        };
        // the near and far planes' camera-space z, on the view axis
        let z = |d: f32| {
            let v = view_from_clip * Vec4::new(0.0, 0.0, d, 1.0);
            v.z / v.w
        };
        let (near, far) = (z(0.0), z(1.0));
        let finite = near.is_finite() && far.is_finite() && far != near;
        Self {
            view_from_clip: view_from_clip.to_cols_array_2d(),
            near: if finite { near } else { 0.0 },
            far: if finite { far } else { 1.0 },
            view: match view {
                DebugView::Off => 0,
                DebugView::Normals => 1,
                DebugView::Depth => 2,
                DebugView::Lights => 3,
                DebugView::Difference => 4,
                DebugView::Wireframe => 5,
            },
            edges: u32::from(edges),
        }
    }
}

/// The pipeline passes a frame of `view` prepares (the main pass first, then the view's
/// geometry passes; `lines`: the device rasterises `PolygonMode::Line`).
pub(crate) fn pass_kinds(view: DebugView, lines: bool) -> &'static [PassKind] {
    const DATA: PassKind = PassKind::Debug(DebugPass::Data);
    match view {
        DebugView::Off => &[PassKind::Main],
        DebugView::Normals | DebugView::Depth | DebugView::Lights => &[PassKind::Main, DATA],
        DebugView::Difference => &[
            PassKind::Main,
            PassKind::Debug(DebugPass::Lit(LightingMode::PerVertex)),
            PassKind::Debug(DebugPass::Lit(LightingMode::PerPixel)),
        ],
        DebugView::Wireframe if lines => &[PassKind::Main, PassKind::Debug(DebugPass::Wire)],
        DebugView::Wireframe => &[PassKind::Main, DATA],
    }
}

/// The compose pass's pipeline, uniform block and the 1x1 stand-ins for the inputs a view
/// does not read.
pub(crate) struct DebugCompose {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    params: wgpu::Buffer,
    dummies: [wgpu::TextureView; 2],
}

impl DebugCompose {
    /// Builds the pass (its shader validated with naga first).
    pub(crate) fn new(device: &wgpu::Device) -> Result<Self, RenderError> {
        use crate::render::shaders::simple_pipeline::{
            fragment_texture_entry, simple_pipeline, SimplePipeline,
        };
        let uniform = wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let (pipeline, layout) = simple_pipeline(
            device,
            SimplePipeline {
                label: "debug view",
                wgsl: DEBUG_WGSL,
                entries: &[
                    uniform,
                    fragment_texture_entry(1),
                    fragment_texture_entry(2),
                    fragment_texture_entry(3),
                    fragment_texture_entry(4),
                ],
                buffers: &[],
                target: wgpu::ColorTargetState::from(COLOR_FORMAT),
            },
        )?;
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("debug view params"),
            size: std::mem::size_of::<DebugParamsRaw>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let dummy = |format| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("debug view stand-in"),
                    size: wgpu::Extent3d {
                        width: 1,
                        height: 1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        Ok(Self {
            pipeline,
            layout,
            params,
            dummies: [dummy(PROBE_FORMAT), dummy(COLOR_FORMAT)],
        })
    }

    /// Writes this frame's uniform block (before the submit).
    pub(crate) fn write_params(&self, queue: &wgpu::Queue, params: &DebugParamsRaw) {
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(params));
    }
}

/// What the debug passes of a frame are built from.
pub(crate) struct DebugFrame<'a> {
    pub(crate) device: &'a wgpu::Device,
    pub(crate) view: DebugView,
    /// The device rasterises lines (else the wireframe is an edge overlay).
    pub(crate) lines: bool,
    pub(crate) compose: &'a DebugCompose,
    pub(crate) prepared: &'a PreparedFrame,
    pub(crate) size: (u32, u32),
    /// The scene's clear (colour, stencil, depth).
    pub(crate) clear: (Vec4, u32, f32),
    /// What the shading passes sample (render targets, shadow maps).
    pub(crate) sampled: Vec<TextureHandle>,
}

/// The compose pass's inputs: data-pass normal and data, lit pictures (by binding 1..4).
type Inputs = [Option<TextureHandle>; 4];

/// Declares the view's passes after the lit picture `lit` (the main and transparent
/// phases' colour); returns the colour the overlay and outputs take.
pub(crate) fn debug_graph<'a>(
    graph: &mut RenderGraph<'a>,
    f: DebugFrame<'a>,
    lit: TextureHandle,
) -> TextureHandle {
    let mut inputs: Inputs = [None; 4];
    match f.view {
        DebugView::Off => return lit,
        DebugView::Normals | DebugView::Depth | DebugView::Lights => {
            let (n, d) = data_pass(graph, &f);
            inputs = [Some(n), Some(d), None, None];
        }
        DebugView::Difference => {
            let a = lit_pass(graph, &f, ["debug per-vertex", "debug per-vertex depth"], 1);
            let b = lit_pass(graph, &f, ["debug per-pixel", "debug per-pixel depth"], 2);
            inputs = [None, None, Some(a), Some(b)];
        }
        DebugView::Wireframe if f.lines => inputs[2] = Some(lit),
        DebugView::Wireframe => {
            let (n, d) = data_pass(graph, &f);
            inputs = [Some(n), Some(d), Some(lit), None];
        }
    }
    let color = compose_pass(graph, &f, inputs);
    if f.view == DebugView::Wireframe && f.lines {
        let mut p = graph.add_pass("debug wireframe");
        let color = p.modify(color);
        let prepared = f.prepared;
        p.record(move |ctx| {
            let mut pass = begin_load(ctx, color);
            prepared.record_range(&mut pass, 1, true, 0..prepared.draws.len());
        });
        return color;
    }
    color
}

/// The data pass: normals and (depth, lights, coverage) with the scene's depth test.
fn data_pass<'a>(
    graph: &mut RenderGraph<'a>,
    f: &DebugFrame<'a>,
) -> (TextureHandle, TextureHandle) {
    let (w, h) = f.size;
    let normal = graph.create_texture(TargetDesc::new("debug normals", w, h, PROBE_FORMAT));
    let data = graph.create_texture(TargetDesc::new("debug data", w, h, PROBE_FORMAT));
    let depth = graph.create_texture(TargetDesc::new("debug depth", w, h, depth_format(f.device)));
    let mut p = graph.add_pass("debug data");
    let (normal, data, depth) = (p.write(normal), p.write(data), p.write(depth));
    let (prepared, (_, stencil, z)) = (f.prepared, f.clear);
    p.record(move |ctx| {
        let clear = (wgpu::Color::TRANSPARENT, stencil, z);
        let mut pass = begin_pass(ctx, "debug data", &[normal, data], Some(depth), clear);
        prepared.record_range(&mut pass, 1, true, 0..prepared.draws.len());
    });
    (normal, data)
}

/// One lit picture of the difference view: every draw (opaque, then transparent) with the
/// pipelines of pass kind `kind` (lit per vertex or per pixel).
fn lit_pass<'a>(
    graph: &mut RenderGraph<'a>,
    f: &DebugFrame<'a>,
    [name, depth_name]: [&'static str; 2],
    kind: usize,
) -> TextureHandle {
    let (w, h) = f.size;
    let color = graph.create_texture(TargetDesc::new(name, w, h, COLOR_FORMAT));
    let depth = graph.create_texture(TargetDesc::new(depth_name, w, h, depth_format(f.device)));
    let mut p = graph.add_pass(name);
    for &t in &f.sampled {
        p.read(t);
    }
    let (color, depth) = (p.write(color), p.write(depth));
    let (prepared, (c, stencil, z)) = (f.prepared, f.clear);
    p.record(move |ctx| {
        let clear = (clear_color(c), stencil, z);
        let mut pass = begin_pass(ctx, name, &[color], Some(depth), clear);
        prepared.record_range(&mut pass, kind, true, prepared.opaque());
        drop(pass);
        let mut pass = continue_pass(ctx, name, color, depth);
        prepared.record_range(&mut pass, kind, true, prepared.transparent());
    });
    color
}

/// The full-screen compose pass into a new colour target.
fn compose_pass<'a>(
    graph: &mut RenderGraph<'a>,
    f: &DebugFrame<'a>,
    inputs: Inputs,
) -> TextureHandle {
    let (w, h) = f.size;
    let out = graph.create_texture(TargetDesc::new("debug view", w, h, COLOR_FORMAT));
    let mut p = graph.add_pass("debug view");
    for t in inputs.iter().flatten() {
        p.read(*t);
    }
    let out = p.write(out);
    let (device, compose) = (f.device, f.compose);
    p.record(move |ctx| {
        let view = |k: usize| match inputs[k] {
            Some(t) => ctx.view(t),
            None => &compose.dummies[k / 2],
        };
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 0,
            resource: compose.params.as_entire_binding(),
        }];
        for k in 0..4 {
            entries.push(wgpu::BindGroupEntry {
                binding: k as u32 + 1,
                resource: wgpu::BindingResource::TextureView(view(k)),
            });
        }
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("debug view"),
            layout: &compose.layout,
            entries: &entries,
        });
        let mut pass = begin_pass(
            ctx,
            "debug view",
            &[out],
            None,
            (wgpu::Color::BLACK, 0, 1.0),
        );
        pass.set_pipeline(&compose.pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.draw(0..3, 0..1);
    });
    out
}

/// A colour-only render pass that keeps what `color` holds (the wireframe's lines).
fn begin_load<'p>(
    ctx: &'p mut crate::render::graph::PassContext<'_>,
    color: TextureHandle,
) -> wgpu::RenderPass<'p> {
    let view = ctx.resources.view(color);
    ctx.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("debug wireframe"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Load,
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::shaders::validate_wgsl;

    #[test]
    fn the_compose_shader_validates_and_its_block_matches() {
        let module = validate_wgsl(DEBUG_WGSL).unwrap();
        let params = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some("Params"))
            .map(|(_, t)| t.inner.size(module.to_ctx()))
            .unwrap();
        assert_eq!(params as usize, std::mem::size_of::<DebugParamsRaw>());
    }

    #[test]
    fn near_and_far_come_back_through_the_inverse_projection() {
        let p = crate::Camera::look_at_perspective(
            glam::Vec3::ZERO,
            glam::Vec3::Z,
            glam::Vec3::Y,
            1.0,
            0.5,
            40.0,
        )
        .clip_from_view(1.5);
        let raw = DebugParamsRaw::new(DebugView::Depth, p, false);
        assert!((raw.near - 0.5).abs() < 1e-5 && (raw.far - 40.0).abs() < 1e-3);
        assert_eq!(raw.view, 2);
        // a singular projection falls back to the identity without NaN
        let raw = DebugParamsRaw::new(DebugView::Depth, Mat4::ZERO, true);
        assert!(raw.near.is_finite() && raw.far.is_finite() && raw.edges == 1);
    }
}
