//! A small f64 CPU rasteriser for checking 8-bit GPU images against the reference: D3D9
//! pixel centres (integer coordinates), perspective-correct interpolation, LESSEQUAL depth,
//! culling by screen winding. Per-vertex lighting interpolates the two reference vertex
//! colours; per-pixel lighting interpolates camera-space position, normal (and its length)
//! and the vertex colours, and lights each pixel in f64. Pixels within one pixel of a
//! silhouette edge (an edge only one drawn triangle has) are reported apart, since coverage
//! there legitimately differs by rounding.

use std::collections::HashMap;

use engine::glam::{DMat4, DVec2, DVec4, Mat4};
use engine::reference::{self, water};

use crate::raster_asm::AsmVaryings;
use crate::raster_blend::RasterOutput;
use crate::raster_fog::RasterFog;
use crate::raster_pixel::{combined_pixel, lit_colours, stage_coords, stage_texcoords, Tri};
use crate::raster_ps::PsRaster;
use crate::raster_texture::{EntityStages, TexelRef};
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
    let camera = engine::Camera::active(&scene.world).unwrap();
    let view = View {
        clip_from_view: camera.clip_from_view(w as f32 / h as f32).as_dmat4(),
        view_from_world: camera.view_from_world_f64(),
        size: (w, h),
        exact,
    };
    let clear = scene.clear_color.as_dvec4().clamp(DVec4::ZERO, DVec4::ONE);
    let mut target = Target::new(w, h, clear);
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
    let entities = crate::raster_blend::draw_order(scene, &view.view_from_world, entities);
    for (e, mesh, world) in entities {
        if let Some(draw) = EntityDraw::new(scene, &view, e, mesh, world) {
            draw.draw(&mut target);
        }
    }
    target.finish()
}

/// The camera the raster draws through, the target's size (pixels) and the water
/// programs' sin/cos (`exact`: the true ones).
struct View {
    clip_from_view: DMat4,
    view_from_world: DMat4,
    size: (usize, usize),
    exact: bool,
}

/// The reference image being drawn: colour and depth per pixel, and each pixel's doubts.
struct Target {
    w: usize,
    h: usize,
    colour: Vec<DVec4>,
    depth: Vec<f64>,
    near_silhouette: Vec<bool>,
    /// The range the pixel's colour may take on the GPU (low, high).
    range: Vec<(DVec4, DVec4)>,
    excluded: Vec<bool>,
    /// An alpha test at its threshold left the pixel (and its depth) open.
    uncertain: Vec<bool>,
}

impl Target {
    fn new(w: usize, h: usize, clear: DVec4) -> Target {
        Target {
            w,
            h,
            colour: vec![clear; w * h],
            depth: vec![1.0; w * h],
            near_silhouette: vec![false; w * h],
            range: vec![(clear, clear); w * h],
            excluded: vec![false; w * h],
            uncertain: vec![false; w * h],
        }
    }

    fn finish(mut self) -> RefImage {
        for (e, u) in self.excluded.iter_mut().zip(&self.uncertain) {
            *e |= *u;
        }
        RefImage {
            width: self.w,
            height: self.h,
            colour: self.colour,
            near_silhouette: self.near_silhouette,
            range: self.range,
            excluded: self.excluded,
        }
    }
}

/// Pixel coordinates of clip position `c` on a `(w, h)` target (D3D9 centres on integers).
fn screen(c: DVec4, (w, h): (usize, usize)) -> DVec2 {
    DVec2::new(
        (c.x / c.w + 1.0) * 0.5 * w as f64,
        (1.0 - c.y / c.w) * 0.5 * h as f64,
    )
}

/// The distance (pixels) from point `p` to the segment `a`..`b`.
fn edge_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
    (a + ab * t - p).length()
}

/// One entity's draw: its clip positions and everything its pixels are shaded from.
struct EntityDraw<'a> {
    scene: &'a Scene,
    mesh: Mesh,
    clip: Vec<DVec4>,
    shading: Shading,
    output: RasterOutput,
    stages: Option<EntityStages>,
    fog: RasterFog,
    texcoords: Vec<Vec<DVec4>>,
    pixel_shader: Option<PsRaster>,
}

impl<'a> EntityDraw<'a> {
    /// `None` for an entity whose program has no reference.
    fn new(
        scene: &'a Scene,
        view: &View,
        e: hecs::Entity,
        mesh: Mesh,
        world: Mat4,
    ) -> Option<EntityDraw<'a>> {
        let clip_from_world = view.clip_from_view * view.view_from_world;
        let (mut clip, shading, shader) = entity_raster_inputs(
            scene,
            e,
            &mesh,
            world,
            &clip_from_world,
            view.exact,
            view.size,
        )?;
        if mesh.points {
            let view_from_object = view.view_from_world * world.as_dmat4();
            let out = shader.as_ref();
            crate::raster_points::spread(
                scene,
                &mesh,
                &view_from_object,
                &mut clip,
                out,
                view.size,
            );
        }
        let stages = EntityStages::of(scene, e);
        let shader_fog = shader.as_ref().map(|s| s.fog.as_slice());
        let fog = RasterFog::new(scene, &view.clip_from_view, &clip, &mesh, shader_fog);
        let texcoords = stage_texcoords(scene, &mesh, stages.as_ref(), shader.as_ref());
        let pixel_shader = PsRaster::of(scene, e, &mesh, shader.as_ref());
        Some(EntityDraw {
            scene,
            output: RasterOutput::of(scene, e),
            mesh,
            clip,
            shading,
            stages,
            fog,
            texcoords,
            pixel_shader,
        })
    }

    /// Every pixel centre the entity's drawn triangles cover, in triangle order.
    fn draw(&self, target: &mut Target) {
        let size = (target.w, target.h);
        let states = &self.output.states;
        // a pixel on an edge two of the mesh's triangles share is one fragment (the GPU's
        // fill rule): blending it twice would double it. The owner of each pixel's fragment:
        // the mesh (1), or for a point list the point (its number + 1), whose squares may
        // overlap and then each blends
        let mut covered = vec![
            0u32;
            if states.alpha_blend_enable {
                size.0 * size.1
            } else {
                0
            }
        ];
        // D3D9 never culls points
        let cull = match self.mesh.points {
            true => CullMode::None,
            false => states.cull_mode.unwrap_or(self.scene.states.cull_mode),
        };
        let (drawn, edge_count) =
            drawn_triangles(&self.mesh, &self.clip, &|c| screen(c, size), cull);
        for t in &drawn {
            let p = t.map(|i| screen(self.clip[i], size));
            let tri = Tri {
                p,
                area: (p[1] - p[0]).perp_dot(p[2] - p[0]),
                t: *t,
                clip: &self.clip,
            };
            let min = p[0].min(p[1]).min(p[2]).floor().max(DVec2::ZERO);
            let max = p[0]
                .max(p[1])
                .max(p[2])
                .ceil()
                .min(DVec2::new(size.0 as f64 - 1.0, size.1 as f64 - 1.0));
            for y in min.y as usize..=max.y as usize {
                for x in min.x as usize..=max.x as usize {
                    let q = DVec2::new(x as f64, y as f64);
                    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
                        let key = (t[i].min(t[j]), t[i].max(t[j]));
                        if edge_count[&key] == 1 && edge_distance(q, p[i], p[j]) < 1.0 {
                            target.near_silhouette[y * size.0 + x] = true;
                        }
                    }
                    let ls = tri.bary(q);
                    // a centre on a shared edge belongs to some triangle: f64 rounding must
                    // not leave it to none
                    if ls.iter().any(|l| *l < -1e-12) {
                        continue;
                    }
                    self.fragment(target, &mut covered, &tri, ls, (x, y));
                }
            }
        }
    }

    /// The fragment of triangle `tri` at pixel `(x, y)` (barycentrics `ls`): the depth
    /// test, shading, fog, the alpha test, then the depth and colour writes.
    fn fragment(
        &self,
        target: &mut Target,
        covered: &mut [u32],
        tri: &Tri,
        ls: [f64; 3],
        (x, y): (usize, usize),
    ) {
        let (scene, output, clip, t) = (self.scene, &self.output, &self.clip, tri.t);
        // NDC depth is linear on screen: no perspective division
        let z: f64 = ls
            .iter()
            .zip(t)
            .map(|(l, v)| l * clip[v].z / clip[v].w)
            .sum();
        let z = output.depth(z, tri.p, t.map(|v| clip[v].z / clip[v].w));
        let idx = y * target.w + x;
        let owner = if self.mesh.points {
            t[0] as u32 / 4 + 1
        } else {
            1
        };
        if let Some(seen) = covered.get_mut(idx) {
            if std::mem::replace(seen, owner) == owner {
                return;
            }
        }
        // a depth tie (crossing surfaces) within f32 depth precision: either side may win
        // on the GPU, so the pixel is not compared
        let tie = scene.states.z_enable && (z - target.depth[idx]).abs() < DEPTH_TIE;
        let z_func = output.states.z_func.unwrap_or(scene.states.z_func);
        if scene.states.z_enable && !depth_passes(z_func, z, target.depth[idx]) {
            target.excluded[idx] |= tie;
            return;
        }
        let Some(px) = self.shade(tri, ls, (x, y)) else {
            return; // texkill
        };
        let fog = &self.fog;
        let per_vertex = tri.interp(ls, |v| DVec4::splat(fog.per_vertex[v])).x;
        let clip_w = tri.interp(ls, |v| DVec4::splat(clip[v].w)).x;
        let f = fog.factor(scene, per_vertex, z, clip_w);
        let value = fog.apply(scene, px.value, f);
        let px_range = (fog.apply(scene, px.lo, f), fog.apply(scene, px.hi, f));
        let Some(pass) = output.alpha_test(value.w, px_range.0.w, px_range.1.w) else {
            // the GPU may have kept it (and its depth): the pixel stays uncertain whatever
            // comes later
            target.uncertain[idx] = true;
            return;
        };
        if !pass {
            return;
        }
        let z_write = output.states.z_write_enable.unwrap_or(scene.states.z_write);
        if scene.states.z_enable && z_write {
            target.depth[idx] = z;
        }
        (target.colour[idx], target.range[idx]) =
            output.write(value, px_range, (target.colour[idx], target.range[idx]));
        // a blended pixel keeps what it blends over (and its doubts)
        target.excluded[idx] =
            px.excluded || tie || (output.states.alpha_blend_enable && target.excluded[idx]);
    }

    /// The pixel's colour before fog: the pixel shader (`None`: texkill), the texture
    /// stages, or the lit colours summed; with the range it may take on the GPU.
    fn shade(&self, tri: &Tri, ls: [f64; 3], xy: (usize, usize)) -> Option<TexelRef> {
        let (c0, c1) = lit_colours(&self.shading, self.scene, tri, ls);
        let states = &self.scene.states;
        Some(match (&self.pixel_shader, &self.stages) {
            (Some(ps), _) => {
                let interp = |f: &dyn Fn(usize) -> DVec4| tri.interp(ls, f);
                let coords_at = |c: &[DVec4]| stage_coords(tri, c, xy);
                ps.pixel(&interp, &coords_at, (c0, c1))?
            }
            (None, None) => {
                let c = reference::pixel_color(c0, c1, states.specular_enable);
                TexelRef {
                    value: c,
                    lo: c,
                    hi: c,
                    excluded: false,
                }
            }
            (None, Some(st)) => {
                let input = reference::combiner::CombinerInput::new(c0, c1, states);
                combined_pixel(st, &input, tri, &self.texcoords, xy)
            }
        })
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
