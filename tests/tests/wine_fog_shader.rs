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
//! Pending: the rows with a pixel shader (ps_1_1, issue 22) and vs_2_0 (not an assembler
//! this engine has).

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

/// Row `(vfog, tfog)`'s frame `j`: the quad at its z drawn by `shader`.
fn frame(shader: &str, vfog: FogMode, tfog: FogMode, j: u32) -> Scene {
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
    let program = s
        .programs
        .register_vertex_assembly("wine.vsh", shader, &[[0.0; 4]; 96], VsBindings::default())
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
