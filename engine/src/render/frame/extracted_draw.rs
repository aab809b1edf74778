//! An entity's draw states as one frame's pipelines and shaders use them (interned per
//! frame: `ExtractedFrame::draws`).

/// An entity's [`DrawStates`](crate::DrawStates) as the pipeline and the shader use them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ExtractedDraw {
    /// Blending, colour writes, stencil.
    pub key: crate::render::shaders::draw_key::DrawKey,
    /// The alpha test (function, 8-bit reference).
    pub alpha_test: Option<(crate::render_states::CompareFunc, u8)>,
    /// DEPTHBIAS and SLOPESCALEDEPTHBIAS bits, when either is non-zero.
    pub depth_bias: Option<(u32, u32)>,
    /// The entity's own CULLMODE.
    pub cull_mode: Option<crate::render_states::CullMode>,
    /// The entity's own ZWRITEENABLE.
    pub z_write: Option<bool>,
    /// The entity's own ZFUNC.
    pub z_func: Option<crate::render_states::CompareFunc>,
}

impl ExtractedDraw {
    /// The extracted form of `s` (checked already).
    pub fn of(s: &crate::DrawStates) -> Self {
        Self {
            key: crate::render::shaders::draw_key::DrawKey::of(s),
            alpha_test: s.alpha_test(),
            depth_bias: s
                .biased()
                .then(|| (s.depth_bias.to_bits(), s.slope_scale_depth_bias.to_bits())),
            cull_mode: s.cull_mode,
            z_write: s.z_write_enable,
            z_func: s.z_func,
        }
    }
}
