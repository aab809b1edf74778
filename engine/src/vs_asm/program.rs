//! The parsed form of a vs_1_1 program: registers, operands, instructions, declarations.

use super::isa::Op;

/// A register file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RegFile {
    /// `r#`, temporaries (read and write).
    Temp,
    /// `v#`, vertex inputs (read only).
    Input,
    /// `c#`, float constants (read only; `def` or the host sets them).
    Const,
    /// `a0`, the address register (`mov a0.x` only).
    Addr,
    /// `oPos`, the clip-space position.
    Pos,
    /// `oD0` / `oD1`, the diffuse and specular colours.
    Color,
    /// `oT0`..`oT7`, texture coordinates.
    Tex,
    /// `oFog`, the fog factor (scalar).
    Fog,
    /// `oPts`, the point size (scalar).
    PointSize,
}

impl RegFile {
    /// Whether it is an output register (`o*`).
    pub fn is_output(self) -> bool {
        matches!(
            self,
            RegFile::Pos | RegFile::Color | RegFile::Tex | RegFile::Fog | RegFile::PointSize
        )
    }
}

/// A destination operand: register and write mask (bit 0 x .. bit 3 w).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dst {
    /// The register file.
    pub file: RegFile,
    /// The register number.
    pub index: u16,
    /// The components written.
    pub mask: u8,
}

/// A source operand: register (or `c[a0.x + n]`), swizzle and negation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Src {
    /// The register file.
    pub file: RegFile,
    /// The register number (for a relative constant: the offset `n`).
    pub index: u16,
    /// `c[a0.x + n]`: the index is a0.x + `index`.
    pub relative: bool,
    /// The component each of x, y, z, w reads (0..=3).
    pub swizzle: [u8; 4],
    /// `-src`.
    pub negate: bool,
}

/// One instruction, with where it is in the text.
#[derive(Clone, Debug, PartialEq)]
pub struct Instr {
    /// The operation.
    pub op: Op,
    /// The destination (`None` for `nop`).
    pub dst: Option<Dst>,
    /// The sources.
    pub src: Vec<Src>,
    /// 1-based line.
    pub line: u32,
}

/// `dcl_*` usages (D3DDECLUSAGE).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Usage {
    /// `dcl_position`.
    Position,
    /// `dcl_blendweight`.
    BlendWeight,
    /// `dcl_blendindices`.
    BlendIndices,
    /// `dcl_normal`.
    Normal,
    /// `dcl_psize`.
    PointSize,
    /// `dcl_texcoord`.
    Texcoord,
    /// `dcl_tangent`.
    Tangent,
    /// `dcl_binormal`.
    Binormal,
    /// `dcl_color`.
    Color,
    /// `dcl_fog`.
    Fog,
}

/// Every usage and its `dcl_` name (the parser and the docs read this table).
pub const USAGES: &[(&str, Usage)] = &[
    ("position", Usage::Position),
    ("blendweight", Usage::BlendWeight),
    ("blendindices", Usage::BlendIndices),
    ("normal", Usage::Normal),
    ("psize", Usage::PointSize),
    ("texcoord", Usage::Texcoord),
    ("tangent", Usage::Tangent),
    ("binormal", Usage::Binormal),
    ("color", Usage::Color),
    ("fog", Usage::Fog),
];

/// A `dcl_usageN vK` declaration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decl {
    /// The usage.
    pub usage: Usage,
    /// Its index (`dcl_texcoord1`: 1).
    pub usage_index: u8,
    /// The input register `v#`.
    pub register: u16,
}

/// Which form the program has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    /// `vs_1_1`: inputs declared with `dcl_*`.
    Vs11,
    /// `vs.1.1` (DirectX 8): no `dcl`; the inputs are bound by a declaration given with
    /// the program.
    Dx8,
}

/// A parsed and checked vs_1_1 program.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexProgram {
    /// Its form.
    pub version: Version,
    /// `def c#, x, y, z, w` constants.
    pub defs: Vec<(u16, [f32; 4])>,
    /// Input declarations (empty in the DX8 form).
    pub decls: Vec<Decl>,
    /// The instructions, in order.
    pub instrs: Vec<Instr>,
    /// Instruction slots used (macros as their expansion).
    pub slots: u32,
}

impl VertexProgram {
    /// The stream input register `v{k}` reads (usage and index): its `dcl_` (vs_1_1), the
    /// declaration given with a DirectX 8 program, or without one the fixed-function FVF
    /// order (v0 position, v3 normal, v5 diffuse, v6 specular, v7 texcoord0); `None`: not
    /// declared (it reads D3D9's default (0, 0, 0, 1)).
    pub fn input_usage(&self, k: u16) -> Option<(Usage, u8)> {
        if self.version == Version::Dx8 && self.decls.is_empty() {
            return match k {
                0 => Some((Usage::Position, 0)),
                3 => Some((Usage::Normal, 0)),
                5 => Some((Usage::Color, 0)),
                6 => Some((Usage::Color, 1)),
                7 => Some((Usage::Texcoord, 0)),
                _ => None,
            };
        }
        self.decls
            .iter()
            .find(|d| d.register == k)
            .map(|d| (d.usage, d.usage_index))
    }

    /// Whether it writes any component of `file` register `index`.
    pub fn writes(&self, file: RegFile, index: u16) -> bool {
        self.instrs
            .iter()
            .filter_map(|i| i.dst)
            .any(|d| d.file == file && d.index == index)
    }
}
