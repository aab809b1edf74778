//! The f64 ps_1_x interpreter (`engine::reference::ps_interp`) on the CPU against values
//! worked out by hand (each case's comment shows the arithmetic): every arithmetic
//! instruction and modifier, co-issue, the input and register clamps, the projective
//! divides, and each texture instruction's coordinates, bump offsets, dot products,
//! reflections, kills and depths. `ps_asm_ops` holds the GPU translation to this
//! interpreter; this file holds the interpreter to D3D9's definitions, without a GPU.
//!
//! Arithmetic results leave through `mad r0, r3, c6, c7` (0.25 x + 0.5), so signed values
//! in [-2, 2] survive r0's final saturation. The textures are a probe that records every
//! sample and returns (u + du, v + dv, w, (stage + 1) / 8).

use engine::ps_asm::{assemble, isa};
use engine::reference::ps_interp::{run, PsInputs, PsOutput, PsTextures};
use engine::stage_ops::BumpEnv;

/// One sample: (stage, coordinate, offset).
type Call = (usize, [f64; 4], [f64; 2]);

struct Probe {
    calls: Vec<Call>,
}

/// Each stage's bump states, all different: a read of the wrong stage's shows.
fn bump_env(stage: usize) -> BumpEnv {
    let (matrix, lscale, loffset) = match stage {
        1 => ([0.5, 0.25, -0.75, 2.0], 0.5, 0.125),
        2 => ([0.0, 0.0, 0.0, 0.0], 2.0, -0.5),
        3 => ([0.25, -0.5, 1.0, 0.5], -1.0, 0.25),
        s => ([0.125 * s as f32, 0.0, 0.0, 0.125], 0.0, 0.375),
    };
    BumpEnv {
        matrix,
        lscale,
        loffset,
    }
}

impl PsTextures for Probe {
    fn sample(&mut self, stage: usize, coord: [f64; 4], offset: [f64; 2]) -> [f64; 4] {
        self.calls.push((stage, coord, offset));
        [
            coord[0] + offset[0],
            coord[1] + offset[1],
            coord[2],
            0.125 * (stage as f64 + 1.0),
        ]
    }

    fn bump(&self, stage: usize) -> BumpEnv {
        bump_env(stage)
    }
}

/// v0, v1 and t0..t5 of most cases.
fn inputs() -> PsInputs {
    PsInputs {
        color: [[0.75, 0.25, 0.5, 1.0], [0.125, 0.5, 1.0, 0.25]],
        texcoord: [
            [0.5, 0.25, 1.0, 1.0],
            [0.5, -0.25, 1.5, 0.75],
            [0.25, 0.5, -1.0, 2.0],
            [1.0, -1.5, 0.5, 0.25],
            [0.5, 1.0, 0.25, 0.5],
            [-0.5, 0.25, 0.0, 3.0],
        ],
    }
}

/// [`inputs`] with texture coordinate `n` replaced.
fn with_t(n: usize, t: [f64; 4]) -> PsInputs {
    let mut i = inputs();
    i.texcoord[n] = t;
    i
}

/// Runs `text` with its `def`s (clamped to [-1, 1], as `PsAsm::constant_file`) over zeros.
fn exec(text: &str, inputs: &PsInputs) -> (PsOutput, Vec<Call>) {
    let program = assemble(text, "case.psh").unwrap_or_else(|e| panic!("{text}\n{e}"));
    let mut c = [[0.0; 4]; isa::CONSTANTS as usize];
    for (r, v) in &program.defs {
        c[*r as usize] = v.map(|x| f64::from(x).clamp(-1.0, 1.0));
    }
    let mut probe = Probe { calls: Vec::new() };
    let out = run(&program, &c, inputs, &mut probe);
    (out, probe.calls)
}

fn close(got: &[f64], want: &[f64]) -> bool {
    got.len() == want.len() && got.iter().zip(want).all(|(g, w)| (g - w).abs() <= 1e-12)
}

#[track_caller]
fn assert_r0(name: &str, text: &str, inputs: &PsInputs, want: [f64; 4]) -> Vec<Call> {
    let (out, calls) = exec(text, inputs);
    assert!(
        close(&out.color, &want),
        "{name}: r0 {:?}, by hand {want:?}\n{text}",
        out.color
    );
    assert!(!out.killed && out.depth.is_none(), "{name}: {out:?}");
    calls
}

const PRE14: &str = "ps_1_4\ndef c6, 0.25, 0.25, 0.25, 0.25\ndef c7, 0.5, 0.5, 0.5, 0.5\n\
                     texcrd r1, t1\ntexcrd r2, t2\ntexcrd r4, t3";
const OUT: &str = "mad r0, r3, c6, c7";

/// Each (name, body, r0 by hand) between [`PRE14`] and [`OUT`], on [`inputs`].
#[track_caller]
fn check_14(cases: &[(&str, &str, [f64; 4])]) {
    for &(name, body, want) in cases {
        let text = format!("{PRE14}\n{body}\n{OUT}");
        assert_r0(name, &text, &inputs(), want);
    }
}

/// r1 = t1 = (0.5, -0.25, 1.5, 0.75), r2 = t2 = (0.25, 0.5, -1, 2), r4 = t3 = (1, -1.5,
/// 0.5, 0.25); each case's r3 by hand, then r0 = 0.25 r3 + 0.5, saturated.
#[test]
fn ps_1_4_arithmetic_matches_hand_values() {
    let cases: [(&str, &str, [f64; 4]); 31] = [
        // (0.75, 0.25, 0.5, 2.75)
        ("add", "add r3, r1, r2", [0.6875, 0.5625, 0.625, 1.0]),
        // (0.25, -0.75, 2.5, -1.25)
        ("sub", "sub r3, r1, r2", [0.5625, 0.3125, 1.0, 0.1875]),
        // (0.125, -0.125, -1.5, 1.5)
        ("mul", "mul r3, r1, r2", [0.53125, 0.46875, 0.125, 0.875]),
        // (0.125 + 1, -0.125 - 1.5, -1.5 + 0.5, 1.5 + 0.25)
        (
            "mad",
            "mad r3, r1, r2, r4",
            [0.78125, 0.09375, 0.25, 0.9375],
        ),
        // r1 r2 + (1 - r1) r4: (0.125 + 0.5, -0.125 - 1.875, -1.5 - 0.25, 1.5 + 0.0625)
        (
            "lrp",
            "lrp r3, r1, r2, r4",
            [0.65625, 0.0, 0.0625, 0.890625],
        ),
        // 0.125 - 0.125 - 1.5
        ("dp3", "dp3 r3, r1, r2", [0.125; 4]),
        // r1 . r4 = 0.5 + 0.375 + 0.75, + 0.75 x 0.25
        ("dp4", "dp4 r3, r1, r4", [0.953125; 4]),
        // r1 > 0.5 per component (0.5 is not): (r4.r, r4.g, r2.b, r2.a)
        ("cnd", "cnd r3, r1, r2, r4", [0.75, 0.125, 0.25, 1.0]),
        // r1 >= 0: (r2.r, r4.g, r2.b, r2.a)
        ("cmp", "cmp r3, r1, r2, r4", [0.5625, 0.125, 0.25, 1.0]),
        // c5 = 0 >= 0 everywhere: r2
        ("cmp at 0", "cmp r3, c5, r2, r4", [0.5625, 0.625, 0.25, 1.0]),
        ("mov", "mov r3, r1", [0.625, 0.4375, 0.875, 0.6875]),
        ("nop", "nop\nmov r3, r2", [0.5625, 0.625, 0.25, 1.0]),
        // 2 (0.75, 0.25, 0.5, 2.75)
        ("_x2", "add_x2 r3, r1, r2", [0.875, 0.625, 0.75, 1.0]),
        // 4 (0.125, -0.125, -1.5, 1.5)
        ("_x4", "mul_x4 r3, r1, r2", [0.625, 0.375, 0.0, 1.0]),
        // 8 r1 / 4
        ("_x8", "mul_x8 r3, r1, c6", [0.75, 0.375, 1.0, 0.875]),
        // (0.375, 0.125, 0.25, 1.375)
        (
            "_d2",
            "add_d2 r3, r1, r2",
            [0.59375, 0.53125, 0.5625, 0.84375],
        ),
        // (0.03125, -0.03125, -0.375, 0.375)
        (
            "_d4",
            "mul_d4 r3, r1, r2",
            [0.5078125, 0.4921875, 0.40625, 0.59375],
        ),
        // (1.125, -1.625, -1, 1.75) / 8
        (
            "_d8",
            "mad_d8 r3, r1, r2, r4",
            [0.53515625, 0.44921875, 0.46875, 0.5546875],
        ),
        // (0.75, 0.25, 0.5, 1)
        ("_sat", "add_sat r3, r1, r2", [0.6875, 0.5625, 0.625, 0.75]),
        // saturate(0.25, -0.25, -3, 3)
        ("_x2_sat", "mul_x2_sat r3, r1, r2", [0.5625, 0.5, 0.5, 0.75]),
        // (-0.25, 0.75, -2.5, 1.25)
        ("-src", "add r3, -r1, r2", [0.4375, 0.6875, 0.0, 0.8125]),
        // (0.5, 1.25, -0.5, 0.25) r2
        (
            "1-src",
            "mul r3, 1-r1, r2",
            [0.53125, 0.65625, 0.625, 0.625],
        ),
        // (0, -0.75, 1, 0.25) + r2
        ("_bias", "add r3, r1_bias, r2", [0.5625, 0.4375, 0.5, 1.0]),
        // (0, -1.5, 2, 0.5) r2
        ("_bx2", "mul r3, r1_bx2, r2", [0.5, 0.3125, 0.0, 0.75]),
        // (0, 1.5, -2, -0.5) + r2
        ("-_bx2", "add r3, -r1_bx2, r2", [0.5625, 1.0, 0.0, 0.875]),
        // (1, -0.5, 3, 1.5) - (0.5, 1, -2, 4)
        (
            "_x2 source",
            "add r3, r1_x2, -r2_x2",
            [0.625, 0.125, 1.0, 0.0],
        ),
        (
            "replicate .r",
            "mul r3, r1.r, r2",
            [0.53125, 0.5625, 0.375, 0.75],
        ),
        (
            "replicate .g",
            "mul r3, r1.g, r2",
            [0.484375, 0.46875, 0.5625, 0.375],
        ),
        (
            "replicate .b",
            "mul r3, r1.b, r2",
            [0.59375, 0.6875, 0.125, 1.0],
        ),
        (
            "replicate .a",
            "mul r3, r1.a, r2",
            [0.546875, 0.59375, 0.3125, 0.875],
        ),
        // r4, then .rg = r1 + r2, .b = r1 r2, .a = r1 - r2: (0.75, 0.25, -1.5, -1.25)
        (
            "masks",
            "mov r3, r4\nadd r3.rg, r1, r2\nmul r3.b, r1, r2\nsub r3.a, r1, r2",
            [0.6875, 0.5625, 0.125, 0.1875],
        ),
    ];
    check_14(&cases);
}

/// A co-issued pair reads the registers as they were before the pair, and `bem` moves
/// r1.rg by stage 3's matrix (its destination's) applied to r2.rg.
#[test]
fn co_issue_and_bem_match_hand_values() {
    let cases: [(&str, &str, [f64; 4]); 3] = [
        // .rgb = r1 r2; .a reads the pre-pair r3.r = r4.r = 1 (not the pair's 0.125):
        // 1 + r1.a = 1.75
        (
            "co-issue",
            "mov r3, r4\nmul r3.rgb, r1, r2\n+add r3.a, r3.r, r1",
            [0.53125, 0.46875, 0.125, 0.9375],
        ),
        // .a reads the pre-pair r3.r = r1.r = 0.5, not the pair's 0.75
        (
            "co-issue reads before the pair",
            "mov r3, r1\nadd r3.rgb, r3, r2\n+mov r3.a, r3.r",
            [0.6875, 0.5625, 0.625, 0.625],
        ),
        // m = (0.25, -0.5, 1, 0.5): (0.5 + 0.25 x 0.25 + 1 x 0.5, -0.25 - 0.5 x 0.25 + 0.5 x
        // 0.5) = (1.0625, -0.125), then .ba = r4.ba = (0.5, 0.25)
        (
            "bem",
            "bem r3.rg, r1, r2\nphase\nmov r3.ba, r4",
            [0.765625, 0.46875, 0.625, 0.5625],
        ),
    ];
    check_14(&cases);
}

/// v0 and v1 arrive saturated; every written value is held to +-2^60
/// (PixelShader1xMaxValue), which a difference of two held values shows.
#[test]
fn inputs_saturate_and_results_are_held_to_2_pow_60() {
    let mut i = inputs();
    i.color = [[1.5, -0.5, 0.25, 2.0], [-1.0, 0.5, 2.0, 0.25]];
    // (1, 0, 0.25, 1) + (0, 0.5, 1, 0.25)
    let text = format!("{PRE14}\nadd r3, v0, v1\n{OUT}");
    assert_r0(
        "saturated v0 + v1",
        &text,
        &i,
        [0.75, 0.625, 0.8125, 0.8125],
    );
    let big = 2f64.powi(60);
    let i = with_t(5, [1e30, big, -1e30, 0.5]);
    // r3 = (2^60, 2^60, -2^60, 0.5): .r - 2^60 = 0, .b + 2^60 = 0, .g = c6
    let text = format!(
        "{PRE14}\ntexcrd r3, t5\ntexcrd r5, t5\nsub r3.r, r3, r5.g\nadd r3.b, r3, r5.g\n\
         mov r3.g, c6\n{OUT}"
    );
    assert_r0("held to 2^60", &text, &i, [0.5, 0.5625, 0.5, 0.625]);
}

/// `texcrd` and `texld` with `_dz` / `_dw`: x, y, z divided, alpha 1; a zero divisor gives
/// signed FLT_MAX (held to 2^60), and 0 for a zero numerator.
#[test]
fn projective_divides_match_hand_values() {
    // t3 / 0.5 = (2, -3, 1), alpha c6
    let text = format!("{PRE14}\ntexcrd r3.rgb, t3_dz.xyz\nmov r3.a, c6\n{OUT}");
    assert_r0("texcrd _dz", &text, &inputs(), [1.0, 0.0, 0.75, 0.5625]);
    // (t4.x, t4.y, t4.w) / 0.5 = (1, 2, 1)
    let text = format!("{PRE14}\ntexcrd r3.rg, t4_dw.xyw\nmov r3.ba, c7\n{OUT}");
    assert_r0("texcrd _dw", &text, &inputs(), [0.75, 1.0, 0.625, 0.625]);
    // t5 = (-0.5, 0.25, 0) over z = 0: (-2^60, 2^60, 0)
    let text = format!("{PRE14}\ntexcrd r3.rgb, t5_dz.xyz\nmov r3.a, c6\n{OUT}");
    assert_r0("texcrd _dz by 0", &text, &inputs(), [0.0, 1.0, 0.5, 0.5625]);
    // unmodified texcrd keeps w; texld samples at w = 1
    let text = format!("{PRE14}\ntexcrd r3, t4\n{OUT}");
    assert_r0("texcrd", &text, &inputs(), [0.625, 0.75, 0.5625, 0.625]);
    let calls = assert_r0(
        "texld _dz",
        "ps_1_4\ntexld r3, t3_dz.xyz\nmov r0, r3",
        &inputs(),
        [1.0, 0.0, 1.0, 0.5],
    );
    assert_eq!(calls, [(3, [2.0, -3.0, 1.0, 1.0], [0.0; 2])]);
    let calls = exec("ps_1_4\ntexld r3, t4_dw.xyw\nmov r0, r3", &inputs()).1;
    assert_eq!(calls, [(3, [1.0, 2.0, 1.0, 1.0], [0.0; 2])]);
    let calls = exec("ps_1_4\ntexld r2, t1\nmov r0, r2", &inputs()).1;
    assert_eq!(calls, [(2, [0.5, -0.25, 1.5, 1.0], [0.0; 2])]);
}

const PRE1X: &str =
    "def c1, 1, 0, 1, 1\ndef c6, 0.25, 0.25, 0.25, 0.25\ndef c7, 0.5, 0.5, 0.5, 0.5\ntex t0";

/// ps_1_1-1_3 texture instructions after `tex t0` (t0 = the sample at (0.5, 0.25, 1, 1):
/// (0.5, 0.25, 1, 0.125)): each one's samples and its register, by hand.
#[test]
fn ps_1_x_texture_instructions_match_hand_values() {
    type Case = (&'static str, &'static str, [f64; 4], Vec<Call>);
    let t0: Call = (0, [0.5, 0.25, 1.0, 1.0], [0.0; 2]);
    let cases: Vec<Case> = vec![
        ("1_1", "mov r0, t0", [0.5, 0.25, 1.0, 0.125], vec![t0]),
        // clamped (0.5, 0, 1, 1), no sample
        (
            "1_1",
            "texcoord t1\nmad r0, t1, c6, c7",
            [0.625, 0.5, 0.75, 0.75],
            vec![t0],
        ),
        // offset (0.5 x 0.5 - 0.75 x 0.25, 0.25 x 0.5 + 2 x 0.25) = (0.0625, 0.625):
        // (0.5625, 0.375, 1.5, 0.25)
        (
            "1_1",
            "texbem t1, t0\nmad r0, t1, c6, c7",
            [0.640625, 0.59375, 0.875, 0.5625],
            vec![t0, (1, [0.5, -0.25, 1.5, 0.75], [0.0625, 0.625])],
        ),
        // the texbem texel scaled by saturate(1 x 0.5 + 0.125) = 0.625
        (
            "1_1",
            "texbeml t1, t0\nmad r0, t1, c6, c7",
            [0.587890625, 0.55859375, 0.734375, 0.5390625],
            vec![t0, (1, [0.5, -0.25, 1.5, 0.75], [0.0625, 0.625])],
        ),
        // stage 2: 1 x 2 - 0.5 = 1.5 saturates to 1: (0.25, 0.5, -1, 0.375)
        (
            "1_1",
            "texbeml t2, t0\nmad r0, t2, c6, c7",
            [0.5625, 0.625, 0.25, 0.59375],
            vec![t0, (2, [0.25, 0.5, -1.0, 2.0], [0.0; 2])],
        ),
        // stage 3: 1 x -1 + 0.25 saturates to 0; offset (0.25 x 0.5 + 1 x 0.25, -0.5 x 0.5
        // + 0.5 x 0.25)
        (
            "1_1",
            "texbeml t3, t0\nmad r0, t3, c6, c7",
            [0.5; 4],
            vec![t0, (3, [1.0, -1.5, 0.5, 0.25], [0.375, -0.125])],
        ),
        // at (t0.a, t0.r)
        (
            "1_1",
            "texreg2ar t1, t0\nmad r0, t1, c6, c7",
            [0.53125, 0.625, 0.5, 0.5625],
            vec![t0, (1, [0.125, 0.5, 0.0, 1.0], [0.0; 2])],
        ),
        // at (t0.g, t0.b)
        (
            "1_1",
            "texreg2gb t1, t0\nmad r0, t1, c6, c7",
            [0.5625, 0.75, 0.5, 0.5625],
            vec![t0, (1, [0.25, 1.0, 0.0, 1.0], [0.0; 2])],
        ),
        (
            "1_2",
            "texreg2rgb t1, t0\nmad r0, t1, c6, c7",
            [0.625, 0.5625, 0.75, 0.5625],
            vec![t0, (1, [0.5, 0.25, 1.0, 1.0], [0.0; 2])],
        ),
        // t1 . t0 = 0.25 - 0.0625 + 1.5 = 1.6875 everywhere
        (
            "1_2",
            "texdp3 t1, t0\nmad r0, t1, c6, c7",
            [0.921875; 4],
            vec![t0],
        ),
        (
            "1_2",
            "texdp3tex t1, t0\nmad r0, t1, c6, c7",
            [0.921875, 0.5, 0.5, 0.5625],
            vec![t0, (1, [1.6875, 0.0, 0.0, 1.0], [0.0; 2])],
        ),
        // (t1 . t0, t2 . t0) = (1.6875, 0.125 + 0.125 - 1)
        (
            "1_1",
            "texm3x2pad t1, t0\ntexm3x2tex t2, t0\nmad r0, t2, c6, c7",
            [0.921875, 0.3125, 0.5, 0.59375],
            vec![t0, (2, [1.6875, -0.75, 0.0, 1.0], [0.0; 2])],
        ),
        // arithmetic on the t register (the texel, alpha 0.125, not the coordinate):
        // (0.5 t0 + 0.25) / 2 = (0.25, 0.1875, 0.375, 0.15625)
        (
            "1_3",
            "mad_d2 t0, t0, c7, c6\nmad r0, t0, c6, c7",
            [0.5625, 0.546875, 0.59375, 0.5390625],
            vec![t0],
        ),
    ];
    for (version, body, want, calls) in cases {
        let text = format!("ps_{version}\n{PRE1X}\n{body}");
        let got = assert_r0(body, &text, &inputs(), want);
        assert_eq!(got, calls, "{body}");
    }
}

/// The 3x3 sequences with t1..t3 = (1, 2, 0.25, 0), (-1, 1, 0.5, 1), (0.5, -2, 1, 0):
/// n = (1.25, 0.25, 0.75) (n . n = 2.1875), the eye (0, 1, 0) from their w for vspec
/// and c1 = (1, 0, 1) for spec; reflections 2 (n . e) / (n . n) n - e.
#[test]
fn ps_1_x_matrix_sequences_match_hand_values() {
    let mut i = inputs();
    i.texcoord[1] = [1.0, 2.0, 0.25, 0.0];
    i.texcoord[2] = [-1.0, 1.0, 0.5, 1.0];
    i.texcoord[3] = [0.5, -2.0, 1.0, 0.0];
    let pads = "texm3x3pad t1, t0\ntexm3x3pad t2, t0";
    let t0: Call = (0, [0.5, 0.25, 1.0, 1.0], [0.0; 2]);
    let sample = |c: [f64; 3]| vec![t0, (3, [c[0], c[1], c[2], 1.0], [0.0; 2])];
    let (e7, e35) = (1.0 / 7.0, 1.0 / 35.0);
    let cases = [
        ("1_1", "texm3x3tex t3, t0", [1.25, 0.25, 0.75]),
        // n . e = 1.25 + 0.75, k = 4 / 2.1875 = 64/35: (80/35 - 1, 16/35, 48/35 - 1)
        (
            "1_1",
            "texm3x3spec t3, t0, c1",
            [9.0 * e7, 16.0 * e35, 13.0 * e35],
        ),
        // k = 0.5 / 2.1875 = 8/35: (2/7, 2/35 - 1, 6/35)
        (
            "1_1",
            "texm3x3vspec t3, t0",
            [2.0 * e7, -33.0 * e35, 6.0 * e35],
        ),
    ];
    for (version, body, want) in cases {
        let text = format!("ps_{version}\n{PRE1X}\n{pads}\n{body}\nmov r0, v0");
        let (out, calls) = exec(&text, &i);
        assert_eq!(out.color, [0.75, 0.25, 0.5, 1.0], "{body}");
        let want = sample(want);
        assert_eq!(calls.len(), 2, "{body}: {calls:?}");
        assert_eq!((calls[0], calls[1].0, calls[1].2), (want[0], 3, [0.0; 2]));
        assert!(
            close(&calls[1].1, &want[1].1),
            "{body}: {calls:?}, by hand {want:?}"
        );
    }
    // texm3x3 (1_2) writes (n, 1)
    let text = format!("ps_1_2\n{PRE1X}\n{pads}\ntexm3x3 t3, t0\nmad r0, t3, c6, c7");
    assert_r0("texm3x3", &text, &i, [0.8125, 0.5625, 0.6875, 0.75]);
    // a zero normal reflects to -e
    i.texcoord[0] = [0.0, 0.0, 0.0, 1.0];
    let text = format!("ps_1_1\n{PRE1X}\n{pads}\ntexm3x3vspec t3, t0\nmov r0, v0");
    let calls = exec(&text, &i).1;
    assert_eq!(calls[1], (3, [0.0, -1.0, 0.0, 1.0], [0.0; 2]));
}

/// The coordinate a texture dot product reads is held to 2^60 as every register is: t1 .
/// t0 with t1.x = 10^30 equals t2 . t0 with t2.x = 2^60 (both 2^59): their difference is 0
/// (r0.rgb = 0 + 0.5), and t2 itself is positive and large (r0.a saturates to 1).
#[test]
fn a_texture_dot_product_reads_its_coordinate_held_to_2_pow_60() {
    let mut i = inputs();
    i.texcoord[1] = [1e30, 0.0, 0.0, 1.0];
    i.texcoord[2] = [2f64.powi(60), 0.0, 0.0, 1.0];
    let text = format!(
        "ps_1_2\n{PRE1X}\ntexdp3 t1, t0\ntexdp3 t2, t0\nsub r1, t1, t2\nadd r0.rgb, r1, c7\n\
         +mov r0.a, t2"
    );
    assert_r0("held dp3", &text, &i, [0.5, 0.5, 0.5, 1.0]);
}

/// ps_1_1-1_3 `cnd` compares r0.a once: greater than 0.5 picks the first choice.
#[test]
fn ps_1_1_cnd_compares_r0_alpha_with_one_half() {
    for (a, want) in [
        ("0.5", [0.0, 1.0, 0.0, 1.0]),
        ("0.625", [1.0, 0.0, 0.0, 1.0]),
    ] {
        let text = format!(
            "ps_1_1\ndef c2, 1, 1, 1, {a}\ndef c3, 1, 0, 0, 1\ndef c4, 0, 1, 0, 1\n\
             mov r0, c2\ncnd r0, r0.a, c3, c4"
        );
        assert_r0(a, &text, &inputs(), want);
    }
}

/// `texkill` discards where x, y or z (not w) is negative: in 1_1-1_3 and for a 1_4 `t`
/// the coordinate, for a 1_4 `r` the register.
#[test]
fn texkill_reads_x_y_z_of_its_operand() {
    let overwritten = "ps_1_4\ndef c0, 0.5, 0.5, 0.5, 0.5\ntexcrd r1.rgb, t1\nmov r1.rgb, c0\n\
                       phase\ntexkill r1\nmov r0, v0";
    let cases: [(&str, PsInputs, bool); 8] = [
        ("ps_1_1\ntexkill t2\nmov r0, v0", inputs(), true),
        (
            "ps_1_1\ntexkill t3\nmov r0, v0",
            with_t(3, [1.0, 0.5, 0.5, -0.25]),
            false,
        ),
        (
            "ps_1_1\ntexkill t3\nmov r0, v0",
            with_t(3, [0.0, 0.0, 0.0, 1.0]),
            false,
        ),
        (
            "ps_1_1\ntexkill t3\nmov r0, v0",
            with_t(3, [0.0, 0.0, -0.5, 1.0]),
            true,
        ),
        // two kills stay a kill
        ("ps_1_1\ntexkill t1\ntexkill t2\nmov r0, v0", inputs(), true),
        ("ps_1_4\ntexkill t2\nmov r0, v1", inputs(), true),
        (
            "ps_1_4\ntexcrd r1.rgb, t1\nphase\ntexkill r1\nmov r0, v0",
            inputs(),
            true,
        ),
        // r1 overwritten with c0 (positive) though t1.y is negative
        (overwritten, inputs(), false),
    ];
    for (text, i, killed) in cases {
        let (out, calls) = exec(text, &i);
        assert_eq!(out.killed, killed, "{text}\n{:?}", i.texcoord);
        assert!(calls.is_empty(), "{text}");
    }
}

/// The depths: `texdepth` r5.r / r5.g and `texm3x2depth` (t1 . t0) / (t2 . t0), each
/// clamped to [0, 1] and 1 where the divisor is 0.
#[test]
fn depth_instructions_match_hand_values() {
    for (zw, want) in [
        ("0.25, 0.5", 0.5),
        ("0.25, 0", 1.0),
        ("1, 0.5", 1.0),
        ("-0.25, 0.5", 0.0),
    ] {
        let text =
            format!("ps_1_4\ndef c0, {zw}, 0, 0\nmov r5, c0\nphase\ntexdepth r5\nmov r0, v0");
        let (out, calls) = exec(&text, &inputs());
        assert_eq!(out.depth, Some(want), "{text}");
        assert_eq!(out.color, [0.75, 0.25, 0.5, 1.0]);
        assert!(calls.is_empty() && !out.killed);
    }
    // t1 . t0 = 1.6875; t2 . t0 = 0.25 + 0.25 + 2 = 2.5, 0, 2 x 0.5 = 1, -1
    for (t2, want) in [
        ([0.5, 1.0, 2.0, 0.0], 1.6875 / 2.5),
        ([0.0; 4], 1.0),
        ([2.0, 0.0, 0.0, 0.0], 1.0),
        ([-2.0, 0.0, 0.0, 0.0], 0.0),
    ] {
        let text = format!("ps_1_3\n{PRE1X}\ntexm3x2pad t1, t0\ntexm3x2depth t2, t0\nmov r0, v0");
        let (out, calls) = exec(&text, &with_t(2, t2));
        assert!(
            (out.depth.unwrap() - want).abs() <= 1e-12,
            "{t2:?}: {out:?}, by hand {want}"
        );
        assert_eq!(calls.len(), 1);
    }
}
