//! Loading scene files into a [`Scene`]: parse (with positions), check, spawn entities.

use std::path::{Path, PathBuf};

use glam::{EulerRot, Quat, Vec3};

use super::error::{SceneError, SceneWarning};
use super::file::{CameraFile, MeshFile, ObjectFile, ProgramFile, SceneFile, TransformFile};
use super::load_asm::{build_asm, AsmSource};
use super::locate::{Ctx, Step};
use super::mesh_file::build_mesh;
use super::parse::parse;
use super::texture_file::{build_textures, LoadedTextures};
use crate::camera::{Camera, Projection};
use crate::file_input::{read_text, SCENE_LIMIT, WGSL_LIMIT};
use crate::light::{Light, LightKind};
use crate::mesh::Mesh;
use crate::scene::Scene;
use crate::shader_program::{ProgramKind, ShaderProgram};
use crate::transform::Transform;
use crate::water::WaterWaves;

/// A loaded scene with its file's suggested size and any warnings.
pub struct LoadedScene {
    /// The scene.
    pub scene: Scene,
    /// `size` from the file, if given.
    pub size: Option<(u32, u32)>,
    /// Warnings (the scene loads, but e.g. a light has range 0 and lights nothing).
    pub warnings: Vec<SceneWarning>,
    /// The scene file, then every file it refers to (glTF, textures, WGSL and assembly
    /// programs), as resolved against the scene's folder: what a viewer watches.
    pub files: Vec<std::path::PathBuf>,
}

/// Loads a scene file. Errors name the file, line, column and field.
pub fn load_scene_file(path: impl AsRef<Path>) -> Result<LoadedScene, SceneError> {
    load_scene_file_tracked(path).0
}

/// The text of the scene file at `path` (a regular file within [`SCENE_LIMIT`]).
fn load_scene_file_text(path: &Path) -> Result<String, SceneError> {
    read_text(path, SCENE_LIMIT, "scene file").map_err(|e| SceneError {
        file: path.to_path_buf(),
        line: 0,
        column: 0,
        field: String::new(),
        message: format!("cannot read: {e}"),
    })
}

/// Loads a scene from RON text; `file` names it in errors and resolves relative paths. A
/// leading UTF-8 byte-order mark is ignored.
pub fn load_scene_str(src: &str, file: impl AsRef<Path>) -> Result<LoadedScene, SceneError> {
    load_scene_str_tracked(src, file.as_ref()).0
}

/// [`load_scene_file`] that also returns, whether the scene loaded or not, the files it
/// read or tried to read (the scene file first; on failure, up to the one that failed):
/// what a viewer watches while an edit is broken, so creating or fixing a newly referenced
/// file reloads.
pub fn load_scene_file_tracked(
    path: impl AsRef<Path>,
) -> (Result<LoadedScene, SceneError>, Vec<PathBuf>) {
    let path = path.as_ref();
    match load_scene_file_text(path) {
        Ok(text) => load_scene_str_tracked(&text, path),
        Err(e) => (Err(e), vec![path.to_path_buf()]),
    }
}

fn load_scene_str_tracked(
    src: &str,
    file: &Path,
) -> (Result<LoadedScene, SceneError>, Vec<PathBuf>) {
    let src = src.strip_prefix('\u{feff}').unwrap_or(src);
    let file = file.to_path_buf();
    let parsed = match parse(src, &file) {
        Ok(p) => p,
        Err(e) => return (Err(e), vec![file]),
    };
    let ctx = Ctx {
        src,
        file: file.clone(),
        files: std::cell::RefCell::new(vec![file]),
    };
    match build(parsed, &ctx) {
        Ok(loaded) => {
            let files = loaded.files.clone();
            (Ok(loaded), files)
        }
        Err(e) => (Err(e), ctx.files.into_inner()),
    }
}

/// Spawns the whole glTF scene of every `Gltf(path, scene: true)` object, moved by the
/// object's transform (objects, lights and cameras alike).
fn spawn_gltf_scenes(scene: &mut Scene, file: &SceneFile, ctx: &Ctx) -> Result<(), SceneError> {
    for (i, o) in file.objects.iter().enumerate() {
        let MeshFile::Gltf { path, scene: true } = &o.mesh else {
            continue;
        };
        let mut imported = crate::gltf_import::load_gltf_scene(ctx.path(path)).map_err(|e| {
            let at = [Step::Field("objects"), Step::Index(i), Step::Field("mesh")];
            ctx.error_at(&at, format!("objects[{i}].mesh"), e.to_string())
        })?;
        for file in &imported.files {
            ctx.record(file);
        }
        let m = build_transform(&o.transform).world_from_object;
        if m != glam::Mat4::IDENTITY {
            imported.transform(&m);
        }
        imported.spawn(&mut scene.world);
    }
    Ok(())
}

fn v3(a: [f32; 3]) -> Vec3 {
    Vec3::from_array(a)
}

fn build(file: SceneFile, ctx: &Ctx) -> Result<LoadedScene, SceneError> {
    let mut scene = Scene::new();
    let mut warnings = Vec::new();
    scene.states = file.states;
    scene.states.points.check().map_err(|e| {
        let path = [Step::Field("states"), Step::Field("points")];
        ctx.error_at(&path, "states.points".into(), e)
    })?;
    scene.states.shadows.check().map_err(|e| {
        let path = [
            Step::Field("states"),
            Step::Field("shadows"),
            Step::Field(e.field),
        ];
        ctx.error_at(&path, format!("states.shadows.{}", e.field), e.message)
    })?;
    scene.clear_color = file.clear_color;
    scene.clear_stencil = file.clear_stencil;
    if let Some(z) = file.clear_depth {
        if !(0.0..=1.0).contains(&z) {
            let path = [Step::Field("clear_depth")];
            return Err(ctx.error_at(
                &path,
                "clear_depth".into(),
                format!("{z} is outside the depth range 0..=1"),
            ));
        }
        scene.clear_depth = z;
    }
    scene.time.seconds = file.time;
    // a camera the file gives wins (spawned first, so it is the active one)
    if let Some(camera) = &file.camera {
        scene.world.spawn((build_camera(camera, ctx)?,));
    }
    spawn_gltf_scenes(&mut scene, &file, ctx)?;
    if file.camera.is_none() && crate::Camera::active(&scene.world).is_none() {
        scene
            .world
            .spawn((build_camera(&CameraFile::default(), ctx)?,));
    }
    for (i, light) in file.lights.iter().enumerate() {
        check_light(light, i, ctx, &mut warnings)?;
        scene.world.spawn((*light,));
    }
    let mut textures = LoadedTextures::default();
    for (i, o) in file.objects.iter().enumerate() {
        if matches!(o.mesh, MeshFile::Gltf { scene: true, .. }) {
            continue; // spawned whole above
        }
        let entity = spawn_object(&mut scene, o, i, ctx, &mut warnings)?;
        if let Some(t) = build_textures(o, i, ctx, &mut textures)? {
            if matches!(
                o.program,
                ProgramFile::Unlit | ProgramFile::UnlitWgsl(_) | ProgramFile::Wgsl(_)
            ) {
                warnings.push(SceneWarning {
                    field: format!("objects[{i}].textures"),
                    message: "only lit programs sample textures: this object's program \
                              ignores them"
                        .into(),
                });
            }
            let _ = scene.world.insert_one(entity, t);
        }
    }
    for w in &warnings {
        log::warn!("{}: {w}", ctx.file.display());
    }
    Ok(LoadedScene {
        scene,
        size: file.size,
        warnings,
        files: ctx.files.take(),
    })
}

/// The checks on a light that involve several of its fields (each field's own domain is
/// checked while parsing), and the warning for a faithful default that lights nothing.
fn check_light(
    light: &Light,
    i: usize,
    ctx: &Ctx,
    warnings: &mut Vec<SceneWarning>,
) -> Result<(), SceneError> {
    let err = |name: &str, message: String| {
        let path = [Step::Field("lights"), Step::Index(i), Step::Field(name)];
        ctx.error_at(&path, format!("lights[{i}].{name}"), message)
    };
    if light.kind == LightKind::Spot && light.theta > light.phi {
        return Err(err(
            "theta",
            format!(
                "theta ({}) must not exceed phi ({})",
                light.theta, light.phi
            ),
        ));
    }
    if light.kind != LightKind::Point && light.direction == Vec3::ZERO {
        return Err(err(
            "direction",
            "a spot or directional light needs a non-zero direction".into(),
        ));
    }
    if light.kind == LightKind::Point && light.casts_shadows {
        warnings.push(SceneWarning {
            field: format!("lights[{i}].casts_shadows"),
            message: "point lights cast no shadows yet (cube shadow maps): ignored".into(),
        });
    }
    if light.kind != LightKind::Directional && light.range == 0.0 {
        warnings.push(SceneWarning {
            field: format!("lights[{i}].range"),
            message: "range is 0 (the D3D9 default): this light lights nothing".into(),
        });
    }
    Ok(())
}

fn spawn_object(
    scene: &mut Scene,
    o: &ObjectFile,
    i: usize,
    ctx: &Ctx,
    warnings: &mut Vec<SceneWarning>,
) -> Result<hecs::Entity, SceneError> {
    let mesh = build_mesh(o, i, ctx)?;
    let program = build_program(scene, &o.program, i, ctx)?;
    let material = o.material;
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
    let transform = build_transform(&o.transform);
    let entity = scene
        .world
        .spawn((Mesh::new(mesh), material, transform, program, o.sincos));
    if let Some(draw) = o.draw {
        draw.check()
            .map_err(|e| ctx.object_error(i, "draw", e.to_string()))?;
        let _ = scene.world.insert_one(entity, draw);
    }
    if let Some(constants) = object_constants(o, i, ctx, warnings)? {
        let _ = scene.world.insert_one(entity, constants);
    }
    if let Some(flags) = o.shadows {
        let _ = scene.world.insert_one(entity, flags);
    }
    if !o.waves.is_empty() {
        let mut waves = WaterWaves::default();
        for w in &o.waves {
            waves.add(*w);
        }
        let _ = scene.world.insert_one(entity, waves);
    }
    Ok(entity)
}

/// An object's `shader_constants` and `pixel_constants` (`None`: neither is set); a
/// warning for each set for a half its program does not have.
fn object_constants(
    o: &ObjectFile,
    i: usize,
    ctx: &Ctx,
    warnings: &mut Vec<SceneWarning>,
) -> Result<Option<crate::ShaderConstants>, SceneError> {
    if o.shader_constants.is_empty() && o.pixel_constants.is_empty() {
        return Ok(None);
    }
    let mut constants = crate::ShaderConstants::from_values(&o.shader_constants)
        .map_err(|e| ctx.object_error(i, "shader_constants", e.to_string()))?;
    for &(r, v) in &o.pixel_constants {
        constants
            .set_pixel(r, v)
            .map_err(|e| ctx.object_error(i, "pixel_constants", e.to_string()))?;
    }
    let (vs, ps) = match &o.program {
        ProgramFile::Asm { vs, ps, .. } => (vs.is_some(), ps.is_some()),
        _ => (false, false),
    };
    for (field, set, has, half) in [
        (
            "shader_constants",
            &o.shader_constants,
            vs,
            "a vertex shader (Asm vs)",
        ),
        (
            "pixel_constants",
            &o.pixel_constants,
            ps,
            "a pixel shader (Asm ps)",
        ),
    ] {
        if !set.is_empty() && !has {
            warnings.push(SceneWarning {
                field: format!("objects[{i}].{field}"),
                message: format!(
                    "only {half} reads these constants: this object's program ignores them"
                ),
            });
        }
    }
    Ok(Some(constants))
}

fn build_program(
    scene: &mut Scene,
    program: &ProgramFile,
    i: usize,
    ctx: &Ctx,
) -> Result<ShaderProgram, SceneError> {
    Ok(match program {
        ProgramFile::FixedFunction => ShaderProgram::FIXED_FUNCTION,
        ProgramFile::Unlit => ShaderProgram::UNLIT,
        ProgramFile::Ripple => ShaderProgram::RIPPLE,
        ProgramFile::Water => ShaderProgram::WATER,
        ProgramFile::Wgsl(rel) | ProgramFile::LitWgsl(rel) | ProgramFile::UnlitWgsl(rel) => {
            let kind = match program {
                ProgramFile::LitWgsl(_) => ProgramKind::Lit,
                ProgramFile::UnlitWgsl(_) => ProgramKind::Unlit,
                _ => ProgramKind::Raw,
            };
            let err = |message: String| ctx.object_error(i, "program", message);
            let path = ctx.path(rel);
            let wgsl = read_text(&path, WGSL_LIMIT, "WGSL program")
                .map_err(|e| err(format!("cannot read {}: {e}", path.display())))?;
            scene
                .programs
                .register(&path.display().to_string(), kind, &wgsl)
                .map_err(|e| err(e.to_string()))?
        }
        ProgramFile::Asm {
            vs,
            ps,
            ps_constants,
            constants,
            bind_world_view_projection,
            bind_time,
            bind_world,
            bind_world_view,
            bind_material,
            bind_light,
            declaration,
        } => {
            let bindings = crate::vs_asm::wgsl::VsBindings {
                world_view_projection: *bind_world_view_projection,
                time: *bind_time,
                world: *bind_world,
                world_view: *bind_world_view,
                material: *bind_material,
                light: *bind_light,
            };
            let source = AsmSource {
                vs: vs.as_deref(),
                ps: ps.as_deref(),
                ps_constants,
                constants,
                declaration: declaration.as_deref(),
            };
            build_asm(scene, source, bindings, i, ctx)?
        }
    })
}

fn build_transform(transform: &TransformFile) -> Transform {
    match *transform {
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
    }
}

fn build_camera(camera: &CameraFile, ctx: &Ctx) -> Result<Camera, SceneError> {
    Ok(match *camera {
        CameraFile::LookAt {
            eye,
            target,
            up,
            fov_y_deg,
            near,
            far,
        } => {
            if fov_y_deg >= 180.0 {
                return Err(camera_error(
                    ctx,
                    "fov_y_deg",
                    format!("must be in (0, 180) degrees (got {fov_y_deg})"),
                ));
            }
            let projection = Projection::Perspective {
                fov_y: fov_y_deg.to_radians(),
                near,
                far,
            };
            Camera::try_look_at(v3(eye), v3(target), v3(up), projection)
                .map_err(|e| look_at_error(ctx, e, "fov_y_deg"))?
        }
        CameraFile::Ortho {
            eye,
            target,
            up,
            height,
            near,
            far,
        } => {
            let projection = Projection::Orthographic { height, near, far };
            Camera::try_look_at(v3(eye), v3(target), v3(up), projection)
                .map_err(|e| look_at_error(ctx, e, "height"))?
        }
        CameraFile::Matrices { view, projection } => {
            let camera = Camera::from_d3d(&view, &projection);
            if !(camera.clip_from_view(1.0) * camera.view_from_world).is_finite() {
                return Err(camera_error(
                    ctx,
                    "projection",
                    "projection * view overflows f32: nothing would be drawn".into(),
                ));
            }
            camera
        }
    })
}

fn camera_error(ctx: &Ctx, name: &str, message: String) -> SceneError {
    let path = [Step::Field("camera"), Step::Field(name)];
    ctx.error_at(&path, format!("camera.{name}"), message)
}

/// A [`Camera::try_look_at`] error at its file field (`fov_y` is written in degrees; a
/// projection matrix that is not finite is blamed on `projection_field`).
fn look_at_error(ctx: &Ctx, e: crate::camera::CameraError, projection_field: &str) -> SceneError {
    let field = match e.field {
        "fov_y" => "fov_y_deg",
        "projection" => projection_field,
        other => other,
    };
    camera_error(ctx, field, e.message)
}
