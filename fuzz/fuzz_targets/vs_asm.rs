//! The vs_1_1 assembler (`engine::vs_asm::assemble`) on arbitrary text, then the f64
//! interpreter and the WGSL translation on what it accepts: an error names the file, a line that exists and a
//! column within it; an accepted program runs to the end (no panic) with its colour
//! outputs saturated (or NaN from an inf - inf) and at most 128 slots.
#![no_main]

use engine::reference::vs_interp;
use engine::vs_asm::assemble;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match assemble(text, "fuzz.vsh") {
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
            // the translation never panics either (naga validates translations in the
            // engine's unit tests: too slow per input here)
            let wgsl =
                engine::vs_asm::wgsl::translate(&program, &[[0.0; 4]; 96], Default::default());
            assert!(wgsl.contains("fn unlit_vertex"));
            for x in out.color.iter().flatten() {
                assert!(x.is_nan() || (0.0..=1.0).contains(x), "colour {x}");
            }
        }
        Err(e) => {
            let shown = e.to_string();
            assert!(shown.starts_with("fuzz.vsh:"), "{shown}");
            let lines = text.lines().count().max(1) as u32;
            assert!(e.line >= 1 && e.line <= lines, "{shown}");
            assert!(e.column >= 1, "{shown}");
        }
    }
});
