//! How a translated vertex shader reads its constant registers (`wgsl.rs`): a `def`'d
//! register is its literal, a bound one the engine's value ([`Bound::wgsl_row`]), any other
//! a `let c{i}` at the top of `shader_vertex`: the host's literal, or with the
//! `ENTITY_CONSTANTS` variant the entity's block in `vs_constants` ([`entity_registers`]
//! gives its layout). Relative reads `c[a0.x + n]` go through `vsasm_c`, with the same
//! precedence at run time.

use std::fmt::Write;

use super::bindings::{Bound, VsBindings};
use super::isa;
use super::program::{RegFile, VertexProgram};

/// The registers of an entity's constant block, in block order: all 96 (block index =
/// register) when the program addresses constants relatively, else [`direct_reads`].
pub fn entity_registers(program: &VertexProgram, bindings: &VsBindings) -> Vec<u16> {
    let relative = program
        .instrs
        .iter()
        .any(|i| i.src.iter().any(|s| s.file == RegFile::Const && s.relative));
    if relative {
        (0..isa::CONSTANTS).collect()
    } else {
        direct_reads(program, bindings)
    }
}

/// The registers the program reads directly (not through a0) whose value comes from the
/// constants: no `def` and no binding supplies them (the time binding's, whose y, z, w
/// stay constants, included), in register order.
pub fn direct_reads(program: &VertexProgram, bindings: &VsBindings) -> Vec<u16> {
    let mut out: Vec<u16> = Vec::new();
    for instr in &program.instrs {
        let rows = u16::from(isa::info(instr.op).matrix_rows.max(1));
        for (k, s) in instr.src.iter().enumerate() {
            if s.file != RegFile::Const || s.relative {
                continue;
            }
            // a matrix macro's second source reads its rows
            let n = if k == 1 { rows } else { 1 };
            out.extend(
                (s.index..s.index + n).filter(|&i| supplied_by_constants(program, bindings, i)),
            );
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// Whether register `i`'s value comes from the constants (host or entity): not `def`'d,
/// not bound (time's y, z, w do).
fn supplied_by_constants(program: &VertexProgram, bindings: &VsBindings, i: u16) -> bool {
    !program.defs.iter().any(|(d, _)| *d == i)
        && !matches!(bindings.at(i), Some((b, _)) if b != Bound::Time)
}

/// The translation's view of the constant file.
pub struct Ctx<'a> {
    /// The host's values with the `def`s over them.
    pub c: &'a [[f32; 4]; isa::CONSTANTS as usize],
    /// Which registers a `def` sets.
    pub defined: [bool; isa::CONSTANTS as usize],
    /// The engine's bindings.
    pub bindings: VsBindings,
    /// The entity block's layout ([`entity_registers`]).
    pub entity: Vec<u16>,
    /// The registers read directly from the constants ([`direct_reads`]).
    pub direct: Vec<u16>,
}

fn literal(v: &[f32; 4]) -> String {
    let [x, y, z, w] = v.map(|f| format!("{f:?}f"));
    format!("vec4<f32>({x}, {y}, {z}, {w})")
}

impl Ctx<'_> {
    /// The WGSL of register `i` read directly.
    pub fn constant(&self, i: u16) -> String {
        if self.defined[i as usize] {
            return literal(&self.c[i as usize]);
        }
        match self.bindings.at(i) {
            Some((Bound::Time, _)) => format!("vec4<f32>(frame.time, c{i}.yzw)"),
            Some((b, k)) => b.wgsl_row(&format!("{k}u")),
            None => format!("c{i}"),
        }
    }

    /// The `let c{i}` of every register the body reads directly from the constants (its
    /// slot in the entity block with `ENTITY_CONSTANTS`, else the literal).
    pub fn lets(&self) -> String {
        let mut out = String::new();
        for &i in &self.direct {
            let slot = self.entity.iter().position(|&r| r == i).unwrap_or(0);
            let _ = write!(
                out,
                "#if ENTITY_CONSTANTS\n    let c{i} = vs_constants[inst.constant_offset + {slot}u];\n\
                 #else\n    let c{i} = {};\n#endif\n",
                literal(&self.c[i as usize])
            );
        }
        out
    }

    /// The `VSASM_C` table and `vsasm_c` of relative reads (defs, then bindings, then the
    /// constants; 0 outside c0..c95).
    pub fn relative_reader(&self) -> String {
        let rows: Vec<String> = self.c.iter().map(literal).collect();
        let defined: Vec<String> = (0..3)
            .map(|w| {
                let bits =
                    (0..32).fold(0u32, |m, b| m | (u32::from(self.defined[w * 32 + b]) << b));
                format!("{bits}u")
            })
            .collect();
        let mut s = format!(
            "var<private> VSASM_C: array<vec4<f32>, 96> = array<vec4<f32>, 96>(\n    {}\n);\n\
             var<private> VSASM_DEFINED: array<u32, 3> = array<u32, 3>({});\n",
            rows.join(",\n    "),
            defined.join(", ")
        );
        s.push_str(
            "fn vsasm_base(i: i32, offset: u32) -> vec4<f32> {\n#if ENTITY_CONSTANTS\n    \
             return vs_constants[offset + u32(i)];\n#else\n    return VSASM_C[i];\n#endif\n}\n",
        );
        s.push_str(
            "fn vsasm_c(i: i32, wvp: mat4x4<f32>, world: mat4x4<f32>, wv: mat4x4<f32>, \
             mat: MaterialData, offset: u32) -> vec4<f32> {\n",
        );
        s.push_str("    if (i < 0 || i >= 96) {\n        return vec4<f32>(0.0);\n    }\n");
        s.push_str(
            "    if (((VSASM_DEFINED[u32(i) / 32u] >> (u32(i) % 32u)) & 1u) != 0u) {\n        \
             return VSASM_C[i];\n    }\n",
        );
        for (_, b, n) in self.bindings.ranges() {
            let value = match b {
                Bound::Time => "vec4<f32>(frame.time, vsasm_base(i, offset).yzw)".to_string(),
                _ => b.wgsl_row(&format!("u32(i - {n})")),
            };
            let _ = writeln!(
                s,
                "    if (i >= {n} && i < {}) {{\n        return {value};\n    }}",
                n + b.rows()
            );
        }
        s.push_str("    return vsasm_base(i, offset);\n}\n");
        s
    }
}
