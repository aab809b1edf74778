//! `#[repr(C)]` Pod twins of the WGSL uniform and storage structs in `interface.wgsl`.

use bytemuck::{Pod, Zeroable};

/// Twin of WGSL `Frame` (uniform, 48 bytes).
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
#[repr(C)]
pub struct FrameRaw {
    /// Global ambient colour `Ga`.
    pub global_ambient: [f32; 4],
    /// width, height, 1/width, 1/height in pixels.
    pub viewport: [f32; 4],
    /// Number of lights in the storage buffer.
    pub light_count: u32,
    /// `STATE_*` bits.
    pub flags: u32,
    /// 1 to apply D3D9's half-pixel offset.
    pub pixel_center_fixup: u32,
    /// Padding.
    pub _pad: u32,
}

/// `Frame.flags`: LIGHTING.
pub const STATE_LIGHTING: u32 = 1;
/// `Frame.flags`: SPECULARENABLE.
pub const STATE_SPECULAR_ENABLE: u32 = 2;
/// `Frame.flags`: LOCALVIEWER.
pub const STATE_LOCAL_VIEWER: u32 = 4;
/// `Frame.flags`: NORMALIZENORMALS.
pub const STATE_NORMALIZE_NORMALS: u32 = 8;
/// `Draw.flags`: mesh has colour1.
pub const HAS_COLOR1: u32 = 1;
/// `Draw.flags`: mesh has colour2.
pub const HAS_COLOR2: u32 = 2;

/// Twin of WGSL `Draw` (uniform, 272 bytes; bound at 256-byte aligned dynamic offsets).
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
#[repr(C)]
pub struct DrawRaw {
    /// `clip_from_object`, column-major.
    pub clip_from_object: [[f32; 4]; 4],
    /// `view_from_object`, column-major.
    pub view_from_object: [[f32; 4]; 4],
    /// Normal matrix (upper 3x3 used), column-major.
    pub normal_from_object: [[f32; 4]; 4],
    /// Material diffuse.
    pub diffuse: [f32; 4],
    /// Material ambient.
    pub ambient: [f32; 4],
    /// Material specular.
    pub specular: [f32; 4],
    /// Material emissive.
    pub emissive: [f32; 4],
    /// Material power.
    pub power: f32,
    /// `HAS_COLOR*` bits.
    pub flags: u32,
    /// Effective material sources, 2 bits each: diffuse, specular, ambient, emissive.
    pub sources: u32,
    /// Index of this draw in the frame (G-buffer pixels name their draw with it).
    pub id: u32,
}

/// Twin of WGSL `Light` (storage, 112 bytes).
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
#[repr(C)]
pub struct LightRaw {
    /// Diffuse colour.
    pub diffuse: [f32; 4],
    /// Specular colour.
    pub specular: [f32; 4],
    /// Ambient colour.
    pub ambient: [f32; 4],
    /// Camera-space position (w = 1).
    pub position: [f32; 4],
    /// Camera-space unit direction (w = 0).
    pub direction: [f32; 4],
    /// Range.
    pub range: f32,
    /// Falloff.
    pub falloff: f32,
    /// Constant attenuation.
    pub att0: f32,
    /// Linear attenuation.
    pub att1: f32,
    /// Quadratic attenuation.
    pub att2: f32,
    /// cos(theta / 2).
    pub cos_half_theta: f32,
    /// cos(phi / 2).
    pub cos_half_phi: f32,
    /// 1 point, 2 spot, 3 directional (D3DLIGHTTYPE values).
    pub kind: u32,
}

/// GPU twin of [`crate::mesh::Vertex`] (64 bytes, locations 0..=4 in `interface.wgsl`).
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
#[repr(C)]
pub struct VertexRaw {
    /// Position.
    pub position: [f32; 3],
    /// Normal.
    pub normal: [f32; 3],
    /// Colour1.
    pub color1: [f32; 4],
    /// Colour2.
    pub color2: [f32; 4],
    /// Texcoord 0.
    pub texcoord: [f32; 2],
}

impl From<&crate::mesh::Vertex> for VertexRaw {
    fn from(v: &crate::mesh::Vertex) -> Self {
        Self {
            position: v.position.to_array(),
            normal: v.normal.to_array(),
            color1: v.color1.to_array(),
            color2: v.color2.to_array(),
            texcoord: v.texcoord.to_array(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_alignment_match_wgsl() {
        // WGSL sizes: Frame = 2*16 + 4*4; Draw = 3*64 + 4*16 + 16; Light = 5*16 + 8*4.
        assert_eq!(std::mem::size_of::<FrameRaw>(), 48);
        assert_eq!(std::mem::size_of::<DrawRaw>(), 272);
        assert_eq!(std::mem::size_of::<LightRaw>(), 112);
        assert_eq!(std::mem::size_of::<VertexRaw>(), 64);
        assert_eq!(std::mem::align_of::<FrameRaw>(), 4);
        assert_eq!(std::mem::size_of::<LightRaw>() % 16, 0);
    }
}
