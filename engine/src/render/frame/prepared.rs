//! `PreparedFrame`: what prepare hands the graph passes: the draws with their pipelines
//! and the bound buffers, ready to record (also by a bare wgpu loop, for the baseline).

use std::ops::Range;

use crate::render::resources::mesh_cache::MeshSlot;

/// One recorded draw: the mesh slot and the instance range.
pub struct PreparedDraw {
    /// Where the mesh is in the shared buffers.
    pub slot: MeshSlot,
    /// Instances drawn.
    pub instances: Range<u32>,
    /// Group 1: the draw's texture stages (`None`: untextured).
    pub textures: Option<wgpu::BindGroup>,
    /// STENCILREF's low byte (0 without the stencil test).
    pub stencil_reference: u32,
    /// BLENDFACTOR, when a blend factor reads it.
    pub blend_constant: Option<wgpu::Color>,
}

/// A frame ready to record: everything a bare wgpu loop needs to draw it.
pub struct PreparedFrame {
    /// The draws, in order: the opaque phase, then from `transparent_start` the blended.
    pub draws: Vec<PreparedDraw>,
    /// The first draw of the transparent phase (`draws.len()` without one).
    pub transparent_start: usize,
    /// The pipelines: for each draw, one per pass kind asked of `prepare`, in that order
    /// (see [`PreparedFrame::pipeline`]).
    pub pipelines: Vec<wgpu::RenderPipeline>,
    /// Number of pass kinds asked of `prepare` (pipelines per draw).
    pub passes: usize,
    /// Group 0 (frame, lights, instances, materials, light indices).
    pub bind_group: wgpu::BindGroup,
    /// The shared vertex buffer.
    pub vertex_buffer: wgpu::Buffer,
    /// The shared index buffer (u32).
    pub index_buffer: wgpu::Buffer,
}

impl PreparedFrame {
    /// The pipeline of draw number `draw` for pass kind number `kind`.
    pub fn pipeline(&self, draw: usize, kind: usize) -> &wgpu::RenderPipeline {
        &self.pipelines[draw * self.passes + kind]
    }

    /// Records every draw with its pipeline for pass kind number `kind`: indexed triangles,
    /// or all vertices as points when `indexed` is false (the probe).
    pub fn record(&self, pass: &mut wgpu::RenderPass<'_>, kind: usize, indexed: bool) {
        self.record_range(pass, kind, indexed, 0..self.draws.len());
    }

    /// The opaque phase's draws (before `transparent_start`).
    pub fn opaque(&self) -> std::ops::Range<usize> {
        0..self.transparent_start
    }

    /// The transparent phase's draws.
    pub fn transparent(&self) -> std::ops::Range<usize> {
        self.transparent_start..self.draws.len()
    }

    /// [`PreparedFrame::record`] for the draws `range` only.
    pub fn record_range(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        kind: usize,
        indexed: bool,
        range: std::ops::Range<usize>,
    ) {
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
        if indexed {
            pass.set_index_buffer(self.index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        }
        let mut bound: Option<&wgpu::BindGroup> = None;
        let (mut reference, mut constant) = (0, None);
        for (i, d) in self
            .draws
            .iter()
            .enumerate()
            .take(range.end)
            .skip(range.start)
        {
            pass.set_pipeline(self.pipeline(i, kind));
            if d.stencil_reference != reference {
                pass.set_stencil_reference(d.stencil_reference);
                reference = d.stencil_reference;
            }
            if d.blend_constant.is_some() && d.blend_constant != constant {
                pass.set_blend_constant(d.blend_constant.unwrap_or(wgpu::Color::WHITE));
                constant = d.blend_constant;
            }
            if let Some(textures) = &d.textures {
                if bound != Some(textures) {
                    pass.set_bind_group(1, textures, &[]);
                    bound = Some(textures);
                }
            }
            let s = d.slot;
            if indexed {
                pass.draw_indexed(
                    s.first_index..s.first_index + s.index_count,
                    s.base_vertex as i32,
                    d.instances.clone(),
                );
            } else {
                pass.draw(
                    s.base_vertex..s.base_vertex + s.vertex_count,
                    d.instances.clone(),
                );
            }
        }
    }
}
