//! Checks of the glTF JSON before anything follows it: every index the import follows
//! (buffer views, accessors, meshes, nodes, scenes) names an existing element, buffer views
//! lie inside their buffers, the node hierarchy is a forest, and node transforms and
//! material colours are finite.
//!
//! These run before the `gltf` crate's own validation (which indexes `accessors[POSITION]`
//! unchecked) and before any of its wrappers (which unwrap every index they follow).

use gltf::json::mesh::Primitive;
use gltf::json::validation::Checked;
use gltf::json::Root;

use super::accessor::{check_types, Use};

/// Checks the cross-references and the node transforms of a parsed (unvalidated) file.
pub(super) fn check_document(root: &Root) -> Result<(), String> {
    check_views(root)?;
    check_accessors(root)?;
    check_meshes(root)?;
    check_nodes(root)?;
    check_scenes(root)?;
    check_materials(root)
}

/// `Err` unless `index < len`: `{owner}: {what} names {kind} {index}, which does not exist`.
fn must_exist(owner: &str, what: &str, kind: &str, index: usize, len: usize) -> Result<(), String> {
    if index < len {
        Ok(())
    } else {
        Err(format!(
            "{owner}: {what} names {kind} {index}, which does not exist ({len} in the file)"
        ))
    }
}

fn check_views(root: &Root) -> Result<(), String> {
    for (v, view) in root.buffer_views.iter().enumerate() {
        let owner = format!("buffer view {v}");
        let b = view.buffer.value();
        must_exist(&owner, "buffer", "buffer", b, root.buffers.len())?;
        let offset = view.byte_offset.unwrap_or_default().0;
        let length = view.byte_length.0;
        let buffer_length = root.buffers[b].byte_length.0;
        match offset.checked_add(length) {
            Some(end) if end <= buffer_length => {}
            _ => {
                return Err(format!(
                    "{owner}: byteOffset {offset} + byteLength {length} runs past buffer {b} \
                     (byteLength {buffer_length})"
                ))
            }
        }
    }
    Ok(())
}

fn check_accessors(root: &Root) -> Result<(), String> {
    let views = root.buffer_views.len();
    for (a, accessor) in root.accessors.iter().enumerate() {
        let owner = format!("accessor {a}");
        if let Some(view) = accessor.buffer_view {
            must_exist(&owner, "bufferView", "buffer view", view.value(), views)?;
        }
        if let Some(sparse) = &accessor.sparse {
            let (indices, values) = (&sparse.indices.buffer_view, &sparse.values.buffer_view);
            must_exist(
                &owner,
                "sparse indices",
                "buffer view",
                indices.value(),
                views,
            )?;
            must_exist(
                &owner,
                "sparse values",
                "buffer view",
                values.value(),
                views,
            )?;
        }
    }
    Ok(())
}

fn check_meshes(root: &Root) -> Result<(), String> {
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            check_primitive(root, primitive, &format!("mesh {m} primitive {p}"))?;
        }
    }
    Ok(())
}

/// The primitive's accessors and material exist, and the accessors it reads have types
/// glTF allows for their semantic.
fn check_primitive(root: &Root, primitive: &Primitive, site: &str) -> Result<(), String> {
    let accessors = root.accessors.len();
    for (semantic, accessor) in &primitive.attributes {
        let a = accessor.value();
        let what = format!("attribute {}", semantic.to_string());
        must_exist(site, &what, "accessor", a, accessors)?;
        let use_ = match semantic {
            Checked::Valid(semantic) => Use::of(semantic),
            Checked::Invalid => None, // the crate's validation reports it
        };
        if let Some(use_) = use_ {
            let what = format!("{} of {site}", semantic.to_string());
            check_types(&root.accessors[a], a, use_, &what)?;
        }
    }
    if let Some(indices) = primitive.indices {
        let a = indices.value();
        must_exist(site, "indices", "accessor", a, accessors)?;
        let what = format!("indices of {site}");
        check_types(&root.accessors[a], a, Use::Indices, &what)?;
    }
    if let Some(material) = primitive.material {
        let n = root.materials.len();
        must_exist(site, "material", "material", material.value(), n)?;
    }
    Ok(())
}

fn check_nodes(root: &Root) -> Result<(), String> {
    let n = root.nodes.len();
    let mut parent: Vec<Option<usize>> = vec![None; n];
    for (i, node) in root.nodes.iter().enumerate() {
        let owner = format!("node {i}");
        if let Some(mesh) = node.mesh {
            must_exist(&owner, "mesh", "mesh", mesh.value(), root.meshes.len())?;
        }
        for child in node.children.iter().flatten() {
            let c = child.value();
            must_exist(&owner, "a child", "node", c, n)?;
            if c == i {
                return Err(format!("{owner}: is its own child"));
            }
            if let Some(other) = parent[c].replace(i) {
                return Err(format!(
                    "node {c}: has two parents (nodes {other} and {i}); glTF nodes form trees"
                ));
            }
        }
        check_transform(node).map_err(|e| format!("{owner}: {e}"))?;
    }
    Ok(())
}

/// The node's matrix or translation / rotation / scale are finite (JSON numbers beyond
/// `f32::MAX`, such as `1e39`, read as infinity).
fn check_transform(node: &gltf::json::Node) -> Result<(), String> {
    let finite = |v: &[f32]| v.iter().all(|x| x.is_finite());
    let fields: [(&str, Option<&[f32]>); 4] = [
        ("matrix", node.matrix.as_ref().map(|m| &m[..])),
        ("translation", node.translation.as_ref().map(|t| &t[..])),
        ("rotation", node.rotation.as_ref().map(|r| &r.0[..])),
        ("scale", node.scale.as_ref().map(|s| &s[..])),
    ];
    for (name, values) in fields {
        if let Some(values) = values.filter(|v| !finite(v)) {
            return Err(format!(
                "{name} {values:?} is not finite (NaN, or beyond the f32 range)"
            ));
        }
    }
    Ok(())
}

fn check_scenes(root: &Root) -> Result<(), String> {
    let nodes = root.nodes.len();
    for (s, scene) in root.scenes.iter().enumerate() {
        for node in &scene.nodes {
            must_exist(&format!("scene {s}"), "a root", "node", node.value(), nodes)?;
        }
    }
    if let Some(scene) = root.scene {
        let (s, n) = (scene.value(), root.scenes.len());
        if s >= n {
            return Err(format!(
                "the default scene is scene {s}, which does not exist ({n} in the file)"
            ));
        }
    }
    Ok(())
}

fn check_materials(root: &Root) -> Result<(), String> {
    for (m, material) in root.materials.iter().enumerate() {
        let base = material.pbr_metallic_roughness.base_color_factor.0;
        if !base.iter().all(|x| x.is_finite()) {
            return Err(format!(
                "material {m}: baseColorFactor {base:?} is not finite"
            ));
        }
    }
    Ok(())
}
