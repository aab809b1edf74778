//! Conformance oracle: Wine's d3d9 visual tests (dlls/d3d9/tests/visual.c) assert pixel
//! colours that real D3D9 drivers produce. Their scenes are rebuilt as scene files in
//! `tests/scenes/wine/`; the expected colours and pixel positions are Wine's, as is the
//! tolerance (exact where Wine compares with ==, 1 LSB per channel where it uses
//! `color_match(.., 1)`).

use engine::{load_scene_file, MaterialSource, Mesh, MeshData, Renderer, Scene};
use scene_tests::{color_match, pixel, renderer, root};

fn wine_scene(name: &str) -> Scene {
    let path = root().join("tests/scenes/wine").join(name);
    load_scene_file(&path)
        .unwrap_or_else(|e| panic!("{e}"))
        .scene
}

fn render(r: &mut Renderer, scene: &Scene) -> image::RgbaImage {
    r.render(scene, 640, 480).unwrap()
}

fn check(img: &image::RgbaImage, case: &str, expected: &[(u32, u32, u32)], tolerance: u32) {
    for &(x, y, want) in expected {
        let got = pixel(img, x, y);
        assert!(
            color_match(got, want, tolerance),
            "{case}: pixel ({x}, {y}) is 0x{got:06x}, Wine expects 0x{want:06x} (+-{tolerance})"
        );
    }
}

#[test]
fn lighting_test_unlit_and_unlit_quads() {
    let Some(mut r) = renderer() else { return };
    let img = render(&mut r, &wine_scene("lighting_off.ron"));
    check(
        &img,
        "unlit",
        &[(160, 360, 0xff0000), (480, 360, 0x0000ff)],
        0,
    );
    let img = render(&mut r, &wine_scene("lighting_on_no_lights.ron"));
    check(
        &img,
        "lit, no lights",
        &[(160, 120, 0x000000), (480, 120, 0x000000)],
        0,
    );
}

#[test]
fn lighting_test_world_matrices() {
    let Some(mut r) = renderer() else { return };
    for (file, want) in [
        ("light_world_identity.ron", 0x0000ff),
        ("light_world_singular.ron", 0x0000ff),
        ("light_world_transformed.ron", 0x0000ff),
        ("light_world_nonaffine.ron", 0x000000),
    ] {
        let img = render(&mut r, &wine_scene(file));
        check(&img, file, &[(320, 240, want)], 0);
    }
}

const GRID: [(u32, u32); 9] = [
    (160, 120),
    (320, 120),
    (480, 120),
    (160, 240),
    (320, 240),
    (480, 240),
    (160, 360),
    (320, 360),
    (480, 360),
];

fn grid_expect(corner: u32, edge: u32, centre: u32) -> Vec<(u32, u32, u32)> {
    let grey = |v: u32| v * 0x010101;
    let values = [
        corner, edge, corner, edge, centre, edge, corner, edge, corner,
    ];
    GRID.iter()
        .zip(values)
        .map(|(&(x, y), v)| (x, y, grey(v)))
        .collect()
}

#[test]
fn test_specular_lighting() {
    let Some(mut r) = renderer() else { return };
    for (file, corner, edge, centre) in [
        ("specular_directional.ron", 0xff, 0xff, 0xff),
        ("specular_directional_local.ron", 0x3c, 0x71, 0xff),
        ("specular_point.ron", 0x28, 0x5a, 0xff),
        ("specular_point_local.ron", 0x00, 0x07, 0xff),
        ("specular_spot.ron", 0x00, 0x14, 0xff),
        ("specular_spot_local.ron", 0x00, 0x02, 0xff),
        ("specular_point_range.ron", 0x00, 0x5a, 0xff),
        ("specular_point_side.ron", 0x00, 0x00, 0x00),
    ] {
        let img = render(&mut r, &wine_scene(file));
        check(&img, file, &grid_expect(corner, edge, centre), 1);
    }
}

/// test_color_vertex's FVF cases: (has diffuse, has specular, COLORVERTEX, ambient source,
/// emissive source, expected). Without D3DFVF_DIFFUSE the struct's first colour (red) is the
/// specular colour, as Wine's comment notes.
#[test]
fn test_color_vertex() {
    use MaterialSource::{Color1 as C1, Color2 as C2, Material as M};
    let Some(mut r) = renderer() else { return };
    let cases = [
        (true, true, false, C1, C2, 0x0000c0),
        (true, true, true, C1, C2, 0xffff00),
        (true, true, true, M, C2, 0x00ff80),
        (true, true, true, C1, M, 0xff0040),
        (true, true, true, C1, C1, 0xff0000),
        (true, true, true, C2, C2, 0x00ff00),
        (false, true, true, C1, C2, 0xff0080),
        (false, true, true, C1, M, 0x0000c0),
        (false, true, true, M, C2, 0xff0080),
        (true, false, true, C1, C2, 0xff0040),
        (true, false, true, C1, M, 0xff0040),
        (true, false, true, C2, M, 0x0000c0),
        (false, false, true, C1, C2, 0x0000c0),
    ];
    for (i, (diffuse, specular, color_vertex, ambient, emissive, want)) in
        cases.into_iter().enumerate()
    {
        let mut scene = wine_scene("color_vertex.ron");
        scene.states.color_vertex = color_vertex;
        scene.states.ambient_source = ambient;
        scene.states.emissive_source = emissive;
        let (entity, old) = {
            let mut q = scene.world.query::<(hecs::Entity, &Mesh)>();
            let (e, m) = q.iter().next().unwrap();
            (e, m.0.clone())
        };
        let mut vertices = old.vertices.clone();
        if !diffuse && specular {
            for v in &mut vertices {
                v.color2 = v.color1;
            }
        }
        let mesh = MeshData::new(vertices, old.indices.clone(), diffuse, specular);
        scene.world.insert_one(entity, Mesh::new(mesh)).unwrap();
        let img = render(&mut r, &scene);
        check(
            &img,
            &format!("color_vertex case {i}"),
            &[(320, 240, want)],
            1,
        );
    }
}

#[test]
fn test_lighting_matrices() {
    let Some(mut r) = renderer() else { return };
    let img = render(&mut r, &wine_scene("lighting_matrices_identity.ron"));
    check(
        &img,
        "view identity",
        &[
            (320, 240, 0x939100),
            (10, 430, 0x040400),
            (320, 10, 0xb5a600),
            (630, 430, 0xeafb00),
        ],
        1,
    );
    let img = render(&mut r, &wine_scene("lighting_matrices_translated.ron"));
    check(
        &img,
        "view translated",
        &[
            (320, 240, 0x1d1c00),
            (10, 430, 0x000000),
            (320, 10, 0x3f3d00),
            (630, 430, 0x000000),
        ],
        1,
    );
}
