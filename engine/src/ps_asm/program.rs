//! The parsed form of a ps_1_x program: version, registers, operands and instructions.

use super::isa::Op;

/// A pixel shader version.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PsVersion {
    /// ps_1_1.
    Ps11,
    /// ps_1_2.
    Ps12,
    /// ps_1_3.
    Ps13,
    /// ps_1_4 (one or two phases).
    Ps14,
}

impl PsVersion {
    /// Its bit in [`super::isa::OpInfo::versions`].
    pub fn bit(self) -> u8 {
        1 << self as u8
    }

    /// Temporaries r0..: 2 in 1_1-1_3, 6 in 1_4.
    pub fn temps(self) -> u8 {
        if self == PsVersion::Ps14 {
            6
        } else {
            2
        }
    }

    /// Texture registers t0..: 4 in 1_1-1_3, 6 in 1_4.
    pub fn textures(self) -> u8 {
        if self == PsVersion::Ps14 {
            6
        } else {
            4
        }
    }

    /// Texture-address slots per program (1_1-1_3) or per phase (1_4).
    pub fn tex_slots(self) -> u32 {
        u32::from(self.textures())
    }

    /// The version's name (`ps_1_4`).
    pub fn name(self) -> &'static str {
        ["ps_1_1", "ps_1_2", "ps_1_3", "ps_1_4"][self as usize]
    }
}

/// A register file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PsFile {
    /// `c#`, constants (clamped to [-1, 1]).
    Const,
    /// `r#`, temporaries (r0 is the output colour).
    Temp,
    /// `t#`: in 1_1-1_3 the texture registers (a texture instruction fills them, then they
    /// behave as temporaries); in 1_4 the read-only texture coordinates.
    Texture,
    /// `v0` diffuse, `v1` specular (in 1_4 readable in the last phase only).
    Color,
}

/// A source modifier (applied before the negation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SrcMod {
    /// None.
    None,
    /// `1-s`.
    Complement,
    /// `s_bias`: s - 0.5.
    Bias,
    /// `s_bx2`: 2 (s - 0.5).
    Bx2,
    /// `s_x2` (1_4): 2 s.
    X2,
    /// `s_dz` / `s_db` (1_4 texld, texcrd): (x / z, y / z, z / z, 1).
    Dz,
    /// `s_dw` / `s_da` (1_4 texld, texcrd): divided by w.
    Dw,
}

/// A source operand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PsSrc {
    /// The register file.
    pub file: PsFile,
    /// The register number.
    pub index: u8,
    /// The component each of r, g, b, a reads (0..=3).
    pub swizzle: [u8; 4],
    /// The modifier.
    pub modifier: SrcMod,
    /// `-s` (after the modifier).
    pub negate: bool,
}

/// A destination operand with its instruction modifier.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PsDst {
    /// The register file (`r` or, in 1_1-1_3, `t`).
    pub file: PsFile,
    /// The register number.
    pub index: u8,
    /// Components written (bit 0 r .. bit 3 a).
    pub mask: u8,
    /// The result's scale, as a power of two: -3 (`_d8`) ..= 3 (`_x8`).
    pub shift: i8,
    /// `_sat`: the result clamped to [0, 1].
    pub saturate: bool,
}

/// One instruction, with where it is in the text.
#[derive(Clone, Debug, PartialEq)]
pub struct PsInstr {
    /// The operation.
    pub op: Op,
    /// The destination (`None` for `nop`).
    pub dst: Option<PsDst>,
    /// The sources.
    pub src: Vec<PsSrc>,
    /// Co-issued with the instruction before it (`+`): both read the registers as they were
    /// before the pair.
    pub coissue: bool,
    /// The 1_4 phase (0 before `phase`, 1 after; 0 in other versions).
    pub phase: u8,
    /// 1-based line.
    pub line: u32,
}

/// An assembled ps_1_x program.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelProgram {
    /// The version.
    pub version: PsVersion,
    /// `def c#, r, g, b, a` as written (clamped to [-1, 1] when read).
    pub defs: Vec<(u8, [f32; 4])>,
    /// The instructions in order.
    pub instrs: Vec<PsInstr>,
    /// Whether a 1_4 program has a `phase` (two phases).
    pub phased: bool,
}

impl PixelProgram {
    /// Texture stages the program reads (coordinates or samples): one past the highest.
    pub fn stage_count(&self) -> u8 {
        let mut n = 0;
        for i in &self.instrs {
            // a texture instruction's stage is its destination's number (texkill's when it
            // tests a coordinate t#), and so is bem's (it reads that stage's BUMPENVMAT);
            // texcrd's and texdepth's destinations are only temporaries
            let names_stage = |d: &PsDst| match i.op {
                Op::Texcrd | Op::Texdepth => false,
                Op::Texkill => d.file == PsFile::Texture,
                Op::Bem => true,
                op => is_texture_op(op),
            };
            let stage = i.dst.filter(names_stage).map(|d| d.index);
            let coords = i
                .src
                .iter()
                .filter(|s| s.file == PsFile::Texture)
                .map(|s| s.index);
            for k in stage.into_iter().chain(coords) {
                n = n.max(k + 1);
            }
        }
        n
    }

    /// Bit s: the program samples stage s's texture.
    pub fn sampled_stages(&self) -> u8 {
        self.instrs
            .iter()
            .filter(|i| samples(i.op))
            .filter_map(|i| i.dst)
            .fold(0, |b, d| b | 1 << d.index)
    }

    /// Whether the program writes the depth (`texdepth`, `texm3x2depth`).
    pub fn writes_depth(&self) -> bool {
        self.instrs
            .iter()
            .any(|i| matches!(i.op, Op::Texdepth | Op::Texm3x2depth))
    }

    /// Whether the program discards pixels (`texkill`).
    pub fn kills(&self) -> bool {
        self.instrs.iter().any(|i| i.op == Op::Texkill)
    }
}

/// Whether `op` is a texture-address instruction.
pub fn is_texture_op(op: Op) -> bool {
    super::isa::INSTRUCTIONS
        .iter()
        .any(|i| i.op == op && i.tex_slots > 0)
}

/// Whether `op` samples its destination's stage.
pub fn samples(op: Op) -> bool {
    matches!(
        op,
        Op::Tex
            | Op::Texbem
            | Op::Texbeml
            | Op::Texdp3tex
            | Op::Texld
            | Op::Texm3x2tex
            | Op::Texm3x3spec
            | Op::Texm3x3tex
            | Op::Texm3x3vspec
            | Op::Texreg2ar
            | Op::Texreg2gb
            | Op::Texreg2rgb
    )
}
