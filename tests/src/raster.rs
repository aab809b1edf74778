//! A small f64 CPU rasteriser for checking 8-bit GPU images against the reference: D3D9
//! pixel centres (integer coordinates), perspective-correct interpolation, LESSEQUAL depth,
//! culling by screen winding. Per-vertex lighting interpolates the two reference vertex
//! colours; per-pixel lighting interpolates camera-space position, normal (and its length)
//! and the vertex colours, and lights each pixel in f64. Pixels within one pixel of a
//! silhouette edge (an edge only one drawn triangle has) are reported apart, since coverage
//! there legitimately differs by rounding.

use std::collections::HashMap;

use engine::glam::{DMat4, DVec2, DVec3, DVec4, Mat4};
use engine::reference::{self, water, RefVertex};

use crate::raster_asm::AsmVaryings;
use crate::raster_texture::{EntityStages, StageRef};
use engine::{CullMode, LightingMode, Mesh, Scene, ShaderProgram, Transform};

/// Depths closer than this (a few f32 steps of a 0..1 depth) are a tie the GPU may break
/// either way: such pixels are not compared.
const DEPTH_TIE: f64 = 4e-7;

pub use crate::raster_image::{compare_with_reference, RasterDiff, RefImage};

/// What each vertex of an entity carries into the raster.
pub(crate) enum Shading {
    /// Lit colours per vertex.
    PerVertex(Vec<(DVec4, DVec4)>),
    /// Lighting inputs per vertex.
    PerPixel(reference::EntityInputs),
}

/// The f64 reference image of the built-in programs' entities of `scene` (the water
/// programs with the seed's sin/cos series, as the GPU's default mode).
pub fn rasterize(scene: &Scene, w: usize, h: usize) -> RefImage {
    rasterize_with(scene, w, h, false)
}

/// Clip positions and shading of one entity (and a vertex shader's other outputs), or
/// `None` for a program without a reference. `exact`: the water programs use the true
/// sin/cos (the ideal surface) instead of the seed's series.
fn entity_raster_inputs(
    scene: &Scene,
    e: hecs::Entity,
    mesh: &Mesh,
    world: Mat4,
    clip_from_world: &DMat4,
    exact: bool,
    size: (usize, usize),
) -> Option<(Vec<DVec4>, Shading, Option<AsmVaryings>)> {
    let plain = |(clip, shading)| Some((clip, shading, None));
    if mesh.pretransformed {
        return plain(crate::raster_screen::pretransformed_inputs(mesh, size));
    }
    let per_pixel = scene.states.lighting_mode == LightingMode::PerPixel;
    let clip_from_object = *clip_from_world * world.as_dmat4();
    let program = scene
        .world
        .get::<&ShaderProgram>(e)
        .map(|p| *p)
        .unwrap_or_default();
    let t = scene.time.seconds;
    if let Some(asm) = scene
        .programs
        .get(program.0)
        .and_then(|s| s.vertex_asm.clone())
    {
        let world = world.as_dmat4();
        let view = engine::Camera::active(&scene.world)?.view_from_world_f64();
        let matrices = (&clip_from_object, &world, &view);
        let (clip, shading, varyings) =
            crate::raster_asm::asm_inputs(scene, e, &asm, mesh, matrices);
        return Some((clip, shading, Some(varyings)));
    }
    if program == ShaderProgram::RIPPLE {
        let (clip, lit) = mesh
            .vertices
            .iter()
            .map(|v| {
                let (x, z) = (v.position.x as f64, v.position.y as f64);
                let (height, c, _) = water::ripple_vertex(x, z, t, exact);
                let c = c.clamp(0.0, 1.0);
                (
                    clip_from_object * DVec4::new(x, height, z, 1.0),
                    (DVec4::splat(c), DVec4::ZERO),
                )
            })
            .unzip();
        return plain((clip, Shading::PerVertex(lit)));
    }
    if program == ShaderProgram::WATER {
        let waves = scene.world.get::<&engine::WaterWaves>(e).ok()?.clone();
        let mut inputs = water::water_inputs(scene, e, exact)?;
        let clip = mesh
            .vertices
            .iter()
            .map(|v| {
                let (p, _) = water::water_surface(&waves, t, v.position.as_dvec3(), exact);
                clip_from_object * p.extend(1.0)
            })
            .collect();
        if per_pixel {
            return plain((clip, Shading::PerPixel(inputs)));
        }
        let lit = inputs
            .vertices
            .drain(..)
            .map(|v| {
                engine::reference::light_vertex(&v, &inputs.material, &scene.states, &inputs.lights)
            })
            .collect();
        return plain((clip, Shading::PerVertex(lit)));
    }
    let inputs = reference::entity_inputs(scene, e)?;
    let clip = mesh
        .vertices
        .iter()
        .map(|v| clip_from_object * v.position.as_dvec3().extend(1.0))
        .collect();
    let shading = if per_pixel && reference::fixed_function_vertex(scene, inputs.program) {
        Shading::PerPixel(inputs)
    } else {
        Shading::PerVertex(reference::light_entity(scene, e)?)
    };
    plain((clip, shading))
}

/// [`rasterize`], choosing exact (`true`) or seed sin/cos for the water programs.
pub fn rasterize_with(scene: &Scene, w: usize, h: usize, exact: bool) -> RefImage {
    fn edge_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
        let ab = b - a;
        let t = ((p - a).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
        (a + ab * t - p).length()
    }

    let camera = engine::Camera::active(&scene.world).unwrap();
    let clip_from_world =
        camera.clip_from_view(w as f32 / h as f32).as_dmat4() * camera.view_from_world_f64();
    let clear = scene.clear_color.as_dvec4().clamp(DVec4::ZERO, DVec4::ONE);
    let mut colour = vec![clear; w * h];
    let mut depth = vec![1.0f64; w * h];
    let mut near_silhouette = vec![false; w * h];
    let mut range = vec![(clear, clear); w * h];
    let mut excluded = vec![false; w * h];
    let mut uncertain = vec![false; w * h];
    let mut entities: Vec<(hecs::Entity, Mesh, Mat4)> = scene
        .world
        .query::<(hecs::Entity, &Mesh, Option<&Transform>)>()
        .iter()
        .map(|(e, m, t)| {
            (
                e,
                m.clone(),
                t.copied().unwrap_or_default().world_from_object,
            )
        })
        .collect();
    entities.sort_by_key(|(e, _, _)| e.id());
    let entities = crate::raster_blend::draw_order(scene, &camera.view_from_world_f64(), entities);
    for (e, mesh, world) in entities {
        let output = crate::raster_blend::RasterOutput::of(scene, e);
        let Some((mut clip, shading, shader)) =
            entity_raster_inputs(scene, e, &mesh, world, &clip_from_world, exact, (w, h))
        else {
            continue;
        };
        if mesh.points {
            let view_from_object = camera.view_from_world_f64() * world.as_dmat4();
            let out = shader.as_ref();
            crate::raster_points::spread(scene, &mesh, &view_from_object, &mut clip, out, (w, h));
        }
        let stages = EntityStages::of(scene, e);
        let clip_from_view = camera.clip_from_view(w as f32 / h as f32).as_dmat4();
        let shader_fog = shader.as_ref().map(|s| s.fog.as_slice());
        let fog =
            crate::raster_fog::RasterFog::new(scene, &clip_from_view, &clip, &mesh, shader_fog);
        let texcoords = stage_texcoords(scene, &mesh, stages.as_ref(), shader.as_ref());
        let pixel_shader = crate::raster_ps::PsRaster::of(scene, e, &mesh, shader.as_ref());
        let screen = |c: DVec4| {
            DVec2::new(
                (c.x / c.w + 1.0) * 0.5 * w as f64,
                (1.0 - c.y / c.w) * 0.5 * h as f64,
            )
        };
        // a pixel on an edge two of the mesh's triangles share is one fragment (the GPU's
        // fill rule): blending it twice would double it. The owner of each pixel's fragment:
        // the mesh (1), or for a point list the point (its number + 1), whose squares may
        // overlap and then each blends
        let mut covered = vec![
            0u32;
            if output.states.alpha_blend_enable {
                w * h
            } else {
                0
            }
        ];
        let (drawn, edge_count) = drawn_triangles(
            &mesh,
            &clip,
            &screen,
            // D3D9 never culls points
            match mesh.points {
                true => CullMode::None,
                false => output.states.cull_mode.unwrap_or(scene.states.cull_mode),
            },
        );
        for t in &drawn {
            let p = t.map(|i| screen(clip[i]));
            let area = (p[1] - p[0]).perp_dot(p[2] - p[0]);
            let min = p[0].min(p[1]).min(p[2]).floor().max(DVec2::ZERO);
            let max = p[0]
                .max(p[1])
                .max(p[2])
                .ceil()
                .min(DVec2::new(w as f64 - 1.0, h as f64 - 1.0));
            for y in min.y as usize..=max.y as usize {
                for x in min.x as usize..=max.x as usize {
                    let q = DVec2::new(x as f64, y as f64);
                    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
                        let key = (t[i].min(t[j]), t[i].max(t[j]));
                        if edge_count[&key] == 1 && edge_distance(q, p[i], p[j]) < 1.0 {
                            near_silhouette[y * w + x] = true;
                        }
                    }
                    let tri = Tri {
                        p,
                        area,
                        t: *t,
                        clip: &clip,
                    };
                    let ls = tri.bary(q);
                    // a centre on a shared edge belongs to some triangle: f64 rounding must
                    // not leave it to none
                    if ls.iter().any(|l| *l < -1e-12) {
                        continue;
                    }
                    // NDC depth is linear on screen: no perspective division
                    let z: f64 = ls
                        .iter()
                        .zip(t)
                        .map(|(l, &v)| l * clip[v].z / clip[v].w)
                        .sum();
                    let z = output.depth(z, p, t.map(|v| clip[v].z / clip[v].w));
                    let idx = y * w + x;
                    let owner = if mesh.points { t[0] as u32 / 4 + 1 } else { 1 };
                    if let Some(seen) = covered.get_mut(idx) {
                        if std::mem::replace(seen, owner) == owner {
                            continue;
                        }
                    }
                    // a depth tie (crossing surfaces) within f32 depth precision: either
                    // side may win on the GPU, so the pixel is not compared
                    let tie = scene.states.z_enable && (z - depth[idx]).abs() < DEPTH_TIE;
                    let z_func = output.states.z_func.unwrap_or(scene.states.z_func);
                    if scene.states.z_enable && !depth_passes(z_func, z, depth[idx]) {
                        excluded[idx] |= tie;
                        continue;
                    }
                    let (c0, c1) = lit_colours(&shading, scene, &tri, ls);
                    let spec = scene.states.specular_enable;
                    let px = match (&pixel_shader, &stages) {
                        (Some(ps), _) => {
                            let interp = |f: &dyn Fn(usize) -> DVec4| tri.interp(ls, f);
                            let coords_at = |c: &[DVec4]| stage_coords(&tri, c, (x, y));
                            match ps.pixel(&interp, &coords_at, (c0, c1)) {
                                Some(px) => px,
                                None => continue, // texkill
                            }
                        }
                        (None, None) => {
                            let c = reference::pixel_color(c0, c1, spec);
                            crate::raster_texture::TexelRef {
                                value: c,
                                lo: c,
                                hi: c,
                                excluded: false,
                            }
                        }
                        (None, Some(st)) => {
                            let input =
                                reference::combiner::CombinerInput::new(c0, c1, &scene.states);
                            combined_pixel(st, &input, &tri, &texcoords, (x, y))
                        }
                    };
                    let per_vertex = tri.interp(ls, |v| DVec4::splat(fog.per_vertex[v])).x;
                    let clip_w = tri.interp(ls, |v| DVec4::splat(clip[v].w)).x;
                    let f = fog.factor(scene, per_vertex, z, clip_w);
                    let value = fog.apply(scene, px.value, f);
                    let px_range = (fog.apply(scene, px.lo, f), fog.apply(scene, px.hi, f));
                    let Some(pass) = output.alpha_test(value.w, px_range.0.w, px_range.1.w) else {
                        // the GPU may have kept it (and its depth): the pixel stays
                        // uncertain whatever comes later
                        uncertain[idx] = true;
                        continue;
                    };
                    if !pass {
                        continue;
                    }
                    let z_write = output.states.z_write_enable.unwrap_or(scene.states.z_write);
                    if scene.states.z_enable && z_write {
                        depth[idx] = z;
                    }
                    (colour[idx], range[idx]) =
                        output.write(value, px_range, (colour[idx], range[idx]));
                    // a blended pixel keeps what it blends over (and its doubts)
                    excluded[idx] =
                        px.excluded || tie || (output.states.alpha_blend_enable && excluded[idx]);
                }
            }
        }
    }
    for (e, u) in excluded.iter_mut().zip(&uncertain) {
        *e |= *u;
    }
    RefImage {
        width: w,
        height: h,
        colour,
        near_silhouette,
        range,
        excluded,
    }
}

/// Whether depth `z` passes ZFUNC `f` against the stored `stored`.
fn depth_passes(f: engine::CompareFunc, z: f64, stored: f64) -> bool {
    use engine::CompareFunc as C;
    match f {
        C::Never => false,
        C::Less => z < stored,
        C::Equal => z == stored,
        C::LessEqual => z <= stored,
        C::Greater => z > stored,
        C::NotEqual => z != stored,
        C::GreaterEqual => z >= stored,
        C::Always => true,
    }
}

/// Each bound stage's texture coordinates per vertex of `mesh`: its set, a vertex shader's
/// oT[stage] (TEXCOORDINDEX stays at its default with a vertex shader), or a point
/// sprite's corner.
fn stage_texcoords(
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
struct Tri<'a> {
    p: [DVec2; 3],
    area: f64,
    t: [usize; 3],
    clip: &'a [DVec4],
}

impl Tri<'_> {
    /// Barycentric coordinates of pixel point `q` (on the triangle's plane anywhere).
    fn bary(&self, q: DVec2) -> [f64; 3] {
        let p = &self.p;
        let l0 = (p[2] - p[1]).perp_dot(q - p[1]) / self.area;
        let l1 = (p[0] - p[2]).perp_dot(q - p[2]) / self.area;
        [l0, l1, 1.0 - l0 - l1]
    }

    /// The perspective-correct interpolation of a per-vertex value at barycentrics `ls`.
    fn interp(&self, ls: [f64; 3], f: impl Fn(usize) -> DVec4) -> DVec4 {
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
fn lit_colours(shading: &Shading, scene: &Scene, tri: &Tri, ls: [f64; 3]) -> (DVec4, DVec4) {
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
fn stage_coords(tri: &Tri, texcoords: &[DVec4], (x, y): (usize, usize)) -> [DVec2; 3] {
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
fn combined_pixel(
    st: &EntityStages,
    input: &reference::combiner::CombinerInput,
    tri: &Tri,
    texcoords: &[Vec<DVec4>],
    xy: (usize, usize),
) -> crate::raster_texture::TexelRef {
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
            let t: crate::raster_texture::TexelRef = StageRef::sample(r, uv + offset, dx, dy);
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
    crate::raster_texture::TexelRef {
        value,
        lo,
        hi,
        excluded,
    }
}

/// How many drawn triangles share each edge (vertex pair, lower index first).
type EdgeCounts = HashMap<(usize, usize), u32>;

/// The triangles of `mesh` that are drawn (in front of the eye, not culled by `cull`, not
/// degenerate or non-finite on screen) and how many drawn triangles share each edge (a
/// silhouette edge has one).
fn drawn_triangles(
    mesh: &Mesh,
    clip: &[DVec4],
    screen: &dyn Fn(DVec4) -> DVec2,
    cull: CullMode,
) -> (Vec<[usize; 3]>, EdgeCounts) {
    let mut drawn = Vec::new();
    for t in mesh.indices.chunks(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
        if clip[a].w <= 0.0 || clip[b].w <= 0.0 || clip[c].w <= 0.0 {
            continue; // behind the eye: the example scenes have none
        }
        let (pa, pb, pc) = (screen(clip[a]), screen(clip[b]), screen(clip[c]));
        let area = (pb - pa).perp_dot(pc - pa); // > 0: clockwise on screen (y down)
        let culled = match cull {
            CullMode::None => false,
            CullMode::Ccw => area < 0.0,
            CullMode::Cw => area > 0.0,
        };
        // a vertex the program put at NaN or infinity has no place on screen (Vulkan
        // leaves such a triangle undefined, lavapipe drops it; here its NaN bounding box
        // would cover the whole target for every triangle, minutes per frame): not drawn,
        // so the comparison fails fast
        if !culled && area != 0.0 && area.is_finite() {
            drawn.push([a, b, c]);
        }
    }
    let mut edge_count = EdgeCounts::new();
    for t in &drawn {
        for (i, j) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *edge_count.entry((i.min(j), i.max(j))).or_default() += 1;
        }
    }
    (drawn, edge_count)
}
