//! ps_1_1, ps_1_2, ps_1_3 and ps_1_4 pixel shader assembly, the seed's pixel half:
//! [`assemble`] parses and checks the text into a [`PixelProgram`] (every error names
//! `file:line:column`, the token and the rule, as the vertex assembler's). The f64
//! interpreter is `reference::ps_interp`; the WGSL translation [`wgsl`]. Game-facing (no
//! wgpu types).
//!
//! Semantics, as Wine's tests show them (`dlls/d3d9/tests/visual.c`):
//! - constants, `def` included, are clamped to [-1, 1] (`constant_clamp_ps_test`);
//!   temporaries are not clamped to [-1, 1]: they hold +-2^60 ([`isa::MAX_VALUE`],
//!   PixelShader1xMaxValue; `test_color_clamping`'s 1 + 1 then x 0.25 gives 0x7f);
//! - `texcoord` clamps to [0, 1], `texcrd` does not; `texkill` tests x, y and z;
//! - cnd compares r0.a once in 1_1-1_3 and per component in 1_4 (`cnd_test`);
//! - texbem reads its destination stage's BUMPENVMAT; the output r0 saturates, then the
//!   fixed-function fog applies.

mod check;
pub mod isa;
mod parse;
pub mod program;
pub mod wgsl;

pub use program::{PixelProgram, PsDst, PsFile, PsInstr, PsSrc, PsVersion, SrcMod};

use crate::vs_asm::AsmError;
use parse::{At, Statement};

/// A registered ps_1_x program: the program and the host's constants c0..c7 (as set, before
/// the `def`s and the clamp).
#[derive(Clone, Debug, PartialEq)]
pub struct PsAsm {
    /// The assembled program.
    pub program: PixelProgram,
    /// The host's constants.
    pub constants: [[f32; 4]; isa::CONSTANTS as usize],
}

impl PsAsm {
    /// The constant file a draw sees: the host's values, the entity's pixel registers
    /// (`ShaderConstants::set_pixel`) over them, the `def`s over those, each clamped to
    /// [-1, 1] (as the WGSL reads them).
    pub fn constant_file(
        &self,
        entity: Option<&crate::ShaderConstants>,
    ) -> [[f64; 4]; isa::CONSTANTS as usize] {
        let mut c = self.constants;
        for (r, v) in entity.into_iter().flat_map(|e| e.iter_pixel()) {
            c[r as usize] = v;
        }
        for (r, v) in &self.program.defs {
            c[*r as usize] = *v;
        }
        c.map(|v| v.map(|x| f64::from(x).clamp(-1.0, 1.0)))
    }

    /// The pixel part of `entity`'s constant block as the GPU reads it (after the vertex
    /// part in `vs_constants`): c0..c7, the entity's value or the host's, unclamped (the
    /// shader clamps; registers the program `def`s are not read).
    pub fn entity_block(&self, entity: &crate::ShaderConstants) -> Vec<[f32; 4]> {
        (0..isa::CONSTANTS)
            .map(|r| {
                entity
                    .get_pixel(u16::from(r))
                    .unwrap_or(self.constants[r as usize])
            })
            .collect()
    }
}

/// Most bytes of program text read.
pub const MAX_TEXT: usize = 1 << 20;

/// Parses and checks ps_1_x `text` (named `file` in errors).
pub fn assemble(text: &str, file: &str) -> Result<PixelProgram, AsmError> {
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
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let phased = text
        .lines()
        .any(|l| parse::strip_comment(l).trim().eq_ignore_ascii_case("phase"));
    let mut program = PixelProgram {
        version: PsVersion::Ps11,
        defs: Vec::new(),
        instrs: Vec::new(),
        phased,
    };
    let mut checker: Option<check::Checker> = None;
    let mut last_line = 1;
    for (n, line) in text.lines().enumerate() {
        let at = At {
            file,
            line: n as u32 + 1,
        };
        let version = checker.as_ref().map(|_| program.version);
        let Some(statement) = parse::parse_line(line, &at, version)? else {
            continue;
        };
        last_line = at.line;
        let code = parse::strip_comment(line);
        let column = code.len() - code.trim_start().len() + 1;
        let token = code.split_whitespace().next().unwrap_or("");
        let here = |rule: String| fail(at.line, column as u32, token, rule);
        let Some(check) = checker.as_mut() else {
            let Statement::Version(v) = statement else {
                return Err(here(
                    "the program starts with its version (ps_1_1 .. ps_1_4)".into(),
                ));
            };
            program.version = v;
            checker = Some(check::Checker::new(v, phased));
            continue;
        };
        match statement {
            Statement::Version(_) => return Err(here("a second version line".into())),
            Statement::Def(index, v) => {
                if index >= isa::CONSTANTS {
                    return Err(here("there are 8 constants (c0..c7)".into()));
                }
                if !program.instrs.is_empty() || check.phase > 0 {
                    return Err(here("def comes before the first instruction".into()));
                }
                program.defs.push((index, v));
            }
            Statement::Phase => check.phase().map_err(here)?,
            Statement::Instr {
                info,
                dst,
                src,
                coissue,
            } => {
                let instr = PsInstr {
                    op: info.op,
                    dst,
                    src,
                    coissue,
                    phase: check.phase,
                    line: at.line,
                };
                check.instr(info, &instr).map_err(here)?;
                program.instrs.push(instr);
            }
        }
    }
    let Some(check) = checker.as_mut() else {
        return Err(fail(1, 1, "", "no version line (ps_1_1 .. ps_1_4)".into()));
    };
    check
        .finish()
        .map_err(|rule| fail(last_line, 1, "", rule))?;
    Ok(program)
}

#[cfg(test)]
mod tests;
