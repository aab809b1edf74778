//! Render targets as textures (D3D9: a texture made with `D3DUSAGE_RENDERTARGET` and drawn
//! with `SetRenderTarget`). A [`RenderTarget`] on a camera entity makes that camera draw the
//! scene into the target's texture each frame, before the main view, and any texture stage
//! may sample [`RenderTarget::texture`] in the same frame (a security-camera screen, a
//! planar reflection). Game-facing: no wgpu types; the GPU side is `render::passes::targets`.
//!
//! A target view is drawn only when an object of the main view (before frustum culling)
//! samples its texture; otherwise it is neither prepared nor in the frame's graph, and a
//! target only other targets sample keeps what it last held (zeros if never drawn).
//! Objects that sample a target are left out of that target's own view (a texture cannot
//! be drawn and sampled by one pass); a target view sampling another target sees it as
//! last drawn. Of cameras sharing one target the first (entity order) draws it. A target
//! camera whose view mirrors (a negative determinant: a reflection) draws with CULLMODE
//! flipped, as D3D9 games flip it for reflections.

use glam::Vec4;

use crate::texture::{Texture, TextureData, TextureError};

/// A camera's render target (see the module docs): its texture and the colour its view
/// clears to.
#[derive(Clone, Debug)]
pub struct RenderTarget {
    texture: Texture,
    /// The view's clear colour, RGBA in [0, 1] (default opaque black).
    pub clear_color: Vec4,
    alpha: bool,
}

impl RenderTarget {
    /// A `width x height` target (RGBA8, one level: sample it with MIPFILTER NONE).
    /// Errors as [`TextureData::render_target`].
    pub fn new(width: u32, height: u32) -> Result<Self, TextureError> {
        Ok(Self {
            texture: Texture::new(TextureData::render_target(width, height)?),
            clear_color: Vec4::new(0.0, 0.0, 0.0, 1.0),
            alpha: true,
        })
    }

    /// A `width x height` target without alpha (D3D9's `D3DFMT_X8R8G8B8`): its alpha is
    /// cleared to 1 and never written, so DESTALPHA reads 1 (ONE; INVDESTALPHA is ZERO)
    /// and sampling it gives alpha 1, as wined3d and DXVK treat X8 targets. Errors as
    /// [`RenderTarget::new`].
    pub fn without_alpha(width: u32, height: u32) -> Result<Self, TextureError> {
        Ok(Self {
            alpha: false,
            ..Self::new(width, height)?
        })
    }

    /// Whether the target stores alpha (false: [`RenderTarget::without_alpha`]).
    pub fn has_alpha(&self) -> bool {
        self.alpha
    }

    /// The texture the view is drawn into: bind it to a stage like any texture.
    pub fn texture(&self) -> &Texture {
        &self.texture
    }
}
