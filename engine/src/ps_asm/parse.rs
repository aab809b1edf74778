//! Parsing ps_1_x text into [`Statement`]s, one per line: the version, `def`, `phase` and
//! instructions (`+` co-issues; `_x2`, `_sat`... after the mnemonic) with their operands
//! (`-`, `1-` before a register; `_bias`, `_bx2`, `_x2`, `_dz`, `_dw` and a swizzle after
//! it). Comments run from `;` or `//` to the end of the line; names are case-insensitive.
//! The rules beyond syntax are `check.rs`'s.

use super::isa::{self, OpInfo};
use super::program::{PsDst, PsFile, PsSrc, PsVersion, SrcMod};
use crate::vs_asm::AsmError;

/// One statement of the program text.
#[derive(Clone, Debug)]
pub enum Statement {
    /// `ps_1_1` .. `ps_1_4` (or `ps.1.1`).
    Version(PsVersion),
    /// `def c#, r, g, b, a`.
    Def(u8, [f32; 4]),
    /// `phase` (1_4).
    Phase,
    /// An instruction.
    Instr {
        /// Its table row.
        info: &'static OpInfo,
        /// The destination (absent for `nop`), with the instruction modifiers.
        dst: Option<PsDst>,
        /// The sources.
        src: Vec<PsSrc>,
        /// Written with a leading `+`.
        coissue: bool,
    },
}

use crate::vs_asm::parse::{expect_count, split_statement};
pub(crate) use crate::vs_asm::parse::{strip_comment, At, Tok};

const VERSIONS: [(&str, PsVersion); 8] = [
    ("ps_1_1", PsVersion::Ps11),
    ("ps_1_2", PsVersion::Ps12),
    ("ps_1_3", PsVersion::Ps13),
    ("ps_1_4", PsVersion::Ps14),
    ("ps.1.1", PsVersion::Ps11),
    ("ps.1.2", PsVersion::Ps12),
    ("ps.1.3", PsVersion::Ps13),
    ("ps.1.4", PsVersion::Ps14),
];

/// The instruction modifiers: suffix and its shift (`None` for `_sat`).
const INSTR_MODS: [(&str, Option<i8>); 7] = [
    ("x2", Some(1)),
    ("x4", Some(2)),
    ("x8", Some(3)),
    ("d2", Some(-1)),
    ("d4", Some(-2)),
    ("d8", Some(-3)),
    ("sat", None),
];

/// Parses one line (`version`: the program's, once known, to pick `texkill`'s form).
pub fn parse_line(
    line: &str,
    at: &At<'_>,
    version: Option<PsVersion>,
) -> Result<Option<Statement>, AsmError> {
    let code = strip_comment(line);
    let trimmed = code.trim_start();
    if trimmed.trim().is_empty() {
        return Ok(None);
    }
    let mut lead = code.len() - trimmed.len();
    let (coissue, trimmed) = match trimmed.strip_prefix('+') {
        Some(rest) => {
            let rest_trim = rest.trim_start();
            lead += 1 + rest.len() - rest_trim.len();
            (true, rest_trim)
        }
        None => (false, trimmed),
    };
    let (name, ops) = split_statement(trimmed, lead);
    let lower = name.text.to_ascii_lowercase();
    let plain = |s: Statement| -> Result<Option<Statement>, AsmError> {
        if coissue {
            return Err(at.err(name, "only arithmetic instructions co-issue (`+`)"));
        }
        Ok(Some(s))
    };
    if let Some((_, v)) = VERSIONS.iter().find(|(n, _)| *n == lower) {
        expect_count(&ops, 0, name, at)?;
        return plain(Statement::Version(*v));
    }
    if lower == "def" {
        return plain(parse_def(&ops, name, at)?);
    }
    if lower == "phase" {
        expect_count(&ops, 0, name, at)?;
        return plain(Statement::Phase);
    }
    let mut parts = lower.split('_');
    let mnemonic = parts.next().unwrap_or("");
    let bit = version.map_or(isa::V11, PsVersion::bit);
    let Some(info) = isa::lookup(mnemonic, bit) else {
        let hint = if lower.starts_with("vs") {
            " (a vertex shader's version: this is a pixel shader)"
        } else {
            ""
        };
        return Err(at.err(name, format!("unknown instruction{hint}")));
    };
    let (mut shift, mut saturate) = (0i8, false);
    for m in parts {
        match INSTR_MODS.iter().find(|(n, _)| *n == m) {
            Some((_, Some(s))) if shift == 0 => shift = *s,
            Some((_, None)) if !saturate => saturate = true,
            _ => {
                return Err(at.err(
                    name,
                    format!("`_{m}` is not an instruction modifier here (one of _x2 _x4 _x8 _d2 _d4 _d8, and _sat)"),
                ))
            }
        }
    }
    let want = usize::from(info.sources) + usize::from(info.op != isa::Op::Nop);
    expect_count(&ops, want, name, at)?;
    if info.op == isa::Op::Nop {
        return Ok(Some(Statement::Instr {
            info,
            dst: None,
            src: Vec::new(),
            coissue,
        }));
    }
    let mut dst = parse_dst(ops[0], at)?;
    dst.shift = shift;
    dst.saturate = saturate;
    let src = ops[1..]
        .iter()
        .map(|&t| parse_src(t, at))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Some(Statement::Instr {
        info,
        dst: Some(dst),
        src,
        coissue,
    }))
}

fn parse_def(ops: &[Tok<'_>], name: Tok<'_>, at: &At<'_>) -> Result<Statement, AsmError> {
    expect_count(ops, 5, name, at)?;
    let (file, index, rest) = register(ops[0], at)?;
    if file != PsFile::Const || !rest.is_empty() {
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
    Ok(Statement::Def(index, v))
}

/// A register name and what follows it: `r3`, `t0_bx2.a`, `c7`, `v1`.
fn register<'a>(t: Tok<'a>, at: &At<'_>) -> Result<(PsFile, u8, &'a str), AsmError> {
    let s = t.text;
    let files = [
        ('r', PsFile::Temp),
        ('t', PsFile::Texture),
        ('v', PsFile::Color),
        ('c', PsFile::Const),
    ];
    // the register letter is one ASCII byte (anything else is refused below, and slicing
    // after it stays on a character boundary)
    let first = s
        .bytes()
        .next()
        .filter(u8::is_ascii)
        .map(|c| c.to_ascii_lowercase() as char);
    let file = files.iter().find(|(c, _)| Some(*c) == first).map(|f| f.1);
    let digits = match first {
        Some(_) => s[1..].bytes().take_while(u8::is_ascii_digit).count(),
        None => 0,
    };
    match file {
        Some(file) if digits > 0 && digits <= 3 => {
            let index = s[1..=digits].parse::<u16>().unwrap_or(u16::MAX);
            let index = u8::try_from(index).unwrap_or(u8::MAX);
            Ok((file, index, &s[1 + digits..]))
        }
        _ => Err(at.err(t, "not a pixel shader register (c#, r#, t#, v#)")),
    }
}

/// Component letters: rgba or xyzw.
fn component(c: u8) -> Option<u8> {
    match c.to_ascii_lowercase() {
        b'r' | b'x' => Some(0),
        b'g' | b'y' => Some(1),
        b'b' | b'z' => Some(2),
        b'a' | b'w' => Some(3),
        _ => None,
    }
}

fn parse_dst(t: Tok<'_>, at: &At<'_>) -> Result<PsDst, AsmError> {
    let (file, index, rest) = register(t, at)?;
    let mask = match rest.strip_prefix('.') {
        None if rest.is_empty() => 0xf,
        Some(m) if !m.is_empty() && m.len() <= 4 => {
            let mut mask = 0u8;
            let mut last = -1i8;
            for c in m.bytes() {
                let k =
                    component(c).ok_or_else(|| at.err(t, "a write mask is of rgba (or xyzw)"))?;
                if k as i8 <= last {
                    return Err(at.err(t, "a write mask names components in order, once each"));
                }
                last = k as i8;
                mask |= 1 << k;
            }
            mask
        }
        _ => {
            return Err(at.err(
                t,
                "after a destination register only a write mask (.rgb, .a ...)",
            ))
        }
    };
    Ok(PsDst {
        file,
        index,
        mask,
        shift: 0,
        saturate: false,
    })
}

/// The source modifiers after a register: suffix and modifier.
const SRC_MODS: [(&str, SrcMod); 7] = [
    ("bias", SrcMod::Bias),
    ("bx2", SrcMod::Bx2),
    ("x2", SrcMod::X2),
    ("dz", SrcMod::Dz),
    ("db", SrcMod::Dz),
    ("dw", SrcMod::Dw),
    ("da", SrcMod::Dw),
];

fn parse_src(t: Tok<'_>, at: &At<'_>) -> Result<PsSrc, AsmError> {
    let mut s = t.text;
    let mut negate = false;
    let mut modifier = SrcMod::None;
    if let Some(rest) = s.strip_prefix("1-").or_else(|| s.strip_prefix("1 -")) {
        modifier = SrcMod::Complement;
        s = rest.trim_start();
    } else if let Some(rest) = s.strip_prefix('-') {
        negate = true;
        s = rest.trim_start();
    }
    let (file, index, mut rest) = register(Tok { text: s, ..t }, at)?;
    let mut swizzle = [0, 1, 2, 3];
    let mut swizzled = false;
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix('_') {
            let end = r.find(['_', '.']).unwrap_or(r.len());
            let m = r[..end].to_ascii_lowercase();
            let found = SRC_MODS.iter().find(|(n, _)| *n == m);
            match found {
                Some((_, f)) if modifier == SrcMod::None => modifier = *f,
                _ => {
                    return Err(at.err(
                        t,
                        format!(
                            "`_{m}`: one source modifier of _bias _bx2 _x2 _dz _dw (with 1- none)"
                        ),
                    ))
                }
            }
            rest = &r[end..];
        } else if let Some(r) = rest.strip_prefix('.') {
            let end = r.find('_').unwrap_or(r.len());
            let comps = &r[..end];
            if swizzled || comps.is_empty() || comps.len() > 4 {
                return Err(at.err(t, "one swizzle of 1 to 4 components"));
            }
            let mut picked = Vec::with_capacity(4);
            for c in comps.bytes() {
                picked
                    .push(component(c).ok_or_else(|| at.err(t, "a swizzle is of rgba (or xyzw)"))?);
            }
            for (k, slot) in swizzle.iter_mut().enumerate() {
                *slot = picked[k.min(picked.len() - 1)];
            }
            swizzled = true;
            rest = &r[end..];
        } else {
            return Err(at.err(t, "after a source register: _modifier and .swizzle only"));
        }
    }
    Ok(PsSrc {
        file,
        index,
        swizzle,
        modifier,
        negate,
    })
}
