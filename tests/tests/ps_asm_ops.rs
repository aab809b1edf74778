//! Every ps_1_x instruction and modifier on the GPU against the f64 interpreter
//! (`engine::reference::ps_interp`, driven per pixel by the raster): one program per case on
//! a 64x64 quad whose colours, coordinates and textures vary across it, the 8-bit image
//! within 1 LSB of the reference everywhere it is compared (texel edges of POINT samples
//! and silhouette pixels are not). Signed and large values reach the arithmetic through
//! ps_1_4's unclamped `texcrd` (coordinates over [-2, 2]) and leave it through
//! `mad r0, x, 0.25, 0.5`, so the saturating output does not hide them.

use engine::glam::{Vec2, Vec3, Vec4};
use engine::{
    load_scene_str, Mesh, MeshData, PsSource, SamplerStates, Scene, StageOps, TexcoordSet, Texture,
    TextureAddress, Textures, Vertex,
};
use scene_tests::renderer;

/// The quad: diffuse and specular differ per corner, set 0 runs over [0, 1] and sets 1..5
/// over [-2, 2] in x and y (z in [0.75, 2.25], w in [0.2, 1.8]), each set its own way.
fn scene(ps: &str, c: [[f32; 4]; 8]) -> Scene {
    let mut s = load_scene_str(
        "(size: (64, 64), clear_color: (0.2, 0.3, 0.4, 1.0), states: (lighting: false, cull_mode: None))",
        "ps_ops.ron",
    )
    .unwrap()
    .scene;
    let corners = [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)];
    let diffuse = [
        [0.9, 0.1, 0.3, 0.8],
        [0.2, 0.7, 0.9, 0.3],
        [0.6, 0.95, 0.05, 0.6],
        [0.1, 0.4, 0.6, 0.95],
    ];
    let specular = [
        [0.1, 0.8, 0.4, 0.2],
        [0.7, 0.2, 0.1, 0.9],
        [0.3, 0.6, 0.9, 0.5],
        [0.95, 0.05, 0.5, 0.1],
    ];
    let vertices = corners
        .iter()
        .enumerate()
        .map(|(k, &(x, y))| Vertex {
            texcoord: Vec2::new((x + 1.0) / 2.0, (y + 1.0) / 2.0),
            color1: Vec4::from_array(diffuse[k]),
            color2: Vec4::from_array(specular[k]),
            ..Vertex::new(Vec3::new(x, y, 0.5), Vec3::ZERO)
        })
        .collect();
    let mut mesh = MeshData::new(vertices, engine::mesh::strip_to_list(4), true, true);
    for set in 1..6 {
        let f = set as f32;
        let values = corners
            .iter()
            .map(|&(x, y)| {
                Vec4::new(
                    2.0 * x * (f / 5.0),
                    2.0 * y * (1.0 - f / 6.0),
                    // z and w stay away from 0: _dz / _dw divide by them, and near 0 the
                    // quotient magnifies f32's interpolation error without bound
                    0.75 + 0.25 * f + 0.5 * x * y,
                    1.0 + 0.4 * (x - y) * (f / 5.0),
                )
            })
            .collect();
        let set = TexcoordSet {
            components: 4,
            values,
        };
        mesh = mesh.with_texcoord_set(set).unwrap();
    }
    let program = s
        .programs
        .register_assembly(
            "ops.psh",
            None,
            Some(PsSource {
                text: ps,
                constants: &c,
            }),
        )
        .unwrap_or_else(|e| panic!("{ps}: {e}"));
    s.world.spawn((Mesh::new(mesh), program, textures()));
    s
}

/// Stages 0..5: smooth 16x16 textures (each its own pattern), LINEAR (no mipmaps: the
/// footprint of a dependent read does not matter) and WRAP; every stage has a bump
/// matrix and luminance states.
fn textures() -> Textures {
    let sampler = SamplerStates {
        mag_filter: engine::TextureFilter::Linear,
        min_filter: engine::TextureFilter::Linear,
        ..SamplerStates::default().with_address(TextureAddress::Wrap)
    };
    let mut t = Textures::default();
    for s in 0..6u32 {
        let texels: Vec<u8> = (0..16 * 16)
            .flat_map(|i: u32| {
                let (x, y) = (i % 16, i / 16);
                [
                    (x * 16 + s * 20) as u8,
                    (y * 16 + s * 7) as u8,
                    ((x + y) * 8 + s * 30) as u8,
                    (255 - x * 8 - s * 10) as u8,
                ]
            })
            .collect();
        t.set(
            s as usize,
            Texture::from_rgba8(16, 16, texels).unwrap(),
            sampler,
        );
        let mut ops = StageOps::default_for(s as usize);
        ops.bump_env.matrix = [0.25 + 0.1 * s as f32, -0.125, 0.2, 0.5 - 0.05 * s as f32];
        ops.bump_env.lscale = 0.75;
        ops.bump_env.loffset = 0.125;
        t.set_ops(s as usize, ops);
    }
    t
}

/// (case, program): every instruction, then every modifier, swizzle, mask and co-issue.
fn cases() -> Vec<(String, String)> {
    let out14 = "mad r0, r3, c6, c7";
    let pre14 = "ps_1_4\ndef c6, 0.25, 0.25, 0.25, 0.25\ndef c7, 0.5, 0.5, 0.5, 0.5\ntexcrd r1, t1\ntexcrd r2, t2\ntexcrd r4, t3";
    let mut v: Vec<(String, String)> = Vec::new();
    for (name, body) in [
        ("add", "add r3, r1, r2"),
        ("sub", "sub r3, r1, r2"),
        ("mul", "mul r3, r1, r2"),
        ("mad", "mad r3, r1, r2, r4"),
        ("lrp", "lrp r3, r1, r2, r4"),
        ("dp3", "dp3 r3, r1, r2"),
        ("dp4", "dp4 r3, r1, r2"),
        ("cnd per component", "cnd r3, r1, r2, r4"),
        ("cmp", "cmp r3, r1, r2, r4"),
        ("mov", "mov r3, r1"),
        ("nop", "nop\nmov r3, r2"),
        ("_x2", "add_x2 r3, r1, r2"),
        ("_x4", "mul_x4 r3, r1, r2"),
        ("_x8", "mul_x8 r3, r1, c6"),
        ("_d2", "add_d2 r3, r1, r2"),
        ("_d4", "mul_d4 r3, r1, r2"),
        ("_d8", "mad_d8 r3, r1, r2, r4"),
        ("_sat", "add_sat r3, r1, r2"),
        ("_x2_sat", "mul_x2_sat r3, r1, r2"),
        ("-src", "add r3, -r1, r2"),
        ("1-src", "mul r3, 1-r1, r2"),
        ("_bias", "add r3, r1_bias, r2"),
        ("_bx2", "mul r3, r1_bx2, r2"),
        ("-_bx2", "add r3, -r1_bx2, r2"),
        ("_x2 source", "add r3, r1_x2, -r2_x2"),
        ("replicate .r", "mul r3, r1.r, r2"),
        ("replicate .g", "mul r3, r1.g, r2"),
        ("replicate .b", "mul r3, r1.b, r2"),
        ("replicate .a", "mul r3, r1.a, r2"),
        (
            "masks",
            "mov r3, r4\nadd r3.rg, r1, r2\nmul r3.b, r1, r2\nsub r3.a, r1, r2",
        ),
        (
            "alpha to colour",
            "mov r3, r1\nmad r3.a, r1, r2, r4\nmov r3.rgb, r3.a",
        ),
        (
            "co-issue",
            "mov r3, r4\nmul r3.rgb, r1, r2\n+add r3.a, r3, r1",
        ),
        (
            "co-issue reads before the pair",
            "mov r3, r1\nadd r3.rgb, r3, r2\n+mov r3.a, r3.r",
        ),
    ] {
        v.push((format!("1_4 {name}"), format!("{pre14}\n{body}\n{out14}")));
    }
    // ps_1_4 bem and the texture instructions
    for (name, text) in [
        (
            "bem",
            format!("{pre14}\nbem r3.rg, r1, r2\nphase\nmov r3.ba, r4\n{out14}"),
        ),
        ("texld", "ps_1_4\ntexld r0, t0".into()),
        (
            "texld _dz",
            "ps_1_4\ntexld r3, t3_dz.xyz\nmov r0, r3".into(),
        ),
        (
            "texld _dw",
            "ps_1_4\ntexld r3, t4_dw.xyw\nmov r0, r3".into(),
        ),
        (
            "texcrd _dz",
            format!("{pre14}\ntexcrd r3.rgb, t3_dz.xyz\nmov r3.a, c6\n{out14}"),
        ),
        (
            "texcrd _dw",
            format!("{pre14}\ntexcrd r3.rg, t4_dw.xyw\nmov r3.ba, c7\n{out14}"),
        ),
        (
            "dependent texld",
            "ps_1_4\ntexcrd r1.rgb, t1\nmov r1.rg, r1_x2\nphase\ntexld r2, r1\nmov r0, r2".into(),
        ),
        (
            "texkill r",
            "ps_1_4\ntexcrd r1.rgb, t1\nphase\ntexkill r1\nmov r0, v0".into(),
        ),
        ("texkill t", "ps_1_4\ntexkill t2\nmov r0, v1".into()),
        (
            "v0 v1 in phase 2",
            "ps_1_4\ntexld r1, t0\nphase\nlrp r0, v0, r1, v1".into(),
        ),
    ] {
        v.push((format!("1_4 {name}"), text));
    }
    // ps_1_1-1_3
    for (name, text) in [
        ("tex", "ps_1_1\ntex t0\nmov r0, t0"),
        ("texcoord clamps", "ps_1_1\ntexcoord t1\nmov r0, t1"),
        ("texkill", "ps_1_1\ntexkill t2\nmov r0, v0"),
        ("texbem", "ps_1_1\ntex t0\ntexbem t1, t0\nmov r0, t1"),
        ("texbeml", "ps_1_1\ntex t0\ntexbeml t1, t0\nmov r0, t1"),
        ("texreg2ar", "ps_1_1\ntex t0\ntexreg2ar t1, t0\nmov r0, t1"),
        ("texreg2gb", "ps_1_1\ntex t0\ntexreg2gb t1, t0\nmov r0, t1"),
        ("texreg2rgb", "ps_1_2\ntex t0\ntexreg2rgb t1, t0\nmov r0, t1"),
        ("texm3x2tex", "ps_1_1\ntex t0\ntexm3x2pad t1, t0\ntexm3x2tex t2, t0\nmov r0, t2"),
        ("texm3x2 _bx2", "ps_1_1\ntex t0\ntexm3x2pad t1, t0_bx2\ntexm3x2tex t2, t0_bx2\nmov r0, t2"),
        ("texm3x3tex", "ps_1_1\ntex t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\ntexm3x3tex t3, t0\nmov r0, t3"),
        ("texm3x3", "ps_1_2\ntex t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\ntexm3x3 t3, t0\nmul r0, t3, c0"),
        ("texm3x3spec", "ps_1_1\ntex t0\ntexm3x3pad t1, t0_bx2\ntexm3x3pad t2, t0_bx2\ntexm3x3spec t3, t0_bx2, c1\nmov r0, t3"),
        ("texm3x3vspec", "ps_1_1\ntex t0\ntexm3x3pad t1, t0\ntexm3x3pad t2, t0\ntexm3x3vspec t3, t0\nmov r0, t3"),
        ("texdp3", "ps_1_2\ntex t0\ntexdp3 t1, t0\nmul r0, t1, c0"),
        ("texdp3tex", "ps_1_2\ntex t0\ntexdp3tex t1, t0\nmov r0, t1"),
        ("cnd on r0.a", "ps_1_1\ntex t0\ntex t1\nmov r0, t0\ncnd r0, r0.a, t1, v1"),
        ("arithmetic on t", "ps_1_1\ntex t0\ntex t1\nmad_d2 t0, t0, t1, v0\nsub r1, t0, v1_bias\nadd_x2 r0, r1, 1-t1"),
        ("co-issue", "ps_1_3\ntex t0\nmul r0.rgb, t0, v0\n+add r0.a, t0.b, v1"),
        ("replicate .b", "ps_1_1\ntex t0\nmul r0, t0.b, v0"),
        ("_x4 _d2", "ps_1_1\ntex t0\nmul_x4 r1, t0, v0\nmul_d2 r0, r1, v1"),
    ] {
        v.push((format!("1_x {name}"), text.into()));
    }
    v
}

#[test]
fn every_instruction_and_modifier_matches_the_interpreter() {
    let Some(mut r) = renderer() else { return };
    let mut c = [[0.0f32; 4]; 8];
    c[0] = [0.3, 0.2, 0.1, 0.25];
    c[1] = [0.3, -0.5, 0.8, 1.0];
    let mut failures = Vec::new();
    let mut report = Vec::new();
    for (name, text) in cases() {
        let s = scene(&text, c);
        let img = r.render(&s, 64, 64).unwrap();
        let diff = scene_tests::raster::rasterize(&s, 64, 64).compare(&img);
        report.push(format!("{name}: {diff:?}"));
        // at least half the pixels compared (the rest at silhouettes or texel and wrap
        // edges the GPU may round either way)
        if diff.max_lsb > 1 || diff.compared < 2048 {
            failures.push(format!("{name}: {diff:?}\n{text}"));
        }
    }
    println!("{}", report.join("\n"));
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
