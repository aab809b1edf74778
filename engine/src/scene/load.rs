//! Loading scene files into a [`Scene`]: parse (with positions), check, spawn entities.

use std::path::{Path, PathBuf};

use glam::{EulerRot, Quat, Vec3, Vec4};

use super::error::{SceneError, SceneWarning};
use super::file::*;
use super::mesh_file::build_mesh;
use crate::camera::{Camera, Projection};
use crate::light::{Light, LightKind};
use crate::material::Material;
use crate::mesh::Mesh;
use crate::render_states::RenderStates;
use crate::scene::Scene;
use crate::shader_program::ShaderProgram;
use crate::transform::Transform;

/// A loaded scene with its file's suggested size and any warnings.
pub struct LoadedScene {
    /// The scene.
    pub scene: Scene,
    /// `size` from the file, if given.
    pub size: Option<(u32, u32)>,
    /// Warnings (the scene loads, but e.g. a light has range 0 and lights nothing).
    pub warnings: Vec<SceneWarning>,
}

/// Loads a scene file. Errors name the file, line, column and field.
pub fn load_scene_file(path: impl AsRef<Path>) -> Result<LoadedScene, SceneError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: path.to_path_buf(),
        line: 0,
        column: 0,
        field: String::new(),
        message: format!("cannot read: {e}"),
    })?;
    load_scene_str(&text, path)
}

fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let before = &src[..offset.min(src.len())];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.len(), |nl| before.len() - nl - 1)
        + 1;
    (line, column)
}

fn offset_of(src: &str, line: usize, column: usize) -> usize {
    let mut off = 0;
    for (i, l) in src.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            return off
                + l.char_indices()
                    .nth(column.saturating_sub(1))
                    .map_or(l.len(), |(b, _)| b);
        }
        off += l.len();
    }
    src.len()
}

/// Where field `name` is written, searching backwards from `before` (a byte offset) to the
/// nearest `name:`; used for checks that involve several fields of one struct.
fn locate_field(src: &str, before: usize, name: &str) -> Option<(usize, usize)> {
    let hay = &src[..before.min(src.len())];
    let mut end = hay.len();
    while let Some(i) = hay[..end].rfind(name) {
        let boundary_before = i == 0
            || !hay.as_bytes()[i - 1].is_ascii_alphanumeric() && hay.as_bytes()[i - 1] != b'_';
        let rest = hay[i + name.len()..].trim_start();
        if boundary_before && rest.starts_with(':') {
            return Some(line_col(src, i));
        }
        end = i;
    }
    None
}

/// Where the `index`-th element of the top-level list `key` starts (for errors that concern
/// a whole light or object); falls back to the list itself.
fn locate_element(src: &str, key: &str, index: usize) -> Option<usize> {
    let start = locate_field(src, src.len(), key).map(|(l, c)| offset_of(src, l, c))?;
    let open = start + src[start..].find('[')? + 1;
    let mut depth = 0i32;
    let mut element = 0usize;
    let mut element_start = None;
    for (i, ch) in src[open..].char_indices() {
        let at = open + i;
        match ch {
            '(' | '[' => {
                if depth == 0 && element == index && element_start.is_none() {
                    element_start = Some(at);
                }
                depth += 1;
            }
            ')' | ']' => {
                if depth == 0 {
                    break;
                }
                depth -= 1;
                if depth == 0 && element == index {
                    return element_start.map(|_| at);
                }
            }
            ',' if depth == 0 => element += 1,
            _ => {}
        }
    }
    element_start
}

pub(super) struct Ctx<'a> {
    pub(super) src: &'a str,
    pub(super) file: PathBuf,
}

impl Ctx<'_> {
    /// An error about `field` (last path segment `name`) of list element `list[index]`.
    pub(super) fn field_error(
        &self,
        list: &str,
        index: usize,
        name: &str,
        message: String,
    ) -> SceneError {
        let end = locate_element(self.src, list, index).unwrap_or(self.src.len());
        let (line, column) =
            locate_field(self.src, end, name).unwrap_or_else(|| line_col(self.src, end));
        SceneError {
            file: self.file.clone(),
            line,
            column,
            field: format!("{list}[{index}].{name}"),
            message,
        }
    }
}

/// Loads a scene from RON text; `file` names it in errors and resolves relative paths.
pub fn load_scene_str(src: &str, file: impl AsRef<Path>) -> Result<LoadedScene, SceneError> {
    let file = file.as_ref().to_path_buf();
    let parsed = parse(src, &file)?;
    let ctx = Ctx { src, file };
    build(parsed, &ctx)
}

fn parse(src: &str, file: &Path) -> Result<SceneFile, SceneError> {
    let spanned = |e: ron::error::SpannedError, field: String| SceneError {
        file: file.to_path_buf(),
        line: e.position.line,
        column: e.position.col,
        field,
        message: e.code.to_string(),
    };
    // `Some(..)` may be omitted around optional values (RON's implicit_some extension).
    let options =
        ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    let mut de = ron::Deserializer::from_str_with_options(src, &options)
        .map_err(|e| spanned(e, String::new()))?;
    let value: SceneFile = match serde_path_to_error::deserialize(&mut de) {
        Ok(v) => v,
        Err(e) => {
            let field = e.path().to_string();
            let field = if field == "." { String::new() } else { field };
            let inner = e.into_inner();
            return Err(spanned(de.span_error(inner), field));
        }
    };
    de.end()
        .map_err(|e| spanned(de.span_error(e), String::new()))?;
    Ok(value)
}

fn v3(a: [f32; 3]) -> Vec3 {
    Vec3::from_array(a)
}
fn v4(a: [f32; 4]) -> Vec4 {
    Vec4::from_array(a)
}

fn build(file: SceneFile, ctx: &Ctx) -> Result<LoadedScene, SceneError> {
    let mut scene = Scene::new();
    let mut warnings = Vec::new();
    let s = &file.states;
    scene.states = RenderStates {
        lighting: s.lighting,
        ambient: v4(s.ambient),
        specular_enable: s.specular_enable,
        local_viewer: s.local_viewer,
        color_vertex: s.color_vertex,
        normalize_normals: s.normalize_normals,
        diffuse_source: s.diffuse_source,
        specular_source: s.specular_source,
        ambient_source: s.ambient_source,
        emissive_source: s.emissive_source,
        cull_mode: s.cull_mode,
        z_enable: s.z_enable,
        z_write: s.z_write,
        z_func: s.z_func,
        shade_mode: s.shade_mode,
        lighting_mode: s.lighting_mode,
    };
    scene.clear_color = v4(file.clear_color);
    scene.time.seconds = file.time;
    let camera = match file.camera {
        CameraFile::LookAt {
            eye,
            target,
            up,
            fov_y_deg,
            near,
            far,
        } => {
            check_camera(ctx, eye, target, near, far)?;
            if fov_y_deg >= 180.0 {
                return Err(camera_error(
                    ctx,
                    "fov_y_deg",
                    format!("must be in (0, 180) degrees (got {fov_y_deg})"),
                ));
            }
            Camera::look_at_perspective(
                v3(eye),
                v3(target),
                v3(up),
                fov_y_deg.to_radians(),
                near,
                far,
            )
        }
        CameraFile::Ortho {
            eye,
            target,
            up,
            height,
            near,
            far,
        } => {
            check_camera(ctx, eye, target, near, far)?;
            Camera::look_at(
                v3(eye),
                v3(target),
                v3(up),
                Projection::Orthographic { height, near, far },
            )
        }
        CameraFile::Matrices { view, projection } => Camera::from_d3d(&view, &projection),
    };
    scene.world.spawn((camera,));

    for (i, l) in file.lights.iter().enumerate() {
        let light = Light {
            kind: l.kind,
            diffuse: v4(l.diffuse),
            specular: v4(l.specular),
            ambient: v4(l.ambient),
            position: v3(l.position),
            direction: v3(l.direction),
            range: l.range,
            falloff: l.falloff,
            attenuation0: l.attenuation0,
            attenuation1: l.attenuation1,
            attenuation2: l.attenuation2,
            theta: l.theta,
            phi: l.phi,
        };
        if light.kind == LightKind::Spot && light.theta > light.phi {
            return Err(ctx.field_error(
                "lights",
                i,
                "theta",
                format!(
                    "theta ({}) must not exceed phi ({})",
                    light.theta, light.phi
                ),
            ));
        }
        if light.kind != LightKind::Point && light.direction == Vec3::ZERO {
            return Err(ctx.field_error(
                "lights",
                i,
                "direction",
                "a spot or directional light needs a non-zero direction".into(),
            ));
        }
        if light.kind != LightKind::Directional && light.range == 0.0 {
            warnings.push(SceneWarning {
                field: format!("lights[{i}].range"),
                message: "range is 0 (the D3D9 default): this light lights nothing".into(),
            });
        }
        scene.world.spawn((light,));
    }

    let base = ctx.file.parent().map(Path::to_path_buf).unwrap_or_default();
    for (i, o) in file.objects.iter().enumerate() {
        let mesh = build_mesh(o, i, ctx)?;
        let m = &o.material;
        let material = Material {
            diffuse: v4(m.diffuse),
            ambient: v4(m.ambient),
            specular: v4(m.specular),
            emissive: v4(m.emissive),
            power: m.power,
        };
        let program = match &o.program {
            ProgramFile::FixedFunction => ShaderProgram::FIXED_FUNCTION,
            ProgramFile::Unlit => ShaderProgram::UNLIT,
            ProgramFile::Ripple => ShaderProgram::RIPPLE,
            ProgramFile::Water => ShaderProgram::WATER,
            ProgramFile::Wgsl(rel) => {
                let path = base.join(rel);
                let wgsl = std::fs::read_to_string(&path).map_err(|e| {
                    ctx.field_error(
                        "objects",
                        i,
                        "program",
                        format!("cannot read {}: {e}", path.display()),
                    )
                })?;
                scene
                    .programs
                    .register_wgsl(&path.display().to_string(), &wgsl)
                    .map_err(|e| ctx.field_error("objects", i, "program", e.to_string()))?
            }
        };
        let uses_vertex_colour = scene.states.color_vertex && (mesh.has_color1 || mesh.has_color2);
        if scene.states.lighting
            && program == ShaderProgram::FIXED_FUNCTION
            && material.is_black()
            && !uses_vertex_colour
        {
            warnings.push(SceneWarning {
                field: format!("objects[{i}].material"),
                message: "all material colours are 0 (the D3D9 default): this object renders black"
                    .into(),
            });
        }
        let transform = match o.transform {
            TransformFile::Matrix(m) => Transform::from_d3d(&m),
            TransformFile::Trs {
                translation,
                rotation_deg,
                scale,
            } => {
                let r = v3(rotation_deg) * (std::f32::consts::PI / 180.0);
                Transform::from_scale_rotation_translation(
                    v3(scale),
                    Quat::from_euler(EulerRot::ZYX, r.z, r.y, r.x),
                    v3(translation),
                )
            }
        };
        let entity = scene
            .world
            .spawn((Mesh::new(mesh), material, transform, program, o.sincos));
        if !o.waves.is_empty() {
            let mut waves = crate::water::WaterWaves::default();
            for w in &o.waves {
                waves.add(crate::water::WaveSource {
                    position: glam::Vec2::from_array(w.position),
                    amplitude: w.amplitude,
                    wavenumber: w.wavenumber,
                    angular_frequency: w.angular_frequency,
                    phase: w.phase,
                    spatial_damping: w.spatial_damping,
                    temporal_damping: w.temporal_damping,
                    start_time: w.start_time,
                });
            }
            let _ = scene.world.insert_one(entity, waves);
        }
    }
    for w in &warnings {
        log::warn!("{}: {w}", ctx.file.display());
    }
    Ok(LoadedScene {
        scene,
        size: file.size,
        warnings,
    })
}

fn camera_error(ctx: &Ctx, name: &str, message: String) -> SceneError {
    let end = locate_field(ctx.src, ctx.src.len(), "camera")
        .map_or(ctx.src.len(), |(l, c)| offset_of(ctx.src, l, c));
    let search_end = ctx.src[end..]
        .find("lights")
        .map_or(ctx.src.len(), |i| end + i);
    let (line, column) =
        locate_field(ctx.src, search_end, name).unwrap_or_else(|| line_col(ctx.src, end));
    SceneError {
        file: ctx.file.clone(),
        line,
        column,
        field: format!("camera.{name}"),
        message,
    }
}

fn check_camera(
    ctx: &Ctx,
    eye: [f32; 3],
    target: [f32; 3],
    near: f32,
    far: f32,
) -> Result<(), SceneError> {
    if eye == target {
        return Err(camera_error(
            ctx,
            "target",
            "target must differ from eye".into(),
        ));
    }
    if near >= far {
        return Err(camera_error(
            ctx,
            "far",
            format!("far ({far}) must exceed near ({near})"),
        ));
    }
    Ok(())
}
