//! The vs_1_1 instruction set as one table ([`INSTRUCTIONS`]): each instruction's name,
//! operand count, instruction slots (macros count as their expansion, as the seed's table
//! lists them) and whether its source is a replicated scalar. The parser, the checker and
//! the slot count read this table; the interpreter and the translator match on its `Op`.

/// A vs_1_1 operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    /// `add d, a, b`: a + b.
    Add,
    /// `dp3 d, a, b`: a.xyz . b.xyz in every component.
    Dp3,
    /// `dp4 d, a, b`: a . b in every component.
    Dp4,
    /// `dst d, a, b`: (1, a.y b.y, a.z, b.w), the distance vector for attenuation.
    Dst,
    /// `exp d, a.s`: full-precision 2^a.
    Exp,
    /// `expp d, a.s`: (2^floor(a), frac(a), 2^a to about 10 bits, 1).
    Expp,
    /// `frc d, a`: a - floor(a) (a macro of 3 slots; vs_1_1's write masks are .y and .xy).
    Frc,
    /// `lit d, a`: (1, max(a.x, 0), a.x > 0 && a.y > 0 ? a.y^a.w : 0, 1), the power clamped
    /// to +-127.9961.
    Lit,
    /// `log d, a.s`: full-precision log2 |a| (log 0 = -FLT_MAX).
    Log,
    /// `logp d, a.s`: log2 |a| replicated (partial precision: about 10 bits promised).
    Logp,
    /// `m3x2 d, a, c#`: two dp3 with c#, c#+1.
    M3x2,
    /// `m3x3 d, a, c#`: three dp3.
    M3x3,
    /// `m3x4 d, a, c#`: four dp3.
    M3x4,
    /// `m4x3 d, a, c#`: three dp4.
    M4x3,
    /// `m4x4 d, a, c#`: four dp4 (the transform of a position).
    M4x4,
    /// `mad d, a, b, c`: a b + c.
    Mad,
    /// `max d, a, b`.
    Max,
    /// `min d, a, b`.
    Min,
    /// `mov d, a` (to `a0.x`: the floor of a.x, vs_1_1 as Wine's `test_mova` shows).
    Mov,
    /// `mul d, a, b`.
    Mul,
    /// `nop`.
    Nop,
    /// `rcp d, a.s`: 1 / a (1 / 0 = FLT_MAX, 1 / 1 = 1 exactly).
    Rcp,
    /// `rsq d, a.s`: 1 / sqrt |a| (rsq 0 = FLT_MAX, rsq 1 = 1 exactly).
    Rsq,
    /// `sge d, a, b`: a >= b ? 1 : 0 per component.
    Sge,
    /// `slt d, a, b`: a < b ? 1 : 0 per component.
    Slt,
    /// `sub d, a, b`: a - b.
    Sub,
}

/// One row of the instruction table.
#[derive(Clone, Copy, Debug)]
pub struct OpInfo {
    /// The mnemonic.
    pub name: &'static str,
    /// The operation.
    pub op: Op,
    /// Source operands.
    pub sources: u8,
    /// Instruction slots it takes (its expansion for the macros).
    pub slots: u8,
    /// Its source is one component (a replicate swizzle such as `.w` is required).
    pub scalar: bool,
    /// Rows of the matrix macro (`0` otherwise): how many constant registers it reads
    /// from its second source on.
    pub matrix_rows: u8,
}

const fn op(name: &'static str, op: Op, sources: u8, slots: u8) -> OpInfo {
    OpInfo {
        name,
        op,
        sources,
        slots,
        scalar: false,
        matrix_rows: 0,
    }
}

const fn scalar(name: &'static str, op: Op, slots: u8) -> OpInfo {
    OpInfo {
        scalar: true,
        ..self::op(name, op, 1, slots)
    }
}

const fn matrix(name: &'static str, op: Op, rows: u8) -> OpInfo {
    OpInfo {
        matrix_rows: rows,
        ..self::op(name, op, 2, rows)
    }
}

/// Every vs_1_1 instruction (`def`, `dcl_*` and the version are statements of their own).
pub const INSTRUCTIONS: &[OpInfo] = &[
    op("add", Op::Add, 2, 1),
    op("dp3", Op::Dp3, 2, 1),
    op("dp4", Op::Dp4, 2, 1),
    op("dst", Op::Dst, 2, 1),
    scalar("exp", Op::Exp, 10),
    scalar("expp", Op::Expp, 1),
    op("frc", Op::Frc, 1, 3),
    op("lit", Op::Lit, 1, 1),
    scalar("log", Op::Log, 10),
    scalar("logp", Op::Logp, 1),
    matrix("m3x2", Op::M3x2, 2),
    matrix("m3x3", Op::M3x3, 3),
    matrix("m3x4", Op::M3x4, 4),
    matrix("m4x3", Op::M4x3, 3),
    matrix("m4x4", Op::M4x4, 4),
    op("mad", Op::Mad, 3, 1),
    op("max", Op::Max, 2, 1),
    op("min", Op::Min, 2, 1),
    op("mov", Op::Mov, 1, 1),
    op("mul", Op::Mul, 2, 1),
    op("nop", Op::Nop, 0, 1),
    scalar("rcp", Op::Rcp, 1),
    scalar("rsq", Op::Rsq, 1),
    op("sge", Op::Sge, 2, 1),
    op("slt", Op::Slt, 2, 1),
    op("sub", Op::Sub, 2, 1),
];

/// The table row of mnemonic `name` (lower case), if it is an instruction.
pub fn lookup(name: &str) -> Option<&'static OpInfo> {
    INSTRUCTIONS.iter().find(|i| i.name == name)
}

/// The table row of `op`.
pub fn info(op: Op) -> &'static OpInfo {
    INSTRUCTIONS
        .iter()
        .find(|i| i.op == op)
        .unwrap_or(&INSTRUCTIONS[0])
}

/// vs_1_1's instruction-slot limit.
pub const MAX_SLOTS: u32 = 128;
/// Constant registers c0..c95.
pub const CONSTANTS: u16 = 96;
/// Temporary registers r0..r11.
pub const TEMPS: u16 = 12;
/// Input registers v0..v15.
pub const INPUTS: u16 = 16;
/// Texture-coordinate outputs oT0..oT7.
pub const TEXCOORDS: u16 = 8;
