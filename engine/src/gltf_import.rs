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
//!
//! Malformed files are errors naming the element (`accessor N (...)`, `mesh M primitive P`,
//! `node N`, `buffer view V`), never panics or silently empty meshes: `structure` checks the
//! JSON's references, accessor types and node transforms before the `gltf` crate's
//! validation runs, `accessor` the byte ranges and `primitive` the values before and after
//! its reader runs.

use std::path::{Path, PathBuf};

use glam::{Mat4, Vec3, Vec4};

use crate::material::Material;
use crate::mesh::{MeshData, Vertex};

mod accessor;
mod primitive;
mod scene;
mod structure;

pub use primitive::computed_normals;
pub use scene::{load_gltf_scene, GltfObject, GltfScene, COLOUR_PER_LUX, SUPPORTED_EXTENSIONS};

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
    /// The external buffer files read besides the glTF itself (what a viewer watches).
    pub buffer_files: Vec<std::path::PathBuf>,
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
///
/// Malformed files are errors naming the element (`accessor N (...)`, `mesh M primitive
/// P`, `node N`, ...), never panics: the JSON's references, types and byte ranges are
/// checked before the `gltf` crate's validation and reader run, and NaN or infinite node
/// transforms or vertex values are rejected.
pub fn load_gltf(path: impl AsRef<Path>) -> Result<GltfModel, GltfError> {
    let path = path.as_ref();
    let bytes = crate::file_input::read_gltf(path).map_err(|e| GltfError {
        path: path.to_path_buf(),
        message: format!("cannot read: {e}"),
    })?;
    let dir = path.parent().unwrap_or(Path::new("."));
    load_gltf_bytes(&bytes, path, Some(dir))
}

/// Imports a `.gltf` or `.glb` file already in memory; `name` names it in errors. External
/// buffers (`uri` that is not a `data:` URI) are read relative to `buffer_dir`, or are an
/// error when it is `None` (a file with nothing outside itself, e.g. from a network or a
/// fuzzer). Same checks and errors as [`load_gltf`].
pub fn load_gltf_bytes(
    bytes: &[u8],
    name: &Path,
    buffer_dir: Option<&Path>,
) -> Result<GltfModel, GltfError> {
    let err = |message: String| GltfError {
        path: name.to_path_buf(),
        message,
    };
    let gltf = parse(bytes).map_err(err)?;
    let buffers = load_buffers(&gltf, buffer_dir).map_err(err)?;
    let parts = collect_parts(&gltf.document, &buffers).map_err(err)?;
    if parts.is_empty() {
        return Err(err("no meshes in the default scene".into()));
    }
    let buffer_files = external_buffers(&gltf, buffer_dir);
    Ok(GltfModel {
        parts,
        buffer_files,
    })
}

/// Parses without the `gltf` crate's validation, checks what the import follows
/// ([`structure::check_document`]), then runs the crate's validation.
fn parse(bytes: &[u8]) -> Result<gltf::Gltf, String> {
    let not_valid = |e: gltf::Error| format!("not valid glTF: {e}");
    let gltf::Gltf { document, blob } =
        gltf::Gltf::from_slice_without_validation(bytes).map_err(not_valid)?;
    structure::check_document(document.as_json())?;
    let document = gltf::Document::from_json(document.into_json()).map_err(not_valid)?;
    Ok(gltf::Gltf { document, blob })
}

/// Visits every node of the default scene (every node when the file has no scene) with
/// its world transform in glTF's right-handed convention; a hierarchy deeper than 64 (a
/// cycle) or a non-finite world transform is an error naming the node.
fn walk_nodes(
    document: &gltf::Document,
    mut visit: impl FnMut(&gltf::Node, Mat4) -> Result<(), String>,
) -> Result<(), String> {
    let roots: Vec<gltf::Node> = match document.default_scene().or(document.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => document.nodes().collect(),
    };
    let mut stack: Vec<(gltf::Node, Mat4, usize)> =
        roots.into_iter().map(|n| (n, Mat4::IDENTITY, 0)).collect();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > 64 {
            let n = node.index();
            return Err(format!("node {n}: hierarchy deeper than 64 (a cycle?)"));
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let world_rh = parent * local;
        if !world_rh.is_finite() {
            return Err(format!(
                "node {}: world transform is not finite (its and its ancestors' transforms \
                 overflow f32)",
                node.index()
            ));
        }
        visit(&node, world_rh)?;
        for child in node.children() {
            stack.push((child, world_rh, depth + 1));
        }
    }
    Ok(())
}

/// The primitives of the default scene's nodes, with the nodes' world transforms.
fn collect_parts(document: &gltf::Document, buffers: &[Vec<u8>]) -> Result<Vec<GltfPart>, String> {
    let mut parts = Vec::new();
    let mirror = Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0));
    walk_nodes(document, |node, world_rh| {
        if let Some(mesh) = node.mesh() {
            for primitive in mesh.primitives() {
                let mut part = read_part(node, &mesh, &primitive, buffers)?;
                part.world_from_object = mirror * world_rh * mirror;
                let site = format!("mesh {} primitive {}", mesh.index(), primitive.index());
                check_world_positions(&part, node.index(), &site)?;
                parts.push(part);
            }
        }
        Ok(())
    })?;
    Ok(parts)
}

/// One primitive as a part (identity transform) with its base colour material.
fn read_part(
    node: &gltf::Node,
    mesh: &gltf::Mesh,
    primitive: &gltf::Primitive,
    buffers: &[Vec<u8>],
) -> Result<GltfPart, String> {
    let name = format!(
        "{} / {} / primitive {}",
        node.name().unwrap_or("node"),
        mesh.name().unwrap_or("mesh"),
        primitive.index()
    );
    let data = primitive::read_primitive(primitive, buffers, mesh.index())?;
    let base = primitive
        .material()
        .pbr_metallic_roughness()
        .base_color_factor();
    let base = Vec4::from_array(base);
    Ok(GltfPart {
        name,
        mesh: data,
        world_from_object: Mat4::IDENTITY,
        material: Material {
            diffuse: base,
            ambient: base,
            ..Default::default()
        },
    })
}

/// The part's vertices stay finite in world space (finite transforms can still overflow).
fn check_world_positions(part: &GltfPart, node: usize, site: &str) -> Result<(), String> {
    let m = part.world_from_object;
    if part
        .mesh
        .vertices
        .iter()
        .all(|v| m.transform_point3(v.position).is_finite())
    {
        return Ok(());
    }
    Err(format!(
        "node {node}: its world transform moves vertices of {site} beyond the f32 range"
    ))
}

/// The files of the buffers given by a (non-`data:`) URI, relative to `dir`.
fn external_buffers(gltf: &gltf::Gltf, dir: Option<&Path>) -> Vec<std::path::PathBuf> {
    let Some(dir) = dir else { return Vec::new() };
    gltf.document
        .buffers()
        .filter_map(|b| match b.source() {
            gltf::buffer::Source::Uri(uri) if !uri.starts_with("data:") => Some(dir.join(uri)),
            _ => None,
        })
        .collect()
}

fn load_buffers(gltf: &gltf::Gltf, dir: Option<&Path>) -> Result<Vec<Vec<u8>>, String> {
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
                if let Some(bytes) = data_uri(uri) {
                    bytes.map_err(|e| format!("buffer {}: {e}", buffer.index()))?
                } else {
                    let dir = dir.ok_or_else(|| {
                        format!(
                            "buffer {}: external file {uri:?} (this glTF was given in memory, \
                             with no folder to read it from)",
                            buffer.index()
                        )
                    })?;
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

/// The bytes of a `data:` URI (`None` for any other URI); an error says what is wrong
/// (not base64, bad base64).
fn data_uri(uri: &str) -> Option<Result<Vec<u8>, String>> {
    let rest = uri.strip_prefix("data:")?;
    Some(match rest.split_once(";base64,") {
        None => Err("data URI is not base64".into()),
        Some((_, payload)) => decode_base64(payload).map_err(|e| format!("bad base64 ({e})")),
    })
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
