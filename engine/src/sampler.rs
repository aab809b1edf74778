//! D3D9 sampler states and the `Textures` component: which texture each of the (up to 8)
//! texture stages samples, how, and with which texture-coordinate set. Game-facing: no wgpu
//! types. The GPU mapping is `render::resources::texture_cache`; the f64 mirror of the
//! sampling is `reference::sampler`.

use glam::Vec4;
use serde::Deserialize;

use crate::stage_ops::{StageOps, StageStates};
use crate::texcoord::StageCoords;
use crate::texture::Texture;

/// Most texture stages (D3D9's `MaxTextureBlendStages` / `MaxSimultaneousTextures`: 8).
pub const MAX_TEXTURE_STAGES: usize = 8;
/// Most texture-coordinate sets a vertex may carry (D3D9's `D3DDP_MAXTEXCOORD`: 8).
pub const MAX_TEXCOORD_SETS: usize = 8;
/// Largest `MAXANISOTROPY` (D3D9 drivers report up to 16; wgpu clamps at 16).
pub const MAX_ANISOTROPY: u32 = 16;

/// `D3DTEXTUREADDRESS`: what a coordinate outside [0, 1] reads.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum TextureAddress {
    /// `D3DTADDRESS_WRAP` (default): the texture repeats.
    #[default]
    Wrap,
    /// `D3DTADDRESS_MIRROR`: every other repeat is mirrored.
    Mirror,
    /// `D3DTADDRESS_CLAMP`: the edge texels extend.
    Clamp,
    /// `D3DTADDRESS_BORDER`: `border_color` outside the texture.
    Border,
    /// `D3DTADDRESS_MIRRORONCE`: mirrored once about 0 (so [-1, 1] shows the texture
    /// twice), then clamped.
    MirrorOnce,
}

impl TextureAddress {
    /// Every mode, in D3D9's numbering order (1..5).
    pub const ALL: [TextureAddress; 5] = [
        TextureAddress::Wrap,
        TextureAddress::Mirror,
        TextureAddress::Clamp,
        TextureAddress::Border,
        TextureAddress::MirrorOnce,
    ];

    /// Its code in the manual sampler's `address` constant and the texture set's key (0..4,
    /// the order of [`TextureAddress::ALL`]).
    pub fn code(self) -> u32 {
        TextureAddress::ALL
            .iter()
            .position(|m| *m == self)
            .unwrap_or(0) as u32
    }
}

/// `D3DTEXTUREFILTERTYPE` for MAGFILTER, MINFILTER and MIPFILTER.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum TextureFilter {
    /// `D3DTEXF_NONE`: for MIPFILTER only (the default there): level 0 (or the texture's
    /// first level) only, LOD bias and MAXMIPLEVEL ignored.
    None,
    /// `D3DTEXF_POINT` (default for MAG/MIN; MIPFILTER: the nearest level).
    #[default]
    Point,
    /// `D3DTEXF_LINEAR`: bilinear within a level; MIPFILTER: blend the two nearest levels.
    Linear,
    /// `D3DTEXF_ANISOTROPIC` (MAG/MIN only), up to `max_anisotropy` taps.
    Anisotropic,
}

impl TextureFilter {
    /// Its code in the manual sampler's `filters` constant and the texture set's key: 0 none,
    /// 1 point, 2 linear, 3 anisotropic.
    pub fn code(self) -> u32 {
        match self {
            TextureFilter::None => 0,
            TextureFilter::Point => 1,
            TextureFilter::Linear => 2,
            TextureFilter::Anisotropic => 3,
        }
    }
}

/// One stage's D3D9 sampler states (`D3DSAMP_*`), with D3D9's defaults.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SamplerStates {
    /// `ADDRESSU` (default WRAP).
    pub address_u: TextureAddress,
    /// `ADDRESSV` (default WRAP).
    pub address_v: TextureAddress,
    /// `ADDRESSW` (default WRAP; volume and cube textures, part 2).
    pub address_w: TextureAddress,
    /// `BORDERCOLOR` as RGBA in [0, 1] (default transparent black, D3D9's 0x00000000).
    pub border_color: Vec4,
    /// `MAGFILTER` (default POINT; NONE is not a magnification filter).
    pub mag_filter: TextureFilter,
    /// `MINFILTER` (default POINT; NONE is not a minification filter).
    pub min_filter: TextureFilter,
    /// `MIPFILTER` (default NONE).
    pub mip_filter: TextureFilter,
    /// `MIPMAPLODBIAS` in mip levels, added to the computed LOD (default 0; D3D9 passes it
    /// as the bits of a float; applied in [-16, 15.99], Vulkan's bias range).
    pub mip_lod_bias: f32,
    /// `MAXMIPLEVEL`: the most detailed level sampled (default 0), capped at the last level;
    /// ignored with MIPFILTER NONE.
    pub max_mip_level: u32,
    /// `MAXANISOTROPY`, 1..=16 (default 1).
    pub max_anisotropy: u32,
}

impl Default for SamplerStates {
    fn default() -> Self {
        Self {
            address_u: TextureAddress::Wrap,
            address_v: TextureAddress::Wrap,
            address_w: TextureAddress::Wrap,
            border_color: Vec4::ZERO,
            mag_filter: TextureFilter::Point,
            min_filter: TextureFilter::Point,
            mip_filter: TextureFilter::None,
            mip_lod_bias: 0.0,
            max_mip_level: 0,
            max_anisotropy: 1,
        }
    }
}

/// A sampler state value out of D3D9's range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SamplerStateError {
    /// NONE as a MAG or MIN filter, or ANISOTROPIC as a MIP filter.
    #[error("`{field}` cannot be {filter:?} (D3D9 allows it only for {allowed})")]
    Filter {
        /// The field.
        field: &'static str,
        /// The value given.
        filter: TextureFilter,
        /// Where that filter is allowed.
        allowed: &'static str,
    },
    /// `max_anisotropy` outside 1..=16.
    #[error("`max_anisotropy` is {0}, outside 1..=16")]
    Anisotropy(u32),
    /// A non-finite bias or border colour.
    #[error("`{0}` is not finite")]
    NotFinite(&'static str),
    /// A border colour channel outside [0, 1] (D3D9's BORDERCOLOR is a D3DCOLOR).
    #[error("`border_color` {0:?} is outside [0, 1]")]
    BorderRange([f32; 4]),
    /// A stage's `texcoord_index` past the last texture-coordinate set (7).
    #[error("`texcoord_index` {0} is past the last texture-coordinate set (7)")]
    TexcoordIndex(u32),
    /// A stage's texture transform matrix with a NaN or infinite element.
    #[error("the texture transform matrix is not finite")]
    TransformNotFinite,
    /// A stage's `D3DTSS_CONSTANT` with a channel outside [0, 1] (it is a D3DCOLOR).
    #[error("`constant` {0:?} has a channel outside [0, 1] (a D3DCOLOR)")]
    ConstantRange([f32; 4]),
}

impl SamplerStates {
    /// Bilinear within a level, linear between levels (trilinear), wrapping.
    pub fn trilinear() -> Self {
        Self {
            mag_filter: TextureFilter::Linear,
            min_filter: TextureFilter::Linear,
            mip_filter: TextureFilter::Linear,
            ..Self::default()
        }
    }

    /// The same states with one address mode for U, V and W.
    pub fn with_address(mut self, mode: TextureAddress) -> Self {
        self.address_u = mode;
        self.address_v = mode;
        self.address_w = mode;
        self
    }

    /// Checks every value against D3D9's ranges.
    pub fn check(&self) -> Result<(), SamplerStateError> {
        for (field, filter) in [
            ("mag_filter", self.mag_filter),
            ("min_filter", self.min_filter),
        ] {
            if filter == TextureFilter::None {
                return Err(SamplerStateError::Filter {
                    field,
                    filter,
                    allowed: "mip_filter",
                });
            }
        }
        if self.mip_filter == TextureFilter::Anisotropic {
            return Err(SamplerStateError::Filter {
                field: "mip_filter",
                filter: self.mip_filter,
                allowed: "mag_filter and min_filter",
            });
        }
        if !(1..=MAX_ANISOTROPY).contains(&self.max_anisotropy) {
            return Err(SamplerStateError::Anisotropy(self.max_anisotropy));
        }
        if !self.mip_lod_bias.is_finite() {
            return Err(SamplerStateError::NotFinite("mip_lod_bias"));
        }
        if !self.border_color.is_finite() {
            return Err(SamplerStateError::NotFinite("border_color"));
        }
        if self.border_color.min_element() < 0.0 || self.border_color.max_element() > 1.0 {
            return Err(SamplerStateError::BorderRange(self.border_color.to_array()));
        }
        Ok(())
    }

    /// The bias the sampler applies: MIPMAPLODBIAS clamped to [-16, 15.99] (Vulkan's
    /// `maxSamplerLodBias` range), 0 with MIPFILTER NONE (D3D9 ignores it there).
    pub fn effective_bias(&self) -> f32 {
        if self.mip_filter == TextureFilter::None {
            0.0
        } else {
            self.mip_lod_bias.clamp(-16.0, 15.99)
        }
    }
}

/// One texture stage: a texture, its sampler states and its texture-coordinate set.
#[derive(Clone, Debug)]
pub struct TextureStage {
    /// The texture sampled.
    pub texture: Texture,
    /// Its sampler states.
    pub sampler: SamplerStates,
    /// `D3DTSS_TEXCOORDINDEX`: which texture-coordinate set of the vertex the stage reads
    /// (0..=7; D3D9's default is the stage's own index). A set the mesh lacks reads
    /// (0, 0, 0, 1). Ignored when `coords.generate` generates the coordinates.
    pub texcoord_index: u32,
    /// `D3DTSS_TCI_*` generation and the texture transform (default: the set as it is).
    pub coords: StageCoords,
}

/// The textures component: what each of the 8 texture stages samples and how the stages
/// combine (`ops`, D3D9's defaults: stage 0 COLOROP MODULATE(TEXTURE, CURRENT), ALPHAOP
/// SELECTARG1(TEXTURE), stages 1-7 DISABLE). A component with no texture still sets the
/// stage operations (a chain of TFACTOR, CONSTANT, DIFFUSE, SPECULAR arguments).
#[derive(Clone, Debug, Default)]
pub struct Textures {
    /// Stage `i` at index `i`; `None` for an empty stage.
    pub stages: [Option<TextureStage>; MAX_TEXTURE_STAGES],
    /// The stages' operation states (`D3DTSS_COLOROP` ...).
    pub ops: StageStates,
}

impl Textures {
    /// Stage 0 samples `texture` with `sampler` from texture-coordinate set 0.
    pub fn single(texture: Texture, sampler: SamplerStates) -> Self {
        let mut t = Self::default();
        t.set(0, texture, sampler);
        t
    }

    /// Binds `texture` to stage `stage` (0..=7) with `sampler`, reading the stage's own
    /// texture-coordinate set (D3D9's default). A stage past 7 is ignored.
    pub fn set(&mut self, stage: usize, texture: Texture, sampler: SamplerStates) -> &mut Self {
        if let Some(slot) = self.stages.get_mut(stage) {
            *slot = Some(TextureStage {
                texture,
                sampler,
                texcoord_index: stage as u32,
                coords: StageCoords::default(),
            });
        }
        self
    }

    /// Sets stage `stage`'s coordinate generation and texture transform (nothing if the
    /// stage is empty or past 7).
    pub fn set_coords(&mut self, stage: usize, coords: StageCoords) -> &mut Self {
        if let Some(Some(s)) = self.stages.get_mut(stage) {
            s.coords = coords;
        }
        self
    }

    /// Sets stage `stage`'s operation states (nothing past 7).
    pub fn set_ops(&mut self, stage: usize, ops: StageOps) -> &mut Self {
        if let Some(slot) = self.ops.0.get_mut(stage) {
            *slot = ops;
        }
        self
    }

    /// Bit `s`: stage `s` has a texture.
    pub fn bound(&self) -> u8 {
        (0..MAX_TEXTURE_STAGES).fold(0, |b, s| b | u8::from(self.stages[s].is_some()) << s)
    }

    /// The stage operations as they resolve for these textures
    /// ([`crate::stage_ops::resolve_chain`]).
    pub fn chain(&self) -> crate::stage_ops::ResolvedChain {
        crate::stage_ops::resolve_chain(&self.ops, self.bound())
    }

    /// Number of stages up to the last bound one (0 when none is bound).
    pub fn stage_count(&self) -> usize {
        self.stages
            .iter()
            .rposition(Option::is_some)
            .map_or(0, |i| i + 1)
    }
}
