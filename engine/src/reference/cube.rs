//! Cube-map sampling in f64: the face a direction selects (`texcoord::cube_face`), its face
//! coordinates, then the 2D sampler on that face with every address mode CLAMP (address
//! modes do not apply to cube maps: Wine's `test_cube_wrap`). The footprint is the face
//! coordinates' change along the screen derivatives of the direction, on the selected
//! face. Filtering across a face edge is the GPU's (Vulkan filters seamlessly, D3D9 GPUs
//! did not): samples within a texel of an edge are not comparable and callers exclude
//! them ([`CubeSample::edge_texels`]).

use glam::{DVec2, DVec3};

use super::sampler::{sample, RefSample};
use super::texcoord::{cube_face, face_coords};
use crate::sampler::{SamplerStates, TextureAddress};
use crate::texture::{CubeFace, TextureData};

/// A cube sample and where it fell.
#[derive(Clone, Debug)]
pub struct CubeSample {
    /// The sample on the selected face.
    pub sample: RefSample,
    /// The face.
    pub face: CubeFace,
    /// Face coordinates (s, t) in [0, 1].
    pub st: DVec2,
    /// Distance to the nearest face edge in level-0 texels.
    pub edge_texels: f64,
}

/// Samples the cube whose faces are `faces` (in D3D9's order, as `TextureData::face` gives
/// them) along `dir` with `states` (address modes ignored: CLAMP), the LOD from the
/// direction's screen derivatives `ddx`, `ddy`. `None` for a zero or non-finite direction.
pub fn sample_cube(
    faces: &[TextureData; 6],
    states: &SamplerStates,
    dir: DVec3,
    ddx: DVec3,
    ddy: DVec3,
) -> Option<CubeSample> {
    let (face, st) = cube_face(dir)?;
    let clamp = SamplerStates {
        address_u: TextureAddress::Clamp,
        address_v: TextureAddress::Clamp,
        address_w: TextureAddress::Clamp,
        ..*states
    };
    let texture = &faces[face.index() as usize];
    let dx = face_coords(face, dir + ddx) - st;
    let dy = face_coords(face, dir + ddy) - st;
    let size = f64::from(texture.width());
    let edge = st.min(DVec2::ONE - st).min_element() * size;
    Some(CubeSample {
        sample: sample(texture, &clamp, st, dx, dy),
        face,
        st,
        edge_texels: edge,
    })
}
