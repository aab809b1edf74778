//! D3D9's matrix convention and how it maps onto glam.
//!
//! D3D9 multiplies row vectors: `v' = v * M`, with elements written `_11 .. _44` row by row
//! and the translation in `_41, _42, _43`. glam multiplies column vectors: `v' = G * v`.
//! The two are transposes (`G = Mᵀ`), and reading D3D9's row-major element list as glam's
//! column-major array gives exactly `G`: `Mat4::from_cols_array(&[_11, _12, .., _44])`.
//! So `v * World * View * Proj` in a file becomes `proj * view * world * v` in code.

use glam::Mat4;

/// A matrix as D3D9 writes it: 16 floats `_11, _12, _13, _14, _21, .. _44`, row-vector
/// convention, translation in `_41.._43`.
pub type D3dMatrix = [f32; 16];

/// The glam matrix (column-vector convention) equal to a D3D9 row-vector matrix.
pub fn mat4_from_d3d(m: &D3dMatrix) -> Mat4 {
    Mat4::from_cols_array(m)
}

/// The D3D9 element list `_11.._44` of a glam matrix (inverse of [`mat4_from_d3d`]).
pub fn d3d_from_mat4(m: &Mat4) -> D3dMatrix {
    m.to_cols_array()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    #[test]
    fn translation_in_41_42_43_moves_points() {
        let mut m = d3d_from_mat4(&Mat4::IDENTITY);
        m[12] = 10.0; // _41
        m[13] = 20.0; // _42
        m[14] = 30.0; // _43
        let p = mat4_from_d3d(&m) * Vec4::new(1.0, 2.0, 3.0, 1.0);
        assert_eq!(p, Vec4::new(11.0, 22.0, 33.0, 1.0));
    }

    #[test]
    fn row_vector_product_matches_glam() {
        // v * M with M = [[0,0,1,0],[0,1,0,0],[-1,0,0,0],[10,10,10,1]] (Wine's mat_transf).
        let m: D3dMatrix = [
            0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 10.0, 10.0, 10.0, 1.0,
        ];
        let v = [-10.0f32, -11.0, 11.0, 1.0];
        let mut row = [0.0f32; 4];
        for (j, out) in row.iter_mut().enumerate() {
            *out = (0..4).map(|i| v[i] * m[i * 4 + j]).sum();
        }
        let g = mat4_from_d3d(&m) * Vec4::from_array(v);
        assert_eq!(g.to_array(), row);
    }
}
