//! The batch itself: the draws and their instances, in draw order.

use super::buckets::HOLE;
use super::{Batch, DrawItem, Staged};
use crate::render::frame::extract::ExtractedFrame;
use crate::render::shaders::pipelines::PipelineKey;

impl Batch {
    /// Empties the batch for a frame with `light_count` lights (the full light list,
    /// `0..light_count`, comes first in the light-index buffer).
    pub(super) fn reset(&mut self, light_count: usize) {
        self.instances.clear();
        self.entities.clear();
        self.draws.clear();
        self.transparent_start = 0;
        self.light_indices.clear();
        self.light_indices.extend(0..light_count as u32);
        self.frustum_culled = 0;
        self.light_refs = 0;
        self.drawn = 0;
    }

    /// Lays out the instances in `order` (indices into `staged`, [`HOLE`] for an unused
    /// slot) and the draws over them: a new draw wherever the (group, mesh) changes, after
    /// a hole, or for every instance when not `batching`.
    pub(super) fn emit(
        &mut self,
        order: &[(u64, u32)],
        staged: &[Staged],
        frame: &ExtractedFrame,
        group_keys: &[PipelineKey],
        batching: bool,
    ) {
        self.instances.reserve(order.len());
        self.entities.reserve(order.len());
        let mut last_draw: Option<(u32, u32)> = None;
        for &(_, at) in order {
            if at == HOLE {
                // an unused slot of a bucket's range: never drawn
                self.instances.push(None);
                self.entities.push(hecs::Entity::DANGLING);
                last_draw = None;
                continue;
            }
            let st = &staged[at as usize];
            let object = &frame.objects[st.object as usize];
            let i = self.instances.len() as u32;
            let same = batching && last_draw == Some((st.group, st.rank));
            match self.draws.last_mut() {
                Some(d) if same => d.instances.end = i + 1,
                _ => self.draws.push(DrawItem {
                    key: group_keys[st.group as usize],
                    mesh: frame.meshes[object.mesh as usize].clone(),
                    texture_set: object.texture_set,
                    instances: i..i + 1,
                }),
            }
            last_draw = Some((st.group, st.rank));
            self.instances.push(Some(st.instance));
            self.entities.push(object.entity);
            self.drawn += 1;
        }
    }
}
