//! Wine's vs_1_1 conformance shaders (`dlls/d3d9/tests/visual.c`), written back as
//! assembly from their tokens, run on the f64 interpreter with Wine's constants: the
//! colour each quad gets, as the 8-bit target stores it, against Wine's expectation.
//! (`tests/tests/vs_asm.rs` runs the same tables on the GPU.)

use super::assemble;
use crate::reference::vs_interp::run;

/// oD0 of `text` with constants `c` (index, value) as the 8-bit 0xRRGGBB it writes.
fn colour(text: &str, c: &[(usize, [f64; 4])]) -> u32 {
    let p = assemble(text, "wine.vsh").unwrap_or_else(|e| panic!("{e}"));
    let mut constants = [[0.0; 4]; 96];
    for &(i, v) in c {
        constants[i] = v;
    }
    let out = run(&p, &[[0.0, 0.0, 0.1, 1.0]; 16], &constants);
    let byte = |x: f64| ((x * 255.0).round() as u32).min(255);
    let d = out.color[0];
    byte(d[0]) << 16 | byte(d[1]) << 8 | byte(d[2])
}

/// `test_mova`'s vs_1_1 rows: `mov a0.x, c7.x` floors (exact compare).
#[test]
fn test_mova_vs_1_1_rows() {
    let shader = "vs_1_1\ndcl_position v0\ndef c0, 1, 0, 0, 1\ndef c1, 1, 1, 0, 1\n\
                  def c2, 0, 1, 0, 1\ndef c3, 0, 1, 1, 1\ndef c4, 0, 0, 1, 1\n\
                  def c5, 1, 0, 1, 1\ndef c6, 1, 1, 1, 1\nmov a0.x, c7.x\n\
                  mov oD0, c[a0.x + 3]\nmov oPos, v0\n";
    for (x, want) in [
        (-2.4, 0xff0000),
        (-1.6, 0xffff00),
        (-0.4, 0x00ff00),
        (0.4, 0x00ffff),
        (1.6, 0x0000ff),
        (2.4, 0xff00ff),
    ] {
        let got = colour(shader, &[(7, [x, 0.0, 0.0, 0.0])]);
        assert_eq!(got, want, "c7.x = {x}: 0x{got:06x}");
    }
}

/// `test_constant_clamp_vs`'s vs_1_1 shaders (API constants, then `def`): constants are
/// not clamped, oD0 is saturated: 0xbfbf80 within 1.
#[test]
fn test_constant_clamp_vs_vs_1_1_quads() {
    let body = "dcl_position v0\nmov r1, c1\nadd oD0, r1, c2\nmov oPos, v0\n";
    let api = [(1, [1.25, -0.5, -1.5, 1.0]), (2, [-0.5, 1.25, 2.0, 1.0])];
    let with_defs =
        format!("vs_1_1\ndef c1, 1.25, -0.5, -1.5, 1.0\ndef c2, -0.5, 1.25, 2.0, 1.0\n{body}");
    for (text, constants) in [(format!("vs_1_1\n{body}"), &api[..]), (with_defs, &[][..])] {
        let got = colour(&text, constants);
        let close = [16, 8, 0]
            .iter()
            .all(|s| ((got >> s) & 0xff).abs_diff((0xbfbf80 >> s) & 0xff) <= 1);
        assert!(close, "0x{got:06x}");
    }
}

/// `test_compare_instructions`: sge / slt, vector and scalar (exact compare).
#[test]
fn test_compare_instructions_all_four() {
    let head = "vs_1_1\ndcl_position v0\nmov oPos, v0\nmov r0, c0\n";
    let c = [(0, [0.8, 0.2, 0.2, 0.2]), (1, [0.2, 0.8, 0.2, 0.2])];
    for (body, want) in [
        ("sge oD0, r0, c1\n", 0xff00ff),
        ("slt oD0, r0, c1\n", 0x00ff00),
        (
            "sge oD0.x, r0.x, c1.y\nsge oD0.y, r0.y, c1.z\nsge oD0.z, r0.z, c1.x\n",
            0xffffff,
        ),
        (
            "slt oD0.x, r0.x, c1.z\nslt oD0.y, r0.y, c1.x\nslt oD0.z, r0.z, c1.y\n",
            0x0000ff,
        ),
    ] {
        let got = colour(&format!("{head}{body}"), &c);
        assert_eq!(got, want, "{body}: 0x{got:06x}");
    }
}
