//! Malformed files built in code: each is a clean error naming the element, no panic.

use engine::glam::{Vec2, Vec3, Vec4};
use engine::{load_gltf, load_scene_str};

use crate::built::{assert_error, f32_bytes, write_temp, Built, POSITION_ONLY};

#[test]
fn built_files_load_with_every_allowed_attribute_type() {
    let mut b = Built::triangle();
    b.accessor(
        &f32_bytes(&[0.0, 0.0, -1.0].repeat(3)),
        r#""componentType": 5126, "type": "VEC3", "count": 3"#,
    );
    b.accessor(
        &[255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255],
        r#""componentType": 5121, "type": "VEC4", "count": 3, "normalized": true"#,
    );
    b.accessor(
        &[0u16, 0, 65535, 0, 0, 65535].map(u16::to_le_bytes).concat(),
        r#""componentType": 5123, "type": "VEC2", "count": 3, "normalized": true"#,
    );
    b.accessor(
        &[0, 1, 2],
        r#""componentType": 5121, "type": "SCALAR", "count": 3"#,
    );
    let primitive = r#"{"attributes": {"POSITION": 0, "NORMAL": 1, "COLOR_0": 2,
        "TEXCOORD_0": 3}, "indices": 4}"#;
    let model = load_gltf(b.write("all_types.gltf", primitive)).unwrap();
    let mesh = &model.parts[0].mesh;
    assert_eq!(mesh.indices.len(), 3);
    assert!(mesh.has_color1);
    assert_eq!(mesh.vertices[0].color1, Vec4::new(1.0, 0.0, 0.0, 1.0));
    assert_eq!(mesh.vertices[1].texcoord, Vec2::new(1.0, 0.0));
    assert_eq!(mesh.vertices[2].normal, Vec3::Z, "z mirrored");
}

#[test]
fn attribute_naming_a_missing_accessor_is_an_error() {
    let b = Built::triangle();
    let path = b.write("position_99.gltf", r#"{"attributes": {"POSITION": 99}}"#);
    assert_error(&path, &["mesh 0 primitive 0", "POSITION", "accessor 99"]);
    let path = b.write(
        "normal_7.gltf",
        r#"{"attributes": {"POSITION": 0, "NORMAL": 7}}"#,
    );
    assert_error(&path, &["mesh 0 primitive 0", "NORMAL", "accessor 7"]);
}

#[test]
fn float_indices_are_an_error() {
    let mut b = Built::triangle();
    b.accessor(
        &f32_bytes(&[0.0, 1.0, 2.0]),
        r#""componentType": 5126, "type": "SCALAR", "count": 3"#,
    );
    let path = b.write(
        "float_indices.gltf",
        r#"{"attributes": {"POSITION": 0}, "indices": 1}"#,
    );
    assert_error(
        &path,
        &["accessor 1", "indices of mesh 0 primitive 0", "F32"],
    );
}

#[test]
fn color_with_u32_components_is_an_error() {
    let mut b = Built::triangle();
    b.accessor(
        &[1u32; 12].map(u32::to_le_bytes).concat(),
        r#""componentType": 5125, "type": "VEC4", "count": 3"#,
    );
    let path = b.write(
        "color_u32.gltf",
        r#"{"attributes": {"POSITION": 0, "COLOR_0": 1}}"#,
    );
    assert_error(
        &path,
        &["accessor 1", "COLOR_0 of mesh 0 primitive 0", "U32"],
    );
}

#[test]
fn accessor_counts_that_overflow_are_errors() {
    for count in [u64::MAX, 1 << 63, (1 << 63) - 1, 1 << 62] {
        let mut b = Built::default();
        b.accessor(
            &f32_bytes(&[0.0; 9]),
            &format!(
                r#""componentType": 5126, "type": "VEC3", "count": {count},
                   "min": [0, 0, 0], "max": [0, 0, 0]"#
            ),
        );
        let path = b.write(&format!("count_{count}.gltf"), POSITION_ONLY);
        assert_error(&path, &["accessor 0", "POSITION", &count.to_string()]);
    }
}

#[test]
fn node_scale_beyond_f32_is_an_error() {
    // 1e39 reads as infinity: the mesh would vanish.
    let b = Built::triangle();
    let json = b.json(POSITION_ONLY, r#"{"mesh": 0, "scale": [1e39, 1, 1]}"#);
    let path = write_temp("scale_1e39.gltf", &json);
    assert_error(&path, &["node 0", "scale", "not finite"]);
    for (field, value) in [
        ("translation", "[0, -1e39, 0]"),
        ("rotation", "[0, 0, 1e40, 1]"),
    ] {
        let json = b.json(
            POSITION_ONLY,
            &format!(r#"{{"mesh": 0, "{field}": {value}}}"#),
        );
        let path = write_temp(&format!("{field}_1e39.gltf"), &json);
        assert_error(&path, &["node 0", field, "not finite"]);
    }
}

#[test]
fn node_matrix_beyond_f32_is_an_error() {
    let b = Built::triangle();
    let matrix = "[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1e39, 1]";
    let nodes = format!(r#"{{"children": [1]}}, {{"mesh": 0, "matrix": {matrix}}}"#);
    let path = write_temp("matrix_1e39.gltf", &b.json(POSITION_ONLY, &nodes));
    assert_error(&path, &["node 1", "matrix", "not finite"]);
}

#[test]
fn node_transforms_overflowing_together_are_an_error() {
    // Each scale is finite, the product is not.
    let b = Built::triangle();
    let nodes = r#"{"children": [1], "scale": [1e20, 1, 1]},
        {"children": [2], "scale": [1e20, 1, 1]}, {"mesh": 0}"#;
    let path = write_temp("scales_overflow.gltf", &b.json(POSITION_ONLY, nodes));
    assert_error(&path, &["node 1", "world transform", "not finite"]);
    // A finite transform can still move finite positions beyond the f32 range.
    let nodes = r#"{"mesh": 0, "scale": [3e38, 3e38, 3e38], "translation": [3e38, 0, 0]}"#;
    let path = write_temp("positions_overflow.gltf", &b.json(POSITION_ONLY, nodes));
    assert_error(
        &path,
        &["node 0", "mesh 0 primitive 0", "beyond the f32 range"],
    );
}

/// A triangle whose attribute `semantic` (accessor 1, `fields`) holds `values`, one
/// of them NaN or infinite.
fn nonfinite_attribute(name: &str, semantic: &str, values: &[f32], fields: &str) {
    let mut b = Built::triangle();
    b.accessor(&f32_bytes(values), fields);
    let primitive = format!(r#"{{"attributes": {{"POSITION": 0, "{semantic}": 1}}}}"#);
    let path = b.write(name, &primitive);
    let what = format!("{semantic} of mesh 0 primitive 0");
    assert_error(&path, &["accessor 1", &what, "NaN or infinite"]);
}

#[test]
fn nan_positions_are_an_error() {
    let mut b = Built::default();
    b.accessor(
        &f32_bytes(&[0.0, 0.0, 0.0, 1.0, f32::NAN, 0.0, 0.0, 1.0, 0.0]),
        r#""componentType": 5126, "type": "VEC3", "count": 3,
           "min": [0, 0, 0], "max": [1, 1, 0]"#,
    );
    let path = b.write("nan_position.gltf", POSITION_ONLY);
    assert_error(
        &path,
        &["accessor 0", "POSITION", "element 1", "NaN or infinite"],
    );
}

#[test]
fn infinite_normals_are_an_error() {
    let mut normals = [0.0, 0.0, 1.0].repeat(3);
    normals[8] = f32::INFINITY;
    let fields = r#""componentType": 5126, "type": "VEC3", "count": 3"#;
    nonfinite_attribute("inf_normal.gltf", "NORMAL", &normals, fields);
}

#[test]
fn nan_colors_are_an_error() {
    let mut colors = [1.0; 12];
    colors[5] = f32::NAN;
    let fields = r#""componentType": 5126, "type": "VEC4", "count": 3"#;
    nonfinite_attribute("nan_color.gltf", "COLOR_0", &colors, fields);
}

#[test]
fn infinite_texcoords_are_an_error() {
    let texcoords = [0.0, 0.0, f32::NEG_INFINITY, 0.0, 0.0, 1.0];
    let fields = r#""componentType": 5126, "type": "VEC2", "count": 3"#;
    nonfinite_attribute("inf_texcoord.gltf", "TEXCOORD_0", &texcoords, fields);
}

#[test]
fn references_to_missing_elements_are_errors() {
    let mut b = Built::triangle();
    b.accessor(
        &[0, 1, 2],
        r#""componentType": 5121, "type": "SCALAR", "count": 3"#,
    );
    let indexed = r#"{"attributes": {"POSITION": 0}, "indices": 1}"#;
    let good = b.json(indexed, r#"{"mesh": 0}"#);
    for (name, from, to, want) in [
        (
            "indices",
            r#""indices": 1"#,
            r#""indices": 42"#,
            "accessor 42",
        ),
        (
            "view",
            r#""bufferView": 1"#,
            r#""bufferView": 7"#,
            "buffer view 7",
        ),
        ("buffer", r#""buffer": 0"#, r#""buffer": 3"#, "buffer 3"),
        ("mesh", r#""mesh": 0"#, r#""mesh": 5"#, "mesh 5"),
        (
            "child",
            r#""mesh": 0"#,
            r#""mesh": 0, "children": [9]"#,
            "node 9",
        ),
        ("root", r#""nodes": [0]"#, r#""nodes": [4]"#, "node 4"),
        ("scene", r#""scene": 0"#, r#""scene": 2"#, "scene 2"),
        (
            "material",
            r#""indices": 1"#,
            r#""indices": 1, "material": 3"#,
            "material 3",
        ),
    ] {
        assert!(good.contains(from), "{from}");
        let path = write_temp(&format!("missing_{name}.gltf"), &good.replacen(from, to, 1));
        assert_error(&path, &[want, "does not exist"]);
    }
}

#[test]
fn node_trees_must_be_trees() {
    let b = Built::triangle();
    let nodes = r#"{"children": [2]}, {"children": [2]}, {"mesh": 0}"#;
    let path = write_temp("two_parents.gltf", &b.json(POSITION_ONLY, nodes));
    assert_error(&path, &["node 2", "two parents"]);
    let nodes = r#"{"mesh": 0, "children": [0]}"#;
    let path = write_temp("own_child.gltf", &b.json(POSITION_ONLY, nodes));
    assert_error(&path, &["node 0", "own child"]);
    let nodes = r#"{"mesh": 0, "children": [1]}, {"children": [0]}"#;
    let path = write_temp("cycle.gltf", &b.json(POSITION_ONLY, nodes));
    assert_error(&path, &["node ", "deeper than 64"]);
}

#[test]
fn attribute_types_outside_the_spec_are_errors() {
    for (semantic, bytes, fields, want) in [
        (
            "NORMAL",
            24,
            r#""componentType": 5126, "type": "VEC2""#,
            "F32 Vec2",
        ),
        (
            "NORMAL",
            12,
            r#""componentType": 5121, "type": "VEC3", "normalized": true"#,
            "U8",
        ),
        (
            "TEXCOORD_0",
            8,
            r#""componentType": 5121, "type": "VEC2""#,
            "U8 Vec2",
        ),
        (
            "TEXCOORD_0",
            36,
            r#""componentType": 5126, "type": "VEC3""#,
            "F32 Vec3",
        ),
        (
            "COLOR_0",
            24,
            r#""componentType": 5126, "type": "VEC2""#,
            "F32 Vec2",
        ),
        (
            "COLOR_0",
            12,
            r#""componentType": 5120, "type": "VEC4", "normalized": true"#,
            "I8",
        ),
        (
            "COLOR_1",
            48,
            r#""componentType": 5126, "type": "VEC4", "normalized": true"#,
            "F32",
        ),
    ] {
        let mut b = Built::triangle();
        b.accessor(&vec![0; bytes], &format!(r#"{fields}, "count": 3"#));
        let primitive = format!(r#"{{"attributes": {{"POSITION": 0, "{semantic}": 1}}}}"#);
        let path = b.write(&format!("type_{semantic}_{bytes}.gltf"), &primitive);
        assert_error(&path, &["accessor 1", semantic, want]);
    }
    // POSITION VEC2, with 2- or 3-component min / max: the types are checked before the gltf
    // crate's validation (which would report the min / max, not the accessor).
    let cases: [(&str, &[&str]); 2] = [
        (
            "[0, 0, 0]",
            &["accessor 0", "POSITION", "F32 Vec2", "float VEC3"],
        ),
        (
            "[0, 0]",
            &["accessor 0", "POSITION", "F32 Vec2", "float VEC3"],
        ),
    ];
    for (min_max, want) in cases {
        let mut b = Built::default();
        let fields = format!(
            r#""componentType": 5126, "type": "VEC2", "count": 3,
               "min": {min_max}, "max": {min_max}"#
        );
        b.accessor(&[0; 24], &fields);
        let path = b.write("position_vec2.gltf", POSITION_ONLY);
        assert_error(&path, want);
    }
    let mut b = Built::triangle();
    b.accessor(
        &[0; 12],
        r#""componentType": 5123, "type": "VEC2", "count": 3"#,
    );
    let path = b.write(
        "indices_vec2.gltf",
        r#"{"attributes": {"POSITION": 0}, "indices": 1}"#,
    );
    assert_error(&path, &["accessor 1", "indices", "SCALAR"]);
}

#[test]
fn accessor_byte_ranges_are_checked() {
    let b = Built::triangle();
    // A stride shorter than the 12-byte element.
    let json = b.json(POSITION_ONLY, r#"{"mesh": 0}"#).replacen(
        r#""byteLength": 36}"#,
        r#""byteLength": 36, "byteStride": 4}"#,
        1,
    );
    let path = write_temp("short_stride.gltf", &json);
    assert_error(&path, &["accessor 0", "byteStride 4"]);
    // An offset past the view's end.
    let json = b.json(POSITION_ONLY, r#"{"mesh": 0}"#).replacen(
        r#""count": 3"#,
        r#""byteOffset": 4, "count": 3"#,
        1,
    );
    let path = write_temp("offset_past_view.gltf", &json);
    assert_error(
        &path,
        &["accessor 0", "need 40 bytes", "buffer view 0 has 36"],
    );
    // A view past its buffer, and one whose end overflows.
    for (name, offset) in [
        ("view_past_buffer", "8"),
        ("view_overflow", "18446744073709551615"),
    ] {
        let json = b.json(POSITION_ONLY, r#"{"mesh": 0}"#).replacen(
            r#""byteOffset": 0"#,
            &format!(r#""byteOffset": {offset}"#),
            1,
        );
        let path = write_temp(&format!("{name}.gltf"), &json);
        assert_error(&path, &["buffer view 0", "runs past buffer 0"]);
    }
    let mut b = Built::default();
    b.accessor(
        &[],
        r#""componentType": 5126, "type": "VEC3", "count": 0, "min": [0, 0, 0], "max": [0, 0, 0]"#,
    );
    let path = b.write("count_0.gltf", POSITION_ONLY);
    assert_error(&path, &["accessor 0", "count is 0"]);
}

#[test]
fn index_counts_that_make_no_whole_triangle_are_errors() {
    for (name, indices, mode) in [("two", 2, 4), ("four", 4, 4), ("strip_of_two", 2, 5)] {
        let mut b = Built::triangle();
        b.accessor(
            &vec![0; indices],
            &format!(r#""componentType": 5121, "type": "SCALAR", "count": {indices}"#),
        );
        let primitive =
            format!(r#"{{"attributes": {{"POSITION": 0}}, "indices": 1, "mode": {mode}}}"#);
        let path = b.write(&format!("indices_{name}.gltf"), &primitive);
        assert_error(&path, &["accessor 1", &format!("{indices} indices")]);
    }
}

#[test]
fn scene_files_wrap_gltf_errors_with_their_line() {
    let b = Built::triangle();
    let path = b.write(
        "scene_position_99.gltf",
        r#"{"attributes": {"POSITION": 99}}"#,
    );
    let scene = "(\n camera: LookAt(eye: (0, 0, -3), target: (0, 0, 0)),\n objects: [\n  (mesh: Gltf(path: \"scene_position_99.gltf\")),\n ],\n)";
    let e = load_scene_str(scene, path.with_file_name("x.ron"))
        .err()
        .unwrap()
        .to_string();
    for want in [
        "x.ron:4",
        "objects[0].mesh",
        "scene_position_99.gltf",
        "accessor 99",
    ] {
        assert!(e.contains(want), "{e:?} lacks {want:?}");
    }
}
