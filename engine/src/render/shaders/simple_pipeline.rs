//! `simple_pipeline`: the engine's own full-screen and overlay passes (one bind group,
//! no depth, one colour target), validated with naga before wgpu sees them.

use crate::render::shaders::validate_wgsl;

/// What [`simple_pipeline`] builds: a pass shader with `vs_main` / `fs_main`, one bind
/// group, no depth, one colour target.
pub struct SimplePipeline<'a> {
    /// Label of the module, layouts and pipeline; also names the shader in errors.
    pub label: &'a str,
    /// The standalone WGSL module.
    pub wgsl: &'a str,
    /// The entries of bind group 0.
    pub entries: &'a [wgpu::BindGroupLayoutEntry],
    /// Vertex buffers.
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    /// The colour target.
    pub target: wgpu::ColorTargetState,
}

/// A bind group entry for a non-filterable 2D float texture read by the fragment stage
/// (what the full-screen passes sample with `textureLoad`).
pub fn fragment_texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// Validates `desc.wgsl` with naga, then builds its pipeline and bind group layout (the
/// engine's overlay and present passes).
pub fn simple_pipeline(
    device: &wgpu::Device,
    desc: SimplePipeline<'_>,
) -> Result<(wgpu::RenderPipeline, wgpu::BindGroupLayout), crate::error::RenderError> {
    validate_wgsl(desc.wgsl).map_err(|message| crate::error::RenderError::PassShader {
        pass: desc.label.to_string(),
        message,
    })?;
    let label = Some(desc.label);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label,
        source: wgpu::ShaderSource::Wgsl(desc.wgsl.into()),
    });
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label,
        entries: desc.entries,
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label,
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label,
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: desc.buffers,
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(desc.target)],
        }),
        multiview_mask: None,
        cache: None,
    });
    Ok((pipeline, layout))
}
