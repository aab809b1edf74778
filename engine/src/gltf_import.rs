//! glTF 2.0 import: meshes (positions, normals, indices, vertex colours, texcoords) of every
//! primitive of every node of the default scene, with the node transforms.
//!
//! glTF is right-handed with counter-clockwise front faces; the engine is left-handed with
//! clockwise front faces (D3D9). Import mirrors z (positions, normals and node transforms:
//! `M' = S M S`, `S = diag(1, 1, -1)`), which keeps the picture, and reverses each
//! triangle's winding, so the faces glTF calls front are the engine's front faces.
//!
//! Supported: `.gltf` with external or base64 `data:` buffers, and `.glb`. Missing normals
//! are computed (area-weighted face normals). Not supported (clear errors): sparse
//! accessors, primitive modes other than triangles / strips / fans.

use std::path::{Path, PathBuf};

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::material::Material;
use crate::mesh::{MeshData, Vertex};

/// A glTF file could not be imported.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct GltfError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong, naming the glTF element (e.g. `accessor 3 (POSITION of mesh 0
    /// primitive 1)`).
    pub message: String,
}

/// One primitive of one node: its mesh in object space and the node's world transform.
#[derive(Debug)]
pub struct GltfPart {
    /// `node name / mesh name / primitive index`.
    pub name: String,
    /// The primitive's vertices and indices (engine convention).
    pub mesh: MeshData,
    /// `world_from_object` of the node (engine convention, column vectors).
    pub world_from_object: Mat4,
    /// D3D9 material from the glTF base colour factor (diffuse = ambient = base colour).
    pub material: Material,
}

/// Everything imported from a file.
#[derive(Debug)]
pub struct GltfModel {
    /// The parts, in node traversal order.
    pub parts: Vec<GltfPart>,
}

impl GltfModel {
    /// All parts in one mesh with the node transforms applied (normals by the inverse
    /// transpose): what a scene file's `Gltf(path: ...)` mesh is.
    pub fn merged(&self) -> MeshData {
        let mut vertices = Vec::new();
        let mut indices = Vec::new();
        let has_color1 = self.parts.iter().any(|p| p.mesh.has_color1);
        for part in &self.parts {
            let base = vertices.len() as u32;
            let m = part.world_from_object;
            let normal_m = glam::Mat3::from_mat4(m).inverse().transpose();
            // A mirroring node transform flips the screen winding of its triangles.
            let flip = glam::Mat3::from_mat4(m).determinant() < 0.0;
            vertices.extend(part.mesh.vertices.iter().map(|v| Vertex {
                position: m.transform_point3(v.position),
                normal: (normal_m * v.normal).normalize_or_zero(),
                color1: if part.mesh.has_color1 {
                    v.color1
                } else {
                    Vec4::ONE
                },
                ..*v
            }));
            for t in part.mesh.indices.chunks_exact(3) {
                let t = if flip {
                    [t[0], t[2], t[1]]
                } else {
                    [t[0], t[1], t[2]]
                };
                indices.extend(t.iter().map(|i| i + base));
            }
        }
        MeshData::new(vertices, indices, has_color1, false)
    }
}

/// Loads a `.gltf` or `.glb` file.
pub fn load_gltf(path: impl AsRef<Path>) -> Result<GltfModel, GltfError> {
    let path = path.as_ref();
    let err = |message: String| GltfError {
        path: path.to_path_buf(),
        message,
    };
    let bytes = crate::file_input::read_gltf(path).map_err(|e| err(format!("cannot read: {e}")))?;
    let gltf = gltf::Gltf::from_slice(&bytes).map_err(|e| err(format!("not valid glTF: {e}")))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let buffers = load_buffers(&gltf, dir).map_err(err)?;
    let mut parts = Vec::new();
    let document = &gltf.document;
    let roots: Vec<gltf::Node> = match document.default_scene().or(document.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => document.nodes().collect(),
    };
    let mirror = Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0));
    let mut stack: Vec<(gltf::Node, Mat4, usize)> =
        roots.into_iter().map(|n| (n, Mat4::IDENTITY, 0)).collect();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > 64 {
            return Err(err("node hierarchy deeper than 64 (a cycle?)".into()));
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let world_rh = parent * local;
        if let Some(mesh) = node.mesh() {
            for primitive in mesh.primitives() {
                let name = format!(
                    "{} / {} / primitive {}",
                    node.name().unwrap_or("node"),
                    mesh.name().unwrap_or("mesh"),
                    primitive.index()
                );
                let data = read_primitive(&primitive, &buffers, mesh.index())
                    .map_err(|m| err(format!("{name}: {m}")))?;
                let base = primitive
                    .material()
                    .pbr_metallic_roughness()
                    .base_color_factor();
                let base = Vec4::from_array(base);
                parts.push(GltfPart {
                    name,
                    mesh: data,
                    world_from_object: mirror * world_rh * mirror,
                    material: Material {
                        diffuse: base,
                        ambient: base,
                        ..Default::default()
                    },
                });
            }
        }
        for child in node.children() {
            stack.push((child, world_rh, depth + 1));
        }
    }
    if parts.is_empty() {
        return Err(err("no meshes in the default scene".into()));
    }
    Ok(GltfModel { parts })
}

fn load_buffers(gltf: &gltf::Gltf, dir: &Path) -> Result<Vec<Vec<u8>>, String> {
    let mut out = Vec::new();
    for buffer in gltf.document.buffers() {
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => gltf.blob.clone().ok_or_else(|| {
                format!(
                    "buffer {} refers to a GLB chunk the file lacks",
                    buffer.index()
                )
            })?,
            gltf::buffer::Source::Uri(uri) => {
                if let Some(rest) = uri.strip_prefix("data:") {
                    let (_, payload) = rest.split_once(";base64,").ok_or_else(|| {
                        format!("buffer {}: data URI is not base64", buffer.index())
                    })?;
                    decode_base64(payload)
                        .map_err(|e| format!("buffer {}: bad base64 ({e})", buffer.index()))?
                } else {
                    let file = dir.join(uri);
                    crate::file_input::read_gltf(&file).map_err(|e| {
                        format!(
                            "buffer {}: cannot read {}: {e}",
                            buffer.index(),
                            file.display()
                        )
                    })?
                }
            }
        };
        if data.len() < buffer.length() {
            return Err(format!(
                "buffer {} is truncated: byteLength {} but {} bytes present",
                buffer.index(),
                buffer.length(),
                data.len()
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// Checks that an accessor's elements lie inside its buffer view and buffer.
fn check_accessor(
    accessor: &gltf::Accessor,
    buffers: &[Vec<u8>],
    what: &str,
) -> Result<(), String> {
    let name = format!("accessor {} ({what})", accessor.index());
    if accessor.sparse().is_some() {
        return Err(format!("{name}: sparse accessors are not supported"));
    }
    let view = accessor
        .view()
        .ok_or_else(|| format!("{name}: has no buffer view"))?;
    let buffer_len = buffers[view.buffer().index()].len();
    if view.offset() + view.length() > buffer_len {
        return Err(format!(
            "{name}: buffer view {} (offset {} + length {}) runs past buffer {} ({} bytes)",
            view.index(),
            view.offset(),
            view.length(),
            view.buffer().index(),
            buffer_len
        ));
    }
    let size = accessor.size();
    let stride = view.stride().unwrap_or(size);
    if accessor.count() > 0 {
        let end = accessor.offset() + stride * (accessor.count() - 1) + size;
        if end > view.length() {
            return Err(format!(
                "{name}: {} elements of {size} bytes (stride {stride}) at offset {} need {end} bytes, buffer view {} has {}",
                accessor.count(),
                accessor.offset(),
                view.index(),
                view.length()
            ));
        }
    }
    Ok(())
}

fn read_primitive(
    primitive: &gltf::Primitive,
    buffers: &[Vec<u8>],
    mesh_index: usize,
) -> Result<MeshData, String> {
    use gltf::mesh::Mode;
    for (semantic, accessor) in primitive.attributes() {
        check_accessor(
            &accessor,
            buffers,
            &format!("{semantic:?} of mesh {mesh_index}"),
        )?;
    }
    if let Some(accessor) = primitive.indices() {
        check_accessor(&accessor, buffers, &format!("indices of mesh {mesh_index}"))?;
    }
    let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| d.as_slice()));
    let positions: Vec<Vec3> = reader
        .read_positions()
        .ok_or("no POSITION attribute")?
        .map(|p| Vec3::new(p[0], p[1], -p[2]))
        .collect();
    if positions.iter().any(|p| !p.is_finite()) {
        return Err("POSITION has NaN or infinite values".into());
    }
    let count = positions.len();
    let per_vertex = |name: &str, n: usize| -> Result<(), String> {
        if n != count {
            return Err(format!("{name} has {n} elements, POSITION has {count}"));
        }
        Ok(())
    };
    let normals: Option<Vec<Vec3>> = reader
        .read_normals()
        .map(|it| it.map(|n| Vec3::new(n[0], n[1], -n[2])).collect());
    let colors: Option<Vec<Vec4>> = reader
        .read_colors(0)
        .map(|it| it.into_rgba_f32().map(Vec4::from_array).collect());
    let texcoords: Option<Vec<Vec2>> = reader
        .read_tex_coords(0)
        .map(|it| it.into_f32().map(Vec2::from_array).collect());
    for (name, n) in [
        ("NORMAL", normals.as_ref().map(Vec::len)),
        ("COLOR_0", colors.as_ref().map(Vec::len)),
        ("TEXCOORD_0", texcoords.as_ref().map(Vec::len)),
    ] {
        if let Some(n) = n {
            per_vertex(name, n)?;
        }
    }
    let raw: Vec<u32> = match reader.read_indices() {
        Some(it) => it.into_u32().collect(),
        None => (0..count as u32).collect(),
    };
    if let Some(bad) = raw.iter().find(|&&i| i as usize >= count) {
        return Err(format!("index {bad} is out of range ({count} vertices)"));
    }
    // Triangles as glTF gives them (counter-clockwise fronts).
    let ccw: Vec<[u32; 3]> = match primitive.mode() {
        Mode::Triangles => raw.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
        Mode::TriangleStrip => (2..raw.len())
            .map(|i| {
                if i % 2 == 0 {
                    [raw[i - 2], raw[i - 1], raw[i]]
                } else {
                    [raw[i - 1], raw[i - 2], raw[i]]
                }
            })
            .collect(),
        Mode::TriangleFan => (2..raw.len())
            .map(|i| [raw[0], raw[i - 1], raw[i]])
            .collect(),
        other => {
            return Err(format!(
                "primitive mode {other:?} is not supported (triangles only)"
            ))
        }
    };
    // Mirroring z keeps the picture; reversing each triangle makes glTF's fronts clockwise.
    let indices: Vec<u32> = ccw.iter().flat_map(|t| [t[0], t[2], t[1]]).collect();
    let normals = normals.unwrap_or_else(|| computed_normals(&positions, &indices));
    let vertices = (0..count)
        .map(|i| Vertex {
            position: positions[i],
            normal: normals[i],
            color1: colors.as_ref().map_or(Vec4::ZERO, |c| c[i]),
            color2: Vec4::ZERO,
            texcoord: texcoords.as_ref().map_or(Vec2::ZERO, |t| t[i]),
        })
        .collect();
    Ok(MeshData::new(vertices, indices, colors.is_some(), false))
}

/// Area-weighted vertex normals of clockwise (engine) triangles.
pub fn computed_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| positions[i as usize]);
        // Clockwise seen from the front in a left-handed frame: (b - a) x (c - a) points out.
        let n = (b - a).cross(c - a);
        for &i in t {
            normals[i as usize] += n;
        }
    }
    normals.iter().map(|n| n.normalize_or_zero()).collect()
}

/// Decodes a data URI's base64 payload (standard alphabet, padding optional, non-zero
/// trailing bits ignored, ASCII whitespace ignored; error offsets count the payload
/// without its whitespace).
fn decode_base64(payload: &str) -> Result<Vec<u8>, base64::DecodeError> {
    use base64::engine::{general_purpose::GeneralPurpose, DecodePaddingMode};
    use base64::Engine;
    const ENGINE: GeneralPurpose = GeneralPurpose::new(
        &base64::alphabet::STANDARD,
        base64::engine::GeneralPurposeConfig::new()
            .with_decode_padding_mode(DecodePaddingMode::Indifferent)
            .with_decode_allow_trailing_bits(true),
    );
    let compact: String = payload
        .chars()
        .filter(|c| !c.is_ascii_whitespace())
        .collect();
    ENGINE.decode(compact)
}

#[cfg(test)]
mod tests {
    use super::decode_base64;

    #[test]
    fn data_uri_base64_follows_rfc4648() {
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
            ("fo", "Zm8"), // padding is optional
        ] {
            assert_eq!(decode_base64(coded).unwrap(), plain.as_bytes(), "{coded}");
        }
        assert_eq!(decode_base64("Zm9v\nYmFy").unwrap(), b"foobar");
        // non-canonical trailing bits are ignored, as RFC 4648 section 3.5 allows
        assert_eq!(decode_base64("Zh==").unwrap(), b"f");
        assert!(decode_base64("Zm9v!").is_err());
        assert!(decode_base64("Z").is_err());
        assert!(decode_base64("Zg==Zg").is_err());
    }
}
