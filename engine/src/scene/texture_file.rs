//! An object's `textures: [...]` in a scene file: each entry's file loaded (once per scene
//! for the same path and mip setting), its sampler states checked, errors at the entry's
//! `file:line` naming the field.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::error::SceneError;
use super::file::ObjectFile;
use super::locate::{Ctx, Step};
use crate::sampler::{TextureStage, Textures, MAX_TEXCOORD_SETS, MAX_TEXTURE_STAGES};
use crate::texture::{load_texture, Texture, TextureLoadOptions};

/// Textures already loaded by this scene, by (path, mip levels).
#[derive(Default)]
pub(super) struct LoadedTextures {
    by_path: HashMap<(PathBuf, u32), Texture>,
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
    let base = ctx.file.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut textures = Textures::default();
    for (k, t) in o.textures.iter().enumerate() {
        let sampler = t.sampler();
        if let Err(e) = sampler.check() {
            let field = match &e {
                crate::sampler::SamplerStateError::Filter { field, .. } => field,
                crate::sampler::SamplerStateError::Anisotropy(_) => &"max_anisotropy",
                crate::sampler::SamplerStateError::NotFinite(field) => field,
                crate::sampler::SamplerStateError::BorderRange(_) => &"border_color",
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
        let path = base.join(&t.path);
        // one load per file: `a/../b.png` and `b.png` are the same texture
        let key = (
            std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone()),
            t.mip_levels,
        );
        let texture = match loaded.by_path.get(&key) {
            Some(texture) => texture.clone(),
            None => {
                let options = TextureLoadOptions {
                    mip_levels: t.mip_levels,
                };
                let data = load_texture(&path, options)
                    .map_err(|e| err(Some(k), "path", e.to_string()))?;
                let texture = Texture::new(data);
                loaded.by_path.insert(key, texture.clone());
                texture
            }
        };
        textures.stages[k] = Some(TextureStage {
            texture,
            sampler,
            texcoord_index,
            coords: t.coords(),
        });
    }
    Ok(Some(textures))
}
