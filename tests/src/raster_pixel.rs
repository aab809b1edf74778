//! The f64 raster's per-pixel pieces: a drawn triangle's barycentrics and
//! perspective-correct interpolation, the lit colours at a pixel, and the texture stages'
//! coordinates, derivatives and combined colour there.

use engine::glam::{DVec2, DVec3, DVec4};
use engine::reference::{self, RefVertex};
use engine::{Mesh, Scene};

use crate::raster::Shading;
use crate::raster_asm::AsmVaryings;
use crate::raster_texture::{EntityStages, StageRef, TexelRef};

/// Each bound stage's texture coordinates per vertex of `mesh`: its set, a vertex shader's
/// oT[stage] (TEXCOORDINDEX stays at its default with a vertex shader), or a point
/// sprite's corner.
pub(crate) fn stage_texcoords(
    scene: &Scene,
    mesh: &Mesh,
    stages: Option<&EntityStages>,
    shader: Option<&AsmVaryings>,
) -> Vec<Vec<DVec4>> {
    let Some(st) = stages else {
        return Vec::new();
    };
    let sprites = mesh.points && scene.states.points.sprite_enable;
    st.stages
        .iter()
        .enumerate()
        .map(|(stage, s)| {
            s.as_ref().map_or(Vec::new(), |s| {
                (0..mesh.vertices.len())
                    .map(|v| match shader {
                        _ if sprites => crate::raster_points::sprite_coord(v),
                        Some(out) => out.tex[v][stage],
                        None => s.texcoord(mesh, v),
                    })
                    .collect()
            })
        })
        .collect()
}

/// One drawn triangle on screen: its vertices' pixel positions, signed area, indices and
/// clip positions.
pub(crate) struct Tri<'a> {
    pub p: [DVec2; 3],
    pub area: f64,
    pub t: [usize; 3],
    pub clip: &'a [DVec4],
}

impl Tri<'_> {
    /// Barycentric coordinates of pixel point `q` (on the triangle's plane anywhere).
    pub fn bary(&self, q: DVec2) -> [f64; 3] {
        let p = &self.p;
        let l0 = (p[2] - p[1]).perp_dot(q - p[1]) / self.area;
        let l1 = (p[0] - p[2]).perp_dot(q - p[2]) / self.area;
        [l0, l1, 1.0 - l0 - l1]
    }

    /// The perspective-correct interpolation of a per-vertex value at barycentrics `ls`.
    pub fn interp(&self, ls: [f64; 3], f: impl Fn(usize) -> DVec4) -> DVec4 {
        let w = |v: usize| self.clip[v].w;
        let inv_w: f64 = ls.iter().zip(self.t).map(|(l, v)| l / w(v)).sum();
        ls.iter()
            .zip(self.t)
            .map(|(l, v)| f(v) * (l / w(v)))
            .sum::<DVec4>()
            / inv_w
    }
}

/// The two lit colours at barycentrics `ls`: interpolated per-vertex colours, or the
/// per-pixel lighting of the interpolated inputs.
pub(crate) fn lit_colours(
    shading: &Shading,
    scene: &Scene,
    tri: &Tri,
    ls: [f64; 3],
) -> (DVec4, DVec4) {
    match shading {
        Shading::PerVertex(lit) => (tri.interp(ls, |v| lit[v].0), tri.interp(ls, |v| lit[v].1)),
        Shading::PerPixel(inputs) => {
            let vx = &inputs.vertices;
            let p = tri.interp(ls, |v| vx[v].position.extend(0.0)).truncate();
            let n = tri.interp(ls, |v| vx[v].normal.extend(vx[v].normal.length()));
            let pixel = RefVertex {
                position: p,
                normal: DVec3::new(n.x, n.y, n.z),
                color1: tri.interp(ls, |v| vx[v].color1),
                color2: tri.interp(ls, |v| vx[v].color2),
                ..vx[0]
            };
            reference::light_pixel(inputs, &scene.states, &pixel, n.w)
        }
    }
}

/// A stage's texture coordinates at pixel (x, y) (perspective-correct) and lavapipe's
/// derivatives (per 2x2 quad, forward differences at its top-left pixel: coarse).
pub(crate) fn stage_coords(tri: &Tri, texcoords: &[DVec4], (x, y): (usize, usize)) -> [DVec2; 3] {
    let uv_at = |q: DVec2| {
        tri.interp(tri.bary(q), |v| texcoords[v])
            .truncate()
            .truncate()
    };
    let q = DVec2::new(x as f64, y as f64);
    let q0 = DVec2::new((x & !1) as f64, (y & !1) as f64);
    [
        uv_at(q),
        uv_at(q0 + DVec2::X) - uv_at(q0),
        uv_at(q0 + DVec2::Y) - uv_at(q0),
    ]
}

/// One pixel through the texture stages: the f64 combiner on the exact samples, and the
/// range it spans over every corner of the samples' GPU ranges (each sampled stage at its
/// low or high end; 2^stages evaluations); excluded if any sample is at a texel edge or a
/// mip switch.
pub(crate) fn combined_pixel(
    st: &EntityStages,
    input: &reference::combiner::CombinerInput,
    tri: &Tri,
    texcoords: &[Vec<DVec4>],
    xy: (usize, usize),
) -> TexelRef {
    let coords: Vec<Option<[DVec2; 3]>> = st
        .stages
        .iter()
        .enumerate()
        .map(|(s, r)| r.as_ref().map(|_| stage_coords(tri, &texcoords[s], xy)))
        .collect();
    let mut excluded = false;
    // corner None: the exact samples; Some(mask): bit s picks stage s's high end
    let mut eval = |corner: Option<u32>| {
        let mut texel = |s: usize, offset: DVec2| -> DVec4 {
            let (Some(r), Some([uv, dx, dy])) = (&st.stages[s], coords[s]) else {
                return DVec4::ONE; // the dummy texture of an empty stage
            };
            let t: TexelRef = StageRef::sample(r, uv + offset, dx, dy);
            excluded |= t.excluded;
            match corner {
                None => t.value,
                Some(mask) if mask & (1 << s) != 0 => t.hi,
                Some(_) => t.lo,
            }
        };
        reference::combiner::combine(&st.chain, st.stages.len(), &st.ops, input, &mut texel)
    };
    let value = eval(None);
    let (mut lo, mut hi) = (value, value);
    for mask in 0..1u32 << st.stages.len() {
        let v = eval(Some(mask));
        lo = lo.min(v);
        hi = hi.max(v);
    }
    TexelRef {
        value,
        lo,
        hi,
        excluded,
    }
}
