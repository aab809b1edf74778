//! Pre-transformed (XYZRHW) meshes in the f64 raster: their clip positions from screen
//! coordinates and their colours passed through.

use engine::glam::DVec4;
use engine::Mesh;

use crate::raster::Shading;

/// A pre-transformed (XYZRHW) mesh's clip positions in a `size` target (the WGSL's
/// `pretransformed_clip`, without the half-pixel shift: the raster samples D3D9's integer
/// centres) and its colours, passed through saturated (D3D9's defaults for absent streams).
pub(crate) fn pretransformed_inputs(mesh: &Mesh, (w, h): (usize, usize)) -> (Vec<DVec4>, Shading) {
    let clip = mesh
        .vertices
        .iter()
        .map(|v| {
            let rhw = f64::from(v.normal.x);
            let cw = if rhw.abs() >= f64::from(f32::MIN_POSITIVE) {
                1.0 / rhw
            } else {
                1.0
            };
            let p = v.position.as_dvec3();
            let ndc = engine::glam::DVec3::new(
                p.x * 2.0 / w as f64 - 1.0,
                1.0 - p.y * 2.0 / h as f64,
                p.z.clamp(0.0, 1.0),
            );
            (ndc * cw).extend(cw)
        })
        .collect();
    let colour = |has: bool, c: engine::glam::Vec4, default: DVec4| match has {
        true => c.as_dvec4().clamp(DVec4::ZERO, DVec4::ONE),
        false => default,
    };
    let lit = mesh
        .vertices
        .iter()
        .map(|v| {
            (
                colour(mesh.has_color1, v.color1, DVec4::ONE),
                colour(mesh.has_color2, v.color2, DVec4::ZERO),
            )
        })
        .collect();
    (clip, Shading::PerVertex(lit))
}
