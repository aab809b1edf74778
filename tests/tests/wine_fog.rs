//! Wine's d3d9 `visual.c` fog tests, rebuilt with Wine's setups, pixel positions and
//! tolerances (640x480, `XYZ | DIFFUSE | SPECULAR` vertices; the matrices each test sets):
//! `fog_test` (the untransformed parts: the fog sources, FOGSTART == FOGEND, reversed fog,
//! table fog through a world matrix and an affine projection, RANGEFOGENABLE),
//! `fog_special_test` (its fixed-function rows), `test_fog_interpolation` (all 8 rows,
//! FLAT included), `test_negative_fixedfunction_fog` (all four rows) and
//! `test_table_fog_zw` (all eight rows); the pre-transformed (`D3DFVF_XYZRHW`) quads of
//! `fog_test` parts 1 and 2 are drawn as Wine draws them, in the same frame.
//!
//! `fog_with_shader_test`'s vs_1_1 rows without a pixel shader are `wine_fog_shader.rs`.
//! Pending: `fog_special_test` rows 1-3 and 5-7 and the pixel-shader rows wait for the
//! ps_1_x assembler. D3D9 sets fog states between draws; here the render
//! states are the scene's, so each state change is a scene of its own.

use engine::glam::{Mat4, Vec3, Vec4};
use engine::{
    d3d_from_mat4, ArgSource, Camera, FogMode, Mesh, MeshData, PretransformedVertex, RenderStates,
    Scene, ShadeMode, StageOps, TextureArg, TextureOp, Textures, Transform, Vertex,
};
use scene_tests::{color_match, d3dcolor, pixel, renderer};

/// One vertex: position, diffuse and specular (0xAARRGGBB).
type V = ([f32; 3], u32, u32);

fn mesh(vertices: &[V], indices: Vec<u32>) -> Mesh {
    let v = vertices
        .iter()
        .map(|&(p, d, s)| Vertex {
            color1: d3dcolor(d),
            color2: d3dcolor(s),
            ..Vertex::new(Vec3::from_array(p), Vec3::ZERO)
        })
        .collect();
    Mesh::new(MeshData::new(v, indices, true, true))
}

/// A pre-transformed (XYZRHW) quad of 4 corners (x, y, z, rhw) drawn with Wine's indices
/// {0, 1, 2, 2, 3, 0}; specular absent when `specular` is `None`.
fn screen_quad(corners: [[f32; 4]; 4], diffuse: u32, specular: Option<u32>) -> Mesh {
    let v: Vec<PretransformedVertex> = corners
        .iter()
        .map(|&p| PretransformedVertex {
            position: Vec4::from_array(p),
            color1: d3dcolor(diffuse),
            color2: d3dcolor(specular.unwrap_or(0)),
            ..Default::default()
        })
        .collect();
    let indices = vec![0, 1, 2, 2, 3, 0];
    Mesh::new(MeshData::pretransformed(
        &v,
        indices,
        true,
        specular.is_some(),
    ))
}

/// `fog_test`'s transformed_1 (upper-right quarter) and transformed_2 (lower-right).
const UPPER_RIGHT_SCREEN: [[f32; 4]; 4] = [
    [320.0, 0.0, 1.0, 1.0],
    [640.0, 0.0, 1.0, 1.0],
    [640.0, 240.0, 1.0, 1.0],
    [320.0, 240.0, 1.0, 1.0],
];
const LOWER_RIGHT_SCREEN: [[f32; 4]; 4] = [
    [320.0, 240.0, 1.0, 1.0],
    [640.0, 240.0, 1.0, 1.0],
    [640.0, 480.0, 1.0, 1.0],
    [320.0, 480.0, 1.0, 1.0],
];
const YELLOW: u32 = 0xffffff00;

/// A quad of 4 corners drawn with Wine's indices {0, 1, 2, 2, 3, 0}.
fn quad(corners: [[f32; 3]; 4], diffuse: u32, specular: u32) -> Mesh {
    let v: Vec<V> = corners.iter().map(|&p| (p, diffuse, specular)).collect();
    mesh(&v, vec![0, 1, 2, 2, 3, 0])
}

/// A scene with fog states, identity matrices unless given, clear colour `clear`.
fn scene(clear: u32, states: RenderStates, projection: Mat4) -> Scene {
    let mut s = Scene::new();
    s.clear_color = d3dcolor(clear);
    s.states = states;
    let view = d3d_from_mat4(&Mat4::IDENTITY);
    s.world
        .spawn((Camera::from_d3d(&view, &d3d_from_mat4(&projection)),));
    s
}

/// Wine's fog_test states: ZENABLE and LIGHTING off, FOGENABLE on, green fog.
fn fog_states(vertex: FogMode, table: FogMode, start: f32, end: f32) -> RenderStates {
    RenderStates {
        z_enable: false,
        lighting: false,
        cull_mode: engine::CullMode::None,
        fog_enable: true,
        fog_color: d3dcolor(0xff00ff00),
        fog_vertex_mode: vertex,
        fog_table_mode: table,
        fog_start: start,
        fog_end: end,
        ..RenderStates::default()
    }
}

fn check(img: &image::RgbaImage, (x, y): (u32, u32), want: u32, tol: u32, case: &str) {
    let got = pixel(img, x, y);
    assert!(
        color_match(got, want, tol),
        "{case}: ({x}, {y}) is 0x{got:06x}, Wine expects 0x{want:06x} (tolerance {tol})"
    );
}

const LOWER_LEFT: fn(f32) -> [[f32; 3]; 4] = |z| {
    [
        [-1.0, -1.0, z],
        [-1.0, 0.0, z],
        [0.0, 0.0, z],
        [0.0, -1.0, z],
    ]
};
const UPPER_LEFT: fn(f32) -> [[f32; 3]; 4] =
    |z| [[-1.0, 0.0, z], [-1.0, 1.0, z], [0.0, 1.0, z], [0.0, 0.0, z]];
const RED: u32 = 0xffff0000;
const SPEC: u32 = 0xff000000;

#[test]
fn fog_test_parts_1_to_5() {
    let Some(mut r) = renderer() else { return };
    let mut draw = |states: RenderStates, clear: u32, proj: Mat4, objects: Vec<(Mesh, Mat4)>| {
        let mut s = scene(clear, states, proj);
        for (m, world) in objects {
            s.world.spawn((
                m,
                Transform {
                    world_from_object: world,
                },
            ));
        }
        r.render(&s, 640, 480).unwrap()
    };
    let id = Mat4::IDENTITY;
    let none = FogMode::None;
    let lin = FogMode::Linear;
    // part 1: both modes NONE (f = specular alpha = 1), then vertex LINEAR at z = 1
    let img = draw(
        fog_states(none, none, 0.0, 1.0),
        0xffff00ff,
        id,
        vec![(quad(LOWER_LEFT(0.1), RED, SPEC), id)],
    );
    check(
        &img,
        (160, 360),
        0xff0000,
        0,
        "both NONE: the specular alpha, 1",
    );
    let img = draw(
        fog_states(lin, none, 0.0, 1.0),
        0xffff00ff,
        id,
        vec![(quad(UPPER_LEFT(1.0), RED, SPEC), id)],
    );
    check(&img, (160, 120), 0x00ff00, 1, "vertex LINEAR at z = 1");
    // part 1, XYZRHW: vertex LINEAR reads the specular alpha (1: unfogged); table LINEAR
    // the vertex z (1: fully fogged)
    let img = draw(
        fog_states(lin, none, 0.0, 1.0),
        0xffff00ff,
        id,
        vec![(screen_quad(UPPER_RIGHT_SCREEN, YELLOW, Some(SPEC)), id)],
    );
    check(&img, (480, 120), 0xffff00, 0, "XYZRHW, vertex LINEAR");
    let img = draw(
        fog_states(lin, lin, 0.0, 1.0),
        0xffff00ff,
        id,
        vec![(screen_quad(LOWER_RIGHT_SCREEN, YELLOW, Some(SPEC)), id)],
    );
    check(
        &img,
        (480, 360),
        0x00ff00,
        1,
        "XYZRHW, table LINEAR at z = 1",
    );
    // part 2: FOGSTART == FOGEND: vertex fog fogs everything
    let img = draw(
        fog_states(lin, none, 512.0, 512.0),
        0xff0000ff,
        id,
        vec![
            (quad(LOWER_LEFT(0.1), RED, SPEC), id),
            (quad(UPPER_LEFT(1.0), RED, SPEC), id),
            (screen_quad(UPPER_RIGHT_SCREEN, YELLOW, Some(SPEC)), id),
        ],
    );
    check(&img, (160, 360), 0x00ff00, 1, "start == end, z = 0.1");
    check(&img, (160, 120), 0x00ff00, 1, "start == end, z = 1");
    check(
        &img,
        (480, 120),
        0xffff00,
        0,
        "start == end, XYZRHW: specular alpha",
    );
    // part 3: reversed (start 0.8 > end 0.2): the formula, then clamped
    let blue = 0x000000ff;
    let q = |c: [[f32; 3]; 4]| (quad(c, blue, 0), id);
    let img = draw(
        fog_states(lin, none, 0.8, 0.2),
        0xffff0000,
        id,
        vec![
            q(LOWER_LEFT(0.1)),
            q([
                [0.0, -1.0, 0.9],
                [0.0, 0.0, 0.9],
                [1.0, 0.0, 0.9],
                [1.0, -1.0, 0.9],
            ]),
            q([
                [0.0, 0.0, 0.4],
                [0.0, 1.0, 0.4],
                [1.0, 1.0, 0.4],
                [1.0, 0.0, 0.4],
            ]),
            q(UPPER_LEFT(0.7)),
        ],
    );
    check(&img, (160, 360), 0x00ff00, 1, "reversed, z = 0.1");
    check(&img, (160, 120), 0x002bd4, 2, "reversed, z = 0.7");
    check(&img, (480, 120), 0x00aa55, 2, "reversed, z = 0.4");
    check(&img, (480, 360), 0x0000ff, 0, "reversed, z = 0.9");
    // part 4a: table fog after a world matrix (z - 0.5)
    let world1 = Mat4::from_translation(Vec3::new(0.0, 0.0, -0.5));
    let img = draw(
        fog_states(none, lin, 0.0, 1.0),
        0xffff00ff,
        id,
        vec![
            (quad(LOWER_LEFT(0.5), RED, SPEC), world1),
            (quad(UPPER_LEFT(1.5), RED, SPEC), world1),
        ],
    );
    check(&img, (160, 360), 0xff0000, 4, "table fog, z 0.5 - 0.5");
    check(&img, (160, 120), 0x00ff00, 1, "table fog, z 1.5 - 0.5");
    // part 4b: an affine projection (z - 1): table fog from the projected z
    let world2 = Mat4::from_translation(Vec3::new(0.0, 0.0, 1.0));
    let proj = Mat4::from_translation(Vec3::new(0.0, 0.0, -1.0));
    let img = draw(
        fog_states(none, lin, 0.0, 1.0),
        0xffff00ff,
        proj,
        vec![
            (quad(LOWER_LEFT(0.1), RED, SPEC), world2),
            (quad(UPPER_LEFT(1.0), RED, SPEC), world2),
        ],
    );
    check(
        &img,
        (160, 360),
        0xe51900,
        4,
        "table fog from the projected z = 0.1",
    );
    check(
        &img,
        (160, 120),
        0x00ff00,
        1,
        "table fog from the projected z = 1",
    );
    // part 5: RANGEFOGENABLE, start 0.75, end 0.75001, a full-screen quad at z = 0.5
    let full = [
        [-1.0, -1.0, 0.5],
        [-1.0, 1.0, 0.5],
        [1.0, 1.0, 0.5],
        [1.0, -1.0, 0.5],
    ];
    let corners = [(10, 10), (630, 10), (10, 470), (630, 470)];
    let mut states = fog_states(none, lin, 0.75, 0.75001);
    states.range_fog_enable = true;
    let img = draw(states, 0xffff00ff, id, vec![(quad(full, RED, SPEC), id)]);
    for p in corners {
        check(&img, p, 0xff0000, 0, "table fog ignores RANGEFOGENABLE");
    }
    let mut states = fog_states(lin, none, 0.75, 0.75001);
    states.range_fog_enable = true;
    let img = draw(states, 0xffff00ff, id, vec![(quad(full, RED, SPEC), id)]);
    for p in corners {
        check(
            &img,
            p,
            0x00ff00,
            1,
            "vertex range fog: distance 1.5 at every vertex",
        );
    }
}

#[test]
fn fog_special_test_fixed_function_rows() {
    let Some(mut r) = renderer() else { return };
    let v: Vec<V> = [
        [-1.0, -1.0, 0.0],
        [-1.0, 1.0, 0.0],
        [1.0, -1.0, 1.0],
        [1.0, 1.0, 1.0],
    ]
    .iter()
    .map(|&p| (p, 0xff00ff00, 0))
    .collect();
    for (vertex, table, left, right) in [
        (FogMode::Linear, FogMode::None, 0xff0000, 0xff0000),
        (FogMode::None, FogMode::Linear, 0x00ff00, 0xff0000),
    ] {
        let states = RenderStates {
            lighting: false,
            cull_mode: engine::CullMode::None,
            fog_enable: true,
            fog_color: d3dcolor(0xffff0000),
            fog_vertex_mode: vertex,
            fog_table_mode: table,
            fog_start: 0.5,
            fog_end: 0.5,
            ..RenderStates::default()
        };
        let mut s = scene(0xff0000ff, states, Mat4::IDENTITY);
        s.world.spawn((mesh(&v, engine::mesh::strip_to_list(4)),));
        let img = r.render(&s, 640, 480).unwrap();
        let case = format!("start == end, vertex {vertex:?}, table {table:?}");
        check(&img, (310, 240), left, 1, &case);
        check(&img, (330, 240), right, 1, &case);
    }
}

#[test]
fn test_fog_interpolation_all_rows() {
    let Some(mut r) = renderer() else { return };
    let v: Vec<V> = vec![
        ([-1.0, -1.0, 0.0], 0xffff0000, 0xff000000),
        ([-1.0, 1.0, 0.0], 0xffff0000, 0xff000000),
        ([1.0, -1.0, 1.0], 0xffff0000, 0x00000000),
        ([1.0, 1.0, 1.0], 0xffff0000, 0x00000000),
    ];
    use FogMode::{Exp, None as N};
    let rows = [
        (N, N, ShadeMode::Flat, 0x007f80),
        (N, N, ShadeMode::Gouraud, 0x007f80),
        (Exp, N, ShadeMode::Flat, 0x007f80),
        (Exp, N, ShadeMode::Gouraud, 0x007f80),
        (N, Exp, ShadeMode::Flat, 0x00ea15),
        (N, Exp, ShadeMode::Gouraud, 0x00ea15),
        (Exp, Exp, ShadeMode::Flat, 0x00ea15),
        (Exp, Exp, ShadeMode::Gouraud, 0x00ea15),
    ];
    for (vertex, table, shade, middle) in rows {
        let states = RenderStates {
            lighting: false,
            z_enable: false,
            cull_mode: engine::CullMode::None,
            shade_mode: shade,
            fog_enable: true,
            fog_color: d3dcolor(0x0000ff00),
            fog_density: 5.0,
            fog_vertex_mode: vertex,
            fog_table_mode: table,
            texture_factor: d3dcolor(0x000000ff),
            ..RenderStates::default()
        };
        let mut s = scene(0x00808080, states, Mat4::IDENTITY);
        let mut t = Textures::default();
        let tf = TextureArg::new(ArgSource::TFactor);
        t.set_ops(
            0,
            StageOps::default_for(0).color(TextureOp::SelectArg1, tf, tf),
        );
        s.world.spawn((mesh(&v, engine::mesh::strip_to_list(4)), t));
        let img = r.render(&s, 640, 480).unwrap();
        let case = format!("vertex {vertex:?}, table {table:?}, {shade:?}");
        check(&img, (0, 240), 0x0000ff, 2, &case);
        check(&img, (320, 240), middle, 2, &case);
        check(&img, (639, 240), 0x00fd02, 2, &case);
    }
}

#[test]
fn test_negative_fixedfunction_fog_pretransformed_rows() {
    let Some(mut r) = renderer() else { return };
    // table fog from the screen z = -0.5 as given: no abs (rows 0 and 1)
    let tquad = [
        [0.0, 0.0, -0.5, 1.0],
        [640.0, 0.0, -0.5, 1.0],
        [640.0, 480.0, -0.5, 1.0],
        [0.0, 480.0, -0.5, 1.0],
    ];
    for (start, end, want) in [(0.0, 1.0, 0xff0000), (-1.0, 0.0, 0x808000)] {
        let mut states = fog_states(FogMode::None, FogMode::Linear, start, end);
        states.fog_color = d3dcolor(0x0000ff00);
        let mut s = scene(0x000000ff, states, Mat4::IDENTITY);
        s.world.spawn((screen_quad(tquad, RED, None),));
        let img = r.render(&s, 640, 480).unwrap();
        let case = format!("XYZRHW, table LINEAR from z = -0.5, start {start}, end {end}");
        check(&img, (320, 240), want, 2, &case);
    }
}

#[test]
fn test_table_fog_zw_all_rows() {
    let Some(mut r) = renderer() else { return };
    // table fog of XYZRHW vertices from z whatever the rhw and ZENABLE
    let rows = [
        (0.7, 0.0, true, 0x4cb200),
        (0.7, 0.0, false, 0x4cb200),
        (0.7, 0.3, true, 0x4cb200),
        (0.7, 0.3, false, 0x4cb200),
        (0.7, 3.0, true, 0x4cb200),
        (0.7, 3.0, false, 0x4cb200),
        (0.3, 0.0, true, 0xb24c00),
        (0.3, 0.0, false, 0xb24c00),
    ];
    for (z, rhw, z_enable, want) in rows {
        let states = RenderStates {
            lighting: false,
            z_enable,
            cull_mode: engine::CullMode::None,
            fog_enable: true,
            fog_color: d3dcolor(0x0000ff00),
            fog_table_mode: FogMode::Linear,
            ..RenderStates::default()
        };
        let mut s = scene(0x000000ff, states, Mat4::IDENTITY);
        let corners = [
            [0.0, 0.0, z, rhw],
            [640.0, 0.0, z, rhw],
            [640.0, 480.0, z, rhw],
            [0.0, 480.0, z, rhw],
        ];
        s.world.spawn((screen_quad(corners, RED, None),));
        let img = r.render(&s, 640, 480).unwrap();
        let case = format!("XYZRHW z {z}, rhw {rhw}, ZENABLE {z_enable}");
        check(&img, (320, 240), want, 2, &case);
    }
}

#[test]
fn test_negative_fixedfunction_fog_untransformed_rows() {
    let Some(mut r) = renderer() else { return };
    // PROJECTION with _33 = 0: the projected z is 0, camera-space z stays -0.5
    let zero = Mat4::from_cols(Vec4::X, Vec4::Y, Vec4::ZERO, Vec4::W);
    let full = [
        [-1.0, -1.0, -0.5],
        [-1.0, 1.0, -0.5],
        [1.0, 1.0, -0.5],
        [1.0, -1.0, -0.5],
    ];
    for (start, end, mode, want) in [
        (0.0, 1.0, FogMode::Linear, 0x808000),
        (-1.0, 0.0, FogMode::Linear, 0x00ff00),
        (0.0, 1.0, FogMode::Exp, 0x9b6400),
    ] {
        let mut states = fog_states(mode, FogMode::None, start, end);
        states.fog_color = d3dcolor(0x0000ff00);
        let mut s = scene(0x000000ff, states, zero);
        let v: Vec<V> = full.iter().map(|&p| (p, RED, 0)).collect();
        s.world.spawn((mesh(&v, vec![0, 1, 2, 2, 3, 0]),));
        let img = r.render(&s, 640, 480).unwrap();
        check(
            &img,
            (320, 240),
            want,
            2,
            &format!("vertex {mode:?} from |z| = 0.5, start {start}, end {end}"),
        );
    }
}
