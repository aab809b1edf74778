//! The setups Wine's d3d9 pixel shader tests share (`tests/tests/wine_ps*.rs`): a 640x480
//! scene with identity matrices, quads in strip order, assembly registration, Wine's
//! `color_match` check.

use engine::glam::{Vec2, Vec3};
use engine::{load_scene_str, MeshData, PsSource, Scene, ShaderProgram, Vertex, VsSource};

use crate::{color_match, d3dcolor};

/// A Wine-like scene: 640x480, identity matrices, `states` (a scene file's states block).
pub fn wine_scene(clear: u32, states: &str) -> Scene {
    let c = d3dcolor(clear);
    load_scene_str(
        &format!(
            "(size: (640, 480), clear_color: ({}, {}, {}, {}), states: ({states}))",
            c.x, c.y, c.z, c.w
        ),
        "wine_ps.ron",
    )
    .unwrap()
    .scene
}

/// A quad from (x0, y0) to (x1, y1) at depth `z` (strip order (x0,y0) (x0,y1) (x1,y0)
/// (x1,y1)), texture coordinates `uv(corner)`, corner 0..4 in strip order.
pub fn quad(rect: [f32; 4], z: [f32; 4], uv: impl Fn(usize) -> Vec2) -> MeshData {
    let [x0, y0, x1, y1] = rect;
    let corners = [(x0, y0), (x0, y1), (x1, y0), (x1, y1)];
    let vertices = corners
        .iter()
        .enumerate()
        .map(|(k, &(x, y))| Vertex {
            texcoord: uv(k),
            ..Vertex::new(Vec3::new(x, y, z[k]), Vec3::ZERO)
        })
        .collect();
    MeshData::new(vertices, engine::mesh::strip_to_list(4), false, false)
}

/// The strip's (0,0) (0,1) (1,0) (1,1) corners: u left to right, v bottom to top.
pub fn unit_uv(k: usize) -> Vec2 {
    Vec2::new((k / 2) as f32, (k % 2) as f32)
}

/// Registers a pixel shader (and optionally a vertex shader) in `scene`.
pub fn program(scene: &mut Scene, vs: Option<&str>, ps: &str, c: &[[f32; 4]; 8]) -> ShaderProgram {
    let vs = vs.map(|text| VsSource {
        text,
        declaration: &[],
        constants: &[[0.0; 4]; 96],
        bindings: Default::default(),
    });
    let ps = PsSource {
        text: ps,
        constants: c,
    };
    scene
        .programs
        .register_assembly("wine.psh", vs, Some(ps))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Asserts `got` is within `tolerance` per channel of Wine's `want`, naming `case`.
pub fn check(got: u32, want: u32, tolerance: u32, case: &str) {
    assert!(
        color_match(got, want, tolerance),
        "{case}: 0x{got:08x}, Wine expects 0x{want:08x} (tolerance {tolerance})"
    );
}
