//! An object's `textures: [...]` in a scene file: each entry's file loaded (once per scene
//! for the same path and mip setting), its sampler states checked, errors at the entry's
//! `file:line` naming the field.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::error::SceneError;
use super::file::ObjectFile;
use super::locate::{Ctx, Step};
use crate::sampler::{TextureStage, Textures, MAX_TEXCOORD_SETS, MAX_TEXTURE_STAGES};
use crate::texture::{load_cube_faces, load_texture, Texture, TextureLoadOptions};

/// Textures already loaded by this scene, by (paths, mip levels): one path, or a cube's six.
#[derive(Default)]
pub(super) struct LoadedTextures {
    by_path: HashMap<(Vec<PathBuf>, u32), Texture>,
}

/// The `Textures` component of object `i` (`None` without textures).
pub(super) fn build_textures(
    o: &ObjectFile,
    i: usize,
    ctx: &Ctx,
    loaded: &mut LoadedTextures,
) -> Result<Option<Textures>, SceneError> {
    if o.textures.is_empty() {
        return Ok(None);
    }
    let err = |k: Option<usize>, field: &'static str, message: String| {
        let mut path = vec![
            Step::Field("objects"),
            Step::Index(i),
            Step::Field("textures"),
        ];
        let mut name = format!("objects[{i}].textures");
        if let Some(k) = k {
            path.push(Step::Index(k));
            path.push(Step::Field(field));
            name = format!("{name}[{k}].{field}");
        }
        ctx.error_at(&path, name, message)
    };
    if o.textures.len() > MAX_TEXTURE_STAGES {
        return Err(err(
            None,
            "",
            format!(
                "{} stages, but D3D9 has {MAX_TEXTURE_STAGES}",
                o.textures.len()
            ),
        ));
    }
    let mut textures = Textures::default();
    for (k, t) in o.textures.iter().enumerate() {
        let sampler = t.sampler();
        if let Err(e) = sampler.check() {
            let field = match &e {
                crate::sampler::SamplerStateError::Filter { field, .. } => field,
                crate::sampler::SamplerStateError::Anisotropy(_) => &"max_anisotropy",
                crate::sampler::SamplerStateError::NotFinite(field) => field,
                crate::sampler::SamplerStateError::BorderRange(_) => &"border_color",
                crate::sampler::SamplerStateError::TexcoordIndex(_) => &"texcoord_index",
                crate::sampler::SamplerStateError::TransformNotFinite => &"transform",
                crate::sampler::SamplerStateError::ConstantRange(_) => &"constant",
            };
            return Err(err(Some(k), field, e.to_string()));
        }
        let texcoord_index = t.texcoord_index.unwrap_or(k as u32);
        if texcoord_index as usize >= MAX_TEXCOORD_SETS {
            return Err(err(
                Some(k),
                "texcoord_index",
                format!("{texcoord_index} is past the last texture-coordinate set (7)"),
            ));
        }
        textures.ops.0[k] = t.ops(k);
        if !t.has_texture() {
            continue; // a stage without a texture: its ops only
        }
        let texture =
            load_stage_texture(t, ctx, loaded).map_err(|(field, m)| err(Some(k), field, m))?;
        if !t.coords().transform.is_finite() {
            return Err(err(Some(k), "transform", "the matrix is not finite".into()));
        }
        textures.stages[k] = Some(TextureStage {
            texture,
            sampler,
            texcoord_index,
            coords: t.coords(),
        });
    }
    Ok(Some(textures))
}

/// The texture of one entry: `path` (an image, or a DDS that may hold a cube) or the six
/// `faces` of a cube, each file loaded once per scene. Errors: (field, message).
fn load_stage_texture(
    t: &super::file::TextureFile,
    ctx: &Ctx<'_>,
    loaded: &mut LoadedTextures,
) -> Result<Texture, (&'static str, String)> {
    let options = TextureLoadOptions {
        mip_levels: t.mip_levels,
    };
    // which files, and the field errors name
    let (paths, field): (Vec<PathBuf>, &'static str) = match (t.path.is_empty(), t.faces.len()) {
        (false, 0) => (vec![ctx.path(&t.path)], "path"),
        (true, 6) => (t.faces.iter().map(|f| ctx.path(f)).collect(), "faces"),
        (true, 0) => {
            let m = "give a file (`path`) or a cube's six `faces`";
            return Err(("path", m.into()));
        }
        (false, _) => return Err(("faces", "give `path` or `faces`, not both".into())),
        (true, n) => {
            let m = format!("{n} faces, but a cube has 6 (+x, -x, +y, -y, +z, -z)");
            return Err(("faces", m));
        }
    };
    // one load per file set: `a/../b.png` and `b.png` are the same texture
    let canonical = |p: &PathBuf| std::fs::canonicalize(p).unwrap_or_else(|_| p.clone());
    let key = (paths.iter().map(canonical).collect(), t.mip_levels);
    if let Some(texture) = loaded.by_path.get(&key) {
        return Ok(texture.clone());
    }
    let data = match paths.as_slice() {
        [one] => load_texture(one, options),
        six => {
            let refs: [&Path; 6] = std::array::from_fn(|i| six[i].as_path());
            load_cube_faces(&refs, options)
        }
    }
    .map_err(|e| (field, e.to_string()))?;
    let texture = Texture::new(data);
    loaded.by_path.insert(key, texture.clone());
    Ok(texture)
}
