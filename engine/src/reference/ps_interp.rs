//! An f64 interpreter of ps_1_x programs ([`crate::ps_asm`]): the reference the WGSL
//! translation (`ps_asm::wgsl`) is held to, instruction for instruction. Texture reads go
//! through [`PsTextures`] (the f64 sampler in the raster). Semantics (Wine's tests,
//! wined3d):
//! - constants come clamped to [-1, 1] ([`crate::ps_asm::PsAsm::constant_file`]); every
//!   result to +-2^60 (PixelShader1xMaxValue, `ps_asm::isa::MAX_VALUE`); v0 and v1 arrive
//!   saturated; r0 saturates at the end;
//! - source modifiers, then negation: `1-s`, `s_bias` = s - 0.5, `s_bx2` = 2 s - 1,
//!   `s_x2` = 2 s; the result is scaled by the instruction modifier (`_x2` ... `_d8`),
//!   then `_sat` clamps it;
//! - a co-issued pair reads the registers as they were before the pair;
//! - `cnd`: > 0.5 picks the first choice, per component (1_1-1_3 compare r0.a once: the
//!   assembler admits no other first source);
//!   `cmp`: >= 0 picks the first choice;
//! - `texcoord`: (u, v, w, 1) clamped to [0, 1]; `texcrd`: the coordinate as it is (with
//!   `_dz`/`_dw`: x, y, z divided, alpha 1); `texld` samples (x, y, z) after the divide;
//! - `texkill`: discarded when x, y or z is negative;
//! - `texbem`: stage N's coordinate moved by BUMPENVMAT(N) tM.rg (after the stage's
//!   projective divide); `texbeml` scales the texel by saturate(tM.b LSCALE + LOFFSET);
//! - depth: `texm3x2depth` and `texdepth` write z / w clamped to [0, 1], 1 where w is 0.

use crate::ps_asm::isa::{self, Op};
use crate::ps_asm::{PixelProgram, PsDst, PsFile, PsInstr, PsSrc, PsVersion, SrcMod};
use crate::stage_ops::BumpEnv;

/// The textures a pixel shader reads, per stage.
pub trait PsTextures {
    /// Stage `stage`'s texel at `coord` (x, y, z, w) moved by `offset` after the stage's
    /// projective divide (PROJECTED; 1_4 coordinates come with w = 1): (0, 0, 0, 1) for a
    /// stage without a texture.
    fn sample(&mut self, stage: usize, coord: [f64; 4], offset: [f64; 2]) -> [f64; 4];
    /// Stage `stage`'s bump-mapping states.
    fn bump(&self, stage: usize) -> BumpEnv;
}

/// One pixel's inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PsInputs {
    /// v0 (diffuse) and v1 (specular), as interpolated (saturated here).
    pub color: [[f64; 4]; 2],
    /// The texture coordinates of stages 0..5, as interpolated.
    pub texcoord: [[f64; 4]; 6],
}

/// What the program gives one pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PsOutput {
    /// r0, saturated.
    pub color: [f64; 4],
    /// `texkill` discarded the pixel.
    pub killed: bool,
    /// The depth it wrote (`texdepth`, `texm3x2depth`), if any.
    pub depth: Option<f64>,
}

/// f32's largest finite value as f64 (a divide by 0 gives it, signed).
const FLT_MAX: f64 = f32::MAX as f64;
/// The range every result is clamped to ([`isa::MAX_VALUE`]).
const MAX_VALUE: f64 = isa::MAX_VALUE as f64;

#[derive(Clone, Copy)]
struct Regs {
    r: [[f64; 4]; 6],
    t: [[f64; 4]; 6],
}

struct Machine<'a, T: PsTextures> {
    version: PsVersion,
    c: &'a [[f64; 4]; isa::CONSTANTS as usize],
    v: [[f64; 4]; 2],
    coords: [[f64; 4]; 6],
    regs: Regs,
    rows: [f64; 3],
    row: usize,
    killed: bool,
    depth: Option<f64>,
    textures: &'a mut T,
}

/// Runs `program` on one pixel with constants `c` (clamped, `PsAsm::constant_file`).
pub fn run(
    program: &PixelProgram,
    c: &[[f64; 4]; isa::CONSTANTS as usize],
    inputs: &PsInputs,
    textures: &mut impl PsTextures,
) -> PsOutput {
    let mut m = Machine {
        version: program.version,
        c,
        v: inputs.color.map(|v| v.map(|x| x.clamp(0.0, 1.0))),
        coords: inputs.texcoord,
        regs: Regs {
            r: [[0.0; 4]; 6],
            t: [[0.0; 4]; 6],
        },
        rows: [0.0; 3],
        row: 0,
        killed: false,
        depth: None,
        textures,
    };
    let mut before_pair = m.regs;
    for instr in &program.instrs {
        let snapshot = if instr.coissue { before_pair } else { m.regs };
        before_pair = m.regs;
        m.step(instr, &snapshot);
    }
    PsOutput {
        color: m.regs.r[0].map(|x| x.clamp(0.0, 1.0)),
        killed: m.killed,
        depth: m.depth,
    }
}

fn dot3(a: [f64; 4], b: [f64; 4]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// x / d, signed FLT_MAX where d is 0 (texcoord.wgsl's projective divide).
fn divide(x: f64, d: f64) -> f64 {
    if d == 0.0 {
        if x == 0.0 {
            0.0
        } else {
            x.signum() * FLT_MAX
        }
    } else {
        (x / d).clamp(-FLT_MAX, FLT_MAX)
    }
}

/// The depth z / w clamped to [0, 1], 1 where w is 0.
fn depth(z: f64, w: f64) -> f64 {
    if w == 0.0 {
        1.0
    } else {
        (z / w).clamp(0.0, 1.0)
    }
}

/// A source modifier and negation applied to a read value.
pub fn modify(x: f64, s: &PsSrc) -> f64 {
    let y = match s.modifier {
        SrcMod::Complement => 1.0 - x,
        SrcMod::Bias => x - 0.5,
        SrcMod::Bx2 => 2.0 * x - 1.0,
        SrcMod::X2 => 2.0 * x,
        SrcMod::None | SrcMod::Dz | SrcMod::Dw => x,
    };
    if s.negate {
        -y
    } else {
        y
    }
}

impl<T: PsTextures> Machine<'_, T> {
    fn raw(&self, s: &PsSrc, regs: &Regs) -> [f64; 4] {
        let i = s.index as usize;
        match s.file {
            PsFile::Const => self.c[i],
            PsFile::Temp => regs.r[i],
            PsFile::Texture if self.version == PsVersion::Ps14 => self.coords[i],
            PsFile::Texture => regs.t[i],
            PsFile::Color => self.v[i],
        }
    }

    fn read(&self, s: &PsSrc, regs: &Regs) -> [f64; 4] {
        let raw = self.raw(s, regs);
        std::array::from_fn(|k| modify(raw[s.swizzle[k] as usize], s))
    }

    fn write(&mut self, d: &PsDst, value: [f64; 4]) {
        let scale = 2f64.powi(i32::from(d.shift));
        let reg = match d.file {
            PsFile::Texture => &mut self.regs.t[d.index as usize],
            _ => &mut self.regs.r[d.index as usize],
        };
        for (k, (slot, x)) in reg.iter_mut().zip(value).enumerate() {
            if d.mask & (1 << k) != 0 {
                // PixelShader1xMaxValue, then _sat
                let y = (x * scale).clamp(-MAX_VALUE, MAX_VALUE);
                *slot = if d.saturate { y.clamp(0.0, 1.0) } else { y };
            }
        }
    }

    fn step(&mut self, instr: &PsInstr, regs: &Regs) {
        let Some(dst) = instr.dst else { return };
        let s: Vec<[f64; 4]> = instr.src.iter().map(|s| self.read(s, regs)).collect();
        let per = |f: &dyn Fn(usize) -> f64| -> [f64; 4] { std::array::from_fn(f) };
        // (`nop` has no destination)
        let value = match instr.op {
            Op::Add => per(&|k| s[0][k] + s[1][k]),
            Op::Sub => per(&|k| s[0][k] - s[1][k]),
            Op::Mul => per(&|k| s[0][k] * s[1][k]),
            Op::Mad => per(&|k| s[0][k] * s[1][k] + s[2][k]),
            Op::Lrp => per(&|k| s[0][k] * s[1][k] + (1.0 - s[0][k]) * s[2][k]),
            Op::Mov => s[0],
            Op::Dp3 => [dot3(s[0], s[1]); 4],
            Op::Dp4 => [dot3(s[0], s[1]) + s[0][3] * s[1][3]; 4],
            Op::Cmp => per(&|k| if s[0][k] >= 0.0 { s[1][k] } else { s[2][k] }),
            // per component; in 1_1-1_3 the assembler admits only r0.a (replicated) as the
            // first source, so that is the one compare of r0.a
            Op::Cnd => per(&|k| if s[0][k] > 0.5 { s[1][k] } else { s[2][k] }),
            Op::Bem => {
                let m = self.textures.bump(dst.index as usize).matrix.map(f64::from);
                let (a, b) = (s[0], s[1]);
                [
                    a[0] + m[0] * b[0] + m[2] * b[1],
                    a[1] + m[1] * b[0] + m[3] * b[1],
                    0.0,
                    0.0,
                ]
            }
            _ => match self.texture(instr, dst, regs) {
                Some(v) => v,
                None => return,
            },
        };
        self.write(&dst, value);
    }

    /// A texture instruction's result (`None`: it writes no register).
    fn texture(&mut self, instr: &PsInstr, dst: PsDst, regs: &Regs) -> Option<[f64; 4]> {
        let n = dst.index as usize;
        let c = self.coords[n];
        // the coordinate as a dot product's operand: within MAX_VALUE, as every register
        let cc = c.map(|x| x.clamp(-MAX_VALUE, MAX_VALUE));
        let from = instr.src.first().map(|s| self.read(s, regs));
        let from = from.unwrap_or([0.0; 4]);
        let sample = |m: &mut Self, coord: [f64; 4]| m.textures.sample(n, coord, [0.0; 2]);
        let v = match instr.op {
            Op::Tex => self.textures.sample(n, c, [0.0; 2]),
            Op::Texcoord => [c[0], c[1], c[2], 1.0].map(|x| x.clamp(0.0, 1.0)),
            Op::Texkill => {
                let x = match (self.version, dst.file) {
                    (PsVersion::Ps14, PsFile::Temp) => regs.r[n],
                    _ => c,
                };
                self.killed |= x[..3].iter().any(|&k| k < 0.0);
                return None;
            }
            Op::Texbem | Op::Texbeml => {
                let b = self.textures.bump(n);
                let m = b.matrix.map(f64::from);
                let offset = [
                    m[0] * from[0] + m[2] * from[1],
                    m[1] * from[0] + m[3] * from[1],
                ];
                let t = self.textures.sample(n, c, offset);
                if instr.op == Op::Texbeml {
                    let l = (from[2] * f64::from(b.lscale) + f64::from(b.loffset)).clamp(0.0, 1.0);
                    t.map(|x| x * l)
                } else {
                    t
                }
            }
            Op::Texreg2ar => sample(self, [from[3], from[0], 0.0, 1.0]),
            Op::Texreg2gb => sample(self, [from[1], from[2], 0.0, 1.0]),
            Op::Texreg2rgb => sample(self, [from[0], from[1], from[2], 1.0]),
            Op::Texdp3 => [dot3(cc, from); 4],
            Op::Texdp3tex => sample(self, [dot3(cc, from), 0.0, 0.0, 1.0]),
            Op::Texm3x2pad | Op::Texm3x3pad => {
                // the sequence's pads fill rows 0 (and 1) in order; a program holds one
                // sequence at most (the assembler checks each; two need more than the
                // four texture registers of 1_1-1_3), so the rows are never reset
                self.rows[self.row.min(2)] = dot3(cc, from);
                self.row += 1;
                return None;
            }
            Op::Texm3x2tex => sample(self, [self.rows[0], dot3(cc, from), 0.0, 1.0]),
            Op::Texm3x2depth => {
                self.depth = Some(depth(self.rows[0], dot3(cc, from)));
                return None;
            }
            Op::Texm3x3 | Op::Texm3x3tex | Op::Texm3x3spec | Op::Texm3x3vspec => {
                let v = [self.rows[0], self.rows[1], dot3(cc, from)];
                match instr.op {
                    Op::Texm3x3 => [v[0], v[1], v[2], 1.0],
                    Op::Texm3x3tex => sample(self, [v[0], v[1], v[2], 1.0]),
                    _ => {
                        let e = if instr.op == Op::Texm3x3spec {
                            let e = self.read(&instr.src[1], regs);
                            [e[0], e[1], e[2]]
                        } else {
                            // the sequence is t1, t2 (the pads, from t0) and t3: the only
                            // 3x3 sequence four texture registers hold
                            debug_assert_eq!(n, 3);
                            [self.coords[1][3], self.coords[2][3], c[3]]
                                .map(|x| x.clamp(-MAX_VALUE, MAX_VALUE))
                        };
                        let r = reflect(v, e);
                        sample(self, [r[0], r[1], r[2], 1.0])
                    }
                }
            }
            Op::Texld | Op::Texcrd => {
                let s = &instr.src[0];
                let raw = self.raw(s, regs);
                let p = [
                    raw[s.swizzle[0] as usize],
                    raw[s.swizzle[1] as usize],
                    raw[s.swizzle[2] as usize],
                ];
                let divided = match s.modifier {
                    SrcMod::Dz => Some(p[2]),
                    SrcMod::Dw => Some(raw[3]),
                    _ => None,
                };
                let coord = match divided {
                    Some(d) => [divide(p[0], d), divide(p[1], d), divide(p[2], d), 1.0],
                    None => [p[0], p[1], p[2], raw[3]],
                };
                if instr.op == Op::Texcrd {
                    coord
                } else {
                    sample(self, [coord[0], coord[1], coord[2], 1.0])
                }
            }
            Op::Texdepth => {
                let r5 = regs.r[5];
                self.depth = Some(depth(r5[0], r5[1]));
                return None;
            }
            _ => return None,
        };
        Some(v)
    }
}

/// The reflection of eye ray `e` about normal `n`: 2 (n . e) / (n . n) n - e.
fn reflect(n: [f64; 3], e: [f64; 3]) -> [f64; 3] {
    let ne = n[0] * e[0] + n[1] * e[1] + n[2] * e[2];
    let nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    let k = if nn == 0.0 { 0.0 } else { 2.0 * ne / nn };
    [k * n[0] - e[0], k * n[1] - e[1], k * n[2] - e[2]]
}
