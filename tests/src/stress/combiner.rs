//! The texture-stage combiner stage of the stress suite: seeded random chains of 1 to 8
//! stages (every op as COLOROP and ALPHAOP, DISABLE included as ALPHAOP; every argument
//! form; RESULTARG CURRENT or TEMP; bump matrices up to 1e3, luminance scales up to 1e3;
//! constants and TEXTUREFACTOR anywhere in [0, 1]) over vertex colours far outside [0, 1]
//! (±1e30, denormals, negative), signed and unsigned textures, drawn on a 4x4 grid of
//! quads through the G-buffer, alternately specialised and run-time. Each pixel's combined
//! colour must be finite and within 1e-4 of the f64 combiner fed the G-buffer's lit colours
//! and texels (the bound of `tests/combiner_reference.rs`). Stage 1's texture is 1x1, so
//! a bump-perturbed coordinate, however far, reads a known texel: the perturbation itself
//! is checked by `tests/combiner_reference.rs` (4x4 texels) and Wine's bump tests.

use engine::glam::{DVec2, DVec4, Vec2, Vec3, Vec4};
use engine::reference::combiner::{combine, CombinerInput};
use engine::reference::interval::Interval;
use engine::stage_ops::OP_TABLE;
use engine::texture::{MipLevel, TexelFormat, Texture};
use engine::{
    load_scene_str, ArgSource, Mesh, MeshData, Renderer, ResultArg, SamplerStates, StageStates,
    TextureArg, TextureData, Textures, Vertex,
};

use super::{Rng, Stats};

/// The per-channel bound.
const BOUND: f64 = 1e-4;
const SIZE: u32 = 64;
const GRID: u32 = 4;

impl Rng {
    fn index_below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit_f(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    /// A vertex colour channel: mostly in [0, 1], sometimes far outside.
    fn colour_channel(&mut self) -> f32 {
        match self.index_below(8) {
            0 => 1e30,
            1 => -1e30,
            2 => 1e-40,
            3 => -0.5 + 2.0 * self.unit_f(),
            _ => self.unit_f(),
        }
    }
    fn arg(&mut self) -> TextureArg {
        TextureArg {
            source: ArgSource::ALL[self.index_below(7)],
            complement: self.index_below(3) == 0,
            alpha_replicate: self.index_below(3) == 0,
        }
    }
    fn chain(&mut self) -> StageStates {
        let mut st = StageStates::default();
        let len = 1 + self.index_below(8);
        for (s, o) in st.0.iter_mut().enumerate() {
            if s >= len {
                o.color_op = engine::TextureOp::Disable;
                continue;
            }
            o.color_op = OP_TABLE[1 + self.index_below(OP_TABLE.len() - 1)].op;
            o.alpha_op = OP_TABLE[self.index_below(OP_TABLE.len())].op;
            o.color_args = [self.arg(), self.arg(), self.arg()];
            o.alpha_args = [self.arg(), self.arg(), self.arg()];
            o.result = if self.index_below(3) == 0 {
                ResultArg::Temp
            } else {
                ResultArg::Current
            };
            o.constant = Vec4::new(self.unit_f(), self.unit_f(), self.unit_f(), self.unit_f());
            let m = [1e-3f32, 0.5, 1.0, 1e3][self.index_below(4)];
            o.bump_env.matrix = std::array::from_fn(|_| (2.0 * self.unit_f() - 1.0) * m);
            o.bump_env.lscale = (2.0 * self.unit_f() - 1.0) * [1.0, 1e3][self.index_below(2)];
            o.bump_env.loffset = 2.0 * self.unit_f() - 1.0;
        }
        st
    }
    /// A `w x h` texture of random bytes, UNORM or SNORM.
    fn texture(&mut self, w: u32, h: u32) -> Texture {
        let format = [TexelFormat::Rgba8Unorm, TexelFormat::Rgba8Snorm][self.index_below(2)];
        let data = (0..w * h * 4).map(|_| self.next() as u8).collect();
        let level = MipLevel {
            width: w,
            height: h,
            data,
        };
        Texture::new(TextureData::from_levels(format, vec![level], "stress", "random").unwrap())
    }
}

/// The quad of cell `i` with random vertex colours.
fn cell(rng: &mut Rng, i: u32) -> MeshData {
    let (cx, cy) = (i % GRID, i / GRID);
    let x = |c: u32| -1.0 + 2.0 * c as f32 / GRID as f32;
    let y = |r: u32| 1.0 - 2.0 * r as f32 / GRID as f32;
    let mut v = |px: f32, py: f32, u: f32, tv: f32| Vertex {
        texcoord: Vec2::new(u, tv),
        color1: Vec4::from_array(std::array::from_fn(|_| rng.colour_channel())),
        color2: Vec4::from_array(std::array::from_fn(|_| rng.colour_channel())),
        ..Vertex::new(Vec3::new(px, py, 0.5), Vec3::ZERO)
    };
    let vertices = vec![
        v(x(cx), y(cy + 1), 0.0, 1.0),
        v(x(cx), y(cy), 0.0, 0.0),
        v(x(cx + 1), y(cy + 1), 1.0, 1.0),
        v(x(cx + 1), y(cy), 1.0, 0.0),
    ];
    MeshData::new(vertices, engine::mesh::strip_to_list(4), true, true)
}

/// One seed: 16 random chains in one G-buffer frame, each pixel recorded.
pub fn run(r: &mut Renderer, seed: u64, stats: &mut Stats) {
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let tf = Vec4::new(rng.unit_f(), rng.unit_f(), rng.unit_f(), rng.unit_f());
    let src = format!(
        "(size: (64, 64), states: (lighting: false, z_enable: false, cull_mode: None, \
         specular_enable: {}, texture_factor: ({}, {}, {}, {})))",
        rng.index_below(2) == 0,
        tf.x,
        tf.y,
        tf.z,
        tf.w
    );
    let mut scene = load_scene_str(&src, "stress_combiner.ron").unwrap().scene;
    let mut entities = Vec::new();
    for i in 0..GRID * GRID {
        let mut t = Textures {
            ops: rng.chain(),
            ..Textures::default()
        };
        if rng.index_below(4) != 0 {
            let tex = rng.texture(2, 2);
            t.set(0, tex, SamplerStates::default());
        }
        if rng.index_below(4) != 0 {
            let tex = rng.texture(1, 1);
            t.set(1, tex, SamplerStates::default());
        }
        let mesh = cell(&mut rng, i);
        entities.push(scene.world.spawn((Mesh::new(mesh), t)));
    }
    let specialised = r.options.specialisation;
    r.options.specialisation = seed.is_multiple_of(2);
    let g = r.gbuffer(&scene, SIZE, SIZE);
    r.options.specialisation = specialised;
    let g = g.unwrap();
    let states = scene.states;
    for p in 0..(SIZE * SIZE) as usize {
        let Some(e) = g.entity[p] else { continue };
        let t = scene.world.get::<&Textures>(e).unwrap();
        let (bound, chain) = (t.bound(), t.chain());
        let input = CombinerInput::new(g.lit0[p].as_dvec4(), g.lit1[p].as_dvec4(), &states);
        // stage 0 is never perturbed; stage 1 is 1x1: any coordinate reads its texel
        let mut texel = |s: usize, _offset: DVec2| -> DVec4 {
            if bound & (1 << s) == 0 {
                DVec4::ONE
            } else {
                g.sample[s][p].as_dvec4()
            }
        };
        let want = combine(&chain, t.stage_count(), &t.ops, &input, &mut texel);
        let got = g.output[p].as_dvec4();
        let values: Vec<(f64, f64, Interval)> = (0..4)
            .map(|c| (got[c], want[c], Interval::around(want[c], BOUND)))
            .collect();
        stats.record(&values, &[], |c| {
            format!("seed {seed} pixel {p} channel {c}: chain {chain:?}")
        });
    }
}
