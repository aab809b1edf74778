//! The GPU forms of the frame's texturing: each texture set's stage blocks
//! ([`StageParamsRaw`]), and what each draw's instances point at (its set's blocks, its
//! mesh's extra texture-coordinate sets in the mesh cache).

use crate::mesh::TexcoordSet;
use crate::render::frame::batch::Batch;
use crate::render::frame::extract::ExtractedFrame;
use crate::render::frame::raw::StageParamsRaw;
use crate::render::frame::texture_sets::ExtractedStage;
use crate::render::resources::mesh_cache::MeshSlot;
use crate::sampler::{TextureFilter, MAX_TEXCOORD_SETS};

/// Where a draw's instances find their texturing data.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DrawTexturing {
    /// First stage block of the draw's texture set.
    pub stage_offset: u32,
    /// First value of the mesh's extra texture-coordinate sets in the mesh cache.
    pub texcoord_base: u32,
    /// Number of extra sets (sets 1..) of the mesh.
    pub texcoord_sets: u32,
    /// Components of each set, 3 bits per set (set 0: 2), as `InstanceRaw::texcoord_dims`.
    pub texcoord_dims: u32,
}

/// The texturing arrays of one frame, rebuilt into the same allocations.
#[derive(Default)]
pub struct TextureStaging {
    /// Stage blocks of every texture set, set after set.
    pub stage_params: Vec<StageParamsRaw>,
    /// Per draw of the batch: where its instances look.
    pub draws: Vec<DrawTexturing>,
    set_offsets: Vec<u32>,
}

impl TextureStaging {
    /// Builds the arrays for `frame` and `batch` (`slot`: each draw's mesh slot).
    pub fn build(
        &mut self,
        frame: &ExtractedFrame,
        batch: &Batch,
        slot: impl Fn(usize) -> MeshSlot,
    ) {
        self.stage_params.clear();
        self.set_offsets.clear();
        for set in &frame.texture_sets {
            self.set_offsets.push(self.stage_params.len() as u32);
            let chain = set.chain();
            for s in 0..set.block_count() {
                let bound = set.stages.iter().find(|st| st.stage == s);
                let mut block = bound.map_or_else(|| unbound_stage(s), stage_params_raw);
                let ops = &set.ops.0[s as usize];
                let [lo, hi] = chain.0[s as usize].halves();
                block.constant = ops.constant.to_array();
                block.bump_matrix = ops.bump_env.matrix;
                block.bump_luminance = [ops.bump_env.lscale, ops.bump_env.loffset, 0.0, 0.0];
                block.chain = [lo, hi, chain.len() as u32, 0];
                self.stage_params.push(block);
            }
        }
        self.draws.clear();
        for (d, draw) in batch.draws.iter().enumerate() {
            self.draws.push(DrawTexturing {
                stage_offset: self.set_offsets[draw.texture_set as usize],
                texcoord_base: slot(d).texcoord_base,
                texcoord_sets: draw.mesh.texcoord_sets.len() as u32,
                texcoord_dims: texcoord_dims(&draw.mesh.texcoord_sets),
            });
        }
        if self.stage_params.is_empty() {
            // a storage binding may not be empty
            self.stage_params.push(StageParamsRaw::default());
        }
    }
}

/// The component counts of a mesh's texture-coordinate sets, 3 bits per set: set 0 (the
/// vertex's `texcoord`) has 2, set `k` its [`TexcoordSet::components`], a set the mesh lacks
/// 0 (D3D9's texture transform pads and masks by them: `texcoord.wgsl`).
pub fn texcoord_dims(sets: &[TexcoordSet]) -> u32 {
    (1..MAX_TEXCOORD_SETS).fold(2, |dims, k| {
        let c = sets
            .get(k - 1)
            .map_or(0, |s| u32::from(s.components.clamp(1, 4)));
        dims | c << (3 * k)
    })
}

/// The block of a bound stage. Sizes, level counts and MAXMIPLEVEL are those of the levels
/// the stage sees (from its texture LOD on: the GPU binds a view starting there).
pub fn stage_params_raw(stage: &ExtractedStage) -> StageParamsRaw {
    let t = &stage.texture;
    let s = &stage.sampler;
    let levels = t.level_count().saturating_sub(stage.lod).max(1);
    // (0, 0) for a texture whose levels code emptied: it fails its check at upload
    let (width, height) = t
        .levels
        .get(stage.lod as usize)
        .or(t.levels.last())
        .map_or((0, 0), |l| (l.width, l.height));
    StageParamsRaw {
        border: s.border_color.to_array(),
        size: [
            width as f32,
            height as f32,
            levels as f32,
            s.effective_bias(),
        ],
        texcoord: stage.texcoord_index,
        max_level: if s.mip_filter == TextureFilter::None {
            0
        } else {
            s.max_mip_level.saturating_sub(stage.lod)
        },
        transform: stage.coords.transform.matrix.to_cols_array_2d(),
        ..StageParamsRaw::default()
    }
}

/// The block of a stage without a texture in the layout: its own texture-coordinate set
/// (TEXCOORDINDEX's default, which a pixel shader reads). The rest stays zero and unread:
/// its 1x1 dummy samples through wgpu's sampler at LOD bias 0, and its coordinate takes no
/// transform (code 0).
fn unbound_stage(stage: u32) -> StageParamsRaw {
    StageParamsRaw {
        texcoord: stage,
        ..StageParamsRaw::default()
    }
}
