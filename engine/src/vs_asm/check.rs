//! The rules of a vs_1_1 program beyond its syntax, as the seed's register tables state
//! them: register counts (96 c, 12 r, 16 v, one a0, 8 oT, 2 oD), which files an operand may
//! name (outputs are write-only, inputs and constants read-only, `a0` only as `mov a0.x`,
//! relative addressing only on `c`), the read ports (one constant and one input register
//! per instruction; a matrix macro's rows take the constant port), a temporary's component
//! read before any write, the scalar sources and the matrix macros' operands. The version,
//! `def` / `dcl_` placement, undeclared inputs and the slot limit are `mod.rs`'s.

use super::isa::{self, Op, OpInfo};
use super::program::{Dst, RegFile, Src};

/// Why an instruction breaks a rule (the caller adds file, line, column and token).
pub(super) fn check_instr(
    info: &OpInfo,
    dst: &Dst,
    src: &[Src],
    written: &mut [u8; isa::TEMPS as usize],
) -> Result<(), String> {
    check_dst(info, dst)?;
    for s in src {
        check_src(s)?;
    }
    if info.scalar
        && src
            .iter()
            .any(|s| s.swizzle.iter().any(|&c| c != s.swizzle[0]))
    {
        return Err(format!(
            "{} reads one component: give its source a replicate swizzle (.x, .y, .z or .w)",
            info.name
        ));
    }
    if info.matrix_rows > 0 {
        let rows_mask = (1u8 << info.matrix_rows) - 1;
        if dst.mask != rows_mask {
            let want = &"xyzw"[..info.matrix_rows as usize];
            return Err(format!(
                "{} writes .{want}: give its destination that mask",
                info.name
            ));
        }
        if src[0].file == RegFile::Const {
            return Err(format!(
                "{}'s vector is not a constant: its rows already read the constant port",
                info.name
            ));
        }
        if src[0].file == dst.file && src[0].index == dst.index && dst.file == RegFile::Temp {
            return Err(format!("{} cannot write the register it reads", info.name));
        }
        if src[1].negate || src[1].swizzle != [0, 1, 2, 3] {
            return Err(format!(
                "{}'s matrix takes no modifier or swizzle",
                info.name
            ));
        }
        let m = &src[1];
        if m.file != RegFile::Const
            || m.relative && m.index + u16::from(info.matrix_rows) > isa::CONSTANTS
        {
            return Err(format!(
                "{}'s matrix is constant registers c#..c#+{}",
                info.name,
                info.matrix_rows - 1
            ));
        }
        if !m.relative && m.index + u16::from(info.matrix_rows) > isa::CONSTANTS {
            return Err(format!(
                "{}'s matrix c{}..c{} passes c95",
                info.name,
                m.index,
                m.index + u16::from(info.matrix_rows) - 1
            ));
        }
    }
    read_ports(src)?;
    // every temporary component read must have been written before
    for (position, s) in src
        .iter()
        .enumerate()
        .filter(|(_, s)| s.file == RegFile::Temp)
    {
        let reads = reads_of(info, s, dst.mask, position);
        let have = written[s.index as usize];
        if reads & !have != 0 {
            let missing: String = (0..4)
                .filter(|k| reads & !have & (1 << k) != 0)
                .map(|k| ['x', 'y', 'z', 'w'][k])
                .collect();
            return Err(format!(
                "reads r{}.{missing} before anything writes it",
                s.index
            ));
        }
    }
    if dst.file == RegFile::Temp {
        written[dst.index as usize] |= dst.mask;
    }
    Ok(())
}

/// The components of `s`, source number `position`, that an instruction writing `mask`
/// reads (its swizzle over the lanes the op uses: the written lanes for a per-component op).
fn reads_of(info: &OpInfo, s: &Src, mask: u8, position: usize) -> u8 {
    let lanes: u8 = match info.op {
        Op::Dst if position == 0 => 0b0110,
        Op::Dst => 0b1010,
        Op::Dp3 | Op::M3x2 | Op::M3x3 | Op::M3x4 => 0b0111,
        Op::Dp4 | Op::M4x3 | Op::M4x4 => 0b1111,
        _ if info.scalar => 0b0001,
        Op::Lit => 0b1011,
        _ => mask,
    };
    (0..4)
        .filter(|l| lanes & (1 << l) != 0)
        .fold(0, |m, l| m | 1 << s.swizzle[l])
}

fn check_dst(info: &OpInfo, d: &Dst) -> Result<(), String> {
    let limit = match d.file {
        RegFile::Temp => isa::TEMPS,
        RegFile::Color => 2,
        RegFile::Tex => isa::TEXCOORDS,
        RegFile::Input => return Err("v# registers are inputs: read-only".into()),
        RegFile::Const => return Err("c# registers are constants: read-only".into()),
        RegFile::Addr => {
            if info.op != Op::Mov || d.mask != 1 {
                return Err("a0 is written only by `mov a0.x, src`".into());
            }
            1
        }
        RegFile::Pos | RegFile::Fog | RegFile::PointSize => 1,
    };
    if d.index >= limit {
        return Err(format!(
            "there are {limit} such registers (0..={})",
            limit - 1
        ));
    }
    if matches!(d.file, RegFile::Fog | RegFile::PointSize) && !matches!(d.mask, 0b0001 | 0b1111) {
        return Err("oFog and oPts are scalars: write them whole or .x".into());
    }
    if info.op == Op::Frc && !matches!(d.mask, 0b0010 | 0b0011) {
        return Err(
            "vs_1_1's frc writes .y or .xy (the documented masks; .x is not allowed)".into(),
        );
    }
    Ok(())
}

fn check_src(s: &Src) -> Result<(), String> {
    let limit = match s.file {
        RegFile::Temp => isa::TEMPS,
        RegFile::Input => isa::INPUTS,
        RegFile::Const => isa::CONSTANTS,
        RegFile::Addr => return Err("a0 is read only as an index, c[a0.x + n]".into()),
        _ => return Err("output registers are write-only".into()),
    };
    if s.index >= limit {
        return Err(format!(
            "there are {limit} such registers (0..={})",
            limit - 1
        ));
    }
    Ok(())
}

/// At most one distinct constant and one distinct input register per instruction (the
/// seed's read-port column: 1 for c# and v#, 3 for r#).
fn read_ports(src: &[Src]) -> Result<(), String> {
    for (file, name) in [(RegFile::Const, "constant"), (RegFile::Input, "input")] {
        let mut seen: Vec<(u16, bool)> = src
            .iter()
            .filter(|s| s.file == file)
            .map(|s| (s.index, s.relative))
            .collect();
        seen.dedup();
        seen.sort_unstable();
        seen.dedup();
        if seen.len() > 1 {
            return Err(format!(
                "reads {} different {name} registers: vs_1_1 has one {name} read port",
                seen.len()
            ));
        }
    }
    Ok(())
}
