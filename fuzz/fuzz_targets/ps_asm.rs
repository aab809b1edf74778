//! The ps_1_x assembler (`engine::ps_asm::assemble`) on arbitrary text, then the f64
//! interpreter and the WGSL translation on what it accepts: an error names the file, a
//! line that exists and a column within it; an accepted program reads at most 6 stages, runs
//! to the end (no panic) with its colour saturated (or NaN from an inf - inf) and a depth, if
//! it writes one, in [0, 1].
#![no_main]

use engine::ps_asm::{assemble, PsAsm};
use engine::reference::ps_interp::{self, PsInputs, PsTextures};
use engine::stage_ops::BumpEnv;
use libfuzzer_sys::fuzz_target;

/// Every stage's texel is a fixed edge value; the bump matrices are large.
struct Edge([f64; 4]);

impl PsTextures for Edge {
    fn sample(&mut self, _: usize, c: [f64; 4], o: [f64; 2]) -> [f64; 4] {
        let mut t = self.0;
        t[0] += (c[0] + o[0]).fract();
        t
    }
    fn bump(&self, _: usize) -> BumpEnv {
        BumpEnv {
            matrix: [1e30, -2.0, 0.5, f32::MAX],
            lscale: 1e30,
            loffset: -1e30,
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match assemble(text, "fuzz.psh") {
        Ok(program) => {
            assert!(program.stage_count() <= 6, "{} stages", program.stage_count());
            let edge = [0.0, -0.0, 1.0, -1.0, 0.5, 1e30, -1e30, f64::from(f32::MAX), 1e-40];
            let pick = |i: usize| edge[data.get(i).map_or(0, |b| *b as usize) % edge.len()];
            let inputs = PsInputs {
                color: std::array::from_fn(|i| std::array::from_fn(|k| pick(i * 4 + k))),
                texcoord: std::array::from_fn(|i| std::array::from_fn(|k| pick(8 + i * 4 + k))),
            };
            let constants = std::array::from_fn(|i| {
                std::array::from_fn(|k| pick(40 + i * 4 + k).clamp(-3e38, 3e38) as f32)
            });
            let asm = PsAsm { program, constants };
            let c = asm.constant_file(None);
            assert!(c.iter().flatten().all(|x| (-1.0..=1.0).contains(x)));
            let mut textures = Edge([pick(72), pick(73), pick(74), pick(75)]);
            let out = ps_interp::run(&asm.program, &c, &inputs, &mut textures);
            for x in out.color {
                assert!(x.is_nan() || (0.0..=1.0).contains(&x), "colour {x}");
            }
            if let Some(z) = out.depth {
                assert!(z.is_nan() || (0.0..=1.0).contains(&z), "depth {z}");
            }
            // the translation never panics (naga validates translations in the engine's
            // unit tests: too slow per input here)
            let wgsl = engine::ps_asm::wgsl::translate(&asm, 6, 0b10_1010, Some(3));
            assert!(wgsl.contains("fn pixel_shader"));
        }
        Err(e) => {
            let shown = e.to_string();
            assert!(shown.starts_with("fuzz.psh:"), "{shown}");
            let lines = text.lines().count().max(1) as u32;
            assert!(e.line >= 1 && e.line <= lines, "{shown}");
            assert!(e.column >= 1, "{shown}");
        }
    }
});
