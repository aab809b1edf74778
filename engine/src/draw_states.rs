//! `DrawStates`: the D3D9 render states of the pixel pipeline's end, per entity (D3D9 sets
//! them between draws): the alpha test, alpha blending, colour writes, the stencil test and
//! depth bias. Game-facing (no wgpu types); `render/shaders/draw_key.rs` turns them into
//! pipeline state, and `reference::blend` is their f64 mirror.
//!
//! An entity without the component draws with D3D9's defaults ([`DrawStates::default`]):
//! no alpha test, no blending, every channel written, no stencil, no bias.

use glam::Vec4;
use serde::{Deserialize, Serialize};

use crate::render_states::CompareFunc;

/// `D3DBLEND`: a blend factor (D3D9's values 1..=15).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BlendFactor {
    /// `D3DBLEND_ZERO`: (0, 0, 0, 0).
    Zero,
    /// `D3DBLEND_ONE`: (1, 1, 1, 1).
    #[default]
    One,
    /// `D3DBLEND_SRCCOLOR`: the source colour.
    SrcColor,
    /// `D3DBLEND_INVSRCCOLOR`: 1 - the source colour.
    InvSrcColor,
    /// `D3DBLEND_SRCALPHA`: the source alpha in every channel.
    SrcAlpha,
    /// `D3DBLEND_INVSRCALPHA`: 1 - the source alpha.
    InvSrcAlpha,
    /// `D3DBLEND_DESTALPHA`: the target's alpha (1 on a target without alpha).
    DestAlpha,
    /// `D3DBLEND_INVDESTALPHA`: 1 - the target's alpha.
    InvDestAlpha,
    /// `D3DBLEND_DESTCOLOR`: the target's colour.
    DestColor,
    /// `D3DBLEND_INVDESTCOLOR`: 1 - the target's colour.
    InvDestColor,
    /// `D3DBLEND_SRCALPHASAT`: min(As, 1 - Ad) in rgb, 1 in alpha.
    SrcAlphaSat,
    /// `D3DBLEND_BOTHSRCALPHA` (as SRCBLEND): source SRCALPHA, destination INVSRCALPHA,
    /// whatever DESTBLEND says.
    BothSrcAlpha,
    /// `D3DBLEND_BOTHINVSRCALPHA` (as SRCBLEND): source INVSRCALPHA, destination SRCALPHA.
    BothInvSrcAlpha,
    /// `D3DBLEND_BLENDFACTOR`: `D3DRS_BLENDFACTOR`.
    BlendFactor,
    /// `D3DBLEND_INVBLENDFACTOR`: 1 - `D3DRS_BLENDFACTOR`.
    InvBlendFactor,
}

/// `D3DBLENDOP`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BlendOp {
    /// `D3DBLENDOP_ADD` (default): src * sf + dst * df.
    #[default]
    Add,
    /// `D3DBLENDOP_SUBTRACT`: src * sf - dst * df.
    Subtract,
    /// `D3DBLENDOP_REVSUBTRACT`: dst * df - src * sf.
    RevSubtract,
    /// `D3DBLENDOP_MIN`: min(src, dst); the factors are ignored.
    Min,
    /// `D3DBLENDOP_MAX`: max(src, dst); the factors are ignored.
    Max,
}

/// `D3DSTENCILOP`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum StencilOp {
    /// `D3DSTENCILOP_KEEP` (default).
    #[default]
    Keep,
    /// `D3DSTENCILOP_ZERO`.
    Zero,
    /// `D3DSTENCILOP_REPLACE`: the reference value.
    Replace,
    /// `D3DSTENCILOP_INCRSAT`: +1, clamped at 255.
    IncrSat,
    /// `D3DSTENCILOP_DECRSAT`: -1, clamped at 0.
    DecrSat,
    /// `D3DSTENCILOP_INVERT`: bitwise not.
    Invert,
    /// `D3DSTENCILOP_INCR`: +1, wrapping.
    Incr,
    /// `D3DSTENCILOP_DECR`: -1, wrapping.
    Decr,
}

/// The stencil test of one face: `D3DRS_STENCILFUNC` / `STENCILFAIL` / `STENCILZFAIL` /
/// `STENCILPASS`, or their `CCW_` forms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StencilFace {
    /// The comparison `(ref & mask) FUNC (stencil & mask)` (default ALWAYS).
    pub func: CompareFunc,
    /// When the stencil test fails.
    pub fail: StencilOp,
    /// When it passes and the depth test fails.
    pub z_fail: StencilOp,
    /// When both pass.
    pub pass: StencilOp,
}

impl Default for StencilFace {
    fn default() -> Self {
        Self {
            func: CompareFunc::Always,
            fail: StencilOp::Keep,
            z_fail: StencilOp::Keep,
            pass: StencilOp::Keep,
        }
    }
}

/// The per-draw states, with D3D9's defaults. Also a scene file object's `draw: (..)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DrawStates {
    /// `D3DRS_ALPHATESTENABLE`: discard pixels whose alpha fails the test.
    pub alpha_test_enable: bool,
    /// `D3DRS_ALPHAREF`: the reference, 0..=255 (D3D9 compares `ALPHAREF & 0xff`; larger
    /// values are masked the same way).
    pub alpha_ref: u32,
    /// `D3DRS_ALPHAFUNC` (default ALWAYS): `roundEven(alpha * 255) FUNC alpha_ref`.
    pub alpha_func: CompareFunc,
    /// `D3DRS_ALPHABLENDENABLE`.
    pub alpha_blend_enable: bool,
    /// `D3DRS_SRCBLEND` (default ONE).
    pub src_blend: BlendFactor,
    /// `D3DRS_DESTBLEND` (default ZERO).
    pub dest_blend: BlendFactor,
    /// `D3DRS_BLENDOP` (default ADD).
    pub blend_op: BlendOp,
    /// `D3DRS_SEPARATEALPHABLENDENABLE`: alpha blends with the three states below (else
    /// with the colour's).
    pub separate_alpha_blend_enable: bool,
    /// `D3DRS_SRCBLENDALPHA` (default ONE).
    pub src_blend_alpha: BlendFactor,
    /// `D3DRS_DESTBLENDALPHA` (default ZERO).
    pub dest_blend_alpha: BlendFactor,
    /// `D3DRS_BLENDOPALPHA` (default ADD).
    pub blend_op_alpha: BlendOp,
    /// `D3DRS_BLENDFACTOR`: the constant of BLENDFACTOR / INVBLENDFACTOR, a D3DCOLOR
    /// (each channel 0..1; default opaque white).
    pub blend_factor: Vec4,
    /// `D3DRS_COLORWRITEENABLE`: bit 0 red, 1 green, 2 blue, 3 alpha (default 0xf).
    pub color_write_enable: u8,
    /// `D3DRS_STENCILENABLE`.
    pub stencil_enable: bool,
    /// `D3DRS_STENCILREF`, 0..=255.
    pub stencil_ref: u32,
    /// `D3DRS_STENCILMASK` (default 0xff; the 8-bit stencil buffer uses its low byte).
    pub stencil_mask: u32,
    /// `D3DRS_STENCILWRITEMASK` (default 0xff).
    pub stencil_write_mask: u32,
    /// The clockwise (front) face's test, or both faces' without two-sided stencil.
    pub stencil: StencilFace,
    /// `D3DRS_TWOSIDEDSTENCILMODE`: counter-clockwise triangles use `ccw_stencil`.
    pub two_sided_stencil_mode: bool,
    /// `D3DRS_CCW_STENCILFUNC` / `CCW_STENCILFAIL` / `CCW_STENCILZFAIL` / `CCW_STENCILPASS`.
    pub ccw_stencil: StencilFace,
    /// `D3DRS_DEPTHBIAS`: added to each pixel's depth (depth units, 0..1 range; finite).
    pub depth_bias: f32,
    /// `D3DRS_SLOPESCALEDEPTHBIAS`: times the triangle's largest depth slope
    /// `max(|dz/dx|, |dz/dy|)` per pixel, added too (finite).
    pub slope_scale_depth_bias: f32,
    /// `D3DRS_CULLMODE` for this entity (`None`, the default: the scene's
    /// `RenderStates::cull_mode`).
    pub cull_mode: Option<crate::render_states::CullMode>,
    /// `D3DRS_ZWRITEENABLE` for this entity (`None`, the default: the scene's
    /// `RenderStates::z_write`; glows and halos turn it off).
    pub z_write_enable: Option<bool>,
    /// `D3DRS_ZFUNC` for this entity (`None`, the default: the scene's
    /// `RenderStates::z_func`).
    pub z_func: Option<CompareFunc>,
}

impl Default for DrawStates {
    fn default() -> Self {
        Self {
            alpha_test_enable: false,
            alpha_ref: 0,
            alpha_func: CompareFunc::Always,
            alpha_blend_enable: false,
            src_blend: BlendFactor::One,
            dest_blend: BlendFactor::Zero,
            blend_op: BlendOp::Add,
            separate_alpha_blend_enable: false,
            src_blend_alpha: BlendFactor::One,
            dest_blend_alpha: BlendFactor::Zero,
            blend_op_alpha: BlendOp::Add,
            blend_factor: Vec4::ONE,
            color_write_enable: 0xf,
            stencil_enable: false,
            stencil_ref: 0,
            stencil_mask: 0xff,
            stencil_write_mask: 0xff,
            stencil: StencilFace::default(),
            two_sided_stencil_mode: false,
            ccw_stencil: StencilFace::default(),
            depth_bias: 0.0,
            slope_scale_depth_bias: 0.0,
            cull_mode: None,
            z_write_enable: None,
            z_func: None,
        }
    }
}

/// A draw-state value the engine refuses.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DrawStatesError {
    /// BLENDFACTOR outside [0, 1] or not finite.
    #[error("blend_factor {0:?}: each channel must be a D3DCOLOR channel in [0, 1]")]
    BlendFactor(Vec4),
    /// COLORWRITEENABLE beyond bits 0..=3.
    #[error("color_write_enable {0:#x}: only bits 0..=3 (red, green, blue, alpha) exist")]
    ColorWrite(u8),
    /// A depth bias that is not finite.
    #[error("depth_bias {0} / slope_scale_depth_bias {1}: both must be finite")]
    DepthBias(f32, f32),
    /// BOTHSRCALPHA / BOTHINVSRCALPHA as a destination factor.
    #[error("{0}: BothSrcAlpha and BothInvSrcAlpha are source-blend values only")]
    BothAsDestination(&'static str),
}

/// One channel group's blend equation after D3D9's rules: factors and op.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BlendEquation {
    /// Source factor (never BOTH*).
    pub src: BlendFactor,
    /// Destination factor (never BOTH*).
    pub dst: BlendFactor,
    /// The op.
    pub op: BlendOp,
}

impl BlendEquation {
    /// D3D9's rules on (SRCBLEND, DESTBLEND, BLENDOP): BOTHSRCALPHA / BOTHINVSRCALPHA as
    /// the source set both factors (the destination state is ignored: wined3d, DXVK); MIN
    /// and MAX ignore the factors, so both become ONE (wgpu accepts only ONE there).
    pub fn resolve(src: BlendFactor, dst: BlendFactor, op: BlendOp) -> Self {
        let (src, dst) = match src {
            BlendFactor::BothSrcAlpha => (BlendFactor::SrcAlpha, BlendFactor::InvSrcAlpha),
            BlendFactor::BothInvSrcAlpha => (BlendFactor::InvSrcAlpha, BlendFactor::SrcAlpha),
            _ => (src, dst),
        };
        match op {
            BlendOp::Min | BlendOp::Max => Self {
                src: BlendFactor::One,
                dst: BlendFactor::One,
                op,
            },
            _ => Self { src, dst, op },
        }
    }

    /// Whether it reads the blend constant.
    pub fn reads_constant(&self) -> bool {
        let c = |f| matches!(f, BlendFactor::BlendFactor | BlendFactor::InvBlendFactor);
        c(self.src) || c(self.dst)
    }
}

impl DrawStates {
    /// Checks the values D3D9 leaves undefined or the engine cannot honour.
    pub fn check(&self) -> Result<(), DrawStatesError> {
        let f = self.blend_factor;
        if !(f.is_finite() && f.cmpge(Vec4::ZERO).all() && f.cmple(Vec4::ONE).all()) {
            return Err(DrawStatesError::BlendFactor(f));
        }
        if self.color_write_enable > 0xf {
            return Err(DrawStatesError::ColorWrite(self.color_write_enable));
        }
        if !(self.depth_bias.is_finite() && self.slope_scale_depth_bias.is_finite()) {
            return Err(DrawStatesError::DepthBias(
                self.depth_bias,
                self.slope_scale_depth_bias,
            ));
        }
        let both = |b| matches!(b, BlendFactor::BothSrcAlpha | BlendFactor::BothInvSrcAlpha);
        for (name, factor) in [
            ("dest_blend", self.dest_blend),
            ("dest_blend_alpha", self.dest_blend_alpha),
        ] {
            if both(factor) {
                return Err(DrawStatesError::BothAsDestination(name));
            }
        }
        Ok(())
    }

    /// The colour and the alpha blend equations, `None` without ALPHABLENDENABLE. Without
    /// SEPARATEALPHABLENDENABLE alpha uses the colour's states; SRCALPHASAT is 1 in alpha.
    pub fn blend(&self) -> Option<(BlendEquation, BlendEquation)> {
        if !self.alpha_blend_enable {
            return None;
        }
        let color = BlendEquation::resolve(self.src_blend, self.dest_blend, self.blend_op);
        let alpha = if self.separate_alpha_blend_enable {
            BlendEquation::resolve(
                self.src_blend_alpha,
                self.dest_blend_alpha,
                self.blend_op_alpha,
            )
        } else {
            color
        };
        let sat = |f| match f {
            BlendFactor::SrcAlphaSat => BlendFactor::One,
            f => f,
        };
        let alpha = BlendEquation {
            src: sat(alpha.src),
            dst: sat(alpha.dst),
            ..alpha
        };
        Some((color, alpha))
    }

    /// The alpha test as (function, 8-bit reference), `None` when off or ALWAYS.
    pub fn alpha_test(&self) -> Option<(CompareFunc, u8)> {
        (self.alpha_test_enable && self.alpha_func != CompareFunc::Always)
            .then_some((self.alpha_func, (self.alpha_ref & 0xff) as u8))
    }

    /// Whether the depth bias is on (either state non-zero).
    pub fn biased(&self) -> bool {
        self.depth_bias != 0.0 || self.slope_scale_depth_bias != 0.0
    }
}
