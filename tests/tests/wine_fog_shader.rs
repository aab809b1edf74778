//! Wine's d3d9 `fog_with_shader_test`, the rows with a vs_1_1 vertex shader and the
//! fixed-function pixel stage (rows 5 to 9 and 20 to 23): a full-screen red quad at z =
//! 0.001 + j / 10.02 (j = 0..10), drawn by `mov oPos, v0` shaders (so the camera is
//! irrelevant), FOGSTART 0.1, FOGEND 0.9, FOGDENSITY 1, FOGCOLOR green, read at (128, 240)
//! with Wine's tolerance of 13 per channel (alpha masked), each j a frame of its own.
//!
//! What the rows show: a shader that writes no oFog is fully fogged when both fog modes
//! are NONE; table fog ignores oFog and uses z whatever the vertex mode; without table fog
//! oFog is the factor whatever FOGVERTEXMODE says. The same frames through the f64 raster
//! driving the interpreter (`scene_tests::raster`) land within 1 LSB of the GPU.
//! The rows with the ps_1_1 pixel shader `mov r0, v0` (0-4 after the fixed-function
//! vertex stage, 10-19, 28-31 and 44-46 after these vertex shaders) land on the same
//! curves: the fixed-function fog still applies after a pixel shader. Not here: the rows
//! with vs_2_0 or ps_2_0 (not assemblers this engine has).

use engine::glam::{Mat4, Vec3};
use engine::vs_asm::wgsl::VsBindings;
use engine::{FogMode, Mesh, MeshData, RenderStates, Scene, Vertex};
use scene_tests::{color_match, d3dcolor, pixel, renderer};

/// `vertex_shader_code1`: no oFog.
const NON_FOGGY: &str = "vs_1_1\ndcl_position v0\ndcl_color0 v1\nmov oPos, v0\nmov oD0, v1\n";

/// `vertex_shader_code2`: oFog = 1.25 (0.9 - z), linear fog from 0.1 to 0.9 in the shader.
const FOGGY: &str = "vs_1_1\ndcl_position v0\ndcl_color0 v1\n\
                     def c0, -1.25, 0.0, -0.9, 0.0\nmov oPos, v0\nmov oD0, v1\n\
                     add r0, v0.z, c0.z\nmul oFog, r0.x, c0.x\n";

/// The linear table fog curve (and fixed-function linear vertex fog) over j = 0..10.
const TABLE_LIN: [u32; 11] = [
    0xff0000, 0xff0000, 0xdf2000, 0xbf4000, 0x9f6000, 0x7f8000, 0x5fa000, 0x40bf00, 0x20df00,
    0x00ff00, 0x00ff00,
];
/// The foggy shader's oFog curve.
const SHADER_FOG: [u32; 11] = [
    0xff0000, 0xfe0100, 0xde2100, 0xbf4000, 0x9f6000, 0x7f8000, 0x5fa000, 0x3fc000, 0x1fe000,
    0x00ff00, 0x00ff00,
];
const ALL_GREEN: [u32; 11] = [0x00ff00; 11];

/// (Wine's row, shader, FOGVERTEXMODE, FOGTABLEMODE, expected colours).
const ROWS: [(u32, &str, FogMode, FogMode, [u32; 11]); 9] = [
    (5, NON_FOGGY, FogMode::None, FogMode::None, ALL_GREEN),
    (6, NON_FOGGY, FogMode::None, FogMode::Linear, TABLE_LIN),
    (7, NON_FOGGY, FogMode::Exp, FogMode::Linear, TABLE_LIN),
    (8, NON_FOGGY, FogMode::Exp2, FogMode::Linear, TABLE_LIN),
    (9, NON_FOGGY, FogMode::Linear, FogMode::Linear, TABLE_LIN),
    (20, FOGGY, FogMode::None, FogMode::None, SHADER_FOG),
    (21, FOGGY, FogMode::Exp, FogMode::None, SHADER_FOG),
    (22, FOGGY, FogMode::Exp2, FogMode::None, SHADER_FOG),
    (23, FOGGY, FogMode::Linear, FogMode::None, SHADER_FOG),
];

/// The exponential table fog curves (density 1) over j = 0..10.
const TABLE_EXP: [u32; 11] = [
    0xff0000, 0xe71800, 0xd12e00, 0xbd4200, 0xab5400, 0x9b6400, 0x8d7200, 0x7f8000, 0x738c00,
    0x689700, 0x5ea100,
];
const TABLE_EXP2: [u32; 11] = [
    0xfd0200, 0xf50200, 0xf50a00, 0xe91600, 0xd92600, 0xc73800, 0xb24d00, 0x9c6300, 0x867900,
    0x728d00, 0x5ea100,
];

/// `pixel_shader_code1`: ps_1_1 `mov r0, v0`.
const PS_1_1: &str = "ps_1_1\nmov r0, v0";

/// A row with the ps_1_1 shader.
type PsRow = (u32, Option<&'static str>, FogMode, FogMode, [u32; 11]);

/// The rows with the ps_1_1 shader: (Wine's row, vertex shader (None: fixed function),
/// FOGVERTEXMODE, FOGTABLEMODE, expected colours).
const PS_ROWS: [PsRow; 22] = [
    (0, None, FogMode::None, FogMode::Linear, TABLE_LIN),
    (1, None, FogMode::Exp, FogMode::Linear, TABLE_LIN),
    (2, None, FogMode::Exp2, FogMode::Linear, TABLE_LIN),
    (3, None, FogMode::Linear, FogMode::None, TABLE_LIN),
    (4, None, FogMode::Linear, FogMode::Linear, TABLE_LIN),
    (10, Some(NON_FOGGY), FogMode::None, FogMode::None, ALL_GREEN),
    (
        11,
        Some(NON_FOGGY),
        FogMode::Linear,
        FogMode::None,
        ALL_GREEN,
    ),
    (12, Some(NON_FOGGY), FogMode::Exp, FogMode::None, ALL_GREEN),
    (13, Some(NON_FOGGY), FogMode::Exp2, FogMode::None, ALL_GREEN),
    (
        14,
        Some(NON_FOGGY),
        FogMode::None,
        FogMode::Linear,
        TABLE_LIN,
    ),
    (
        15,
        Some(NON_FOGGY),
        FogMode::Exp,
        FogMode::Linear,
        TABLE_LIN,
    ),
    (
        16,
        Some(NON_FOGGY),
        FogMode::Exp2,
        FogMode::Linear,
        TABLE_LIN,
    ),
    (
        17,
        Some(NON_FOGGY),
        FogMode::Linear,
        FogMode::Linear,
        TABLE_LIN,
    ),
    (18, Some(NON_FOGGY), FogMode::None, FogMode::Exp, TABLE_EXP),
    (
        19,
        Some(NON_FOGGY),
        FogMode::None,
        FogMode::Exp2,
        TABLE_EXP2,
    ),
    (28, Some(FOGGY), FogMode::None, FogMode::None, SHADER_FOG),
    (29, Some(FOGGY), FogMode::Exp, FogMode::None, SHADER_FOG),
    (30, Some(FOGGY), FogMode::Exp2, FogMode::None, SHADER_FOG),
    (31, Some(FOGGY), FogMode::Linear, FogMode::None, SHADER_FOG),
    (44, Some(FOGGY), FogMode::None, FogMode::Exp, TABLE_EXP),
    (45, Some(FOGGY), FogMode::None, FogMode::Exp2, TABLE_EXP2),
    (46, Some(FOGGY), FogMode::None, FogMode::Linear, TABLE_LIN),
];

/// Row `(vfog, tfog)`'s frame `j`: the quad at its z drawn by `shader`.
fn frame(shader: &str, vfog: FogMode, tfog: FogMode, j: u32) -> Scene {
    frame_with(Some(shader), None, vfog, tfog, j)
}

/// [`frame`] with either shader optional.
fn frame_with(vs: Option<&str>, ps: Option<&str>, vfog: FogMode, tfog: FogMode, j: u32) -> Scene {
    let mut s = Scene::new();
    s.clear_color = d3dcolor(0xffff00ff);
    s.states = RenderStates {
        lighting: false,
        fog_enable: true,
        fog_color: d3dcolor(0xff00ff00),
        fog_vertex_mode: vfog,
        fog_table_mode: tfog,
        fog_start: 0.1,
        fog_end: 0.9,
        ..RenderStates::default()
    };
    let id = engine::d3d_from_mat4(&Mat4::IDENTITY);
    s.world.spawn((engine::Camera::from_d3d(&id, &id),));
    let z = 0.001 + j as f32 / 10.02;
    let v = |x, y| Vertex {
        color1: d3dcolor(0xffff0000),
        ..Vertex::new(Vec3::new(x, y, z), Vec3::ZERO)
    };
    let vertices = vec![v(-1.0, -1.0), v(-1.0, 1.0), v(1.0, -1.0), v(1.0, 1.0)];
    let mesh = MeshData::new(vertices, engine::mesh::strip_to_list(4), true, false);
    let vs = vs.map(|text| engine::VsSource {
        text,
        declaration: &[],
        constants: &[[0.0; 4]; 96],
        bindings: VsBindings::default(),
    });
    let ps = ps.map(|text| engine::PsSource {
        text,
        constants: &[[0.0; 4]; 8],
    });
    let program = s
        .programs
        .register_assembly("wine", vs, ps)
        .unwrap_or_else(|e| panic!("{e}"));
    s.world.spawn((Mesh::new(mesh), program));
    s
}

#[test]
fn fog_with_shader_test_vs_1_1_rows_without_a_pixel_shader() {
    let Some(mut r) = renderer() else { return };
    for (row, shader, vfog, tfog, want) in ROWS {
        for (j, &want) in want.iter().enumerate() {
            let s = frame(shader, vfog, tfog, j as u32);
            let img = r.render(&s, 640, 480).unwrap();
            let got = pixel(&img, 128, 240);
            assert!(
                color_match(got, want, 13),
                "row {row} ({vfog:?} / {tfog:?}) j = {j}: 0x{got:06x}, Wine expects 0x{want:06x} \
                 (tolerance 13)"
            );
        }
    }
}

#[test]
fn fog_with_shader_test_frames_match_the_f64_raster() {
    let Some(mut r) = renderer() else { return };
    // one row of each kind (no oFog, table fog over it, oFog), every third z; a smaller
    // target keeps the debug-built raster quick (the quad covers it whatever its size)
    for (row, shader, vfog, tfog, _) in [ROWS[0], ROWS[2], ROWS[5]] {
        for j in [0, 3, 6, 9] {
            let s = frame(shader, vfog, tfog, j);
            let img = r.render(&s, 64, 48).unwrap();
            let diff = scene_tests::raster::rasterize(&s, 64, 48).compare(&img);
            assert!(
                diff.compared > 2500 && diff.max_lsb <= 1,
                "row {row} j = {j}: {diff:?}"
            );
        }
    }
}

#[test]
fn fog_with_shader_test_ps_1_1_rows() {
    let Some(mut r) = renderer() else { return };
    for (row, vs, vfog, tfog, want) in PS_ROWS {
        for (j, &want) in want.iter().enumerate() {
            let s = frame_with(vs, Some(PS_1_1), vfog, tfog, j as u32);
            let img = r.render(&s, 640, 480).unwrap();
            let got = pixel(&img, 128, 240);
            assert!(
                color_match(got, want, 13),
                "ps_1_1 row {row} ({vfog:?} / {tfog:?}) j = {j}: 0x{got:06x}, Wine expects \
                 0x{want:06x} (tolerance 13)"
            );
        }
    }
}
