//! The frame's distinct texture sets: what each drawn entity's [`Textures`] component binds,
//! deduplicated by value (textures by identity, sampler states by bits), so entities that
//! share textures share a bind group and a draw. Set 0 is the empty set (no textures).

use std::sync::Arc;

use crate::sampler::{
    SamplerStateError, SamplerStates, TextureAddress, Textures, MAX_TEXCOORD_SETS,
    MAX_TEXTURE_STAGES,
};
use crate::stage_ops::{resolve_chain, ResolvedChain, StageStates};
use crate::texcoord::StageCoords;
use crate::texture::{TextureData, TextureShape};
use rustc_hash::FxHashMap;

/// One bound stage of a texture set.
#[derive(Clone, Debug)]
pub struct ExtractedStage {
    /// The stage, 0..=7.
    pub stage: u32,
    /// The texture.
    pub texture: Arc<TextureData>,
    /// Its texture LOD ([`crate::texture::Texture::lod`]): the level the stage sees as 0.
    pub lod: u32,
    /// Its sampler states.
    pub sampler: SamplerStates,
    /// The texture-coordinate set it reads.
    pub texcoord_index: u32,
    /// Its coordinate generation and texture transform.
    pub coords: StageCoords,
}

/// A distinct set of bound stages and stage operations.
#[derive(Clone, Debug, Default)]
pub struct ExtractedTextureSet {
    /// The bound stages, in stage order.
    pub stages: Vec<ExtractedStage>,
    /// The stage operation states.
    pub ops: StageStates,
    /// Stages the layout has at least: those a pixel shader reads (coordinates or
    /// samples), bound or not.
    pub min_stages: u32,
}

impl ExtractedTextureSet {
    /// Stages up to the last bound one, and at least [`ExtractedTextureSet::min_stages`].
    pub fn stage_count(&self) -> u32 {
        self.stages
            .last()
            .map_or(0, |s| s.stage + 1)
            .max(self.min_stages)
    }

    /// Bit `s`: stage `s` has a texture.
    pub fn bound(&self) -> u8 {
        self.stages.iter().fold(0, |b, s| b | 1 << s.stage)
    }

    /// The resolved stage chain ([`resolve_chain`]).
    pub fn chain(&self) -> ResolvedChain {
        resolve_chain(&self.ops, self.bound())
    }

    /// Stage blocks the set needs: every stage of the layout and every active stage (at
    /// least one, so every set's first block holds its chain length).
    pub fn block_count(&self) -> u32 {
        self.stage_count().max(self.chain().len() as u32).max(1)
    }

    /// The shader's texturing for this set: which stages are bound and which need the
    /// manual sampler (`border_native`: the device has wgpu's CLAMP_TO_BORDER).
    pub fn texturing(&self, border_native: bool) -> Texturing {
        let mut t = Texturing {
            stages: self.stage_count() as u8,
            chain: self.chain(),
            ..Texturing::default()
        };
        for s in &self.stages {
            t.bound |= 1 << s.stage;
            t.coords[s.stage as usize] = s.coords.code();
            if s.texture.shape == TextureShape::Cube {
                // cube maps always clamp (Wine's test_cube_wrap): wgpu's sampler does
                t.cube |= 1 << s.stage;
            } else if needs_manual(&s.sampler, border_native) {
                t.manual |= 1 << s.stage;
                t.manual_codes[s.stage as usize] = manual_codes(&s.sampler);
            }
        }
        t
    }
}

/// What of the texture stages changes a pipeline: how many stages its layout binds, which
/// are bound (an unbound stage below the last reads a 1x1 opaque white dummy; an op whose
/// arguments read its TEXTURE becomes SELECTARG1(CURRENT), `stage_ops::chain`), and which sample through the manual sampler (`sampling.wgsl`) rather than
/// wgpu's sampler.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Texturing {
    /// Stages in the layout, 0..=8.
    pub stages: u8,
    /// Bit `s`: stage `s` has a texture.
    pub bound: u8,
    /// Bit `s`: stage `s` samples manually.
    pub manual: u8,
    /// Per manually sampled stage: its address codes (u | v << 4) and filter codes
    /// (mag | min << 4 | mip << 8) << 12, compiled into its code as constants so the
    /// manual sampler's branches on them fold away (0 for other stages).
    pub manual_codes: [u32; 8],
    /// Per stage: its coordinate generation and transform flags ([`StageCoords::code`]),
    /// compiled into the vertex stage (0: pass-through, no transform).
    pub coords: [u8; 8],
    /// Bit `s`: stage `s` samples a cube texture (its binding is `texture_cube`).
    pub cube: u8,
    /// The resolved stage operations, compiled into the pixel stage (all zero with
    /// `dynamic_ops`).
    pub chain: ResolvedChain,
    /// The run-time combiner: the chain is read from the stage blocks and every stage of
    /// the layout is sampled (the unspecialised "uber" shader, `RenderOptions::NAIVE`).
    pub dynamic_ops: bool,
    /// The pixel stage reads the instance for another reason: a pixel shader reading its
    /// constants from the instance's block (set by `compose` under `ENTITY_CONSTANTS`).
    pub pixel_instance: bool,
}

/// A stage's address codes (u | v << 4) and filter codes (mag | min << 4 | mip << 8) << 12:
/// [`Texturing::manual_codes`], the manual sampler's `address` and `filters` constants.
/// ADDRESSW is not among them: the manual sampler is 2D only (cube maps take wgpu's).
pub fn manual_codes(s: &SamplerStates) -> u32 {
    let address = s.address_u.code() | s.address_v.code() << 4;
    let filters = s.mag_filter.code() | s.min_filter.code() << 4 | s.mip_filter.code() << 8;
    address | filters << 12
}

impl Texturing {
    /// The same texturing with the chain evaluated at run time ([`Texturing::dynamic_ops`]).
    pub fn dynamic(mut self) -> Self {
        self.dynamic_ops = true;
        self.chain = ResolvedChain::default();
        self
    }

    /// Whether the pixel stage reads the stage blocks (textures, the run-time chain or a
    /// CONSTANT / bump state, a pixel shader's constant block): its vertex outputs then
    /// carry the instance.
    pub fn reads_blocks(&self) -> bool {
        self.stages > 0
            || self.dynamic_ops
            || self.pixel_instance
            || self
                .chain
                .0
                .iter()
                .any(|c| c.reads(crate::stage_ops::ArgSource::Constant) || c.color_op().is_bump())
    }
}

/// The border colours wgpu's ClampToBorder offers (transparent black, opaque black, opaque
/// white); any other BORDERCOLOR is emulated.
pub fn native_border(c: glam::Vec4) -> Option<wgpu::SamplerBorderColor> {
    use wgpu::SamplerBorderColor as B;
    match c.to_array() {
        [0.0, 0.0, 0.0, 0.0] => Some(B::TransparentBlack),
        [0.0, 0.0, 0.0, 1.0] => Some(B::OpaqueBlack),
        [1.0, 1.0, 1.0, 1.0] => Some(B::OpaqueWhite),
        _ => None,
    }
}

/// Whether a stage's states need the manual sampler: MIRRORONCE (no wgpu mode) or BORDER
/// with a colour wgpu lacks or on a device without CLAMP_TO_BORDER (GL). U and V decide
/// (W is for volume and cube textures).
pub fn needs_manual(s: &SamplerStates, border_native: bool) -> bool {
    [s.address_u, s.address_v].iter().any(|m| match m {
        TextureAddress::MirrorOnce => true,
        TextureAddress::Border => !border_native || native_border(s.border_color).is_none(),
        _ => false,
    })
}

/// The dedupe key of a stage: stage, texture id and LOD, sampler state bits, texcoord
/// index.
pub(crate) type StageKey = (u32, (u64, u32), [u32; 13], u32, [u32; 17]);

/// The bits of a stage's coordinate processing: its code, then the matrix.
pub fn coords_bits(c: &StageCoords) -> [u32; 17] {
    let mut bits = [0; 17];
    bits[0] = u32::from(c.code());
    for (b, m) in bits[1..].iter_mut().zip(c.transform.matrix.to_cols_array()) {
        *b = m.to_bits();
    }
    bits
}

/// The bits of sampler states (for hashing: equal bits, equal sampling). Destructured
/// without `..`: a state added to [`SamplerStates`] fails to compile here until it is keyed.
pub fn sampler_bits(s: &SamplerStates) -> [u32; 13] {
    let SamplerStates {
        address_u,
        address_v,
        address_w,
        border_color,
        mag_filter,
        min_filter,
        mip_filter,
        mip_lod_bias,
        max_mip_level,
        max_anisotropy,
    } = *s;
    let c = border_color.to_array().map(f32::to_bits);
    [
        address_u.code(),
        address_v.code(),
        address_w.code(),
        c[0],
        c[1],
        c[2],
        c[3],
        mag_filter.code(),
        min_filter.code(),
        mip_filter.code(),
        mip_lod_bias.to_bits(),
        max_mip_level,
        max_anisotropy,
    ]
}

/// A texture set whose sampler states D3D9 would refuse (set from Rust: scene files are
/// checked when they load), naming the entity and the stage.
#[derive(Clone, Debug, PartialEq)]
pub struct BadSamplerStates {
    /// The entity.
    pub entity: hecs::Entity,
    /// The stage, 0..=7.
    pub stage: usize,
    /// What is wrong.
    pub error: SamplerStateError,
}

/// Dedupes the frame's texture sets (set 0 is the empty set).
pub(crate) struct TextureSetInterner<'a> {
    sets: &'a mut Vec<ExtractedTextureSet>,
    index: &'a mut FxHashMap<Vec<StageKey>, u32>,
    key: Vec<StageKey>,
}

impl<'a> TextureSetInterner<'a> {
    pub(crate) fn new(
        sets: &'a mut Vec<ExtractedTextureSet>,
        index: &'a mut FxHashMap<Vec<StageKey>, u32>,
    ) -> Self {
        sets.clear();
        index.clear();
        sets.push(ExtractedTextureSet::default());
        Self {
            sets,
            index,
            key: Vec::with_capacity(MAX_TEXTURE_STAGES),
        }
    }

    /// The index of `entity`'s `textures` set with at least `min_stages` stages (its
    /// pixel shader's; 0 for none or no bound stage and no minimum); a new set's sampler
    /// states are checked first ([`SamplerStates::check`]).
    pub(crate) fn index_of(
        &mut self,
        entity: hecs::Entity,
        textures: Option<&Textures>,
        min_stages: u32,
    ) -> Result<u32, BadSamplerStates> {
        let empty;
        let textures = match textures {
            Some(t) => t,
            None if min_stages > 0 => {
                empty = Textures::default();
                &empty
            }
            None => return Ok(0),
        };
        stage_keys(&mut self.key, textures);
        if min_stages > 0 {
            self.key.push((
                u32::MAX - 1,
                (u64::from(min_stages), 0),
                [0; 13],
                0,
                [0; 17],
            ));
        }
        if self.key.is_empty() {
            return Ok(0);
        }
        if let Some(&i) = self.index.get(&self.key) {
            return Ok(i);
        }
        check_set(entity, textures)?;
        let i = self.sets.len() as u32;
        self.sets.push(ExtractedTextureSet {
            stages: textures
                .stages
                .iter()
                .enumerate()
                .filter_map(|(i, s)| {
                    s.as_ref().map(|s| ExtractedStage {
                        stage: i as u32,
                        texture: s.texture.data().clone(),
                        lod: s.texture.lod(),
                        sampler: s.sampler,
                        texcoord_index: s.texcoord_index,
                        coords: s.coords,
                    })
                })
                .collect(),
            ops: textures.ops,
            min_stages,
        });
        self.index.insert(self.key.clone(), i);
        Ok(i)
    }
}

/// The dedupe key of a `Textures` component: its operation states (when not D3D9's
/// defaults) as leading pseudo-stages, then each bound stage.
fn stage_keys(key: &mut Vec<StageKey>, textures: &Textures) {
    key.clear();
    if textures.ops != StageStates::DEFAULT {
        let bits = textures.ops.bits();
        key.push((u32::MAX, (bits.len() as u64, 0), [0; 13], 0, [0; 17]));
        for chunk in bits.chunks(17) {
            let mut b = [0; 17];
            b[..chunk.len()].copy_from_slice(chunk);
            key.push((u32::MAX, (0, 0), [0; 13], 0, b));
        }
    }
    for (i, stage) in textures.stages.iter().enumerate() {
        if let Some(s) = stage {
            key.push((
                i as u32,
                (s.texture.id(), s.texture.lod()),
                sampler_bits(&s.sampler),
                s.texcoord_index,
                coords_bits(&s.coords),
            ));
        }
    }
}

/// Checks a new set's states against D3D9's ranges, naming the entity and the stage.
fn check_set(entity: hecs::Entity, textures: &Textures) -> Result<(), BadSamplerStates> {
    for (stage, ops) in textures.ops.0.iter().enumerate() {
        ops.check().map_err(|error| BadSamplerStates {
            entity,
            stage,
            error,
        })?;
    }
    for (stage, s) in textures.stages.iter().enumerate() {
        if let Some(s) = s {
            let bad = |error| BadSamplerStates {
                entity,
                stage,
                error,
            };
            s.sampler.check().map_err(bad)?;
            if s.texcoord_index as usize >= MAX_TEXCOORD_SETS {
                return Err(bad(SamplerStateError::TexcoordIndex(s.texcoord_index)));
            }
            if !s.coords.transform.is_finite() {
                return Err(bad(SamplerStateError::TransformNotFinite));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
#[path = "texture_sets_tests.rs"]
mod tests;
