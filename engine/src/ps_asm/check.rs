//! The rules of ps_1_x beyond syntax, checked instruction by instruction: the version has
//! the instruction and its modifiers, registers exist and are read only after they are
//! written, texture instructions come before arithmetic ones (per phase in 1_4) with their
//! operand forms and matrix sequences, co-issued pairs split rgb and alpha, and the slot
//! limits of the seed's table. Each error is a rule's text; `mod.rs` locates it.

use super::isa::{Form, Op, OpInfo, ARITH_SLOTS};
use super::program::{PsDst, PsFile, PsInstr, PsSrc, PsVersion, SrcMod};

/// The checker's state over one program.
#[derive(Debug)]
pub struct Checker {
    version: PsVersion,
    /// The 1_4 phase: 0 before `phase`, 1 after.
    pub phase: u8,
    phased_program: bool,
    /// Bit i: r(i) written.
    temps: u8,
    /// Bit i: t(i) written (1_1-1_3: by a texture instruction or arithmetic).
    textures: u8,
    arith: u32,
    tex: u32,
    /// An arithmetic instruction came in this phase (texture instructions must precede).
    arith_seen: bool,
    /// The matrix sequence in progress: (op family 2 or 3, rows so far, next register, source).
    matrix: Option<(u8, u8, u8, PsSrc)>,
    /// The previous instruction (for co-issue).
    last: Option<PsInstr>,
}

impl Checker {
    /// A checker for `version`; `phased`: the text has a `phase` (1_4).
    pub fn new(version: PsVersion, phased: bool) -> Self {
        Self {
            version,
            phase: 0,
            phased_program: phased,
            temps: 0,
            textures: 0,
            arith: 0,
            tex: 0,
            arith_seen: false,
            matrix: None,
            last: None,
        }
    }

    /// `phase`: the counts start again.
    pub fn phase(&mut self) -> Result<(), String> {
        if self.version != PsVersion::Ps14 {
            return Err("phase is ps_1_4's".into());
        }
        if self.phase == 1 {
            return Err("ps_1_4 has two phases: one `phase`".into());
        }
        self.end_matrix()?;
        self.phase = 1;
        // a co-issued pair does not span the phase marker
        self.last = None;
        self.arith = 0;
        self.tex = 0;
        self.arith_seen = false;
        Ok(())
    }

    /// Whether v0/v1 are readable now (1_4: the last phase only).
    fn colors_readable(&self) -> bool {
        self.version != PsVersion::Ps14 || !self.phased_program || self.phase == 1
    }

    /// At the end: no open matrix sequence, r0 written.
    pub fn finish(&mut self) -> Result<(), String> {
        self.end_matrix()?;
        if self.temps & 1 == 0 {
            return Err("the program never writes r0, its output colour".into());
        }
        Ok(())
    }

    fn end_matrix(&self) -> Result<(), String> {
        match self.matrix {
            Some((n, _, next, _)) => Err(format!(
                "the texm{n}x{n}pad sequence ends without its last row (t{next})"
            )),
            None => Ok(()),
        }
    }

    /// Checks one instruction and takes it into the state.
    pub fn instr(&mut self, info: &OpInfo, instr: &PsInstr) -> Result<(), String> {
        let v = self.version;
        if info.versions & v.bit() == 0 {
            return Err(format!(
                "{} is not in {} (it is in {})",
                info.name,
                v.name(),
                super::isa::version_names(info.versions)
            ));
        }
        if instr.coissue && (info.form != Form::Arith || info.op == Op::Nop) {
            return Err("only arithmetic instructions co-issue (`+`)".into());
        }
        let Some(dst) = instr.dst else {
            return self.count(info, instr);
        };
        if v != PsVersion::Ps14 && !(-1..=2).contains(&dst.shift) {
            return Err("_x8, _d4 and _d8 are ps_1_4's".into());
        }
        match info.form {
            Form::Arith => self.arith(info, instr, dst)?,
            Form::TexOnly | Form::TexFrom => self.legacy_tex(info, instr, dst)?,
            Form::Tex14 | Form::Tex14One => self.tex14(info, instr, dst)?,
        }
        self.count(info, instr)
    }

    fn count(&mut self, info: &OpInfo, instr: &PsInstr) -> Result<(), String> {
        if !instr.coissue {
            self.arith += u32::from(info.arith_slots);
        }
        self.tex += u32::from(info.tex_slots);
        let per = if self.version == PsVersion::Ps14 {
            " in a phase"
        } else {
            ""
        };
        if self.arith > ARITH_SLOTS {
            return Err(format!(
                "{} arithmetic instructions{per}, over {}'s {ARITH_SLOTS} (a co-issued pair takes one)",
                self.arith,
                self.version.name()
            ));
        }
        if self.tex > self.version.tex_slots() {
            return Err(format!(
                "{} texture instructions{per}, over {}'s {}",
                self.tex,
                self.version.name(),
                self.version.tex_slots()
            ));
        }
        self.last = Some(instr.clone());
        Ok(())
    }

    fn arith(&mut self, info: &OpInfo, instr: &PsInstr, dst: PsDst) -> Result<(), String> {
        let v = self.version;
        if self.matrix.is_some() {
            self.end_matrix()?;
        }
        self.arith_seen = true;
        let legacy = v != PsVersion::Ps14;
        match dst.file {
            PsFile::Temp if dst.index < v.temps() => {}
            PsFile::Texture if legacy && dst.index < v.textures() => {}
            _ => {
                return Err(format!(
                    "an arithmetic result goes to r0..r{}{}",
                    v.temps() - 1,
                    if legacy { " or t0..t3" } else { "" }
                ))
            }
        }
        if legacy && ![0xf, 0x7, 0x8].contains(&dst.mask) {
            return Err(format!("{}'s write masks are .rgba, .rgb and .a", v.name()));
        }
        if info.op == Op::Bem {
            if dst.mask != 0x3 || !self.phased_program || self.phase != 0 {
                return Err(
                    "bem writes .rg, in the first phase of a two-phase ps_1_4 program".into(),
                );
            }
            if dst.saturate || dst.shift != 0 {
                return Err("bem takes no instruction modifier".into());
            }
        }
        if instr.coissue {
            self.coissue(dst)?;
        }
        for (k, s) in instr.src.iter().enumerate() {
            self.arith_src(s)?;
            if info.op == Op::Cnd && k == 0 && legacy {
                let r0a = s.file == PsFile::Temp && s.index == 0 && s.swizzle == [3; 4];
                if !r0a {
                    return Err(format!("{}'s cnd compares r0.a", v.name()));
                }
            }
        }
        self.write(dst);
        Ok(())
    }

    fn coissue(&self, dst: PsDst) -> Result<(), String> {
        let prev = self.last.as_ref().and_then(|p| {
            let arith = super::isa::INSTRUCTIONS
                .iter()
                .any(|i| i.op == p.op && i.form == Form::Arith);
            (arith && !p.coissue && p.op != Op::Nop).then_some(p)
        });
        let Some(prev) = prev.and_then(|p| p.dst) else {
            return Err("`+` co-issues with an arithmetic instruction just before".into());
        };
        let pair = [prev.mask, dst.mask];
        let rgb_ok = |m: u8| {
            if self.version == PsVersion::Ps14 {
                m != 0 && m & 8 == 0
            } else {
                m == 7
            }
        };
        let split = (rgb_ok(pair[0]) && pair[1] == 8) || (pair[0] == 8 && rgb_ok(pair[1]));
        if !split {
            return Err(
                "a co-issued pair writes the colour (.rgb) in one and .a in the other".into(),
            );
        }
        Ok(())
    }

    fn arith_src(&self, s: &PsSrc) -> Result<(), String> {
        let v = self.version;
        let legacy = v != PsVersion::Ps14;
        match s.file {
            PsFile::Const if s.index < super::isa::CONSTANTS => {}
            PsFile::Const => return Err("there are 8 constants (c0..c7)".into()),
            PsFile::Temp if s.index >= v.temps() => {
                return Err(format!(
                    "there are {} temporaries (r0..r{})",
                    v.temps(),
                    v.temps() - 1
                ))
            }
            PsFile::Temp if self.temps & (1 << s.index) == 0 => {
                return Err(format!("reads r{} before anything writes it", s.index))
            }
            PsFile::Temp => {}
            PsFile::Texture if !legacy => {
                return Err(
                    "ps_1_4's t# are coordinates: texld, texcrd or texkill reads them".into(),
                )
            }
            PsFile::Texture if s.index >= v.textures() => {
                return Err("there are 4 texture registers (t0..t3)".into())
            }
            PsFile::Texture if self.textures & (1 << s.index) == 0 => {
                return Err(format!(
                    "reads t{} before a texture instruction writes it",
                    s.index
                ))
            }
            PsFile::Texture => {}
            PsFile::Color if s.index >= 2 => return Err("there are 2 colours (v0, v1)".into()),
            PsFile::Color if !self.colors_readable() => {
                return Err("ps_1_4 reads v0 and v1 in its last phase only".into())
            }
            PsFile::Color => {}
        }
        match s.modifier {
            SrcMod::X2 if legacy => return Err("the _x2 source modifier is ps_1_4's".into()),
            SrcMod::Dz | SrcMod::Dw => {
                return Err("_dz and _dw modify texld and texcrd sources only".into())
            }
            SrcMod::Complement if s.negate => return Err("1- and - do not combine".into()),
            _ => {}
        }
        let identity = s.swizzle == [0, 1, 2, 3];
        let replicate = s.swizzle.iter().all(|&c| c == s.swizzle[0]);
        let allowed = if legacy {
            identity || s.swizzle == [3; 4] || s.swizzle == [2; 4]
        } else {
            identity || replicate
        };
        if !allowed {
            let what = if legacy {
                ".a and .b"
            } else {
                "replicates (.r .g .b .a)"
            };
            return Err(format!("{}'s source swizzles are {what}", v.name()));
        }
        Ok(())
    }

    fn write(&mut self, dst: PsDst) {
        match dst.file {
            PsFile::Temp => self.temps |= 1 << dst.index,
            PsFile::Texture => self.textures |= 1 << dst.index,
            _ => {}
        }
    }

    fn legacy_tex(&mut self, info: &OpInfo, instr: &PsInstr, dst: PsDst) -> Result<(), String> {
        if self.arith_seen {
            return Err("texture instructions come before the arithmetic ones".into());
        }
        if dst.file != PsFile::Texture || dst.index >= 4 || dst.mask != 0xf {
            return Err(format!(
                "{} works on a whole texture register t0..t3",
                info.name
            ));
        }
        if dst.saturate || dst.shift != 0 {
            return Err("texture instructions take no instruction modifier".into());
        }
        if self.textures & (1 << dst.index) != 0 {
            return Err(format!(
                "t{} is already written by a texture instruction",
                dst.index
            ));
        }
        if let Some(s) = instr.src.first() {
            let bx2 = matches!(s.modifier, SrcMod::None | SrcMod::Bx2);
            if s.file != PsFile::Texture || s.index >= dst.index || s.negate || !bx2 {
                return Err(format!(
                    "{}'s source is an earlier texture register (t0..t{}), plain or _bx2",
                    info.name,
                    dst.index.saturating_sub(1)
                ));
            }
            if self.textures & (1 << s.index) == 0 {
                return Err(format!("t{} has no texture instruction before", s.index));
            }
            if s.swizzle != [0, 1, 2, 3] {
                return Err("a texture instruction's source takes no swizzle".into());
            }
        }
        if info.op == Op::Texm3x3spec {
            let c = instr.src[1];
            if c.file != PsFile::Const || c.index >= 8 || c.modifier != SrcMod::None || c.negate {
                return Err("texm3x3spec's eye ray is a constant c0..c7".into());
            }
        }
        self.matrix_rule(info.op, dst, instr.src.first().copied())?;
        if info.op != Op::Texkill {
            self.write(dst);
        }
        Ok(())
    }

    /// texm3x2pad, then texm3x2tex/depth on the next register; texm3x3pad twice, then
    /// texm3x3tex/spec/vspec/texm3x3; all with one source.
    fn matrix_rule(&mut self, op: Op, dst: PsDst, src: Option<PsSrc>) -> Result<(), String> {
        let family = match op {
            Op::Texm3x2pad | Op::Texm3x2tex | Op::Texm3x2depth => Some(2),
            Op::Texm3x3pad | Op::Texm3x3 | Op::Texm3x3tex | Op::Texm3x3spec | Op::Texm3x3vspec => {
                Some(3)
            }
            _ => None,
        };
        let pad = matches!(op, Op::Texm3x2pad | Op::Texm3x3pad);
        match (self.matrix, family) {
            (None, None) => Ok(()),
            (Some(_), None) => self.end_matrix(),
            (None, Some(n)) if pad => {
                self.matrix = Some((n, 1, dst.index + 1, src.unwrap_or_else(no_src)));
                Ok(())
            }
            (None, Some(n)) => Err(format!(
                "a texm{n}x{n} result follows its texm{n}x{n}pad row(s)"
            )),
            (Some((m, rows, next, s)), Some(n)) => {
                if m != n || next != dst.index || Some(s) != src {
                    return Err(format!(
                        "the texm{m}x{m} sequence continues on t{next} with the same source"
                    ));
                }
                let last = rows + 1 == n;
                if pad == last {
                    return Err(format!(
                        "texm{n}x{n}pad gives {} row(s), then its result",
                        n - 1
                    ));
                }
                self.matrix = (!last).then_some((n, rows + 1, next + 1, s));
                Ok(())
            }
        }
    }

    fn tex14(&mut self, info: &OpInfo, instr: &PsInstr, dst: PsDst) -> Result<(), String> {
        if self.arith_seen {
            return Err(
                "texture instructions come before the arithmetic ones of their phase".into(),
            );
        }
        if dst.saturate || dst.shift != 0 {
            return Err("texture instructions take no instruction modifier".into());
        }
        let second = !self.phased_program || self.phase == 1;
        match info.op {
            Op::Texdepth => {
                if dst.file != PsFile::Temp || dst.index != 5 || !second {
                    return Err("texdepth works on r5, in the last phase".into());
                }
                if self.temps & (1 << 5) == 0 {
                    return Err("texdepth reads r5 before anything writes it".into());
                }
                return Ok(());
            }
            Op::Texkill => {
                let ok = match dst.file {
                    PsFile::Texture => dst.index < 6,
                    PsFile::Temp => dst.index < 6 && self.temps & (1 << dst.index) != 0,
                    _ => false,
                };
                if !ok {
                    return Err("texkill tests a coordinate t0..t5 or a written r0..r5".into());
                }
                return Ok(());
            }
            _ => {}
        }
        if dst.file != PsFile::Temp || dst.index >= 6 {
            return Err(format!("{}'s destination is r0..r5 (its stage)", info.name));
        }
        let s = instr.src[0];
        let from_temp = s.file == PsFile::Temp
            && info.op == Op::Texld
            && self.phase == 1
            && self.temps & (1 << s.index) != 0
            && s.index < 6;
        if !(s.file == PsFile::Texture && s.index < 6 || from_temp) {
            return Err(format!(
                "{}'s source is a coordinate t0..t5{}",
                info.name,
                if info.op == Op::Texld {
                    " (or in phase 2 a temporary the first phase wrote)"
                } else {
                    ""
                }
            ));
        }
        if s.negate
            || matches!(
                s.modifier,
                SrcMod::Complement | SrcMod::Bias | SrcMod::Bx2 | SrcMod::X2
            )
        {
            return Err("a texld/texcrd source takes _dz or _dw only".into());
        }
        let xyz = [s.swizzle[0], s.swizzle[1], s.swizzle[2]] == [0, 1, 2];
        let xyw = [s.swizzle[0], s.swizzle[1], s.swizzle[2]] == [0, 1, 3];
        if !(xyz || xyw) {
            return Err("a texld/texcrd source reads .xyz or .xyw".into());
        }
        if info.op == Op::Texld && dst.mask != 0xf {
            return Err("texld writes the whole register".into());
        }
        if info.op == Op::Texcrd && ![0xf, 0x7, 0x3].contains(&dst.mask) {
            return Err("texcrd writes .rgba, .rgb or .rg".into());
        }
        self.write(dst);
        Ok(())
    }
}

fn no_src() -> PsSrc {
    PsSrc {
        file: PsFile::Const,
        index: 0,
        swizzle: [0, 1, 2, 3],
        modifier: SrcMod::None,
        negate: false,
    }
}
