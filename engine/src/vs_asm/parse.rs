//! Parsing vs_1_1 text into [`Statement`]s, one per line: the version, `def`, `dcl_*` and
//! instructions, with their operands. Comments run from `;` or `//` to the end of the line.
//! Mnemonics, register names, masks and swizzles are case-insensitive. Every error names
//! its line, column and token (the rules beyond syntax are `check.rs`'s and `mod.rs`'s).

use super::isa::{self, OpInfo};
use super::program::{Decl, Dst, RegFile, Src, Usage, Version, USAGES};
use super::AsmError;

/// One statement of the program text.
#[derive(Clone, Debug)]
pub enum Statement {
    /// `vs_1_1` or `vs.1.1`.
    Version(Version),
    /// `def c#, x, y, z, w`.
    Def(u16, [f32; 4]),
    /// `dcl_usage v#`.
    Decl(Decl),
    /// An instruction with its operands (`dst` first).
    Instr {
        /// The instruction.
        info: &'static OpInfo,
        /// The destination (absent for `nop`).
        dst: Option<Dst>,
        /// The sources.
        src: Vec<Src>,
    },
}

/// A token with its 1-based column (shared with `ps_asm::parse`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tok<'a> {
    /// The text.
    pub text: &'a str,
    /// 1-based column.
    pub column: u32,
}

/// Where errors point: the file and line being parsed (shared with `ps_asm::parse`).
pub(crate) struct At<'a> {
    /// The file (or the name given for a string).
    pub file: &'a str,
    /// 1-based line.
    pub line: u32,
}

impl At<'_> {
    /// An error at `tok` breaking `rule`.
    pub(crate) fn err(&self, tok: Tok<'_>, rule: impl Into<String>) -> AsmError {
        AsmError {
            file: self.file.to_string(),
            line: self.line,
            column: tok.column,
            token: tok.text.to_string(),
            rule: rule.into(),
        }
    }
}

/// The line without its comment.
pub(crate) fn strip_comment(line: &str) -> &str {
    let cut = [line.find(';'), line.find("//")]
        .into_iter()
        .flatten()
        .min()
        .unwrap_or(line.len());
    &line[..cut]
}

/// Splits `text` (starting at byte `base` of its line) into comma-separated operand
/// tokens, trimmed, with their columns.
pub(crate) fn operands(text: &str, base: usize) -> Vec<Tok<'_>> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, c) in text.char_indices().chain([(text.len(), ',')]) {
        if c == ',' {
            let raw = &text[start..i];
            let lead = raw.len() - raw.trim_start().len();
            out.push(Tok {
                text: raw.trim(),
                column: (base + start + lead + 1) as u32,
            });
            start = i + 1;
        }
    }
    out
}

/// A statement's mnemonic and its comma-separated operands: `trimmed` is the line's code
/// from its first character on, which sits at byte `lead` of the line (shared with
/// `ps_asm::parse`).
pub(crate) fn split_statement(trimmed: &str, lead: usize) -> (Tok<'_>, Vec<Tok<'_>>) {
    let name_len = trimmed.find(char::is_whitespace).unwrap_or(trimmed.len());
    let name = Tok {
        text: &trimmed[..name_len],
        column: lead as u32 + 1,
    };
    let rest = &trimmed[name_len..];
    let ops = if rest.trim().is_empty() {
        Vec::new()
    } else {
        operands(rest, lead + name_len)
    };
    (name, ops)
}

/// Parses one line into its statement (`None` for a blank or comment line).
pub(super) fn parse_line(line: &str, at: &At<'_>) -> Result<Option<Statement>, AsmError> {
    let code = strip_comment(line);
    let trimmed = code.trim_start();
    if trimmed.trim().is_empty() {
        return Ok(None);
    }
    let lead = code.len() - trimmed.len();
    let (name, ops) = split_statement(trimmed, lead);
    let lower = name.text.to_ascii_lowercase();
    if lower == "vs_1_1" || lower == "vs.1.1" {
        let version = if lower == "vs_1_1" {
            Version::Vs11
        } else {
            Version::Dx8
        };
        return expect_count(&ops, 0, name, at).map(|()| Some(Statement::Version(version)));
    }
    if lower == "def" {
        return parse_def(&ops, name, at).map(Some);
    }
    if let Some(usage) = lower.strip_prefix("dcl_") {
        return parse_decl(usage, &ops, name, at).map(Some);
    }
    let Some(info) = isa::lookup(&lower) else {
        let hint = if lower == "fract" {
            " (the seed's `fract` is vs_1_1's `frc`)"
        } else {
            ""
        };
        return Err(at.err(name, format!("unknown instruction{hint}")));
    };
    let want = usize::from(info.sources) + usize::from(info.op != isa::Op::Nop);
    expect_count(&ops, want, name, at)?;
    if info.op == isa::Op::Nop {
        return Ok(Some(Statement::Instr {
            info,
            dst: None,
            src: Vec::new(),
        }));
    }
    let dst = parse_dst(ops[0], at)?;
    let src = ops[1..]
        .iter()
        .map(|&t| parse_src(t, at))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Some(Statement::Instr {
        info,
        dst: Some(dst),
        src,
    }))
}

/// `ops` has `want` operands, else an error at the mnemonic `name`.
pub(crate) fn expect_count(
    ops: &[Tok<'_>],
    want: usize,
    name: Tok<'_>,
    at: &At<'_>,
) -> Result<(), AsmError> {
    if ops.len() == want {
        Ok(())
    } else {
        Err(at.err(
            name,
            format!("takes {want} operand(s), {} given", ops.len()),
        ))
    }
}

fn parse_def(ops: &[Tok<'_>], name: Tok<'_>, at: &At<'_>) -> Result<Statement, AsmError> {
    expect_count(ops, 5, name, at)?;
    let reg = register(ops[0], at)?;
    if reg.0 != RegFile::Const {
        return Err(at.err(ops[0], "def defines a constant register c#"));
    }
    let mut v = [0.0f32; 4];
    for (k, t) in ops[1..].iter().enumerate() {
        v[k] = t
            .text
            .parse::<f32>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| at.err(*t, "a def value is a finite number"))?;
    }
    Ok(Statement::Def(reg.1, v))
}

fn parse_decl(
    usage: &str,
    ops: &[Tok<'_>],
    name: Tok<'_>,
    at: &At<'_>,
) -> Result<Statement, AsmError> {
    expect_count(ops, 1, name, at)?;
    let digits = usage.len() - usage.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (base, index) = usage.split_at(usage.len() - digits);
    let usage: Usage = USAGES
        .iter()
        .find(|(n, _)| *n == base)
        .map(|(_, u)| *u)
        .ok_or_else(|| {
            let known: Vec<&str> = USAGES.iter().map(|(n, _)| *n).collect();
            at.err(name, format!("unknown usage (known: {})", known.join(", ")))
        })?;
    let usage_index = if index.is_empty() {
        0
    } else {
        index
            .parse::<u8>()
            .ok()
            .filter(|i| *i < 16)
            .ok_or_else(|| at.err(name, "a usage index is 0..=15"))?
    };
    let (file, register, mask) = dst_register(ops[0], at)?;
    if file != RegFile::Input || mask != 0xf {
        return Err(at.err(ops[0], "dcl declares a whole input register v#"));
    }
    Ok(Statement::Decl(Decl {
        usage,
        usage_index,
        register,
    }))
}

/// A register name: `r3`, `v0`, `c12`, `a0`, `oPos`, `oD1`, `oT7`, `oFog`, `oPts`.
fn register(t: Tok<'_>, at: &At<'_>) -> Result<(RegFile, u16), AsmError> {
    let s = t.text;
    let lower = s.to_ascii_lowercase();
    let fixed = [
        ("opos", RegFile::Pos),
        ("ofog", RegFile::Fog),
        ("opts", RegFile::PointSize),
        ("a0", RegFile::Addr),
    ];
    if let Some((_, f)) = fixed.iter().find(|(n, _)| *n == lower) {
        return Ok((*f, 0));
    }
    let prefixes = [
        ("od", RegFile::Color),
        ("ot", RegFile::Tex),
        ("r", RegFile::Temp),
        ("v", RegFile::Input),
        ("c", RegFile::Const),
    ];
    for (p, file) in prefixes {
        if let Some(n) = lower.strip_prefix(p) {
            if !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()) {
                let index = n.parse::<u16>().unwrap_or(u16::MAX);
                return Ok((file, index));
            }
        }
    }
    Err(at.err(
        t,
        "not a vs_1_1 register (r#, v#, c#, a0, oPos, oD#, oT#, oFog, oPts)",
    ))
}

/// A destination register with its write mask (0xf without one).
fn dst_register(t: Tok<'_>, at: &At<'_>) -> Result<(RegFile, u16, u8), AsmError> {
    let (name, mask) = match t.text.split_once('.') {
        Some((n, m)) => (n, Some(m)),
        None => (t.text, None),
    };
    let (file, index) = register(Tok { text: name, ..t }, at)?;
    let mask = match mask {
        None => 0xf,
        Some(m) => write_mask(m)
            .ok_or_else(|| at.err(t, "a write mask is x, y, z, w in order, each at most once"))?,
    };
    Ok((file, index, mask))
}

fn write_mask(m: &str) -> Option<u8> {
    let mut mask = 0u8;
    let mut last = -1i32;
    for c in m.to_ascii_lowercase().chars() {
        let k = "xyzw".find(c)? as i32;
        if k <= last {
            return None;
        }
        last = k;
        mask |= 1 << k;
    }
    (mask != 0).then_some(mask)
}

fn parse_dst(t: Tok<'_>, at: &At<'_>) -> Result<Dst, AsmError> {
    let (file, index, mask) = dst_register(t, at)?;
    Ok(Dst { file, index, mask })
}

/// A source: `[-]reg[.swizzle]` or `[-]c[a0.x + n][.swizzle]`.
fn parse_src(t: Tok<'_>, at: &At<'_>) -> Result<Src, AsmError> {
    let (negate, body) = match t.text.strip_prefix('-') {
        Some(b) => (true, b.trim_start()),
        None => (false, t.text),
    };
    let (reg, swizzle) = match body.rfind('.') {
        Some(dot) if !body[dot..].contains(']') => (&body[..dot], Some(&body[dot + 1..])),
        _ => (body, None),
    };
    let swizzle = match swizzle {
        None => [0, 1, 2, 3],
        Some(s) => swizzle_of(s).ok_or_else(|| {
            at.err(
                t,
                "a swizzle is 1 to 4 of x, y, z, w (the last one repeats)",
            )
        })?,
    };
    let tok = Tok { text: reg, ..t };
    if let Some(inner) = reg
        .strip_prefix(['c', 'C'])
        .and_then(|r| r.strip_prefix('['))
        .and_then(|r| r.strip_suffix(']'))
    {
        let offset = relative_offset(inner).ok_or_else(|| {
            at.err(
                t,
                "relative addressing is c[a0.x + n] (or c[a0.x], c[a0.x - n] is not vs_1_1)",
            )
        })?;
        return Ok(Src {
            file: RegFile::Const,
            index: offset,
            relative: true,
            swizzle,
            negate,
        });
    }
    let (file, index) = register(tok, at)?;
    Ok(Src {
        file,
        index,
        relative: false,
        swizzle,
        negate,
    })
}

fn swizzle_of(s: &str) -> Option<[u8; 4]> {
    if s.is_empty() || s.len() > 4 {
        return None;
    }
    let picks: Vec<u8> = s
        .to_ascii_lowercase()
        .chars()
        .map(|c| "xyzw".find(c).map(|k| k as u8))
        .collect::<Option<_>>()?;
    let last = *picks.last()?;
    Some(std::array::from_fn(|i| {
        picks.get(i).copied().unwrap_or(last)
    }))
}

/// `a0.x + n`, `n + a0.x` or `a0.x`: the offset n.
fn relative_offset(inner: &str) -> Option<u16> {
    let parts: Vec<&str> = inner.split('+').map(str::trim).collect();
    let is_a0 = |p: &str| p.eq_ignore_ascii_case("a0.x");
    match parts.as_slice() {
        [a] if is_a0(a) => Some(0),
        [a, n] | [n, a] if is_a0(a) => n.parse::<u16>().ok(),
        _ => None,
    }
}
