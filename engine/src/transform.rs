//! `Transform`: where an entity sits in the world.

use glam::{Mat4, Quat, Vec3};

use crate::d3d_matrix::{mat4_from_d3d, D3dMatrix};

/// The world matrix of an entity (D3D9's `D3DTS_WORLD`), stored in glam's column-vector form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// `world_from_object`; any 4x4 matrix, including singular and non-affine ones as D3D9 allows.
    pub world_from_object: Mat4,
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Self = Self {
        world_from_object: Mat4::IDENTITY,
    };

    /// Scale, then rotate, then translate (world units, radians via the quaternion).
    pub fn from_scale_rotation_translation(scale: Vec3, rotation: Quat, translation: Vec3) -> Self {
        Self {
            world_from_object: Mat4::from_scale_rotation_translation(scale, rotation, translation),
        }
    }

    /// A pure translation.
    pub fn from_translation(translation: Vec3) -> Self {
        Self {
            world_from_object: Mat4::from_translation(translation),
        }
    }

    /// A world matrix written the D3D9 way (row vectors, `_11.._44`).
    pub fn from_d3d(m: &D3dMatrix) -> Self {
        Self {
            world_from_object: mat4_from_d3d(m),
        }
    }
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}
