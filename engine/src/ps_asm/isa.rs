//! The ps_1_x instruction set as one table ([`INSTRUCTIONS`]): each instruction's name,
//! operands, kind (arithmetic or texture address), the versions that have it and the slots
//! it takes, as the seed's tables list them. The parser, the checker and the slot counts
//! read this table; the interpreter and the translator match on its [`Op`].

/// A ps_1_x operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    /// `add d, a, b`: a + b.
    Add,
    /// `bem d.rg, a, b` (1_4 phase 1): a.rg + BUMPENVMAT(stage d) b.rg.
    Bem,
    /// `cmp d, a, b, c` (1_2+): a >= 0 ? b : c per component.
    Cmp,
    /// `cnd d, a, b, c`: a > 0.5 ? b : c (1_1-1_3: one compare of r0.a; 1_4 per component).
    Cnd,
    /// `dp3 d, a, b`: a.rgb . b.rgb replicated.
    Dp3,
    /// `dp4 d, a, b` (1_2+): a . b replicated.
    Dp4,
    /// `lrp d, a, b, c`: a b + (1 - a) c.
    Lrp,
    /// `mad d, a, b, c`: a b + c.
    Mad,
    /// `mov d, a`.
    Mov,
    /// `mul d, a, b`.
    Mul,
    /// `nop`.
    Nop,
    /// `sub d, a, b`: a - b.
    Sub,
    /// `tex tN`: stage N's texel at tN's coordinate (PROJECTED applies).
    Tex,
    /// `texbem tN, tM`: stage N's texel at tN's coordinate moved by BUMPENVMAT(N) tM.rg.
    Texbem,
    /// `texbeml tN, tM`: texbem, scaled by saturate(tM.b LSCALE(N) + LOFFSET(N)).
    Texbeml,
    /// `texcoord tN`: tN's coordinate (u, v, w, 1) clamped to [0, 1].
    Texcoord,
    /// `texcrd rN, tM` (1_4): tM's coordinate, not clamped (`_dz`/`_dw` divide).
    Texcrd,
    /// `texdepth r5` (1_4 phase 2): the depth r5.r / r5.g (1 where g is 0).
    Texdepth,
    /// `texdp3 tN, tM` (1_2+): tN's coordinate . tM.rgb replicated.
    Texdp3,
    /// `texdp3tex tN, tM` (1_2+): stage N's texel at (tN . tM.rgb, 0).
    Texdp3tex,
    /// `texkill s`: the pixel is discarded when any of s.xyz is negative (1_1-1_3: tN's
    /// coordinate; 1_4: a temporary's value or a coordinate).
    Texkill,
    /// `texld rN, s` (1_4): stage N's texel at s (a coordinate, or in phase 2 a temporary).
    Texld,
    /// `texm3x2depth tN, tM` (1_3): the depth (tN-1 . tM) / (tN . tM) (1 where the
    /// divisor is 0).
    Texm3x2depth,
    /// `texm3x2pad tN, tM`: the u of the next row's texm3x2tex / texm3x2depth.
    Texm3x2pad,
    /// `texm3x2tex tN, tM`: stage N's texel at (tN-1 . tM, tN . tM).
    Texm3x2tex,
    /// `texm3x3 tN, tM` (1_2+): (tN-2 . tM, tN-1 . tM, tN . tM, 1) as a colour.
    Texm3x3,
    /// `texm3x3pad tN, tM`: a row of the texm3x3* that follows.
    Texm3x3pad,
    /// `texm3x3spec tN, tM, c#`: stage N's texel at the reflection of eye ray c# about the
    /// normal the three rows give.
    Texm3x3spec,
    /// `texm3x3tex tN, tM`: stage N's texel at the three rows' vector.
    Texm3x3tex,
    /// `texm3x3vspec tN, tM`: texm3x3spec with the eye ray in the rows' fourth components.
    Texm3x3vspec,
    /// `texreg2ar tN, tM`: stage N's texel at (tM.a, tM.r).
    Texreg2ar,
    /// `texreg2gb tN, tM`: stage N's texel at (tM.g, tM.b).
    Texreg2gb,
    /// `texreg2rgb tN, tM` (1_2+): stage N's texel at (tM.r, tM.g, tM.b).
    Texreg2rgb,
}

/// The version bits of [`OpInfo::versions`].
pub const V11: u8 = 1;
/// ps_1_2.
pub const V12: u8 = 2;
/// ps_1_3.
pub const V13: u8 = 4;
/// ps_1_4.
pub const V14: u8 = 8;
const ALL: u8 = V11 | V12 | V13 | V14;
const LEGACY: u8 = V11 | V12 | V13;

/// What an instruction's operands are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// Arithmetic: a destination and `sources` sources of any readable register.
    Arith,
    /// A 1_1-1_3 texture instruction on its destination tN alone (`tex`, `texcoord`,
    /// `texkill`).
    TexOnly,
    /// A 1_1-1_3 texture instruction `tN, tM` (tM written by an earlier texture
    /// instruction, M < N); `texm3x3spec` adds a constant.
    TexFrom,
    /// A 1_4 texture instruction with a destination and a source (`texld`, `texcrd`).
    Tex14,
    /// A 1_4 texture instruction on one register (`texkill`, `texdepth`).
    Tex14One,
}

/// One row of the instruction table.
#[derive(Clone, Copy, Debug)]
pub struct OpInfo {
    /// The mnemonic.
    pub name: &'static str,
    /// The operation.
    pub op: Op,
    /// Its operand form.
    pub form: Form,
    /// Source operands after the destination.
    pub sources: u8,
    /// The versions that have it ([`V11`] | ...).
    pub versions: u8,
    /// Arithmetic slots it takes.
    pub arith_slots: u8,
    /// Texture-address slots it takes.
    pub tex_slots: u8,
}

const fn arith(name: &'static str, op: Op, sources: u8, versions: u8) -> OpInfo {
    OpInfo {
        name,
        op,
        form: Form::Arith,
        sources,
        versions,
        arith_slots: 1,
        tex_slots: 0,
    }
}

const fn tex(name: &'static str, op: Op, form: Form, sources: u8, versions: u8) -> OpInfo {
    OpInfo {
        name,
        op,
        form,
        sources,
        versions,
        arith_slots: 0,
        tex_slots: 1,
    }
}

/// Every ps_1_x instruction (`def`, `phase` and the version are statements of their own).
/// `texkill` has a row per form (1_1-1_3 and 1_4): the parser picks by version.
pub const INSTRUCTIONS: &[OpInfo] = &[
    arith("add", Op::Add, 2, ALL),
    OpInfo {
        arith_slots: 2,
        ..arith("bem", Op::Bem, 2, V14)
    },
    arith("cmp", Op::Cmp, 3, V12 | V13 | V14),
    arith("cnd", Op::Cnd, 3, ALL),
    arith("dp3", Op::Dp3, 2, ALL),
    arith("dp4", Op::Dp4, 2, V12 | V13 | V14),
    arith("lrp", Op::Lrp, 3, ALL),
    arith("mad", Op::Mad, 3, ALL),
    arith("mov", Op::Mov, 1, ALL),
    arith("mul", Op::Mul, 2, ALL),
    OpInfo {
        arith_slots: 0,
        ..arith("nop", Op::Nop, 0, ALL)
    },
    arith("sub", Op::Sub, 2, ALL),
    tex("tex", Op::Tex, Form::TexOnly, 0, LEGACY),
    tex("texbem", Op::Texbem, Form::TexFrom, 1, LEGACY),
    OpInfo {
        arith_slots: 1,
        ..tex("texbeml", Op::Texbeml, Form::TexFrom, 1, LEGACY)
    },
    tex("texcoord", Op::Texcoord, Form::TexOnly, 0, LEGACY),
    tex("texcrd", Op::Texcrd, Form::Tex14, 1, V14),
    tex("texdepth", Op::Texdepth, Form::Tex14One, 0, V14),
    tex("texdp3", Op::Texdp3, Form::TexFrom, 1, V12 | V13),
    tex("texdp3tex", Op::Texdp3tex, Form::TexFrom, 1, V12 | V13),
    tex("texkill", Op::Texkill, Form::TexOnly, 0, LEGACY),
    tex("texkill", Op::Texkill, Form::Tex14One, 0, V14),
    tex("texld", Op::Texld, Form::Tex14, 1, V14),
    tex("texm3x2depth", Op::Texm3x2depth, Form::TexFrom, 1, V13),
    tex("texm3x2pad", Op::Texm3x2pad, Form::TexFrom, 1, LEGACY),
    tex("texm3x2tex", Op::Texm3x2tex, Form::TexFrom, 1, LEGACY),
    tex("texm3x3", Op::Texm3x3, Form::TexFrom, 1, V12 | V13),
    tex("texm3x3pad", Op::Texm3x3pad, Form::TexFrom, 1, LEGACY),
    tex("texm3x3spec", Op::Texm3x3spec, Form::TexFrom, 2, LEGACY),
    tex("texm3x3tex", Op::Texm3x3tex, Form::TexFrom, 1, LEGACY),
    tex("texm3x3vspec", Op::Texm3x3vspec, Form::TexFrom, 1, LEGACY),
    tex("texreg2ar", Op::Texreg2ar, Form::TexFrom, 1, LEGACY),
    tex("texreg2gb", Op::Texreg2gb, Form::TexFrom, 1, LEGACY),
    tex("texreg2rgb", Op::Texreg2rgb, Form::TexFrom, 1, V12 | V13),
];

/// The table row of mnemonic `name` (lower case) in `version` (a bit), if any; else the
/// first row of that name (the checker then names the versions that have it).
pub fn lookup(name: &str, version: u8) -> Option<&'static OpInfo> {
    let mut rows = INSTRUCTIONS.iter().filter(|i| i.name == name);
    let first = rows.clone().next();
    rows.find(|i| i.versions & version != 0).or(first)
}

/// The versions' names for a version mask.
pub fn version_names(mask: u8) -> String {
    let names = ["ps_1_1", "ps_1_2", "ps_1_3", "ps_1_4"];
    (0..4)
        .filter(|k| mask & (1 << k) != 0)
        .map(|k| names[k])
        .collect::<Vec<_>>()
        .join(", ")
}

/// Constant registers c0..c7 (every 1_x version).
pub const CONSTANTS: u8 = 8;
/// Arithmetic slots per program (1_1-1_3) or per phase (1_4).
pub const ARITH_SLOTS: u32 = 8;
/// PixelShader1xMaxValue: every instruction's result (a register written, texture
/// instructions included) is clamped to [-MAX_VALUE, MAX_VALUE] = +-2^60. D3D9 requires at
/// least 1 (the hardware of the day gave 1 to 8; wined3d reports FLT_MAX and does not
/// clamp). 2^60 is far beyond any colour, yet every ps_1_x operation on operands within it
/// stays finite in f32 (the largest, a dp4 of two _x2 sources with _x8, reaches 2^127), so
/// no inf or NaN can arise inside a program. Constants are clamped to [-1, 1].
pub const MAX_VALUE: f32 = (1u64 << 60) as f32;
