//! `Renderer`: uploads an extracted frame and runs the render graph (main pass, readback).

use glam::Vec4;

use crate::debug_view::DebugView;
use crate::error::RenderError;
use crate::overlay::{Font, OverlayPass, OverlayText, PreparedOverlay};
use crate::render::frame::batch::{Batcher, RenderOptions};
use crate::render::frame::bindings::{FrameBindings, Layouts};
use crate::render::frame::extract::{extract_into, ExtractedFrame};
use crate::render::frame::prepared::PreparedFrame;
use crate::render::frame::staging::FrameStaging;
use crate::render::graph::RenderGraph;
use crate::render::limits::{check_target_memory, ErrorScopes, TargetKind};
use crate::render::passes::debug::{self, DebugCompose, DebugFrame};
use crate::render::passes::main::{main_graph, main_targets, MainFrame};
use crate::render::passes::present::PresentPass;
use crate::render::passes::readback::{Readback, ReadbackBuffer, ReadbackPool};
use crate::render::passes::targets::{target_passes, ViewSlot};
use crate::render::resources::gpu::GpuContext;
use crate::render::resources::gpu_timer::{self, GpuTimer, TIMER_FEATURES};
use crate::render::resources::mesh_cache::MeshCache;
use crate::render::resources::targets::TargetPool;
use crate::render::resources::texture_cache::TextureCache;
use crate::render::shaders::pipeline_cache::PipelineCache;
use crate::render::shaders::pipelines::{self, COLOR_FORMAT};
pub use crate::render::stats::FrameStats;
use crate::scene::Scene;

/// Renders scenes headless into images (and probes vertex outputs for tests).
pub struct Renderer {
    /// The device this renderer draws with.
    pub gpu: GpuContext,
    /// Which optimisations frames use (all by default).
    pub options: RenderOptions,
    pub(crate) layouts: Layouts,
    pub(crate) pipelines: PipelineCache,
    pub(crate) meshes: MeshCache,
    pub(crate) textures: TextureCache,
    pub(crate) targets: TargetPool,
    pub(crate) bindings: FrameBindings,
    pub(crate) staging: FrameStaging,
    /// The group-0 bind group and the mesh cache's relocation count it was built at.
    pub(crate) bind_group: Option<(wgpu::BindGroup, (usize, u64))>,
    /// The shadow maps (dummy, array, sampler).
    pub(crate) shadow_maps: crate::render::shadow::ShadowMaps,
    /// The shadow views' slots (one per kept map of a frame).
    pub(crate) shadow_views: Vec<ViewSlot>,
    /// The view being prepared binds the shadow array (the main view), else the dummy.
    pub(crate) bind_shadow_maps: bool,
    pub(crate) stats: FrameStats,
    pub(crate) batcher: Batcher,
    frame_scratch: ExtractedFrame,
    pub(crate) readbacks: ReadbackPool,
    overlay_pass: Option<OverlayPass>,
    present_pass: PresentPass,
    last: Option<PreparedFrame>,
    /// Render targets' views (`passes::targets`), one slot per target view of a frame.
    pub(crate) views: Vec<ViewSlot>,
    pub(crate) keep_graph_dump: bool,
    pub(crate) graph_dump: Option<String>,
    /// The debug views' compose pass, built on first use.
    debug_compose: Option<DebugCompose>,
    /// The pass timer (`None` inside: the device has no timestamp queries), made on first use.
    timer: Option<Option<GpuTimer>>,
    /// Draw the wireframe view with lines where the device can (else the edge overlay).
    line_wireframe: bool,
}

impl Renderer {
    /// A renderer on the given device.
    pub fn new(gpu: GpuContext) -> Self {
        let device = &gpu.device;
        let textures = TextureCache::new(device, &gpu.queue);
        let layouts = Layouts::new(device);
        let bindings = FrameBindings::new(device);
        // GL's provoking vertex is the last, D3D9's (and Vulkan's) the first.
        let rotate_for_flat = gpu.adapter.get_info().backend == wgpu::Backend::Gl;
        let meshes = MeshCache::new(device, rotate_for_flat);
        let mut batcher = Batcher::default();
        batcher.border_native = textures.caps().border;
        let shadow_maps = crate::render::shadow::ShadowMaps::new(device);
        Self {
            gpu,
            options: RenderOptions::default(),
            layouts,
            pipelines: PipelineCache::default(),
            meshes,
            textures,
            targets: TargetPool::default(),
            bindings,
            staging: FrameStaging::default(),
            bind_group: None,
            shadow_maps,
            shadow_views: Vec::new(),
            bind_shadow_maps: false,
            stats: FrameStats::default(),
            batcher,
            frame_scratch: ExtractedFrame::default(),
            readbacks: ReadbackPool::default(),
            overlay_pass: None,
            present_pass: PresentPass::default(),
            last: None,
            views: Vec::new(),
            keep_graph_dump: false,
            graph_dump: None,
            debug_compose: None,
            timer: None,
            line_wireframe: true,
        }
    }

    /// Whether the wireframe view draws lines: the device has `POLYGON_MODE_LINE` and
    /// [`Renderer::set_line_wireframe`] did not turn them off (else it is an edge overlay).
    pub fn wireframe_lines(&self) -> bool {
        self.line_wireframe
            && self
                .gpu
                .device
                .features()
                .contains(wgpu::Features::POLYGON_MODE_LINE)
    }

    /// Lets the wireframe view draw lines where the device can (`true`, the default), or
    /// always use the edge overlay that devices without `POLYGON_MODE_LINE` get.
    pub fn set_line_wireframe(&mut self, on: bool) {
        self.line_wireframe = on;
    }

    /// Whether [`FrameRequest::time_passes`] can time passes on this device (timestamp
    /// queries inside command encoders).
    pub fn pass_timing_supported(&self) -> bool {
        self.gpu.device.features().contains(TIMER_FEATURES)
    }

    /// A renderer on a new headless device (see [`GpuContext::headless`]).
    pub fn headless() -> Result<Self, RenderError> {
        Ok(Self::new(GpuContext::headless()?))
    }

    /// Textures uploaded to the GPU so far (a texture shared by many entities counts once).
    pub fn texture_uploads(&self) -> usize {
        self.textures.uploads()
    }

    /// Textures resident on the GPU now (those no handle holds are freed at the next frame).
    pub fn textures_resident(&self) -> usize {
        self.textures.resident()
    }

    /// Texture bind groups held now: one per distinct binding of stages that this frame or
    /// one of the 120 before it (`KEEP_BIND_GROUPS`) used and whose textures are all still
    /// held.
    pub fn texture_bind_groups(&self) -> usize {
        self.textures.bind_groups()
    }

    /// Texture bind groups made so far (flat while frames reuse theirs).
    pub fn texture_bind_groups_made(&self) -> usize {
        self.textures.bind_groups_made()
    }

    /// Decode BC1/2/3 textures on the CPU (to RGBA8) even where the device samples them
    /// compressed: the path adapters without TEXTURE_COMPRESSION_BC take. Forgets every
    /// resident texture, so the next frames upload through the chosen path.
    pub fn set_cpu_texture_decode(&mut self, on: bool) {
        self.textures.force_cpu_decode = on;
        self.textures.clear();
    }

    /// Statistics of the last render.
    pub fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// Transient targets held now (those of sizes no recent frame used are freed).
    pub fn targets_held(&self) -> usize {
        self.targets.len()
    }

    /// Total texture allocations of transient targets (flat when frames reuse them).
    pub fn target_allocations(&self) -> usize {
        self.targets.allocations()
    }

    /// Total mesh uploads.
    pub fn mesh_uploads(&self) -> usize {
        self.meshes.uploads()
    }

    /// Pipelines cached (one per distinct composed shader and state).
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    /// Shader modules cached (one per distinct composed WGSL source: equal programs in
    /// different scenes share one).
    pub fn shader_module_count(&self) -> usize {
        self.pipelines.module_count()
    }

    /// Drops the pipelines and shader modules no frame used in the last `max_age_frames`
    /// frames (0: keep only those of the last frame), e.g. after a scene with its own
    /// programs is dropped; returns the number of modules dropped. Frames also do this
    /// themselves for entries unused for `pipeline_cache::EVICT_AFTER_FRAMES`.
    pub fn evict_unused_shaders(&mut self, max_age_frames: u64) -> usize {
        self.pipelines.evict_unused(max_age_frames)
    }

    /// Checks a `width x height` frame of `kind` before anything is allocated: each side
    /// within the device's `max_texture_dimension_2d`, the targets within the target memory
    /// budget ([`crate::render::TARGET_MEMORY_BUDGET`]), each readback within
    /// `max_buffer_size`.
    pub(crate) fn check_size(
        &self,
        kind: TargetKind,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        let limits = self.gpu.device.limits();
        let max = limits.max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::BadSize { width, height, max });
        }
        check_target_memory(kind, width, height, limits.max_buffer_size)
    }

    /// The last main-pass frame, ready to record again (for a bare wgpu baseline that
    /// draws exactly the engine's buffers), with its colour and depth target views.
    pub fn last_frame(
        &mut self,
        width: u32,
        height: u32,
    ) -> Option<(&PreparedFrame, wgpu::TextureView, wgpu::TextureView)> {
        let ((_, color), (_, depth)) = self.main_targets(width, height);
        self.last.as_ref().map(|f| (f, color, depth))
    }

    /// The main pass's colour and depth targets at this size (allocated once, reused).
    fn main_targets(
        &mut self,
        width: u32,
        height: u32,
    ) -> (
        (wgpu::Texture, wgpu::TextureView),
        (wgpu::Texture, wgpu::TextureView),
    ) {
        let device = &self.gpu.device;
        let [color, depth] = main_targets(device, width, height);
        (
            self.targets.get(device, color),
            self.targets.get(device, depth),
        )
    }

    /// Total mesh re-packs of the shared vertex buffer (growth or compaction).
    pub fn mesh_relocations(&self) -> usize {
        self.meshes.relocations()
    }

    /// Renders `scene` into a `width x height` RGBA8 image (UNORM, no sRGB encode).
    pub fn render(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<image::RgbaImage, RenderError> {
        self.render_view(scene, width, height, DebugView::Off)
    }

    /// Renders a debug view of `scene` into a `width x height` RGBA8 image (see
    /// [`DebugView`]; [`DebugView::Off`] is [`Renderer::render`]).
    pub fn render_view(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        view: DebugView,
    ) -> Result<image::RgbaImage, RenderError> {
        self.render_frame(
            scene,
            width,
            height,
            FrameRequest {
                read_back: true,
                debug_view: view,
                ..Default::default()
            },
        )?
        .ok_or(RenderError::Internal("the readback pass did not run"))
    }

    /// Renders `scene` into the offscreen target without reading it back, and returns once
    /// the GPU has finished (`device.poll` waits): the frame to time in benchmarks.
    pub fn render_and_wait(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        self.render_frame(scene, width, height, FrameRequest::default())
            .map(|_| ())
    }

    /// Renders one frame: the scene, then the overlay text if any; then presents it onto a
    /// surface view and/or reads it back. Without `read_back` it waits until the GPU is done.
    pub fn render_frame(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        request: FrameRequest<'_>,
    ) -> Result<Option<image::RgbaImage>, RenderError> {
        self.check_size(TargetKind::Frame, width, height)?;
        let scopes = ErrorScopes::push(&self.gpu.device);
        self.pipelines.begin_frame();
        let t0 = std::time::Instant::now();
        let mut frame = std::mem::take(&mut self.frame_scratch);
        extract_into(scene, width, height, true, &mut frame)?;
        self.stats.extract_seconds = t0.elapsed().as_secs_f64();
        self.stats.target_views = 0;
        // render targets the main view samples first (own bindings, batcher), then the main
        let lines = self.wireframe_lines();
        let kinds = debug::pass_kinds(request.debug_view, lines);
        let views = self.prepare_views(scene, &mut frame, (kinds, pipelines::for_debug));
        let debug_params = (request.debug_view != DebugView::Off)
            .then(|| debug::DebugParamsRaw::new(request.debug_view, frame.clip_from_view, !lines));
        let clear = frame.clear_color.clamp(Vec4::ZERO, Vec4::ONE);
        let (clear_stencil, clear_depth) = (frame.clear_stencil, frame.clear_depth);
        let light_count = frame.lights.len();
        self.frame_scratch = frame;
        let (shadows, targets, prepared) = views?;
        let device = self.gpu.device.clone();
        self.targets.begin_frame();
        self.readbacks.begin_frame();
        let readback = request
            .read_back
            .then(|| self.readbacks.get(&device, "frame", width, height, 4));
        let overlay = self.prepare_overlay(request.overlay, width, height)?;
        if let Some(params) = &debug_params {
            if self.debug_compose.is_none() {
                self.debug_compose = Some(DebugCompose::new(&device)?);
            }
            if let Some(c) = &self.debug_compose {
                c.write_params(&self.gpu.queue, params);
            }
        }
        if request.time_passes && self.timer.is_none() {
            self.timer = Some(GpuTimer::new(&device));
        }
        let timer = self.timer.as_ref().and_then(|t| t.as_ref());
        let timer = timer.filter(|_| request.time_passes);
        let mut present_error = None;
        let mut graph = RenderGraph::new();
        let depth = crate::render::shaders::pipelines::depth_format(&self.gpu.device);
        let mut sampled_targets = target_passes(&mut graph, &self.textures, &targets, depth);
        sampled_targets.extend(crate::render::shadow::views::shadow_passes(
            &mut graph,
            &self.shadow_maps,
            &shadows,
        ));
        let outputs = main_graph(
            &mut graph,
            MainFrame {
                device: &device,
                width,
                height,
                clear,
                clear_stencil,
                clear_depth,
                prepared: &prepared,
                overlay: overlay.as_ref().zip(self.overlay_pass.as_ref()),
                readback: readback.as_ref(),
                present: request
                    .present
                    .map(|(view, format)| (view, format, &mut self.present_pass)),
                present_error: &mut present_error,
                debug: self
                    .debug_compose
                    .as_ref()
                    .filter(|_| debug_params.is_some())
                    .map(|compose| DebugFrame {
                        device: &device,
                        view: request.debug_view,
                        lines,
                        compose,
                        prepared: &prepared,
                        size: (width, height),
                        clear: (clear, u32::from(clear_stencil), clear_depth),
                        sampled: sampled_targets.clone(),
                    }),
                sampled_targets,
            },
        );
        if self.keep_graph_dump {
            self.graph_dump = Some(graph.dump(&outputs)?);
        }
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        let stamps = timer.map(|t| (&t.set, gpu_timer::MAX_TIMESTAMPS));
        let passes =
            graph.execute_timed(&device, &mut self.targets, &mut encoder, &outputs, stamps)?;
        if let Some(e) = present_error {
            return Err(e);
        }
        let stamps = passes.len() as u32 + 1;
        if let Some(t) = timer {
            t.resolve(&mut encoder, stamps);
        }
        self.gpu.queue.submit([encoder.finish()]);
        let pixels = self.wait_for_frame(readback.as_ref(), request.present.is_some());
        self.stats.pass_gpu_ms = match timer {
            Some(t) => t.read(&device, &self.gpu.queue, stamps)?,
            None => Vec::new(),
        };
        scopes.pop()?;
        let pixels = pixels?;
        self.stats.draws = prepared.draws.len();
        self.stats.lights = light_count;
        self.stats.passes = passes;
        self.last = Some(prepared);
        pixels
            .map(|p| {
                image::RgbaImage::from_raw(width, height, p.data)
                    .ok_or(RenderError::Internal("readback size mismatch"))
            })
            .transpose()
    }

    /// After the submit: maps the readback (waiting for the GPU), or waits for the GPU when
    /// the frame is neither read back nor presented (benchmarks time this).
    fn wait_for_frame(
        &self,
        readback: Option<&ReadbackBuffer>,
        presented: bool,
    ) -> Result<Option<Readback>, RenderError> {
        if let Some(rb) = readback {
            return rb.finish(&self.gpu.device).map(Some);
        }
        if !presented {
            self.gpu
                .device
                .poll(wgpu::PollType::wait_indefinitely())
                .map_err(|e| RenderError::Readback(e.to_string()))?;
        }
        Ok(None)
    }

    /// Lays out and uploads the overlay text of a frame (none for empty text).
    fn prepare_overlay(
        &mut self,
        overlay: Option<(&Font, &OverlayText)>,
        width: u32,
        height: u32,
    ) -> Result<Option<PreparedOverlay>, RenderError> {
        let Some((font, text)) = overlay.filter(|(_, t)| !t.lines.is_empty()) else {
            return Ok(None);
        };
        let device = &self.gpu.device;
        if self.overlay_pass.is_none() {
            self.overlay_pass = Some(OverlayPass::new(device, COLOR_FORMAT)?);
        }
        Ok(self
            .overlay_pass
            .as_mut()
            .and_then(|p| p.prepare(device, &self.gpu.queue, font, text, width, height)))
    }

    /// Keep a dump of each frame's render graph (see [`Renderer::last_graph_dump`]).
    pub fn keep_graph_dump(&mut self, on: bool) {
        self.keep_graph_dump = on;
        if !on {
            self.graph_dump = None;
        }
    }

    /// The last frame's (or G-buffer's, or probe's) render graph: passes with the resource
    /// versions they read and write, resources, the order and what was culled; kept only
    /// after [`Renderer::keep_graph_dump`]`(true)`.
    pub fn last_graph_dump(&self) -> Option<&str> {
        self.graph_dump.as_deref()
    }
}

/// What a frame produces besides the colour target.
#[derive(Clone, Copy, Default)]
pub struct FrameRequest<'a> {
    /// Text drawn over the scene with this font.
    pub overlay: Option<(&'a Font, &'a OverlayText)>,
    /// A surface view (and its format) to present the frame onto, same size as the frame.
    pub present: Option<(&'a wgpu::TextureView, wgpu::TextureFormat)>,
    /// Read the frame back as an image (includes the overlay).
    pub read_back: bool,
    /// What the frame shows: the lit picture, or a debug view of it (`render::passes::debug`).
    pub debug_view: DebugView,
    /// Time each render-graph pass on the GPU into [`FrameStats::pass_gpu_ms`] (where the
    /// device has timestamp queries, see [`Renderer::pass_timing_supported`]); the frame
    /// then waits for the GPU.
    pub time_passes: bool,
}
