//! Pipeline keys, the shared layouts and the render-pipeline descriptor of every engine
//! program pass (the cache that builds them on first use is `pipeline_cache`).

use crate::program_library::SourceHash;
use crate::render::frame::raw::VertexRaw;
use crate::render::frame::texture_sets::Texturing;
use crate::render::shaders::{self, Features, Variant};
use crate::render_states::{CompareFunc, CullMode, LightingMode, RenderStates};

/// The colour target format of the main pass: 8-bit UNORM, no sRGB encode (as D3D9).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The depth-stencil format on `device`: 32-bit float depth with 8 stencil bits where the
/// device has `DEPTH32FLOAT_STENCIL8` (the depth every golden was made with), else
/// `Depth24PlusStencil8` (D3D9's D24S8).
pub fn depth_format(device: &wgpu::Device) -> wgpu::TextureFormat {
    if device
        .features()
        .contains(wgpu::Features::DEPTH32FLOAT_STENCIL8)
    {
        wgpu::TextureFormat::Depth32FloatStencil8
    } else {
        wgpu::TextureFormat::Depth24PlusStencil8
    }
}
/// Format of the vertex-probe targets (exact f32 vertex outputs).
pub const PROBE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// What a pipeline renders into.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PassKind {
    /// The main pass: triangles into the RGBA8 colour target with depth.
    #[default]
    Main,
    /// The vertex probe: every vertex as a point into two Rgba32Float targets.
    Probe,
    /// The texture-coordinate probe: as `Probe`, with texture stage 0's and 1's vertex
    /// coordinates (lit programs).
    ProbeTexcoords,
    /// G-buffer pass 0..=4: triangles with depth into two Rgba32Float targets
    /// (0: camera-space position + draw id, normal + length; 1: colour1, colour2;
    /// 2: the lit colour0, colour1; 3 and 4: texture stage 0 / 1 coordinates and sample).
    GBuffer(u8),
    /// A shadow map's depth pass: the program's vertex stage only, into a `Depth32Float`
    /// layer (`render::shadow`; no fragment stage: alpha test and texkill do not cut
    /// holes in shadows).
    Shadow,
    /// A debug view's geometry pass (`render::debug`).
    Debug(DebugPass),
}

/// The geometry passes of the debug views (`render::debug`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DebugPass {
    /// `fs_debug_data` into two Rgba32Float targets with depth (normal; depth, lights).
    Data,
    /// The main pass's `fs_main` into an RGBA8 target, lit in the given mode (the
    /// difference view draws both).
    Lit(LightingMode),
    /// `fs_debug_wire` with `PolygonMode::Line` into an RGBA8 target, no depth.
    Wire,
}

/// Which pipeline: everything that cannot change without rebuilding it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// The program's source (the same program in two libraries has the same key).
    pub program: SourceHash,
    /// Shader variant.
    pub variant: Variant,
    /// Target and entry points.
    pub pass: PassKind,
    /// Cull mode.
    pub cull: CullMode,
    /// Depth test on.
    pub z_enable: bool,
    /// Depth write on.
    pub z_write: bool,
    /// Depth compare.
    pub z_func: CompareFunc,
    /// Blending, colour writes and stencil (main pass only; the other passes write data).
    pub draw: super::draw_key::DrawKey,
}

impl PipelineKey {
    /// The main-pass key for a program with `features` and `texturing` under the scene's
    /// states.
    pub fn main(
        program: SourceHash,
        features: Features,
        texturing: Texturing,
        states: &RenderStates,
        fog: crate::fog::FogSource,
    ) -> Self {
        Self {
            program,
            variant: Variant {
                shade: states.shade_mode,
                lighting: states.lighting_mode,
                features,
                texturing,
                fog,
                pretransformed: false,
                alpha_test: None,
                depth_bias: None,
                entity_constants: false,
                points: false,
                shadows: false,
            },
            pass: PassKind::Main,
            cull: states.cull_mode,
            z_enable: states.z_enable,
            z_write: states.z_write,
            z_func: states.z_func,
            draw: Default::default(),
        }
    }
}

impl PipelineKey {
    /// The main-pass key of a batch group `id` drawn by a program of source `program` and
    /// `kind` (`None`: unknown) with `features` in `frame`: fog for lit programs and vertex
    /// shaders (oFog) only, the
    /// pre-transformed vertex stage, the draw states (alpha test and depth bias in the
    /// shader of templated programs; a raw program's own `fs_main` does its own).
    pub fn of_group(
        program: SourceHash,
        kind: Option<crate::ProgramKind>,
        id: &crate::render::frame::batch::GroupId,
        features: Features,
        frame: &crate::render::frame::extract::ExtractedFrame,
    ) -> Self {
        let fog = match kind {
            Some(crate::ProgramKind::Lit) => frame.fog,
            Some(crate::ProgramKind::VertexShader) => frame.fog.vertex_shader(),
            _ => crate::fog::FogSource::Off,
        };
        let mut key = Self::main(program, features, id.texturing, &frame.states, fog)
            .with_pretransformed(id.pretransformed);
        if id.points {
            // D3D9 never culls points
            key.variant.points = true;
            key.cull = CullMode::None;
        }
        if kind == Some(crate::ProgramKind::VertexShader) {
            // a vertex shader draws per vertex in either lighting mode: one pipeline
            key.variant.lighting = crate::render_states::LightingMode::PerVertex;
        }
        // only an entity with `ShaderConstants` drawn by an assembly half has a block
        key.variant.entity_constants = id.entity_constants;
        if kind == Some(crate::ProgramKind::Lit) && id.receives_shadow && !frame.shadows.is_empty()
        {
            // its shadowed lights per pixel (the others per vertex in per-vertex mode, in
            // three more varyings: with 8 stages there is no room, and all go per pixel)
            key.variant.shadows = true;
            if key.variant.texturing.stages > 7 {
                key.variant.lighting = crate::render_states::LightingMode::PerPixel;
            }
        }
        let draw = frame
            .draws
            .get(id.draw as usize)
            .copied()
            .unwrap_or_default();
        key.draw = if frame.mirrored {
            draw.key.mirrored()
        } else {
            draw.key
        };
        if let Some(cull) = draw.cull_mode.filter(|_| !id.points) {
            key.cull = if frame.mirrored { cull.flipped() } else { cull };
        }
        if !frame.target_alpha {
            // an X8 target: its alpha stays the clear's 1
            key.draw.write_mask &= 0b0111;
        }
        if let Some(z_write) = draw.z_write {
            key.z_write = z_write;
        }
        if let Some(z_func) = draw.z_func {
            key.z_func = z_func;
        }
        if kind != Some(crate::ProgramKind::Raw) {
            key.variant.alpha_test = draw.alpha_test;
            key.variant.depth_bias = draw.depth_bias;
        }
        key
    }

    /// This key for a pre-transformed (`D3DFVF_XYZRHW`) mesh when `pretransformed`: the
    /// `PRETRANSFORMED` vertex stage, and its fog ([`FogSource::pretransformed`]).
    ///
    /// [`FogSource::pretransformed`]: crate::fog::FogSource::pretransformed
    pub fn with_pretransformed(mut self, pretransformed: bool) -> Self {
        if pretransformed {
            self.variant.pretransformed = true;
            self.variant.fog = self.variant.fog.pretransformed();
        }
        self
    }
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x4, 4 => Float32x2
];

/// Builds the render pipeline of `key` (pass and states) from its validated `module`.
pub fn build_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    key: PipelineKey,
    label: &str,
) -> wgpu::RenderPipeline {
    let (vs, fs) = entry_points(key.pass);
    let buffers = [Some(wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<VertexRaw>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &VERTEX_ATTRIBUTES,
    })];
    let probe_targets = [
        Some(wgpu::ColorTargetState::from(PROBE_FORMAT)),
        Some(wgpu::ColorTargetState::from(PROBE_FORMAT)),
    ];
    let main_targets = [Some(key.draw.color_target(COLOR_FORMAT))];
    let wire_targets = [Some(wgpu::ColorTargetState::from(COLOR_FORMAT))];
    let probe = matches!(key.pass, PassKind::Probe | PassKind::ProbeTexcoords);
    let wire = key.pass == PassKind::Debug(DebugPass::Wire);
    let (targets, topology): (&[Option<wgpu::ColorTargetState>], _) = match key.pass {
        PassKind::Main | PassKind::Debug(DebugPass::Lit(_)) => {
            (&main_targets, wgpu::PrimitiveTopology::TriangleList)
        }
        PassKind::Debug(DebugPass::Data) => (&probe_targets, wgpu::PrimitiveTopology::TriangleList),
        PassKind::Debug(DebugPass::Wire) => (&wire_targets, wgpu::PrimitiveTopology::TriangleList),
        PassKind::Probe | PassKind::ProbeTexcoords => {
            (&probe_targets, wgpu::PrimitiveTopology::PointList)
        }
        PassKind::GBuffer(_) => (&probe_targets, wgpu::PrimitiveTopology::TriangleList),
        PassKind::Shadow => (&[], wgpu::PrimitiveTopology::TriangleList),
    };
    let shadow = key.pass == PassKind::Shadow;
    let cull_mode = match key.cull {
        CullMode::None => None,
        CullMode::Ccw => Some(wgpu::Face::Back),
        CullMode::Cw => Some(wgpu::Face::Front),
    };
    let depth_stencil = if shadow {
        Some(wgpu::DepthStencilState {
            format: crate::render::shadow::SHADOW_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::LessEqual),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        })
    } else {
        main_depth(device, &key, probe || wire)
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology,
            // D3D9's front faces are clockwise.
            front_face: wgpu::FrontFace::Cw,
            cull_mode: if probe { None } else { cull_mode },
            polygon_mode: if wire {
                wgpu::PolygonMode::Line
            } else {
                wgpu::PolygonMode::Fill
            },
            ..Default::default()
        },
        depth_stencil,
        multisample: wgpu::MultisampleState::default(),
        fragment: (!shadow).then_some(wgpu::FragmentState {
            module,
            entry_point: Some(fs),
            compilation_options: Default::default(),
            targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The depth-stencil state of the colour passes (none for the probes and the wireframe).
fn main_depth(
    device: &wgpu::Device,
    key: &PipelineKey,
    probe: bool,
) -> Option<wgpu::DepthStencilState> {
    let main = matches!(
        key.pass,
        PassKind::Main | PassKind::Debug(DebugPass::Lit(_))
    );
    (!probe).then(|| wgpu::DepthStencilState {
        format: depth_format(device),
        depth_write_enabled: Some(key.z_enable && key.z_write),
        depth_compare: Some(if key.z_enable {
            super::draw_key::compare(key.z_func)
        } else {
            wgpu::CompareFunction::Always
        }),
        // D3D9's depth bias is exact in the shader (output.wgsl), not wgpu's format-scaled one
        stencil: if main {
            key.draw.stencil_state()
        } else {
            wgpu::StencilState::default()
        },
        bias: wgpu::DepthBiasState::default(),
    })
}

/// Vertex and fragment entry points of a pass kind.
pub fn entry_points(pass: PassKind) -> (&'static str, &'static str) {
    match pass {
        PassKind::Main => ("vs_main", "fs_main"),
        PassKind::Probe => ("vs_probe", "fs_probe"),
        PassKind::ProbeTexcoords => ("vs_probe_texcoords", "fs_probe"),
        PassKind::GBuffer(i) => (
            "vs_main",
            shaders::GBUFFER_ENTRY_POINTS
                [(i as usize).min(shaders::GBUFFER_ENTRY_POINTS.len() - 1)],
        ),
        PassKind::Shadow => ("vs_main", "fs_main"),
        PassKind::Debug(DebugPass::Data) => ("vs_main", "fs_debug_data"),
        PassKind::Debug(DebugPass::Lit(_)) => ("vs_main", "fs_main"),
        PassKind::Debug(DebugPass::Wire) => ("vs_main", "fs_debug_wire"),
    }
}

impl PipelineKey {
    /// The shadow depth pass's key of a draw's main key (`render::shadow`): its vertex
    /// stage into the map; no shadows read, and what only the fragment stage reads (fog,
    /// alpha test, depth output, the colour and stencil states) normalised away so draws
    /// differing only there share a pipeline.
    pub fn for_shadow(mut key: PipelineKey) -> PipelineKey {
        key.pass = PassKind::Shadow;
        key.variant.shadows = false;
        key.variant.fog = crate::fog::FogSource::Off;
        key.variant.alpha_test = None;
        key.variant.depth_bias = None;
        key.draw = Default::default();
        (key.z_enable, key.z_write, key.z_func) = (true, true, CompareFunc::LessEqual);
        key
    }
}

/// The per-pixel variant of `key` (G-buffer passes always light per pixel).
pub fn per_pixel(mut key: PipelineKey) -> PipelineKey {
    key.variant.lighting = LightingMode::PerPixel;
    key
}

/// The key of a debug view's pass from a draw's main key (`render::debug`): the data pass
/// lights per pixel (its normal is the interpolated one); the difference view's passes in
/// their mode, except where per-vertex mode has no room (shadows with 8 stages: per
/// pixel in both, so the difference there is 0); the main pass and wireframe unchanged.
pub fn for_debug(mut key: PipelineKey) -> PipelineKey {
    match key.pass {
        PassKind::Debug(DebugPass::Data) => per_pixel(key),
        PassKind::Debug(DebugPass::Lit(mode)) => {
            let full = key.variant.shadows && key.variant.texturing.stages > 7;
            if !full && key.variant.lighting != mode {
                key.variant.lighting = mode;
            }
            key
        }
        _ => key,
    }
}
