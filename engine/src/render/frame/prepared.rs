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
}

/// A frame ready to record: everything a bare wgpu loop needs to draw it.
pub struct PreparedFrame {
    /// The draws, in order.
    pub draws: Vec<PreparedDraw>,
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
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
        if indexed {
            pass.set_index_buffer(self.index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        }
        let mut bound: Option<&wgpu::BindGroup> = None;
        for (i, d) in self.draws.iter().enumerate() {
            pass.set_pipeline(self.pipeline(i, kind));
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
