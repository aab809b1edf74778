//! Point lists in the f64 raster (`engine::points`, mirroring `points.wgsl`): each of the
//! four copies of a point moves to its corner of the point's square, `size` pixels a side
//! (a vertex shader's oPts, else POINTSIZE with POINTSCALEENABLE's scale, clamped), and
//! with POINTSPRITEENABLE every stage's coordinate runs (0, 0) to (1, 1) across it.

use engine::glam::{DMat4, DVec4};
use engine::{Mesh, Scene};

use crate::raster_asm::AsmVaryings;

/// Spreads `clip` (one per vertex of the point list `mesh`, drawn with `view_from_object`;
/// `shader`: a vertex shader's outputs) into the points' squares in a `w x h` target.
pub(crate) fn spread(
    scene: &Scene,
    mesh: &Mesh,
    view_from_object: &DMat4,
    clip: &mut [DVec4],
    shader: Option<&AsmVaryings>,
    (w, h): (usize, usize),
) {
    let p = &scene.states.points;
    for (v, c) in clip.iter_mut().enumerate() {
        let size = match shader {
            Some(out) => out.point_size[v],
            None if mesh.pretransformed => f64::from(p.size),
            None => {
                let eye = *view_from_object * mesh.vertices[v].position.as_dvec3().extend(1.0);
                p.scaled((eye.truncate() / eye.w).length(), h as f64)
            }
        };
        let size = p.clamped(size);
        let (cx, cy) = engine::points::corner(v);
        c.x += cx * size / w as f64 * c.w;
        c.y += cy * size / h as f64 * c.w;
    }
}

/// POINTSPRITEENABLE's coordinate of vertex `v` of a point list.
pub(crate) fn sprite_coord(v: usize) -> DVec4 {
    let (cx, cy) = engine::points::corner(v);
    DVec4::new(0.5 * (cx + 1.0), 0.5 * (1.0 - cy), 0.0, 1.0)
}
