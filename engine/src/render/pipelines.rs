//! `PipelineCache`: shader modules and render pipelines, built on first use and cached by
//! the features that force a separate pipeline.

use std::collections::HashMap;

use crate::error::RenderError;
use crate::render::raw::VertexRaw;
use crate::render::shaders::{self, Features, Variant};
use crate::render_states::{CompareFunc, CullMode, LightingMode, RenderStates};
use crate::shader_program::{ProgramId, ProgramLibrary};

/// The colour target format of the main pass: 8-bit UNORM, no sRGB encode (as D3D9).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Depth buffer format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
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
    /// G-buffer pass 0, 1 or 2: triangles with depth into two Rgba32Float targets
    /// (0: camera-space position + draw id, normal + length; 1: colour1, colour2;
    /// 2: the lit colour0, colour1).
    GBuffer(u8),
}

/// Which pipeline: everything that cannot change without rebuilding it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// Program.
    pub program: ProgramId,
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
}

impl PipelineKey {
    /// The main-pass key for a program with `features` under the scene's states.
    pub fn main(program: ProgramId, features: Features, states: &RenderStates) -> Self {
        Self {
            program,
            variant: Variant {
                shade: states.shade_mode,
                lighting: states.lighting_mode,
                features,
            },
            pass: PassKind::Main,
            cull: states.cull_mode,
            z_enable: states.z_enable,
            z_write: states.z_write,
            z_func: states.z_func,
        }
    }
}

/// The bind group layout shared by every program.
pub struct Layouts {
    /// Group 0: frame uniform; light, instance, material, light-index and wave storage.
    pub frame: wgpu::BindGroupLayout,
    /// The pipeline layout.
    pub pipeline: wgpu::PipelineLayout,
}

impl Layouts {
    /// Creates the layouts.
    pub fn new(device: &wgpu::Device) -> Self {
        let vf = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let storage = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: vf,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let frame = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: vf,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                storage(1),
                storage(2),
                storage(3),
                storage(4),
                storage(5),
            ],
        });
        let pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("engine"),
            bind_group_layouts: &[Some(&frame)],
            immediate_size: 0,
        });
        Self { frame, pipeline }
    }
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x4, 4 => Float32x2
];

fn compare(f: CompareFunc) -> wgpu::CompareFunction {
    match f {
        CompareFunc::Never => wgpu::CompareFunction::Never,
        CompareFunc::Less => wgpu::CompareFunction::Less,
        CompareFunc::Equal => wgpu::CompareFunction::Equal,
        CompareFunc::LessEqual => wgpu::CompareFunction::LessEqual,
        CompareFunc::Greater => wgpu::CompareFunction::Greater,
        CompareFunc::NotEqual => wgpu::CompareFunction::NotEqual,
        CompareFunc::GreaterEqual => wgpu::CompareFunction::GreaterEqual,
        CompareFunc::Always => wgpu::CompareFunction::Always,
    }
}

/// Caches shader modules per (program, variant) and pipelines per [`PipelineKey`].
#[derive(Default)]
pub struct PipelineCache {
    modules: HashMap<(ProgramId, Variant), (wgpu::ShaderModule, naga::Module)>,
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
}

impl PipelineCache {
    /// Number of pipelines built so far.
    pub fn len(&self) -> usize {
        self.pipelines.len()
    }

    /// True when no pipeline was built yet.
    pub fn is_empty(&self) -> bool {
        self.pipelines.is_empty()
    }

    fn module(
        &mut self,
        device: &wgpu::Device,
        programs: &ProgramLibrary,
        program: ProgramId,
        variant: Variant,
    ) -> Result<&(wgpu::ShaderModule, naga::Module), RenderError> {
        use std::collections::hash_map::Entry;
        if let Entry::Vacant(slot) = self.modules.entry((program, variant)) {
            let source = programs
                .get(program)
                .ok_or(RenderError::UnknownProgram(program.0))?;
            let naga_module = shaders::validate_variant(source, variant)?;
            // validate_variant composed the same text without error.
            let text =
                shaders::compose(&source.wgsl, variant).map_err(|e| RenderError::Gpu(e.message))?;
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(&format!("{} {}", source.name, variant.name())),
                source: wgpu::ShaderSource::Wgsl(text.into()),
            });
            slot.insert((module, naga_module));
        }
        Ok(&self.modules[&(program, variant)])
    }

    /// The pipeline for `key`, built on first use.
    pub fn get(
        &mut self,
        device: &wgpu::Device,
        layouts: &Layouts,
        programs: &ProgramLibrary,
        key: PipelineKey,
    ) -> Result<wgpu::RenderPipeline, RenderError> {
        if let Some(p) = self.pipelines.get(&key) {
            return Ok(p.clone());
        }
        let (vs, fs) = entry_points(key.pass);
        let (module, naga_module) = self.module(device, programs, key.program, key.variant)?;
        if !shaders::has_entry_points(naga_module, &[vs, fs]) {
            return Err(RenderError::Gpu(format!(
                "program {} ({}) has no {vs}/{fs} entry points",
                key.program.0,
                key.variant.name()
            )));
        }
        let module = module.clone();
        let buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<VertexRaw>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &VERTEX_ATTRIBUTES,
        })];
        let probe_targets = [
            Some(wgpu::ColorTargetState::from(PROBE_FORMAT)),
            Some(wgpu::ColorTargetState::from(PROBE_FORMAT)),
        ];
        let main_targets = [Some(wgpu::ColorTargetState::from(COLOR_FORMAT))];
        let probe = key.pass == PassKind::Probe;
        let (targets, topology): (&[Option<wgpu::ColorTargetState>], _) = match key.pass {
            PassKind::Main => (&main_targets, wgpu::PrimitiveTopology::TriangleList),
            PassKind::Probe => (&probe_targets, wgpu::PrimitiveTopology::PointList),
            PassKind::GBuffer(_) => (&probe_targets, wgpu::PrimitiveTopology::TriangleList),
        };
        let cull_mode = match key.cull {
            CullMode::None => None,
            CullMode::Ccw => Some(wgpu::Face::Back),
            CullMode::Cw => Some(wgpu::Face::Front),
        };
        let depth_stencil = (!probe).then(|| wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(key.z_enable && key.z_write),
            depth_compare: Some(if key.z_enable {
                compare(key.z_func)
            } else {
                wgpu::CompareFunction::Always
            }),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&format!(
                "program {} {} {:?}",
                key.program.0,
                key.variant.name(),
                key.pass
            )),
            layout: Some(&layouts.pipeline),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(vs),
                compilation_options: Default::default(),
                buffers: &buffers,
            },
            primitive: wgpu::PrimitiveState {
                topology,
                // D3D9's front faces are clockwise.
                front_face: wgpu::FrontFace::Cw,
                cull_mode: if probe { None } else { cull_mode },
                ..Default::default()
            },
            depth_stencil,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(fs),
                compilation_options: Default::default(),
                targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        self.pipelines.insert(key, pipeline.clone());
        Ok(pipeline)
    }
}

/// Vertex and fragment entry points of a pass kind.
pub fn entry_points(pass: PassKind) -> (&'static str, &'static str) {
    match pass {
        PassKind::Main => ("vs_main", "fs_main"),
        PassKind::Probe => ("vs_probe", "fs_probe"),
        PassKind::GBuffer(i) => (
            "vs_main",
            shaders::GBUFFER_ENTRY_POINTS[(i as usize).min(2)],
        ),
    }
}

/// The per-pixel variant of `key` (G-buffer passes always light per pixel).
pub fn per_pixel(mut key: PipelineKey) -> PipelineKey {
    key.variant.lighting = LightingMode::PerPixel;
    key
}
