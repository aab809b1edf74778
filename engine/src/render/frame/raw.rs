//! `#[repr(C)]` Pod twins of the WGSL structs (the frame block and the storage arrays) in `interface.wgsl`.

use bytemuck::{Pod, Zeroable};

/// Twin of WGSL `Frame` (the frame block, a read-only storage buffer, 384 bytes).
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
#[repr(C)]
pub struct FrameRaw {
    /// Camera from world (identity when instances are in camera space), column-major.
    pub view_from_world: [[f32; 4]; 4],
    /// Clip from world, column-major.
    pub clip_from_world: [[f32; 4]; 4],
    /// Upper 3x3 of the inverse transpose of `view_from_world` (w row/column zero).
    pub normal_view_from_world: [[f32; 4]; 4],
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
    /// Scene time, seconds (Ripple.vsh's c4.x).
    pub time: f32,
    /// `D3DRS_TEXTUREFACTOR`, RGBA (the texture stages' TFACTOR).
    pub texture_factor: [f32; 4],
    /// `D3DRS_FOGCOLOR`, RGBA.
    pub fog_color: [f32; 4],
    /// FOGSTART, FOGEND, FOGDENSITY, LINEAR's scale 1 / (end - start) (`fog::linear_scale`).
    pub fog_params: [f32; 4],
    /// World from the instances' space (the inverse view in camera-space mode, the render
    /// origin's translation otherwise), column-major: vertex shaders' world bindings.
    pub world_from_instance: [[f32; 4]; 4],
    /// POINTSIZE, POINTSIZE_MIN, POINTSIZE_MAX, POINTSPRITEENABLE (0 or 1).
    pub point: [f32; 4],
    /// POINTSCALE_A, _B, _C, POINTSCALEENABLE (0 or 1).
    pub point_scale: [f32; 4],
}

/// `Frame.flags`: LIGHTING.
pub const STATE_LIGHTING: u32 = 1;
/// `Frame.flags`: SPECULARENABLE.
pub const STATE_SPECULAR_ENABLE: u32 = 2;
/// `Frame.flags`: LOCALVIEWER.
pub const STATE_LOCAL_VIEWER: u32 = 4;
/// `Frame.flags`: NORMALIZENORMALS.
pub const STATE_NORMALIZE_NORMALS: u32 = 8;
/// `Instance.flags`: mesh has colour1.
pub const HAS_COLOR1: u32 = 1;
/// `Instance.flags`: mesh has colour2.
pub const HAS_COLOR2: u32 = 2;

/// Twin of WGSL `Instance` (storage, 192 bytes): one drawn entity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
#[repr(C)]
pub struct InstanceRaw {
    /// `world_from_object` (or `view_from_object` in camera-space mode), column-major.
    pub world_from_object: [[f32; 4]; 4],
    /// Its normal matrix: upper 3x3 of the inverse transpose (w row/column zero).
    pub normal_from_object: [[f32; 4]; 4],
    /// Index into the material buffer.
    pub material: u32,
    /// `HAS_COLOR*` bits.
    pub flags: u32,
    /// Effective material sources, 2 bits each: diffuse, specular, ambient, emissive.
    pub sources: u32,
    /// First entry of this instance's light list in the light-index buffer.
    pub light_offset: u32,
    /// Number of lights in the list.
    pub light_count: u32,
    /// Index of this instance in the frame.
    pub id: u32,
    /// First vertex of the mesh in the shared vertex buffer.
    pub base_vertex: u32,
    /// `SINCOS_*` mode of the water programs.
    pub sincos: u32,
    /// First wave source in the wave buffer.
    pub wave_offset: u32,
    /// Number of wave sources.
    pub wave_count: u32,
    /// First of its texture stages' blocks in the stage buffer.
    pub stage_offset: u32,
    /// First value of its mesh's extra texture-coordinate sets in the texcoord buffer.
    pub texcoord_base: u32,
    /// Number of extra texture-coordinate sets (sets 1..) its mesh has.
    pub texcoord_sets: u32,
    /// Components of each texture-coordinate set, 3 bits per set (set `k` at bits
    /// `3k..3k+3`; set 0 has 2): how D3D9 pads the set for the texture transform.
    pub texcoord_dims: u32,
    /// First of its vertex-shader constants in the constant buffer (`ShaderConstants`).
    pub constant_offset: u32,
    /// Padding.
    pub _pad: u32,
}

/// Twin of WGSL `StageParams` (storage, 176 bytes): one texture stage's sampler block,
/// texture transform and operation states.
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
#[repr(C)]
pub struct StageParamsRaw {
    /// BORDERCOLOR, RGBA.
    pub border: [f32; 4],
    /// Level-0 width, height (texels), level count, effective LOD bias.
    pub size: [f32; 4],
    /// Texture-coordinate set.
    pub texcoord: u32,
    /// MAXMIPLEVEL past the stage's texture LOD (0 with MIPFILTER NONE); the manual sampler
    /// caps it at the last level. (The address and filter modes are constants of the
    /// stage's pipeline, not in the block.)
    pub max_level: u32,
    /// Padding to the 16-byte alignment of `transform`.
    pub _pad: [u32; 2],
    /// `D3DTS_TEXTUREn` as a glam matrix (columns; `transform * c` is D3D9's `c * M`).
    pub transform: [[f32; 4]; 4],
    /// `D3DTSS_CONSTANT`, RGBA.
    pub constant: [f32; 4],
    /// `BUMPENVMAT00, 01, 10, 11`.
    pub bump_matrix: [f32; 4],
    /// `BUMPENVLSCALE`, `BUMPENVLOFFSET`, 0, 0.
    pub bump_luminance: [f32; 4],
    /// The resolved stage's code (`StageCode::halves`), the set's chain length (in every
    /// block), 0: the run-time combiner reads them.
    pub chain: [u32; 4],
}

/// Twin of WGSL `Wave` (storage, 32 bytes): one wave source in object space.
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
#[repr(C)]
pub struct WaveRaw {
    /// x, z, amplitude now, wavenumber.
    pub a: [f32; 4],
    /// phase now (wrapped), spatial damping, 0, 0.
    pub b: [f32; 4],
}

/// Twin of WGSL `MaterialData` (storage, 80 bytes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
#[repr(C)]
pub struct MaterialRaw {
    /// Diffuse.
    pub diffuse: [f32; 4],
    /// Ambient.
    pub ambient: [f32; 4],
    /// Specular.
    pub specular: [f32; 4],
    /// Emissive.
    pub emissive: [f32; 4],
    /// Power.
    pub power: f32,
    /// Padding.
    pub _pad: [u32; 3],
}

/// Twin of WGSL `Light` (storage, 128 bytes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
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
    /// 0: no shadow map; else 1 + its index in the frame's shadows ([`ShadowRaw`]).
    pub shadow: u32,
    /// Padding to 16 bytes.
    pub _pad: [u32; 3],
}

/// GPU twin of `shadow.wgsl`'s `Shadow`: one light's shadow map (112 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ShadowRaw {
    /// The light's clip space from the main camera space (glam column form).
    pub clip_from_view: [[f32; 4]; 4],
    /// Layer of the map in the shadow array.
    pub layer: u32,
    /// The filter kernel: `ShadowFilter::code`.
    pub kernel: u32,
    /// 1: a perspective (spot) map, whose texel grows with the distance to the light.
    pub perspective: u32,
    /// Padding.
    pub _pad0: u32,
    /// 1 / map size (texture coordinates per texel).
    pub texel: f32,
    /// Normal offset in camera-space units: per unit distance from the light (perspective)
    /// or absolute (orthographic).
    pub normal_offset: f32,
    /// Constant depth bias in map depth units.
    pub depth_bias: f32,
    /// Padding.
    pub _pad1: f32,
    /// The light's camera-space position (perspective maps; w 1).
    pub light_position: [f32; 4],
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
        // WGSL sizes: Frame = 3*64 + 2*16 + 16 + 3*16 + 64 + 2*16; Instance = 2*64 + 64; Material = 4*16 + 16;
        // Light = 5*16 + 8*4 + 4*4; StageParams = 2*16 + 4*4 + 64 + 4*16;
        // Shadow = 64 + 4*4 + 4*4 + 16.
        assert_eq!(std::mem::size_of::<FrameRaw>(), 384);
        assert_eq!(std::mem::size_of::<InstanceRaw>(), 192);
        assert_eq!(std::mem::size_of::<StageParamsRaw>(), 176);
        assert_eq!(std::mem::size_of::<WaveRaw>(), 32);
        assert_eq!(std::mem::size_of::<MaterialRaw>(), 80);
        assert_eq!(std::mem::size_of::<LightRaw>(), 128);
        assert_eq!(std::mem::size_of::<ShadowRaw>(), 112);
        assert_eq!(std::mem::size_of::<VertexRaw>(), 64);
        assert_eq!(std::mem::align_of::<FrameRaw>(), 4);
        assert_eq!(std::mem::size_of::<LightRaw>() % 16, 0);
    }
}
