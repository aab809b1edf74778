//! ps_1_x programs in the f64 raster: each pixel run through the f64 interpreter
//! (`engine::reference::ps_interp`) with the interpolated colours and texture coordinates
//! the WGSL translation (`engine::ps_asm::wgsl`) gets, its texels from the f64 sampler.
//! A stage without a texture reads (0, 0, 0, 1). The texel ranges the GPU may return
//! (`raster_texture`) are carried through by running the program on their corners too.
//! Texture coordinates are the stage's set as stored or a vertex shader's oT[s]
//! (generation, transforms and PROJECTED are not modelled: `covers` says so); the depth a
//! program writes is not modelled either.

use engine::glam::{DVec2, DVec4};
use engine::ps_asm::PsAsm;
use engine::reference::ps_interp::{self, PsInputs, PsTextures};
use engine::stage_ops::BumpEnv;
use engine::{Mesh, Scene, ShaderProgram, Textures};

use crate::raster_asm::AsmVaryings;
use crate::raster_texture::{StageRef, TexelRef};

/// The perspective-correct interpolation at a pixel of a per-vertex value.
pub(crate) type Interp<'a> = dyn Fn(&dyn Fn(usize) -> DVec4) -> DVec4 + 'a;

/// One entity's pixel shader ready to run per pixel.
pub(crate) struct PsRaster {
    asm: std::sync::Arc<PsAsm>,
    constants: [[f64; 4]; 8],
    /// Per stage the program reads: the coordinate of each vertex.
    coords: Vec<Vec<DVec4>>,
    stages: Vec<Option<StageRef>>,
    bump: Vec<BumpEnv>,
}

/// Whether the raster models `scene`'s pixel shaders: none writes depth, and every stage
/// of an entity drawn by one reads its set as stored (no generation, transform or
/// PROJECTED).
pub fn covers(scene: &Scene) -> bool {
    let depth_free = scene
        .programs
        .iter()
        .filter_map(|(_, p)| p.pixel_asm.as_ref())
        .all(|p| !p.program.writes_depth());
    let plain = scene
        .world
        .query::<(&ShaderProgram, Option<&Textures>)>()
        .iter()
        .filter(|(p, _)| {
            scene
                .programs
                .get(p.0)
                .is_some_and(|s| s.pixel_asm.is_some())
        })
        .all(|(_, t)| {
            t.is_none_or(|t| {
                t.stages
                    .iter()
                    .flatten()
                    .all(|s| s.coords == engine::StageCoords::default())
            })
        });
    depth_free && plain
}

impl PsRaster {
    /// `e`'s pixel shader, if its program has one.
    pub(crate) fn of(
        scene: &Scene,
        e: engine::hecs::Entity,
        mesh: &Mesh,
        shader: Option<&AsmVaryings>,
    ) -> Option<PsRaster> {
        let program = scene
            .world
            .get::<&ShaderProgram>(e)
            .map(|p| *p)
            .unwrap_or_default();
        let asm = scene.programs.get(program.0)?.pixel_asm.clone()?;
        let textures = scene.world.get::<&Textures>(e).ok();
        let n = usize::from(asm.program.stage_count());
        let stages: Vec<Option<StageRef>> = (0..n)
            .map(|s| textures.as_ref().and_then(|t| StageRef::of_stage(t, s)))
            .collect();
        let bump = (0..n)
            .map(|s| {
                textures
                    .as_ref()
                    .map_or(BumpEnv::ZERO, |t| t.ops.0[s].bump_env)
            })
            .collect();
        let coords = (0..n)
            .map(|s| {
                (0..mesh.vertices.len())
                    .map(|v| match (shader, &stages[s]) {
                        (Some(out), _) => out.tex[v][s],
                        (None, Some(r)) => set_coord(mesh, r.texcoord_index() as usize, v),
                        (None, None) => set_coord(mesh, s, v),
                    })
                    .collect()
            })
            .collect();
        Some(PsRaster {
            constants: asm.constant_file(
                scene
                    .world
                    .get::<&engine::ShaderConstants>(e)
                    .ok()
                    .as_deref(),
            ),
            asm,
            coords,
            stages,
            bump,
        })
    }

    /// The pixel at barycentrics `ls` of the triangle: `interp` interpolates a per-vertex
    /// value there, `coords_at(s)` gives stage s's (uv, ddx, ddy); `colors` are v0 and v1.
    /// `None`: texkill discarded it.
    pub(crate) fn pixel(
        &self,
        interp: &Interp<'_>,
        coords_at: &dyn Fn(&[DVec4]) -> [DVec2; 3],
        colors: (DVec4, DVec4),
    ) -> Option<TexelRef> {
        let mut texcoord = [[0.0, 0.0, 0.0, 1.0]; 6];
        let mut footprints = Vec::with_capacity(self.coords.len());
        for (s, c) in self.coords.iter().enumerate() {
            texcoord[s] = interp(&|v| c[v]).to_array();
            footprints.push(coords_at(c));
        }
        let inputs = PsInputs {
            color: [colors.0.to_array(), colors.1.to_array()],
            texcoord,
        };
        let mut excluded = false;
        let mut run = |inputs: &PsInputs, end: End| {
            let mut t = Texels {
                raster: self,
                footprints: &footprints,
                end,
                excluded: false,
            };
            let out = ps_interp::run(&self.asm.program, &self.constants, inputs, &mut t);
            excluded |= t.excluded;
            out
        };
        let exact = run(&inputs, End::Exact);
        // texkill on a value within f32 interpolation error of 0 may go either way
        let unsure = [KILL_MARGIN, -KILL_MARGIN].iter().any(|&e| {
            let mut nudged = inputs;
            for c in nudged.texcoord.iter_mut().flatten() {
                *c += e * c.abs().max(1.0);
            }
            run(&nudged, End::Exact).killed != exact.killed
        });
        if exact.killed && !unsure {
            return None;
        }
        // the program over the corners of the texels' ranges: each channel of each stage at
        // its low or high end (16 channel patterns, flipped per stage for the first two
        // stages): a dot product's extremes lie at corners whose channels differ
        let value = DVec4::from_array(exact.color);
        let (mut lo, mut hi) = (value, value);
        let mut kill_varies = false;
        let flips = 1u32 << self.coords.len().min(2);
        let patterns = if self.asm.program.sampled_stages() == 0 {
            0 // nothing sampled: no range to sweep
        } else {
            16
        };
        for channels in 0..patterns {
            for stages in 0..flips {
                let out = run(&inputs, End::Corner(channels, stages));
                kill_varies |= out.killed;
                let v = DVec4::from_array(out.color);
                (lo, hi) = (lo.min(v), hi.max(v));
            }
        }
        Some(TexelRef {
            value,
            lo,
            hi,
            // a pixel texkill may keep or discard on the GPU is not compared
            excluded: excluded || unsure || kill_varies,
        })
    }
}

/// The relative error of the GPU's interpolated coordinates a texkill decision must clear
/// (f32 perspective-correct interpolation, as `raster_texture`'s UV_RELATIVE_ERROR).
const KILL_MARGIN: f64 = 1.0 / 65536.0;

/// Texture-coordinate set `s` of vertex `v` as the fixed-function vertex stage passes it
/// without a transform (texcoord.wgsl's DISABLE): the set's own components, the rest
/// (w included) 0; a set the mesh lacks reads (0, 0, 0, 0).
fn set_coord(mesh: &Mesh, s: usize, v: usize) -> DVec4 {
    let (c, dims) = match s {
        0 => (
            mesh.vertices[v].texcoord.as_dvec2().extend(0.0).extend(0.0),
            2,
        ),
        k => match mesh.texcoord_sets.get(k - 1) {
            Some(set) => (
                set.read(v).as_dvec4(),
                usize::from(set.components.clamp(1, 4)),
            ),
            None => (DVec4::ZERO, 0),
        },
    };
    DVec4::from_array(std::array::from_fn(|i| if i < dims { c[i] } else { 0.0 }))
}

/// Which end of the GPU's texel range a run reads: the exact texel, or a corner: channel
/// k of stage s at its high end when bit k of the first number, flipped by bit min(s, 1)
/// of the second, is set.
#[derive(Clone, Copy)]
enum End {
    Exact,
    Corner(u32, u32),
}

struct Texels<'a> {
    raster: &'a PsRaster,
    footprints: &'a [[DVec2; 3]],
    end: End,
    excluded: bool,
}

impl PsTextures for Texels<'_> {
    fn sample(&mut self, stage: usize, coord: [f64; 4], offset: [f64; 2]) -> [f64; 4] {
        let Some(Some(r)) = self.raster.stages.get(stage) else {
            return [0.0, 0.0, 0.0, 1.0];
        };
        let [_, dx, dy] = self.footprints[stage];
        let uv = DVec2::new(coord[0] + offset[0], coord[1] + offset[1]);
        let t = r.sample(uv, dx, dy);
        self.excluded |= t.excluded;
        match self.end {
            End::Exact => t.value.to_array(),
            End::Corner(channels, stages) => {
                let flip = (stages >> stage.min(1)) & 1;
                std::array::from_fn(|k| {
                    if ((channels >> k) & 1) ^ flip != 0 {
                        t.hi[k]
                    } else {
                        t.lo[k]
                    }
                })
            }
        }
    }

    fn bump(&self, stage: usize) -> BumpEnv {
        self.raster
            .bump
            .get(stage)
            .copied()
            .unwrap_or(BumpEnv::ZERO)
    }
}
