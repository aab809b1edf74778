//! The vs_1_1 assembler (`engine::vs_asm::assemble_declared`) on arbitrary text (a DirectX
//! 8 declaration after a `\n==\n` line, `parse_declaration`), then the f64 interpreter,
//! the constant resolution and the WGSL translation on what it accepts: an error names the
//! file, a line that exists and a column within it; an accepted program runs to the end
//! (no panic) with its colour outputs saturated (or NaN from an inf - inf) and at most 128
//! slots.
#![no_main]

use engine::reference::vs_interp;
use engine::vs_asm::wgsl::VsBindings;
use engine::vs_asm::{assemble_declared, parse_declaration, AsmError, VsAsm};
use libfuzzer_sys::fuzz_target;

/// An error names `file`, a line of `text` and a column.
fn check_error(e: &AsmError, file: &str, text: &str) {
    let shown = e.to_string();
    assert!(shown.starts_with(&format!("{file}:")), "{shown}");
    let lines = text.lines().count().max(1) as u32;
    assert!(e.line >= 1 && e.line <= lines, "{shown}");
    assert!(e.column >= 1, "{shown}");
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (program_text, declaration_text) = text.split_once("\n==\n").unwrap_or((text, ""));
    let declaration = match parse_declaration(declaration_text, "fuzz.decl") {
        Ok(d) => d,
        Err(e) => return check_error(&e, "fuzz.decl", declaration_text),
    };
    match assemble_declared(program_text, "fuzz.vsh", &declaration) {
        Ok(program) => {
            assert!(program.slots <= 128, "{} slots", program.slots);
            // inputs and constants from the text's bytes: edge values included
            let edge = [
                0.0,
                -0.0,
                1.0,
                -1.0,
                0.5,
                1e30,
                -1e30,
                f64::from(f32::MAX),
                1e-40,
            ];
            let pick = |i: usize| edge[data.get(i).map_or(0, |b| *b as usize) % edge.len()];
            let v = std::array::from_fn(|i| std::array::from_fn(|k| pick(i * 4 + k)));
            let c = std::array::from_fn(|i| std::array::from_fn(|k| pick(64 + i * 4 + k)));
            let out = vs_interp::run(&program, &v, &c);
            for x in out.color.iter().flatten() {
                assert!(x.is_nan() || (0.0..=1.0).contains(x), "colour {x}");
            }
            // every binding, the entity block and the resolved constant file; the
            // translation never panics either (naga validates translations in the engine's
            // unit tests: too slow per input here)
            let bindings = VsBindings {
                world_view_projection: Some(0),
                time: Some(4),
                world_view: Some(8),
                material: Some(12),
                light: Some((20, 1)),
                ..VsBindings::default()
            };
            assert!(bindings.check().is_ok());
            let wgsl = engine::vs_asm::wgsl::translate(&program, &[[0.0; 4]; 96], bindings);
            assert!(wgsl.contains("fn shader_vertex"));
            let asm = VsAsm::new(program, [[0.5; 4]; 96], bindings);
            let entity = engine::ShaderConstants::new().with(30, [2.0; 4]).unwrap();
            assert_eq!(asm.entity_block(&entity).len(), asm.entity_registers.len());
            let file = asm.constant_file(Some(&entity), &Default::default());
            assert!(file.iter().flatten().all(|x| x.is_finite()));
        }
        Err(e) => check_error(&e, "fuzz.vsh", program_text),
    }
});
