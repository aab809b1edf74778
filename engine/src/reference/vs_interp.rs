//! An f64 interpreter of vs_1_1 programs ([`crate::vs_asm`]): the reference a GPU
//! translation is held to. Semantics as the DirectX 9 documentation's pseudo-code and
//! Wine's tests pin them:
//! - `rcp`: 1 / x, with rcp(0) = FLT_MAX and rcp(1) = 1 exactly (no absolute value).
//! - `rsq`: 1 / sqrt(|x|), rsq(0) = FLT_MAX, rsq(1) = 1.
//! - `log`: log2 |x|, log(0) = -FLT_MAX. `logp`: the same, replicated (the DirectX 9
//!   documentation, wined3d, DXVK and MojoShader; the DirectX 8.1 pages described a
//!   four-part result no implementation follows).
//! - `exp`: 2^x. `expp`: (2^floor(x), x - floor(x), 2^x, 1). The partial-precision forms
//!   are exact here; D3D9 promises about 10 bits for their z.
//! - `lit`: (1, max(x, 0), x > 0 && y > 0 ? y^p : 0, 1), the power `p = w` clamped to
//!   [-127.9961, 127.9961]: the bound of the DirectX 9 reference pseudo-code (DXVK and
//!   MojoShader use it; wined3d clamps to 128): 127.9961 = 128 - 1/256, the largest 8.8
//!   fixed-point value, what the hardware of the time kept of the power.
//! - `dst`: (1, a.y b.y, a.z, b.w). `frc`: x - floor(x) (in [0, 1) also for negatives).
//! - `mov a0.x, s`: floor(s.x) (Wine's `test_mova`, wined3d and DXVK; the documentation
//!   says round to nearest, which only vs_2_0's `mova` does).
//! - A constant read through a0 outside c0..c95 reads 0 (D3D9 leaves it undefined); a0
//!   from a NaN is 0.
//! - Subnormal inputs are kept here; a GPU that flushes them to 0 gives rcp / rsq of one
//!   FLT_MAX (the fuzz target's 1e-40 edge value is such an input).
//! - Constants are never clamped; `oD0` / `oD1` are saturated when the program ends;
//!   unwritten `oD0` reads white, `oD1` black, `oFog` 0 (fully fogged).

use crate::vs_asm::isa::{self, Op};
use crate::vs_asm::{Dst, RegFile, Src, VertexProgram};

/// f32's largest finite value, as f64 (what rcp(0), rsq(0) and -log(0) give).
pub const FLT_MAX: f64 = f32::MAX as f64;

/// What a program writes for one vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct VsOutputs {
    /// `oPos`.
    pub pos: [f64; 4],
    /// `oD0` and `oD1`, saturated (defaults white and black when unwritten).
    pub color: [[f64; 4]; 2],
    /// `oT0`..`oT7`.
    pub tex: [[f64; 4]; 8],
    /// `oFog` (0 when unwritten: fully fogged).
    pub fog: f64,
    /// `oPts` (1 when unwritten).
    pub point_size: f64,
}

/// The machine state of one run.
struct State<'a> {
    r: [[f64; 4]; isa::TEMPS as usize],
    v: &'a [[f64; 4]; isa::INPUTS as usize],
    c: &'a [[f64; 4]; isa::CONSTANTS as usize],
    a0: i64,
    out: VsOutputs,
    color_written: [bool; 2],
}

impl State<'_> {
    fn read(&self, s: &Src) -> [f64; 4] {
        let raw = match s.file {
            RegFile::Temp => self.r[s.index as usize],
            RegFile::Input => self.v[s.index as usize],
            RegFile::Const => self.constant(s),
            _ => [0.0; 4],
        };
        let sign = if s.negate { -1.0 } else { 1.0 };
        s.swizzle.map(|k| sign * raw[k as usize])
    }

    fn constant(&self, s: &Src) -> [f64; 4] {
        let index = if s.relative {
            self.a0 + i64::from(s.index)
        } else {
            i64::from(s.index)
        };
        usize::try_from(index)
            .ok()
            .and_then(|i| self.c.get(i))
            .copied()
            .unwrap_or([0.0; 4])
    }

    /// Constant register `base + row` of a matrix operand.
    fn row(&self, m: &Src, row: u16) -> [f64; 4] {
        let s = Src {
            index: m.index + row,
            ..*m
        };
        self.read(&s)
    }

    fn write(&mut self, d: &Dst, value: [f64; 4]) {
        let target: &mut [f64; 4] = match d.file {
            RegFile::Temp => &mut self.r[d.index as usize],
            RegFile::Pos => &mut self.out.pos,
            RegFile::Color => {
                self.color_written[d.index as usize] = true;
                &mut self.out.color[d.index as usize]
            }
            RegFile::Tex => &mut self.out.tex[d.index as usize],
            RegFile::Fog => {
                self.out.fog = value[0];
                return;
            }
            RegFile::PointSize => {
                self.out.point_size = value[0];
                return;
            }
            RegFile::Addr => {
                // NaN as i64 is 0
                self.a0 = value[0].floor().clamp(-1e9, 1e9) as i64;
                return;
            }
            RegFile::Input | RegFile::Const => return,
        };
        for k in 0..4 {
            if d.mask & (1 << k) != 0 {
                target[k] = value[k];
            }
        }
    }
}

fn dot(a: [f64; 4], b: [f64; 4], n: usize) -> f64 {
    (0..n).map(|k| a[k] * b[k]).sum()
}

fn splat(x: f64) -> [f64; 4] {
    [x; 4]
}

fn zip(a: [f64; 4], b: [f64; 4], f: impl Fn(f64, f64) -> f64) -> [f64; 4] {
    std::array::from_fn(|k| f(a[k], b[k]))
}

/// `rcp` of x.
pub fn rcp(x: f64) -> f64 {
    if x == 1.0 {
        1.0
    } else if x == 0.0 {
        FLT_MAX
    } else {
        1.0 / x
    }
}

/// `rsq` of x.
pub fn rsq(x: f64) -> f64 {
    let a = x.abs();
    if a == 1.0 {
        1.0
    } else if a == 0.0 {
        FLT_MAX
    } else {
        1.0 / a.sqrt()
    }
}

/// `log` of x.
pub fn log(x: f64) -> f64 {
    let a = x.abs();
    if a == 0.0 {
        -FLT_MAX
    } else {
        a.log2()
    }
}

/// lit's power bound: 128 - 1/256 (the DirectX 9 pseudo-code's 127.9961).
pub const LIT_POWER_MAX: f64 = 128.0 - 1.0 / 256.0;

/// `lit` of (N.L, N.H, -, power).
pub fn lit(s: [f64; 4]) -> [f64; 4] {
    let power = s[3].clamp(-LIT_POWER_MAX, LIT_POWER_MAX);
    let specular = if s[0] > 0.0 && s[1] > 0.0 {
        s[1].powf(power)
    } else {
        0.0
    };
    [1.0, s[0].max(0.0), specular, 1.0]
}

fn matrix(st: &State<'_>, a: [f64; 4], m: &Src, rows: u16, n: usize) -> [f64; 4] {
    let mut out = [0.0; 4];
    for row in 0..rows {
        out[row as usize] = dot(a, st.row(m, row), n);
    }
    out
}

/// One instruction's result (before the write mask).
fn execute(st: &State<'_>, op: Op, src: &[Src]) -> [f64; 4] {
    let s = |i: usize| st.read(&src[i]);
    match op {
        Op::Add => zip(s(0), s(1), |a, b| a + b),
        Op::Sub => zip(s(0), s(1), |a, b| a - b),
        Op::Mul => zip(s(0), s(1), |a, b| a * b),
        Op::Mad => zip(zip(s(0), s(1), |a, b| a * b), s(2), |a, c| a + c),
        Op::Min => zip(s(0), s(1), f64::min),
        Op::Max => zip(s(0), s(1), f64::max),
        Op::Sge => zip(s(0), s(1), |a, b| f64::from(u8::from(a >= b))),
        Op::Slt => zip(s(0), s(1), |a, b| f64::from(u8::from(a < b))),
        Op::Mov => s(0),
        Op::Dp3 => splat(dot(s(0), s(1), 3)),
        Op::Dp4 => splat(dot(s(0), s(1), 4)),
        Op::Dst => {
            let (a, b) = (s(0), s(1));
            [1.0, a[1] * b[1], a[2], b[3]]
        }
        Op::Frc => s(0).map(|x| x - x.floor()),
        Op::Lit => lit(s(0)),
        Op::Rcp => splat(rcp(s(0)[0])),
        Op::Rsq => splat(rsq(s(0)[0])),
        Op::Exp => splat(s(0)[0].exp2()),
        Op::Expp => {
            let x = s(0)[0];
            [x.floor().exp2(), x - x.floor(), x.exp2(), 1.0]
        }
        Op::Log | Op::Logp => splat(log(s(0)[0])),
        Op::M3x2 => matrix(st, s(0), &src[1], 2, 3),
        Op::M3x3 => matrix(st, s(0), &src[1], 3, 3),
        Op::M3x4 => matrix(st, s(0), &src[1], 4, 3),
        Op::M4x3 => matrix(st, s(0), &src[1], 3, 4),
        Op::M4x4 => matrix(st, s(0), &src[1], 4, 4),
        Op::Nop => [0.0; 4],
    }
}

/// Runs `program` for one vertex with inputs `v` and constants `c` (the host's values;
/// the program's `def`s override them).
pub fn run(
    program: &VertexProgram,
    v: &[[f64; 4]; isa::INPUTS as usize],
    c: &[[f64; 4]; isa::CONSTANTS as usize],
) -> VsOutputs {
    run_with_constants(program, v, &with_defs(program, c))
}

/// The host's constants `c` with the program's `def`s over them.
pub fn with_defs(
    program: &VertexProgram,
    c: &[[f64; 4]; isa::CONSTANTS as usize],
) -> [[f64; 4]; isa::CONSTANTS as usize] {
    let mut constants = *c;
    for &(i, d) in &program.defs {
        constants[i as usize] = d.map(f64::from);
    }
    constants
}

/// Runs `program` with the final constant table `constants` (defs and bindings applied).
pub fn run_with_constants(
    program: &VertexProgram,
    v: &[[f64; 4]; isa::INPUTS as usize],
    constants: &[[f64; 4]; isa::CONSTANTS as usize],
) -> VsOutputs {
    let mut st = State {
        r: [[0.0; 4]; isa::TEMPS as usize],
        v,
        c: constants,
        a0: 0,
        out: VsOutputs {
            pos: [0.0; 4],
            color: [[1.0; 4], [0.0; 4]],
            tex: [[0.0; 4]; 8],
            fog: 0.0,
            point_size: 1.0,
        },
        color_written: [false; 2],
    };
    for instr in &program.instrs {
        let Some(d) = instr.dst else { continue };
        let value = execute(&st, instr.op, &instr.src);
        st.write(&d, value);
    }
    let written = st.color_written;
    let mut out = st.out;
    for (k, c) in out.color.iter_mut().enumerate() {
        if written[k] {
            *c = c.map(|x| x.clamp(0.0, 1.0));
        }
    }
    out
}
