//! Bad scene files: clear errors naming file, line:column and field; warnings for faithful
//! defaults that render black; the CLI exits non-zero and writes no PNG.

use engine::load_scene_str;

fn err(src: &str) -> engine::SceneError {
    match load_scene_str(src, "bad.ron") {
        Ok(_) => panic!("scene should not load:\n{src}"),
        Err(e) => e,
    }
}

#[test]
fn syntax_error_names_line_and_column() {
    let e = err("(\n    lights: [\n        (kind: Spot,, range: 1.0),\n    ],\n)\n");
    assert_eq!(e.file.to_str(), Some("bad.ron"));
    assert_eq!(e.line, 3, "{e}");
    assert!(e.column > 1, "{e}");
}

#[test]
fn out_of_domain_values_name_their_field_and_line() {
    for (src, field, line) in [
        (
            "(\n  lights: [\n    (kind: Point,\n     range: -1.0),\n  ],\n)",
            "lights[0].range",
            4,
        ),
        (
            "(\n  lights: [(), (\n     attenuation1: -0.5)],\n)",
            "lights[1].attenuation1",
            3,
        ),
        (
            "(\n  lights: [(kind: Spot, phi: 4.0)],\n)",
            "lights[0].phi",
            2,
        ),
        (
            "(\n  lights: [(diffuse: (1.0, NaN, 0.0, 1.0))],\n)",
            "lights[0].diffuse",
            2,
        ),
        (
            "(\n  lights: [(position: (inf, 0.0, 0.0))],\n)",
            "lights[0].position",
            2,
        ),
        (
            "(\n  objects: [(mesh: Cube(size: 1.0),\n    material: (power: -2.0))],\n)",
            "objects[0].material.power",
            3,
        ),
        (
            "(\n  objects: [(mesh: Cube(size: 1.0),\n    shader_constants: [(96, (0.0, 0.0, 0.0, 0.0))])],\n)",
            "objects[0].shader_constants",
            3,
        ),
        (
            "(\n  objects: [(mesh: Cube(size: 1.0),\n    shader_constants: [(3, (0.0, NaN, 0.0, 0.0))])],\n)",
            "objects[0].shader_constants",
            3,
        ),
    ] {
        let e = err(src);
        assert_eq!(e.field, field, "{e}");
        assert_eq!(e.line, line, "{e}");
        let shown = e.to_string();
        assert!(shown.starts_with(&format!("bad.ron:{line}:")), "{shown}");
        assert!(shown.contains(field), "{shown}");
    }
}

#[test]
fn theta_greater_than_phi_points_at_theta() {
    let src = "(\n  lights: [\n    (kind: Spot, direction: (0.0, 0.0, 1.0), range: 5.0,\n     theta: 1.0,\n     phi: 0.5),\n  ],\n)\n";
    let e = err(src);
    assert_eq!(e.field, "lights[0].theta");
    assert_eq!(e.line, 4, "{e}");
    assert!(e.message.contains("phi"), "{e}");
}

#[test]
fn unknown_field_and_bad_mesh_are_errors() {
    let e = err("(\n  lights: [(rnage: 1.0)],\n)");
    assert_eq!(e.line, 2, "{e}");
    assert!(e.message.contains("rnage"), "{e}");
    let e = err("(\n  objects: [\n    (mesh: Vertices(positions: [(0.0, 0.0, 0.0)], indices: [0, 1, 2])),\n  ],\n)");
    assert_eq!(e.field, "objects[0].indices", "{e}");
    assert_eq!(e.line, 3, "{e}");
    let e =
        err("(\n  objects: [(mesh: Vertices(positions: [(0.0, 0.0, 0.0)], color1: [])),\n  ],\n)");
    assert_eq!(e.field, "objects[0].color1", "{e}");
}

#[test]
fn zero_direction_spot_is_an_error() {
    let e = err("(\n  lights: [(kind: Spot, range: 1.0, direction: (0.0, 0.0, 0.0))],\n)");
    assert_eq!(e.field, "lights[0].direction", "{e}");
}

#[test]
fn faithful_black_defaults_load_with_warnings() {
    let loaded = load_scene_str(
        "(\n  lights: [(kind: Point)],\n  objects: [(mesh: Cube(size: 1.0))],\n)",
        "w.ron",
    )
    .unwrap();
    let fields: Vec<&str> = loaded.warnings.iter().map(|w| w.field.as_str()).collect();
    assert_eq!(fields, vec!["lights[0].range", "objects[0].material"]);
}

#[test]
fn the_black_material_warning_needs_lighting_the_fixed_function_and_no_vertex_colour() {
    // (states, object fields, warned): the object is a unit cube
    let cases = [
        ("", "", true),
        ("lighting: false", "", false),
        ("", "program: Unlit", false),
        ("", "material: (diffuse: (1.0, 1.0, 1.0, 1.0))", false),
        ("", "color1: (1.0, 0.5, 0.25, 1.0)", false),
        ("", "color2: (1.0, 0.5, 0.25, 1.0)", false),
        ("color_vertex: false", "color1: (1.0, 0.5, 0.25, 1.0)", true),
    ];
    for (states, fields, warned) in cases {
        let src = format!("(states: ({states}), objects: [(mesh: Cube(size: 1.0), {fields})])");
        let loaded = load_scene_str(&src, "w.ron").unwrap();
        let warnings: Vec<String> = loaded.warnings.iter().map(|w| w.to_string()).collect();
        let want = if warned {
            vec![
                "warning: field `objects[0].material`: all material colours are 0 (the D3D9 \
                  default): this object renders black"
                    .to_string(),
            ]
        } else {
            vec![]
        };
        assert_eq!(warnings, want, "{src}");
    }
}

/// A fresh temporary folder `name`-pid holding the smallest programs: `t.vsh` (vs_1_1,
/// position only) and `t.psh` (ps_1_1, the diffuse colour).
fn asm_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("t.vsh"), "vs_1_1\ndcl_position v0\nmov oPos, v0").unwrap();
    std::fs::write(dir.join("t.psh"), "ps_1_1\nmov r0, v0").unwrap();
    dir
}

#[test]
fn constants_for_a_half_the_program_lacks_are_warned_about() {
    let dir = asm_dir("scene-constants");
    let (vc, pc) = (
        "shader_constants: [(0, (1.0, 0.0, 0.0, 0.0))]",
        "pixel_constants: [(0, (1.0, 0.0, 0.0, 0.0))]",
    );
    let both = format!("{vc}, {pc}");
    let (vs, ps, pair) = (
        "Asm(vs: \"t.vsh\")",
        "Asm(ps: \"t.psh\")",
        "Asm(vs: \"t.vsh\", ps: \"t.psh\")",
    );
    // (program, constants, the fields warned about)
    let cases: [(&str, &str, &[&str]); 7] = [
        ("FixedFunction", vc, &["shader_constants"]),
        (
            "FixedFunction",
            &both,
            &["shader_constants", "pixel_constants"],
        ),
        (vs, vc, &[]),
        (ps, vc, &["shader_constants"]),
        (ps, pc, &[]),
        (vs, pc, &["pixel_constants"]),
        (pair, &both, &[]),
    ];
    for (program, constants, warned) in cases {
        let src = format!(
            "(states: (lighting: false), objects: [(mesh: Cube(size: 1.0), program: {program}, \
             {constants})])"
        );
        let loaded = load_scene_str(&src, dir.join("s.ron")).unwrap();
        let fields: Vec<&str> = loaded.warnings.iter().map(|w| w.field.as_str()).collect();
        let want: Vec<String> = warned.iter().map(|f| format!("objects[0].{f}")).collect();
        assert_eq!(fields, want, "{src}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn wgsl_bodies_are_registered_as_their_kind() {
    let dir = std::env::temp_dir().join(format!("scene-wgsl-kinds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let lit = "fn object_surface(input: VertexInput) -> ObjectSurface {
    return ObjectSurface(input.position, input.normal);
}
fn probe_color1(input: VertexInput, s: ObjectSurface, l: LitVertex) -> vec4<f32> {
    return l.color1;
}
";
    let unlit = "fn unlit_vertex(input: VertexInput) -> UnlitVertex {
    return UnlitVertex(clip_position(input.instance, input.position), vec4<f32>(1.0), vec4<f32>(0.0));
}
";
    let raw = "@vertex fn vs_main(input: VertexInput) -> @builtin(position) vec4<f32> {
    return clip_position(input.instance, input.position);
}
@fragment fn fs_main() -> @location(0) vec4<f32> { return vec4<f32>(1.0); }
";
    let cases = [
        ("LitWgsl", "lit.wgsl", lit, engine::ProgramKind::Lit),
        ("UnlitWgsl", "unlit.wgsl", unlit, engine::ProgramKind::Unlit),
        ("Wgsl", "raw.wgsl", raw, engine::ProgramKind::Raw),
    ];
    for (variant, file, body, kind) in cases {
        std::fs::write(dir.join(file), body).unwrap();
        let src = format!(
            "(states: (lighting: false), objects: [(mesh: Cube(size: 1.0), \
             program: {variant}(\"{file}\"))])"
        );
        let loaded = load_scene_str(&src, dir.join("s.ron")).unwrap();
        let scene = &loaded.scene;
        let mut programs = scene.world.query::<&engine::ShaderProgram>();
        let program = programs.iter().next().copied().unwrap();
        let source = scene.programs.get(program.0).unwrap();
        assert_eq!(source.kind, kind, "{variant}");
        assert!(source.name.ends_with(file), "{}", source.name);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn asm_constants_past_the_last_register_or_not_finite_are_errors() {
    let dir = asm_dir("scene-asm-constants");
    let load = |constants: &str| {
        let src = format!(
            "(objects: [(mesh: Cube(size: 1.0), program: Asm(vs: \"t.vsh\", ps: \"t.psh\", \
             {constants}))])"
        );
        load_scene_str(&src, dir.join("s.ron"))
    };
    for ok in [
        "constants: [(95, (1.0, 2.0, 3.0, 4.0))]",
        "ps_constants: [(7, (1.0, 0.0, 0.0, 1.0))]",
    ] {
        assert!(load(ok).is_ok(), "{ok}");
    }
    let cases = [
        (
            "constants: [(96, (0.0, 0.0, 0.0, 0.0))]",
            "objects[0].program",
            "c96",
        ),
        (
            "constants: [(5, (0.0, inf, 0.0, 0.0))]",
            "objects[0].program",
            "constant c5",
        ),
        (
            "ps_constants: [(8, (0.0, 0.0, 0.0, 0.0))]",
            "objects[0].program.ps_constants",
            "c8",
        ),
        (
            "ps_constants: [(1, (NaN, 0.0, 0.0, 0.0))]",
            "objects[0].program.ps_constants",
            "c1",
        ),
    ];
    for (constants, field, register) in cases {
        let e = load(constants)
            .err()
            .unwrap_or_else(|| panic!("{constants} loads"));
        assert_eq!(e.field, field, "{e}");
        assert!(
            e.message.contains(register) && e.message.contains("finite"),
            "{e}"
        );
    }
    // each vertex-shader setting alone, on an Asm without a vs, is refused
    for setting in [
        "constants: [(0, (1.0, 0.0, 0.0, 0.0))]",
        "declaration: Some(\"dcl_position v0\")",
        "bind_time: Some(4)",
    ] {
        let src =
            format!("(objects: [(mesh: Cube(size: 1.0), program: Asm(ps: \"t.psh\", {setting}))])");
        let e = load_scene_str(&src, dir.join("s.ron")).err();
        let e = e.unwrap_or_else(|| panic!("{setting} loads without a vs"));
        assert_eq!(e.field, "objects[0].program", "{e}");
        assert!(e.message.contains("this Asm has no vs"), "{e}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_primitive_with_a_degenerate_count_is_an_error_and_its_extreme_counts_load() {
    let bad = [
        (
            "Grid(columns: 0, rows: 4, width: 1.0, height: 1.0)",
            "columns >= 1",
        ),
        (
            "Grid(columns: 4, rows: 0, width: 1.0, height: 1.0)",
            "columns >= 1",
        ),
        ("Sphere(radius: 1.0, rings: 1, segments: 8)", "rings >= 2"),
        ("Sphere(radius: 1.0, rings: 8, segments: 2)", "rings >= 2"),
        ("RippleGrid(cells: 0, size: 1.0)", "1..=2048 cells"),
        ("WaterGrid(cells: 2049, size: 1.0)", "1..=2048 cells"),
    ];
    for (mesh, message) in bad {
        let e = err(&format!("(objects: [(mesh: {mesh})])"));
        assert_eq!(e.field, "objects[0].mesh", "{mesh}: {e}");
        assert!(e.message.contains(message), "{mesh}: {e}");
    }
    let least = [
        ("Grid(columns: 1, rows: 1, width: 1.0, height: 1.0)", 4),
        ("Sphere(radius: 1.0, rings: 2, segments: 3)", 12),
        ("RippleGrid(cells: 1, size: 1.0)", 4),
        ("WaterGrid(cells: 1, size: 1.0)", 4),
        // the most cells a side (4.2 M vertices, ~0.3 GB while the test holds it)
        ("RippleGrid(cells: 2048, size: 1.0)", 2049 * 2049),
    ];
    for (mesh, vertices) in least {
        let src = format!("(states: (lighting: false), objects: [(mesh: {mesh})])");
        let loaded = load_scene_str(&src, "least.ron").unwrap();
        let mut meshes = loaded.scene.world.query::<&engine::Mesh>();
        let m = meshes.iter().next().unwrap();
        assert_eq!(m.vertices.len(), vertices, "{mesh}");
    }
}

#[test]
fn every_stream_of_a_vertices_mesh_must_be_finite() {
    let p = "positions: [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]";
    // (streams, the field blamed): one non-finite value in one stream each
    let cases = [
        (
            "positions: [(0.0, 0.0, 0.0), (NaN, 0.0, 0.0), (0.0, 1.0, 0.0)]",
            "positions",
        ),
        (&format!("{p}, rhw: [1.0, inf, 1.0]") as &str, "rhw"),
        (
            &format!("{p}, normals: [(0.0, 0.0, 1.0), (0.0, NaN, 1.0), (0.0, 0.0, 1.0)]"),
            "mesh",
        ),
        (
            &format!(
                "{p}, color1: [(1.0, 1.0, 1.0, 1.0), (1.0, 1.0, 1.0, 1.0), (inf, 1.0, 1.0, 1.0)]"
            ),
            "mesh",
        ),
        (
            &format!(
                "{p}, color2: [(1.0, 1.0, 1.0, 1.0), (1.0, NaN, 1.0, 1.0), (1.0, 1.0, 1.0, 1.0)]"
            ),
            "mesh",
        ),
        (
            &format!("{p}, texcoords: [(0.0, 0.0), (1.0, 0.0), (0.0, -inf)]"),
            "mesh",
        ),
    ];
    for (streams, field) in cases {
        let e = err(&format!("(objects: [(mesh: Vertices({streams}))])"));
        assert_eq!(e.field, format!("objects[0].{field}"), "{streams}: {e}");
        assert!(e.message.contains("finite"), "{streams}: {e}");
    }
    let all = format!(
        "{p}, normals: [(0.0, 0.0, 1.0), (0.0, 0.0, 1.0), (0.0, 0.0, 1.0)], \
         color1: [(1.0, 1.0, 1.0, 1.0), (1.0, 1.0, 1.0, 1.0), (1.0, 1.0, 1.0, 1.0)], \
         color2: [(0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 1.0)], \
         texcoords: [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]"
    );
    load_scene_str(
        &format!("(objects: [(mesh: Vertices({all}))])"),
        "finite.ron",
    )
    .unwrap();
}

#[test]
fn texcoord_sets_of_a_vertices_mesh_are_checked_and_filled_as_d3d9_fills_them() {
    let p = "positions: [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]";
    let set = "(components: 2, values: [[0.5, 0.25], [1.0, 0.0], [0.0, 1.0]])";
    let mesh = |sets: &str| format!("(objects: [(mesh: Vertices({p}, texcoord_sets: [{sets}]))])");
    let seven = [set; 7].join(", ");
    let loaded = load_scene_str(&mesh(&seven), "sets.ron").unwrap();
    let mut meshes = loaded.scene.world.query::<&engine::Mesh>();
    let m = meshes.iter().next().unwrap();
    assert_eq!(m.texcoord_sets.len(), 7);
    // the components a set lacks read as D3D9's defaults, (u, v, 0, 1)
    let first = &m.texcoord_sets[0];
    assert_eq!(
        (first.components, first.values[0]),
        (2, engine::glam::Vec4::new(0.5, 0.25, 0.0, 1.0))
    );
    let bad = [
        ([set; 8].join(", "), "8 sets, but a mesh has at most 7"),
        (
            "(components: 0, values: [[], [], []])".to_string(),
            "set 1: components must be 1..=4, not 0",
        ),
        (
            "(components: 5, values: [[0, 0, 0, 0, 0], [0, 0, 0, 0, 0], [0, 0, 0, 0, 0]])"
                .to_string(),
            "not 5",
        ),
        (
            "(components: 1, values: [[0.0], [0.0]])".to_string(),
            "set 1: 2 values for 3 vertices",
        ),
        (
            "(components: 2, values: [[0.0, 0.0], [0.0], [0.0, 0.0]])".to_string(),
            "vertex 1: needs 2 finite numbers",
        ),
        (
            "(components: 2, values: [[0.0, 0.0], [0.0, 0.0], [NaN, 0.0]])".to_string(),
            "vertex 2: needs 2 finite numbers",
        ),
    ];
    for (sets, message) in bad {
        let e = err(&mesh(&sets));
        assert_eq!(e.field, "objects[0].texcoord_sets", "{sets}: {e}");
        assert!(e.message.contains(message), "{sets}: {e}");
    }
}

#[test]
fn eight_texture_stages_load_a_ninth_is_an_error_and_omitted_states_are_d3d9_s() {
    let stages = |n: usize| {
        format!(
            "(objects: [(mesh: Cube(size: 1.0), textures: [{}])])",
            vec!["()"; n].join(", ")
        )
    };
    let loaded = load_scene_str(&stages(8), "stages.ron").unwrap();
    let mut textures = loaded.scene.world.query::<&engine::Textures>();
    assert!(textures.iter().next().is_some());
    let e = err(&stages(9));
    assert_eq!(e.field, "objects[0].textures", "{e}");
    assert!(e.message.contains("9 stages, but D3D9 has 8"), "{e}");
    // a stage's MAGFILTER and MINFILTER default to POINT, its MIPFILTER to NONE
    let dir = std::env::temp_dir().join(format!("scene-stage-filters-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    image::RgbaImage::new(1, 1).save(dir.join("t.png")).unwrap();
    let src = "(objects: [(mesh: Cube(size: 1.0), textures: [(path: \"t.png\")])])";
    let loaded = load_scene_str(src, dir.join("s.ron")).unwrap();
    let mut textures = loaded.scene.world.query::<&engine::Textures>();
    let stage = textures.iter().next().unwrap().stages[0].clone().unwrap();
    let s = stage.sampler;
    let none = engine::TextureFilter::None;
    let point = engine::TextureFilter::Point;
    assert_eq!(
        (s.mag_filter, s.min_filter, s.mip_filter),
        (point, point, none)
    );
    // a transform without a matrix is the identity
    let src = "(objects: [(mesh: Cube(size: 1.0), textures: [(path: \"t.png\", \
               transform: Some((count: Count2, projected: true)))])])";
    let loaded = load_scene_str(src, dir.join("s.ron")).unwrap();
    let mut textures = loaded.scene.world.query::<&engine::Textures>();
    let stage = textures.iter().next().unwrap().stages[0].clone().unwrap();
    let identity = engine::glam::Mat4::IDENTITY;
    let want = engine::TextureTransform::new(identity, engine::TransformCount::Count2);
    assert_eq!(stage.coords.transform, want.projected());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_vertices_mesh_without_indices_draws_its_positions_as_a_list_or_a_strip() {
    let p = |n: usize| {
        (0..n)
            .map(|k| format!("({k}.0, {}.0, 0.0)", k % 2))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let indices = |src: String| {
        let loaded = load_scene_str(&src, "topology.ron").unwrap();
        let mut meshes = loaded.scene.world.query::<&engine::Mesh>();
        meshes.iter().next().unwrap().indices.clone()
    };
    let list = indices(format!(
        "(objects: [(mesh: Vertices(positions: [{}]))])",
        p(6)
    ));
    assert_eq!(list, vec![0, 1, 2, 3, 4, 5]);
    let strip = format!(
        "(objects: [(mesh: Vertices(positions: [{}], topology: TriangleStrip))])",
        p(4)
    );
    assert_eq!(indices(strip), engine::mesh::strip_to_list(4));
    // the least strip, 3 positions, is one triangle
    let strip = format!(
        "(objects: [(mesh: Vertices(positions: [{}], topology: TriangleStrip))])",
        p(3)
    );
    assert_eq!(indices(strip), vec![0, 1, 2]);
}

#[test]
fn a_look_at_camera_s_omitted_lens_fields_are_60_degrees_0_1_and_100() {
    let src = "(camera: LookAt(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0)))";
    let loaded = load_scene_str(src, "camera.ron").unwrap();
    let camera = engine::Camera::active(&loaded.scene.world).unwrap();
    let want = engine::Projection::Perspective {
        fov_y: 60f32.to_radians(),
        near: 0.1,
        far: 100.0,
    };
    assert_eq!(camera.projection, want);
}

#[test]
fn clear_depth_in_range_loads_and_outside_it_is_a_located_error() {
    for z in [0.0, 0.25, 1.0] {
        let loaded = load_scene_str(&format!("(clear_depth: {z:?})"), "z.ron").unwrap();
        assert_eq!(loaded.scene.clear_depth, z);
    }
    for z in ["-0.5", "1.5"] {
        let e = err(&format!("(\n  clear_depth: {z},\n)"));
        assert_eq!((e.field.as_str(), e.line), ("clear_depth", 2), "{e}");
        assert!(e.message.contains("outside the depth range 0..=1"), "{e}");
    }
}

#[test]
fn missing_file_is_an_error_naming_it() {
    let e = engine::load_scene_file("does/not/exist.ron").err().unwrap();
    assert!(e.to_string().starts_with("does/not/exist.ron"), "{e}");
}

#[test]
fn a_zero_size_is_a_located_error() {
    for (src, line) in [
        ("(\n  size: (0, 0),\n)", 2),
        ("(\n  size: (640,\n    0),\n)", 3),
    ] {
        let e = err(src);
        assert_eq!((e.field.as_str(), e.line), ("size", line), "{e}");
        assert!(e.column > 0, "{e}");
        assert!(e.message.contains("at least 1"), "{e}");
    }
    let loaded = load_scene_str("(size: (1, 2))", "ok.ron").unwrap();
    assert_eq!(loaded.size, Some((1, 2)));
}

#[test]
fn a_byte_order_mark_is_ignored_and_columns_stay_right() {
    let loaded = load_scene_str("\u{feff}(size: (3, 4))", "bom.ron").unwrap();
    assert_eq!(loaded.size, Some((3, 4)));
    let e = err("\u{feff}(rnage: 1.0)");
    assert_eq!((e.line, e.column), (1, 7), "{e}");
    let dir = std::env::temp_dir().join(format!("scene-bom-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bom.ron");
    std::fs::write(&file, b"\xef\xbb\xbf(\n  size: (5, 6),\n)\n").unwrap();
    assert_eq!(engine::load_scene_file(&file).unwrap().size, Some((5, 6)));
}

#[test]
fn parser_jargon_comes_with_plain_words() {
    // RON itself says "try the raw identifier `r#cam-era` instead".
    let e = err("(\n  cam-era: 1,\n)");
    assert_eq!((e.line, e.field.as_str()), (2, ""), "no `?` field: {e}");
    assert!(
        e.message.contains("`cam-era` is not a valid name") && !e.message.contains("r#"),
        "{e}"
    );
    let e = err("(\n  lights: [(kind: -1.0)],\n)");
    assert!(e.message.contains("`-1.0` is not a valid name"), "{e}");
    let e = err("(size: (1, 1)) extra");
    assert!(e.message.contains("after the end of the scene"), "{e}");
}

#[test]
fn scene_files_must_be_regular_files() {
    for path in ["/dev/zero", "/dev/null", "/"] {
        let e = engine::load_scene_file(path).err().unwrap();
        assert!(
            e.to_string()
                .starts_with(&format!("{path}: cannot read: not a regular file")),
            "{e}"
        );
    }
    let dir = std::env::temp_dir().join(format!("scene-cap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.ron");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(engine::file_input::SCENE_LIMIT + 1).unwrap();
    let e = engine::load_scene_file(&big).err().unwrap().to_string();
    assert!(
        e.contains("big.ron: cannot read: larger than the 16 MiB limit for a scene file"),
        "{e}"
    );
}

#[test]
fn oversized_meshes_are_located_errors_before_allocating() {
    // Millions of rings/segments used to abort with `memory allocation of 228453589056
    // bytes failed`; u32::MAX also wrapped the vertex count in release builds.
    for (src, field, line) in [
        (
            "(\n  objects: [(mesh: Sphere(radius: 1.0,\n    rings: 3000000, segments: 48))],\n)",
            "objects[0].mesh.rings",
            3,
        ),
        (
            "(\n  objects: [(mesh: Sphere(radius: 1.0, rings: 4,\n    segments: 4294967295))],\n)",
            "objects[0].mesh.segments",
            3,
        ),
        (
            "(\n  objects: [\n    (mesh: Cube(size: 1.0)),\n    (mesh: Grid(rows: 8, width: 1.0, height: 1.0,\n      columns: 4294967295)),\n  ],\n)",
            "objects[1].mesh.columns",
            5,
        ),
        (
            "(\n  objects: [(mesh: Grid(columns: 5000, rows: 5000, width: 1.0, height: 1.0))],\n)",
            "objects[0].mesh.columns",
            2,
        ),
    ] {
        let e = err(src);
        assert_eq!(e.field, field, "{e}");
        assert_eq!(e.line, line, "{e}");
        assert!(e.message.contains("MAX_MESH_VERTICES"), "{e}");
        assert!(e.to_string().starts_with(&format!("bad.ron:{line}:")), "{e}");
    }
    // At the budget's edge the counts decide (without building a 1 GiB mesh here).
    let max = engine::mesh::MAX_MESH_VERTICES;
    assert_eq!(engine::primitives::grid_size(4095, 4095).0, Some(max));
    assert!(engine::mesh::check_mesh_budget(Some(max), Some(0)).is_ok());
    assert!(engine::mesh::check_mesh_budget(Some(max + 1), Some(0)).is_err());
}

#[test]
fn times_beyond_the_range_are_located_errors() {
    // 1e39 is finite in f64 but infinite in f32: the frame rendered nothing.
    let e = err("(\n  lights: [],\n  time: 1e39,\n)");
    assert_eq!((e.field.as_str(), e.line), ("time", 3), "{e}");
    assert!(e.message.contains("out of range"), "{e}");
    let e = err("(time: -1000000001.0)");
    assert_eq!(e.field, "time", "{e}");
    let e = err("(objects: [(mesh: WaterGrid(cells: 4, size: 1.0), program: Water,\n  waves: [(start_time: -1e300)])])");
    assert_eq!(e.field, "objects[0].waves[0].start_time", "{e}");
    assert_eq!(e.line, 2, "{e}");
    let ok = load_scene_str("(time: 1e6)", "ok.ron").unwrap();
    assert_eq!(ok.scene.time.seconds, 1e6);
}

#[test]
fn degenerate_cameras_are_located_errors() {
    for (camera, field) in [
        // up parallel to the view direction (+z), or zero
        ("LookAt(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0),\n  up: (0.0, 0.0, 2.0))", "camera.up"),
        ("LookAt(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0),\n  up: (0.0, 0.0, 0.0))", "camera.up"),
        ("Ortho(eye: (0.0, 5.0, 0.0), target: (0.0, 0.0, 0.0), height: 2.0,\n  up: (0.0, -1.0, 0.0))", "camera.up"),
        // field of view: <= 0, >= 180, or so small that its cotangent overflows f32
        ("LookAt(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0),\n  fov_y_deg: 0.0)", "camera.fov_y_deg"),
        ("LookAt(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0),\n  fov_y_deg: 180.0)", "camera.fov_y_deg"),
        ("LookAt(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0),\n  fov_y_deg: 1e-40)", "camera.fov_y_deg"),
        // near <= 0, far <= near, far - near beyond f32, height <= 0
        ("LookAt(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0),\n  near: 0.0)", "camera.near"),
        ("LookAt(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0),\n  near: 2.0, far: 2.0)", "camera.far"),
        ("Ortho(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0), height: 2.0,\n  near: -3e38, far: 3e38)", "camera.far"),
        ("Ortho(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0),\n  height: 0.0)", "camera.height"),
    ] {
        let e = err(&format!("(camera: {camera})"));
        // Values out of their own domain are parse errors, whose path names the variant.
        let shown = e.field.replace("LookAt.", "").replace("Ortho.", "");
        assert_eq!(shown, field, "{camera}: {e}");
        assert_eq!(e.line, 2, "{camera}: {e}");
    }
    // Documented behaviours that render: an eye and target at opposite ends of the f32
    // range, and an orthographic near plane behind the eye.
    for camera in [
        "LookAt(eye: (-3e38, 0.0, 0.0), target: (3e38, 0.0, 0.0))",
        "Ortho(eye: (0.0, 0.0, -5.0), target: (0.0, 0.0, 0.0), height: 2.0, near: -10.0)",
    ] {
        let loaded = load_scene_str(&format!("(camera: {camera})"), "ok.ron").unwrap();
        let c = engine::Camera::active(&loaded.scene.world).unwrap();
        assert!(c.view_from_world.is_finite() && c.clip_from_view(1.0).is_finite());
    }
}

#[test]
fn overflowing_camera_matrices_are_located_errors() {
    // Every element finite, but projection * view = 1e60: a blank frame before.
    let big = "[1e30, 0.0, 0.0, 0.0, 0.0, 1e30, 0.0, 0.0, 0.0, 0.0, 1e30, 0.0, 0.0, 0.0, 0.0, 1.0]";
    let e = err(&format!(
        "(\n  camera: Matrices(view: {big},\n    projection: {big}),\n)"
    ));
    assert_eq!((e.field.as_str(), e.line), ("camera.projection", 3), "{e}");
    assert!(e.message.contains("overflows"), "{e}");
}

/// A `Vertices` mesh without indices whose positions make no whole triangle blames the
/// positions (it used to name the `indices` the file does not have).
#[test]
fn vertices_without_indices_blame_the_positions() {
    let src = "(\n  objects: [(mesh: Vertices(positions: [(0.0, 0.0, 0.0)]))],\n)\n";
    let e = load_scene_str(src, "one.ron").err().unwrap().to_string();
    assert!(e.starts_with("one.ron:2:"), "{e}");
    assert!(
        e.contains("objects[0].positions") && !e.contains("indices`"),
        "{e}"
    );
    let strip = "(\n  objects: [(mesh: Vertices(positions: [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)],\n    topology: TriangleStrip))],\n)\n";
    let e = load_scene_str(strip, "strip.ron")
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("at least 3 positions (got 2)"), "{e}");
    // with indices, the indices are what is wrong
    let src = "(\n  objects: [(mesh: Vertices(positions: [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)],\n    indices: [0, 1]))],\n)\n";
    let e = load_scene_str(src, "ix.ron").err().unwrap().to_string();
    assert!(e.contains("indices") && e.contains("multiple of 3"), "{e}");
}

/// Bad `textures` entries: the file's line and the entry's field, the texture file named.
#[test]
fn bad_textures_name_the_entry_the_field_and_the_file() {
    let dir = std::env::temp_dir().join(format!("engine-texture-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("garbage.png"), b"not an image at all").unwrap();
    std::fs::write(dir.join("short.dds"), b"DDS \x7c\0\0\0").unwrap();
    image::RgbaImage::new(2, 2)
        .save(dir.join("small.png"))
        .unwrap();
    image::RgbaImage::new(4, 4)
        .save(dir.join("large.png"))
        .unwrap();
    let faces = |last: &str| {
        format!(
            "faces: [\"small.png\", \"small.png\", \"small.png\", \"small.png\", \"small.png\", \"{last}\"]"
        )
    };
    let scene = |textures: &str| {
        format!(
            "(\n  objects: [\n    (\n      mesh: Cube(size: 1.0),\n      textures: [\n        {textures}\n      ],\n    ),\n  ],\n)"
        )
    };
    let load = |src: String| match engine::load_scene_str(&src, dir.join("scene.ron")) {
        Ok(_) => panic!("scene should not load:\n{src}"),
        Err(e) => e,
    };
    let check = |entry: String, field: &str, needle: &str| {
        let e = load(scene(&entry));
        assert_eq!(e.field, field, "{e}");
        assert_eq!(e.line, 6, "{e}");
        assert!(e.to_string().contains(needle), "{e}");
    };
    for (entry, field, needle) in [
        (
            "(path: \"missing.png\")",
            "objects[0].textures[0].path",
            "missing.png",
        ),
        (
            "(path: \"garbage.png\")",
            "objects[0].textures[0].path",
            "garbage.png",
        ),
        (
            "(path: \"short.dds\")",
            "objects[0].textures[0].path",
            "short.dds",
        ),
        (
            "(path: \"a.png\", mag_filter: None)",
            "objects[0].textures[0].mag_filter",
            "mag_filter",
        ),
        (
            "(path: \"a.png\", mip_filter: Anisotropic)",
            "objects[0].textures[0].mip_filter",
            "mip_filter",
        ),
        (
            "(path: \"a.png\", max_anisotropy: 0)",
            "objects[0].textures[0].max_anisotropy",
            "1..=16",
        ),
        (
            "(path: \"a.png\", texcoord_index: 8)",
            "objects[0].textures[0].texcoord_index",
            "7",
        ),
    ] {
        check(entry.to_string(), field, needle);
    }
    // cubes: faces of different sizes (the files named), not six faces, both or neither
    for (entry, field, needle) in [
        (
            format!("({})", faces("large.png")),
            "objects[0].textures[0].faces",
            "large.png",
        ),
        (
            "(faces: [\"small.png\"])".to_string(),
            "objects[0].textures[0].faces",
            "a cube has 6",
        ),
        (
            format!("(path: \"small.png\", {})", faces("small.png")),
            "objects[0].textures[0].faces",
            "not both",
        ),
    ] {
        check(entry, field, needle);
    }
    // an entry without a file is a stage without a texture (its ops only)
    let src = scene("(), (path: \"small.png\", color_op: Add)");
    let loaded = engine::load_scene_str(&src, dir.join("scene.ron")).unwrap();
    let mut q = loaded.scene.world.query::<&engine::Textures>();
    let t = q.iter().next().unwrap();
    assert!(t.stages[0].is_none() && t.stages[1].is_some());
    assert_eq!(t.ops.0[1].color_op, engine::TextureOp::Add);
    // an unknown sampler state is a parse error at its line
    let e = load(scene("(path: \"a.png\", address: Wrap)"));
    assert_eq!(e.line, 6, "{e}");
    assert!(e.to_string().contains("address"), "{e}");
    let nine = ["(path: \"a.png\")"; 9].join(", ");
    let e = load(scene(&nine));
    assert!(e.to_string().contains("8"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_stage_states_name_their_field_and_line() {
    let object = |stage: &str| {
        format!("(\n  objects: [(mesh: Cube(size: 1.0),\n    textures: [\n      ({stage})])],\n)")
    };
    for (src, field, needle) in [
        (
            object("constant: (2.0, 0.0, 0.0, 1.0)"),
            "objects[0].textures[0].constant",
            "outside [0, 1]",
        ),
        (
            object("bump_env: (matrix: (0.0, NaN, 0.0, 0.0))"),
            "objects[0].textures[0].bump_env.matrix",
            "finite",
        ),
        (
            object("bump_env: (lscale: inf)"),
            "objects[0].textures[0].bump_env.lscale",
            "finite",
        ),
        (
            "(\n  states: (\n    texture_factor: (0.5, 0.5, -0.1, 1.0)),\n)".to_string(),
            "states.texture_factor",
            "outside [0, 1]",
        ),
    ] {
        let e = err(&src);
        assert_eq!(e.field, field, "{e}");
        assert!(e.line >= 3, "{e}");
        assert!(e.to_string().contains(needle), "{e}");
    }
    // unknown ops and selectors are parse errors at their line, naming the value
    for (stage, needle) in [
        ("color_op: Multiply", "Multiply"),
        ("alpha_arg1: Complement(Textures)", "Textures"),
        ("result_arg: Diffuse", "Diffuse"),
        ("color_arg0: AlphaReplicate", "AlphaReplicate"),
    ] {
        let e = err(&object(stage));
        assert_eq!(e.line, 4, "{stage}: {e}");
        assert!(e.to_string().contains(needle), "{stage}: {e}");
    }
}

/// Bad pre-transformed (`rhw`) meshes: normals with rhw, a wrong count, a non-finite rhw;
/// each names `objects[0].<field>` and its line.
#[test]
fn bad_pretransformed_meshes_name_their_field_and_line() {
    let tri = "positions: [(0.0, 0.0, 0.5), (64.0, 0.0, 0.5), (0.0, 64.0, 0.5)],";
    for (fields, field, line, needle) in [
        (
            "rhw: [1.0, 1.0, 1.0],\n    normals: [(0.0, 0.0, -1.0), (0.0, 0.0, -1.0), (0.0, 0.0, -1.0)]",
            "objects[0].normals",
            4,
            "D3DFVF_XYZRHW excludes D3DFVF_NORMAL",
        ),
        (
            "rhw: [1.0, 1.0]",
            "objects[0].rhw",
            3,
            "has 2 entries but there are 3 positions",
        ),
        ("rhw: [1.0, inf, 1.0]", "objects[0].rhw", 3, "finite"),
    ] {
        let src = format!("(\n  objects: [(mesh: Vertices({tri}\n    {fields}))],\n)\n");
        let e = err(&src);
        assert_eq!(e.field, field, "{e}");
        assert_eq!(e.line, line, "{e}");
        assert!(e.to_string().contains(needle), "{e}");
    }
    // a good one loads as a pre-transformed mesh
    let src = format!("(\n  objects: [(mesh: Vertices({tri}\n    rhw: [1.0, 1.0, 0.5]))],\n)\n");
    let scene = load_scene_str(&src, "ok.ron").unwrap();
    let mut q = scene.scene.world.query::<&engine::Mesh>();
    let mesh = q.iter().next().unwrap();
    assert!(mesh.pretransformed);
    assert_eq!(mesh.vertices[2].normal.x, 0.5);
}
