//! vs_1_1 vertex shader assembly, the language the seed tables and Ripple.vsh is written
//! in: [`assemble`] parses and checks the text into a [`VertexProgram`] (every error names
//! `file:line:column`, the token and the rule). `reference::vs_interp` runs a program in
//! f64. Game-facing (no wgpu types).
//!
//! Accepted: `vs_1_1` (inputs declared with `dcl_*`) or the DirectX 8 form `vs.1.1`
//! (no `dcl`; the inputs are bound by a declaration given with the program); `def c#, x, y,
//! z, w`; every instruction of [`isa::INSTRUCTIONS`] including the macros; write masks,
//! swizzles (1 to 4 components, the last repeating), negation, `c[a0.x + n]`; comments `;`
//! and `//`.

pub mod bindings;
mod check;
pub mod isa;
pub(crate) mod parse;
pub mod program;
pub mod wgsl;
mod wgsl_constants;

pub use program::{Decl, Dst, Instr, RegFile, Src, Usage, Version, VertexProgram};

use parse::{At, Statement};

/// A vs_1_1 text the assembler refuses: where, the token and the rule it breaks.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}:{column}: `{token}`: {rule}")]
pub struct AsmError {
    /// The file (or the name given for a string).
    pub file: String,
    /// 1-based line.
    pub line: u32,
    /// 1-based column of the token.
    pub column: u32,
    /// The offending token.
    pub token: String,
    /// The rule it breaks.
    pub rule: String,
}

/// A registered vs_1_1 program as the f64 interpreter runs it: the program, the host's
/// constants and the engine's bindings.
#[derive(Clone, Debug, PartialEq)]
pub struct VsAsm {
    /// The assembled program.
    pub program: VertexProgram,
    /// The host's constants (before the program's `def`s).
    pub constants: [[f32; 4]; isa::CONSTANTS as usize],
    /// The engine's bindings.
    pub bindings: wgsl::VsBindings,
    /// The layout of an entity's constant block (`ShaderConstants`): the register of each
    /// slot.
    pub entity_registers: Vec<u16>,
}

impl VsAsm {
    /// The program with its host constants and bindings, and the entity block's layout.
    pub fn new(
        program: VertexProgram,
        constants: [[f32; 4]; isa::CONSTANTS as usize],
        bindings: wgsl::VsBindings,
    ) -> Self {
        let entity_registers = wgsl_constants::entity_registers(&program, &bindings);
        Self {
            program,
            constants,
            bindings,
            entity_registers,
        }
    }

    /// The constant file one entity's draw sees, in f64: the host's values, the entity's
    /// `ShaderConstants` over them, the bindings over those, the `def`s over everything
    /// (see `bindings`).
    pub fn constant_file(
        &self,
        entity: Option<&crate::ShaderConstants>,
        values: &bindings::BoundValues,
    ) -> [[f64; 4]; isa::CONSTANTS as usize] {
        let mut c = self.constants.map(|v| v.map(f64::from));
        for (r, v) in entity.into_iter().flat_map(|e| e.iter()) {
            c[r as usize] = v.map(f64::from);
        }
        for (_, b, n) in self.bindings.ranges() {
            for k in 0..b.rows() {
                let row = values.row(b, k);
                let reg = &mut c[(n + k) as usize];
                match b {
                    bindings::Bound::Time => reg[0] = row[0],
                    _ => *reg = row,
                }
            }
        }
        crate::reference::vs_interp::with_defs(&self.program, &c)
    }

    /// The block of `entity`'s constants as the GPU reads it (`vs_constants`): the entity's
    /// value or the host's for each register of [`VsAsm::entity_registers`].
    pub fn entity_block(&self, entity: &crate::ShaderConstants) -> Vec<[f32; 4]> {
        self.entity_registers
            .iter()
            .map(|&r| entity.get(r).unwrap_or(self.constants[r as usize]))
            .collect()
    }
}

/// A vertex-assembly program the library refuses: its text, or (an engine bug) its WGSL.
#[derive(Debug, thiserror::Error)]
pub enum VsProgramError {
    /// The text breaks a rule.
    #[error(transparent)]
    Assembly(#[from] AsmError),
    /// The translation failed naga validation.
    #[error(transparent)]
    Shader(#[from] crate::error::ShaderError),
    /// The bindings or the host constants are refused.
    #[error("{0}")]
    Constants(String),
}

/// Most bytes of program text read (a vs_1_1 program of 128 slots is a few kilobytes).
pub const MAX_TEXT: usize = 1 << 20;

/// Parses and checks vs_1_1 `text` (named `file` in errors).
pub fn assemble(text: &str, file: &str) -> Result<VertexProgram, AsmError> {
    let fail = |line: u32, column: u32, token: &str, rule: String| AsmError {
        file: file.to_string(),
        line,
        column,
        token: token.to_string(),
        rule,
    };
    if text.len() > MAX_TEXT {
        return Err(fail(
            1,
            1,
            "",
            format!("the program is over {MAX_TEXT} bytes"),
        ));
    }
    let mut version = None;
    let mut program = VertexProgram {
        version: Version::Vs11,
        defs: Vec::new(),
        decls: Vec::new(),
        instrs: Vec::new(),
        slots: 0,
    };
    let mut written = [0u8; isa::TEMPS as usize];
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    for (n, line) in text.lines().enumerate() {
        let at = At {
            file,
            line: n as u32 + 1,
        };
        let Some(statement) = parse::parse_line(line, &at)? else {
            continue;
        };
        let code = parse::strip_comment(line);
        let column = code.len() - code.trim_start().len() + 1;
        let token = code.split_whitespace().next().unwrap_or("");
        let here = |rule: String| fail(at.line, column as u32, token, rule);
        match (statement, version) {
            (Statement::Version(v), None) => {
                version = Some(v);
                program.version = v;
            }
            (Statement::Version(_), Some(_)) => return Err(here("a second version line".into())),
            (_, None) => {
                return Err(here(
                    "the program starts with its version, vs_1_1 (or vs.1.1)".into(),
                ))
            }
            (Statement::Def(index, v), Some(_)) => {
                if index >= isa::CONSTANTS {
                    return Err(here(format!(
                        "there are {} constants (c0..=c95)",
                        isa::CONSTANTS
                    )));
                }
                program.defs.push((index, v));
            }
            (Statement::Decl(d), Some(v)) => {
                if v == Version::Dx8 {
                    return Err(here("the vs.1.1 (DirectX 8) form declares no dcl_: its inputs come with the program".into()));
                }
                if !program.instrs.is_empty() {
                    return Err(here("dcl_ comes before the first instruction".into()));
                }
                if d.register >= isa::INPUTS {
                    return Err(here("there are 16 inputs (v0..=v15)".into()));
                }
                program.decls.push(d);
            }
            (Statement::Instr { info, dst, src }, Some(v)) => {
                let undeclared = src.iter().find(|s| {
                    s.file == RegFile::Input
                        && v == Version::Vs11
                        && !program.decls.iter().any(|d| d.register == s.index)
                });
                if let Some(s) = undeclared {
                    return Err(here(format!(
                        "reads v{} without a dcl_ for it (vs_1_1 declares its inputs)",
                        s.index
                    )));
                }
                if let Some(d) = &dst {
                    check::check_instr(info, d, &src, &mut written).map_err(here)?;
                }
                program.slots += u32::from(info.slots);
                if program.slots > isa::MAX_SLOTS {
                    return Err(here(format!(
                        "the program takes {} instruction slots, over vs_1_1's {}",
                        program.slots,
                        isa::MAX_SLOTS
                    )));
                }
                program.instrs.push(Instr {
                    op: info.op,
                    dst,
                    src,
                    line: at.line,
                });
            }
        }
    }
    if version.is_none() {
        return Err(fail(1, 1, "", "no version line (vs_1_1)".into()));
    }
    Ok(program)
}

/// Parses a DirectX 8 vertex declaration given with a `vs.1.1` program: one `dcl_usageN
/// vK` line per input register (comments allowed), the same syntax as vs_1_1's `dcl_`
/// (named `file` in errors).
pub fn parse_declaration(text: &str, file: &str) -> Result<Vec<Decl>, AsmError> {
    let mut out: Vec<Decl> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let at = At {
            file,
            line: n as u32 + 1,
        };
        let code = parse::strip_comment(line);
        let column = (code.len() - code.trim_start().len() + 1) as u32;
        let token = code.split_whitespace().next().unwrap_or("");
        let fail = |rule: String| AsmError {
            file: file.to_string(),
            line: at.line,
            column,
            token: token.to_string(),
            rule,
        };
        match parse::parse_line(line, &at)? {
            None => {}
            Some(Statement::Decl(d)) if d.register >= isa::INPUTS => {
                return Err(fail("there are 16 inputs (v0..=v15)".into()))
            }
            Some(Statement::Decl(d)) if out.iter().any(|o| o.register == d.register) => {
                return Err(fail(format!("v{} is declared twice", d.register)))
            }
            Some(Statement::Decl(d)) => out.push(d),
            Some(_) => return Err(fail("a declaration holds dcl_ lines only".into())),
        }
    }
    Ok(out)
}

/// [`assemble`] a DirectX 8 `vs.1.1` program with its vertex `declaration` (its inputs'
/// usages, [`parse_declaration`]): every input register the program reads must be
/// declared. An empty declaration keeps the fixed-function FVF order
/// ([`VertexProgram::input_usage`]); a `vs_1_1` program declares its own inputs and takes
/// none.
pub fn assemble_declared(
    text: &str,
    file: &str,
    declaration: &[Decl],
) -> Result<VertexProgram, AsmError> {
    let mut program = assemble(text, file)?;
    if declaration.is_empty() {
        return Ok(program);
    }
    let fail = |line: u32, token: String, rule: String| AsmError {
        file: file.to_string(),
        line,
        column: 1,
        token,
        rule,
    };
    if program.version == Version::Vs11 {
        return Err(fail(
            1,
            "vs_1_1".into(),
            "a vs_1_1 program declares its inputs with dcl_: a declaration goes with the \
             vs.1.1 (DirectX 8) form"
                .into(),
        ));
    }
    for instr in &program.instrs {
        let read = instr.src.iter().find(|s| {
            s.file == RegFile::Input && !declaration.iter().any(|d| d.register == s.index)
        });
        if let Some(s) = read {
            return Err(fail(
                instr.line,
                format!("v{}", s.index),
                format!("reads v{} that the declaration does not bind", s.index),
            ));
        }
    }
    program.decls = declaration.to_vec();
    Ok(program)
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod wine_tests;
