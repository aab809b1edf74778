//! The pixel shader stage of the stress suite: seeded random ps_1_1 and ps_1_4 programs
//! within the limits (up to 8 arithmetic instructions of every kind, co-issued pairs, every
//! instruction and source modifier, swizzle and mask the version allows; texcoord / texcrd
//! of both stages, `_dz` / `_dw` divides) over texture coordinates far outside [0, 1]
//! (+-1e30, 1e-40, 0, +-64) and any constants (clamped to [-1, 1]), drawn on a 4x4 grid of
//! quads through the G-buffer (per-pixel lighting, lighting off: v0 and v1 the vertex
//! colours). Each pixel's shader output must be finite, in [0, 1], and where the program is
//! well conditioned (a 1e-6 relative change of the coordinates moves the f64 result by less
//! than 1e-5) within 1e-4 of the f64 interpreter fed the G-buffer's coordinates and colours.

use engine::glam::{Vec2, Vec3, Vec4};
use engine::ps_asm::PsAsm;
use engine::reference::interval::Interval;
use engine::reference::ps_interp::{self, PsInputs, PsTextures};
use engine::stage_ops::BumpEnv;
use engine::{load_scene_str, Mesh, MeshData, PsSource, Renderer, TexcoordSet, Vertex};

use super::{Rng, Stats};

const BOUND: f64 = 1e-4;
const SIZE: u32 = 64;
const GRID: u32 = 4;

impl Rng {
    fn ps_below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn ps_unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn coordinate(&mut self) -> f32 {
        match self.ps_below(10) {
            0 => 1e30,
            1 => -1e30,
            2 => 1e-40,
            3 => 0.0,
            4 => 64.0 * (2.0 * self.ps_unit() - 1.0),
            _ => 4.0 * self.ps_unit() - 2.0,
        }
    }
    fn ps_pick<'a>(&mut self, from: &[&'a str]) -> &'a str {
        from[self.ps_below(from.len())]
    }
}

/// A random source of `regs` (registers written so far) or a constant or colour.
fn source(rng: &mut Rng, regs: &[&str], legacy: bool) -> String {
    let reg = match rng.ps_below(6) {
        0 => format!("c{}", rng.ps_below(8)),
        1 => format!("v{}", rng.ps_below(2)),
        _ => regs[rng.ps_below(regs.len())].to_string(),
    };
    let modifier = match rng.ps_below(8) {
        0 => "_bias",
        1 => "_bx2",
        2 if !legacy => "_x2",
        _ => "",
    };
    let swizzle = if legacy {
        rng.ps_pick(&["", "", ".a", ".b"])
    } else {
        rng.ps_pick(&["", "", ".r", ".g", ".b", ".a"])
    };
    let (pre, modifier) = match rng.ps_below(6) {
        0 => ("-", modifier),
        1 => ("1-", ""),
        _ => ("", modifier),
    };
    format!("{pre}{reg}{modifier}{swizzle}")
}

/// A random program: its text.
fn program(rng: &mut Rng) -> String {
    let legacy = rng.ps_below(2) == 0;
    let mut text = String::new();
    let (temps, mut written): (Vec<&str>, Vec<&str>) = if legacy {
        text.push_str("ps_1_1\ntexcoord t0\ntexcoord t1\n");
        (vec!["r0", "r1", "t0", "t1"], vec!["t0", "t1"])
    } else {
        let d = ["", "_dz.xyz", "_dw.xyw"];
        let (a, b) = (d[rng.ps_below(3)], d[rng.ps_below(3)]);
        text.push_str(&format!(
            "ps_1_4\ntexcrd r2.rgb, t0{a}\ntexcrd r3.rgb, t1{b}\n"
        ));
        (vec!["r0", "r1", "r2", "r3", "r4", "r5"], vec!["r2", "r3"])
    };
    let ops: &[(&str, usize)] = if legacy {
        &[
            ("add", 2),
            ("sub", 2),
            ("mul", 2),
            ("mad", 3),
            ("lrp", 3),
            ("dp3", 2),
            ("mov", 1),
        ]
    } else {
        &[
            ("add", 2),
            ("sub", 2),
            ("mul", 2),
            ("mad", 3),
            ("lrp", 3),
            ("dp3", 2),
            ("dp4", 2),
            ("cmp", 3),
            ("cnd", 3),
            ("mov", 1),
        ]
    };
    let shifts: &[&str] = if legacy {
        &["", "", "_x2", "_x4", "_d2"]
    } else {
        &["", "", "_x2", "_x4", "_x8", "_d2", "_d4", "_d8"]
    };
    let count = 1 + rng.ps_below(7);
    for k in 0..count {
        let last = k + 1 == count;
        let (op, n) = ops[rng.ps_below(ops.len())];
        let dst = if last {
            "r0"
        } else {
            temps[rng.ps_below(temps.len())]
        };
        let sat = if rng.ps_below(4) == 0 { "_sat" } else { "" };
        let srcs: Vec<String> = (0..n).map(|_| source(rng, &written, legacy)).collect();
        let pair = !last && rng.ps_below(4) == 0;
        let mask = if pair { ".rgb" } else { "" };
        let shift = shifts[rng.ps_below(shifts.len())];
        text.push_str(&format!(
            "{op}{shift}{sat} {dst}{mask}, {}\n",
            srcs.join(", ")
        ));
        if pair {
            let src = source(rng, &written, legacy);
            text.push_str(&format!("+mov {dst}.a, {src}\n"));
        }
        if !written.contains(&dst) {
            written.push(dst);
        }
    }
    text
}

/// No textures are sampled.
struct None_;

impl PsTextures for None_ {
    fn sample(&mut self, _: usize, _: [f64; 4], _: [f64; 2]) -> [f64; 4] {
        [0.0, 0.0, 0.0, 1.0]
    }
    fn bump(&self, _: usize) -> BumpEnv {
        BumpEnv::ZERO
    }
}

/// One quad of the grid: cell `i`, with random coordinates in sets 0 (as set 1's copy
/// with 2 components) and 1 (4 components) per corner.
fn cell(rng: &mut Rng, i: u32) -> MeshData {
    let (cx, cy) = ((i % GRID) as f32, (i / GRID) as f32);
    let size = 2.0 / GRID as f32;
    let corners = [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)];
    let vertices = corners
        .iter()
        .map(|&(u, v)| Vertex {
            texcoord: Vec2::new(rng.coordinate(), rng.coordinate()),
            color1: Vec4::new(rng.ps_unit(), rng.ps_unit(), rng.ps_unit(), rng.ps_unit()),
            color2: Vec4::new(rng.ps_unit(), rng.ps_unit(), rng.ps_unit(), rng.ps_unit()),
            ..Vertex::new(
                Vec3::new(-1.0 + (cx + u) * size, -1.0 + (cy + v) * size, 0.5),
                Vec3::ZERO,
            )
        })
        .collect();
    let set = TexcoordSet {
        components: 4,
        values: (0..4)
            .map(|_| {
                Vec4::new(
                    rng.coordinate(),
                    rng.coordinate(),
                    rng.coordinate(),
                    rng.coordinate(),
                )
            })
            .collect(),
    };
    MeshData::new(vertices, engine::mesh::strip_to_list(4), true, true)
        .with_texcoord_set(set)
        .unwrap()
}

/// One seed: 16 random programs on the grid, every covered pixel checked.
pub fn run(r: &mut Renderer, seed: u64, stats: &mut Stats) {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ (seed + 1).wrapping_mul(0x2545_f491_4f6c_dd1d));
    let src = "(size: (64, 64), clear_color: (0, 0, 0, 1), states: (lighting: false, \
               lighting_mode: PerPixel, cull_mode: None))";
    let mut scene = load_scene_str(src, "stress_ps.ron").unwrap().scene;
    let mut programs = Vec::new();
    for i in 0..GRID * GRID {
        let text = program(&mut rng);
        let constants: [[f32; 4]; 8] =
            std::array::from_fn(|_| std::array::from_fn(|_| 4.0 * rng.ps_unit() - 2.0));
        let ps = PsSource {
            text: &text,
            constants: &constants,
        };
        let p = scene
            .programs
            .register_assembly("stress.psh", None, Some(ps))
            .unwrap_or_else(|e| panic!("seed {seed}: {e}\n{text}"));
        let asm = scene.programs.get(p.0).unwrap().pixel_asm.clone().unwrap();
        let e = scene.world.spawn((Mesh::new(cell(&mut rng, i)), p));
        programs.push((e, asm, text));
    }
    let g = r.gbuffer(&scene, SIZE, SIZE).unwrap();
    for p in 0..(SIZE * SIZE) as usize {
        let Some(e) = g.entity[p] else { continue };
        let Some((_, asm, text)) = programs.iter().find(|(pe, _, _)| *pe == e) else {
            continue;
        };
        let mut inputs = PsInputs {
            color: [
                g.lit0[p].as_dvec4().to_array(),
                g.lit1[p].as_dvec4().to_array(),
            ],
            texcoord: [[0.0, 0.0, 0.0, 1.0]; 6],
        };
        inputs.texcoord[0] = g.texcoord[0][p].as_dvec4().to_array();
        inputs.texcoord[1] = g.texcoord[1][p].as_dvec4().to_array();
        let want = eval(asm, &inputs);
        let nudged = |e: f64| {
            let mut i = inputs;
            for c in i.texcoord.iter_mut().flatten() {
                *c *= 1.0 + e;
            }
            eval(asm, &i)
        };
        let (a, b) = (nudged(1e-6), nudged(-1e-6));
        let conditioned = (0..4).all(|c| (a[c] - want[c]).abs().max((b[c] - want[c]).abs()) < 1e-5);
        let got = g.output[p].as_dvec4();
        let values: Vec<(f64, f64, Interval)> = (0..4)
            .map(|c| {
                let bound = match conditioned {
                    true => Interval::around(want[c], BOUND),
                    false => Interval::new(0.0, 1.0),
                };
                (got[c], want[c], bound)
            })
            .collect();
        let edges = if conditioned {
            Vec::new()
        } else {
            vec![engine::reference::enclosure::Edge::IllConditioned]
        };
        stats.record(&values, &edges, |c| {
            format!("seed {seed} pixel {p} channel {c}:\n{text}")
        });
    }
}

fn eval(asm: &PsAsm, inputs: &PsInputs) -> [f64; 4] {
    ps_interp::run(&asm.program, &asm.constant_file(None), inputs, &mut None_).color
}
