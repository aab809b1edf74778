//! Extract: a system over the world that gathers what one frame draws into typed
//! render-world data: camera-space lights, the distinct materials and meshes, the drawables
//! and the water waves. Nothing here is in GPU form; prepare makes the `raw` structs.

use std::sync::Arc;

use glam::{DMat4, DVec3, Mat3, Mat4, Vec2, Vec3, Vec4};

use crate::camera::{rescale_pow2, Camera};
use crate::error::RenderError;
use crate::light::{Light, LightKind};
use crate::material::Material;
use crate::mesh::{Mesh, MeshData};
use crate::render::frame::interners::{MaterialInterner, MeshInterner};
use crate::render::frame::texture_sets::{ExtractedTextureSet, StageKey, TextureSetInterner};
use crate::render_states::RenderStates;
use crate::sampler::Textures;
use crate::scene::Scene;
use crate::shader_program::ShaderProgram;
use crate::transform::Transform;
use crate::water::{SinCos, WaterWaves};
use rustc_hash::FxHashMap;

/// A light as the frame sees it: in camera space, where D3D9 evaluates lighting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtractedLight {
    /// The entity it came from.
    pub entity: hecs::Entity,
    /// Point, spot or directional.
    pub kind: LightKind,
    /// Diffuse colour.
    pub diffuse: Vec4,
    /// Specular colour.
    pub specular: Vec4,
    /// Ambient colour.
    pub ambient: Vec4,
    /// Camera-space position (transformed in f64).
    pub position: Vec3,
    /// Camera-space unit direction (zero when the world direction is zero).
    pub direction: Vec3,
    /// Range (camera-space units).
    pub range: f32,
    /// Spot falloff exponent.
    pub falloff: f32,
    /// Attenuation: constant, linear, quadratic.
    pub attenuation: [f32; 3],
    /// cos(theta / 2): the inner cone.
    pub cos_half_theta: f32,
    /// cos(phi / 2): the outer cone.
    pub cos_half_phi: f32,
    /// 0: no shadow map this frame; else 1 + its index in [`ExtractedFrame::shadows`].
    pub shadow: u32,
}

/// One wave source of a water entity, in its object space, evaluated at the frame's time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtractedWave {
    /// Centre in the object xz plane.
    pub position: Vec2,
    /// Amplitude now (computed in f64).
    pub amplitude: f32,
    /// Radians per unit distance.
    pub wavenumber: f32,
    /// Phase now, wrapped in f64.
    pub phase: f32,
    /// Amplitude decay per unit distance.
    pub spatial_damping: f32,
}

/// One drawable as the world holds it this frame.
pub struct ExtractedObject {
    /// The entity it came from.
    pub entity: hecs::Entity,
    /// Index of its mesh in [`ExtractedFrame::meshes`].
    pub mesh: u32,
    /// Which program draws it.
    pub program: ShaderProgram,
    /// Its world transform (column vectors), relative to the render origin.
    pub world_from_object: Mat4,
    /// Index of its material (D3D9's zero material when absent) in
    /// [`ExtractedFrame::materials`].
    pub material: u32,
    /// Index of its texture set in [`ExtractedFrame::texture_sets`] (0: no textures).
    pub texture_set: u32,
    /// How the water programs evaluate sin and cos.
    pub sincos: SinCos,
    /// First of its wave sources in [`ExtractedFrame::waves`].
    pub wave_offset: u32,
    /// Number of wave sources.
    pub wave_count: u32,
    /// How far the program may move vertices from the mesh (bounds grow by it; infinite:
    /// unbounded, as a vertex shader's oPos).
    pub bounds_growth: f32,
    /// Index of its draw states in [`ExtractedFrame::draws`] (0: D3D9's defaults).
    pub draw: u32,
    /// First of its constant block in [`ExtractedFrame::vs_constants`]: an assembly
    /// program (vertex registers, then pixel c0..c7) drawn with a `ShaderConstants`
    /// component (else `None`: the compiled-in constants).
    pub constant_offset: Option<u32>,
    /// Its `ShadowFlags` (both on without the component).
    pub shadow_flags: crate::shadow::ShadowFlags,
}

pub use super::extracted_draw::ExtractedDraw;

/// Everything one frame needs, detached from the world.
#[derive(Default)]
pub struct ExtractedFrame {
    /// Target width in pixels.
    pub width: u32,
    /// Target height in pixels.
    pub height: u32,
    /// Whether D3D9's half-pixel offset is applied.
    pub pixel_center_fixup: bool,
    /// Scene time, seconds.
    pub time: f64,
    /// Lights in camera space, in entity order.
    pub lights: Vec<ExtractedLight>,
    /// Drawables, in entity order.
    pub objects: Vec<ExtractedObject>,
    /// Wave sources of the water entities, in object space.
    pub waves: Vec<ExtractedWave>,
    /// The shader constant blocks of the entities with `ShaderConstants` (each: the vertex
    /// registers, then the pixel registers).
    pub vs_constants: Vec<[f32; 4]>,
    /// The shadow maps the main view's lights read (`render::shadow`; empty elsewhere).
    pub shadows: Vec<crate::render::frame::raw::ShadowRaw>,
    /// World from the instances' space (the inverse view in camera-space mode, the render
    /// origin's translation otherwise).
    pub world_from_instance: Mat4,
    /// The distinct meshes of the drawn entities.
    pub meshes: Vec<Arc<MeshData>>,
    /// The distinct materials of the drawn entities (at least one).
    pub materials: Vec<Material>,
    /// The distinct texture sets of the drawn entities; set 0 is the empty set.
    pub texture_sets: Vec<ExtractedTextureSet>,
    /// The distinct draw states of the drawn entities; 0 is D3D9's defaults.
    pub draws: Vec<ExtractedDraw>,
    /// Draw states -> index (dedupe scratch).
    draw_index: FxHashMap<ExtractedDraw, u32>,
    /// Texture-set key -> index (dedupe scratch).
    texture_set_index: FxHashMap<Vec<StageKey>, u32>,
    /// Material bits -> index (dedupe scratch, reused across frames).
    material_index: FxHashMap<[u32; 17], u32>,
    /// Mesh id -> index (dedupe scratch).
    mesh_index: FxHashMap<u64, u32>,
    /// Camera from world (relative to the render origin, see [`RENDER_ORIGIN_CELL`]).
    pub view_from_world: Mat4,
    /// Clip from camera (for frustum planes).
    pub clip_from_view: Mat4,
    /// True when the view is not rigid: instances then carry camera-space matrices (exact
    /// for any view), false when they carry world matrices (reused while the camera moves).
    pub camera_space_instances: bool,
    /// Render states.
    pub states: RenderStates,
    /// The fog the states and the projection select.
    pub fog: crate::fog::FogSource,
    /// Clear colour.
    pub clear_color: Vec4,
    /// Stencil clear value.
    pub clear_stencil: u8,
    /// Depth clear value, 0..=1 (1 for a NaN).
    pub clear_depth: f32,
    /// The target stores alpha (false for an X8R8G8B8-style render target: its alpha is
    /// never written and reads 1, so DESTALPHA is ONE there).
    pub target_alpha: bool,
    /// The view mirrors (a reflection): CULLMODE is flipped, the entities' own too.
    pub mirrored: bool,
}

/// Whether `m`'s last row is (0, 0, 0, 1): no projective part.
pub fn is_affine(m: &Mat4) -> bool {
    m.x_axis.w == 0.0 && m.y_axis.w == 0.0 && m.z_axis.w == 0.0 && m.w_axis.w == 1.0
}

/// Normal matrix: upper 3x3 of the inverse transpose of the full 4x4 `view_from_object`.
/// A singular matrix is used unchanged (as Wine does), so normals never become NaN.
/// Computed in f64 from the f32 matrix, then rounded: a near-singular matrix's inverse is
/// accurate to its condition number times 2^-53 instead of 2^-24, and the singular test
/// (`det == 0` in f64 of the f32 entries) is the f64 reference's.
pub fn normal_matrix(view_from_object: &Mat4) -> Mat3 {
    let m = view_from_object;
    if is_affine(m) {
        // Affine: the upper 3x3 of the 4x4 inverse transpose is the 3x3's inverse transpose.
        let m3 = Mat3::from_mat4(*m);
        if m3 == Mat3::IDENTITY {
            return m3;
        }
        let d = m3.as_dmat3();
        let det = d.determinant();
        if det != 0.0 && det.is_finite() {
            let inv_t = d.inverse().transpose().as_mat3();
            if inv_t.is_finite() {
                return inv_t;
            }
        }
        return m3;
    }
    let d = view_from_object.as_dmat4();
    let det = d.determinant();
    if det != 0.0 && det.is_finite() {
        let inv_t = glam::DMat3::from_mat4(d.inverse().transpose()).as_mat3();
        if inv_t.is_finite() {
            return inv_t;
        }
    }
    Mat3::from_mat4(*view_from_object)
}

/// A light in camera space (`view_from_world` in f64: a light far from the world origin
/// keeps its camera-space precision).
pub fn extract_light(
    entity: hecs::Entity,
    light: &Light,
    view_from_world: &DMat4,
) -> ExtractedLight {
    let position = (*view_from_world * light.position.as_dvec3().extend(1.0)).truncate();
    // Scaled by a power of two before the f32 normalise: 1e-30 or 1e30 long directions
    // would otherwise underflow or overflow to a zero direction (a light that lights
    // nothing); any finite non-zero direction now works, bit-identically for the others.
    let direction = rescale_pow2(view_from_world.transform_vector3(light.direction.as_dvec3()))
        .as_vec3()
        .normalize_or_zero();
    ExtractedLight {
        entity,
        kind: light.kind,
        diffuse: light.diffuse,
        specular: light.specular,
        ambient: light.ambient,
        // Clamped to the finite f32 range: a light farther than f32::MAX from the eye
        // would be infinite, and inf * 0 = NaN in the shader; clamped, its distance
        // overflows to inf > range and it adds exactly 0, as beyond range.
        position: position
            .clamp(
                DVec3::splat(-f32::MAX as f64),
                DVec3::splat(f32::MAX as f64),
            )
            .as_vec3(),
        direction,
        range: light.range,
        falloff: light.falloff,
        attenuation: [light.attenuation0, light.attenuation1, light.attenuation2],
        cos_half_theta: (light.theta * 0.5).cos(),
        cos_half_phi: (light.phi * 0.5).cos(),
        shadow: 0,
    }
}

/// Packs the effective material sources of a mesh under the given states.
pub fn packed_sources(states: &RenderStates, has_color1: bool, has_color2: bool) -> u32 {
    let r = |s: crate::material::MaterialSource| {
        s.resolve(states.color_vertex, has_color1, has_color2)
            .index()
    };
    r(states.diffuse_source)
        | (r(states.specular_source) << 2)
        | (r(states.ambient_source) << 4)
        | (r(states.emissive_source) << 6)
}

/// A material's exact bits (dedupe key).
pub fn material_bits(m: &Material) -> [u32; 17] {
    let mut bits = [0u32; 17];
    for (slot, colour) in [m.diffuse, m.ambient, m.specular, m.emissive]
        .iter()
        .enumerate()
    {
        for (c, v) in colour.to_array().iter().enumerate() {
            bits[slot * 4 + c] = v.to_bits();
        }
    }
    bits[16] = m.power.to_bits();
    bits
}

/// Whether `m` is a rotation plus translation (columns orthonormal within 1e-5, last row
/// (0, 0, 0, 1)): then world-space normal matrices compose exactly with the view's.
pub fn is_rigid(m: &Mat4) -> bool {
    let r = Mat3::from_mat4(*m);
    let rtr = r.transpose() * r;
    is_affine(m) && rtr.abs_diff_eq(Mat3::IDENTITY, 1e-5)
}

/// Extracts the frame for a `width x height` target. Entities need `Mesh`; `Transform`
/// defaults to identity, `Material` to D3D9's zero material, `ShaderProgram` to fixed function.
pub fn extract(
    scene: &Scene,
    width: u32,
    height: u32,
    pixel_center_fixup: bool,
) -> Result<ExtractedFrame, RenderError> {
    let mut frame = ExtractedFrame::default();
    extract_into(scene, width, height, pixel_center_fixup, &mut frame)?;
    Ok(frame)
}

/// Side of the cells the render origin snaps to (world units): instance matrices and the
/// view are expressed relative to the origin cell nearest the camera (computed in f64), so a
/// scene 1e6 units from the world origin renders with small f32 coordinates, and a camera
/// moving within one cell changes no instance.
pub const RENDER_ORIGIN_CELL: f64 = 1024.0;

/// The origin `camera`'s frames are drawn relative to: the [`RENDER_ORIGIN_CELL`] corner
/// nearest its eye, or `None` when its view is not rigid (instances then carry
/// camera-space matrices, relative to the world origin).
pub fn render_origin(camera: &Camera) -> Option<DVec3> {
    if !is_rigid(&camera.view_from_world) {
        return None;
    }
    let eye = camera.view_from_world_f64().inverse().w_axis.truncate();
    Some((eye / RENDER_ORIGIN_CELL).round() * RENDER_ORIGIN_CELL)
}

/// [`extract`] into `out`, reusing its allocations (the renderer keeps one across frames).
pub fn extract_into(
    scene: &Scene,
    width: u32,
    height: u32,
    pixel_center_fixup: bool,
    out: &mut ExtractedFrame,
) -> Result<(), RenderError> {
    let camera = Camera::active(&scene.world).ok_or(RenderError::NoCamera)?;
    extract_view_into(scene, &camera, (width, height), pixel_center_fixup, out)
}

/// [`extract_into`] as seen from `camera` (a render target's view) at `width x height`.
pub fn extract_view_into(
    scene: &Scene,
    camera: &Camera,
    (width, height): (u32, u32),
    pixel_center_fixup: bool,
    out: &mut ExtractedFrame,
) -> Result<(), RenderError> {
    let camera = *camera;
    crate::scene::Time::check_seconds(scene.time.seconds)?;
    scene
        .states
        .points
        .check()
        .map_err(RenderError::PointStates)?;
    let view64 = camera.view_from_world_f64();
    let origin = render_origin(&camera);
    let camera_space_instances = origin.is_none();
    let origin = origin.unwrap_or(DVec3::ZERO);
    out.width = width;
    out.height = height;
    out.pixel_center_fixup = pixel_center_fixup;
    out.time = scene.time.seconds;
    // view relative to the render origin: V * T(origin), in f64
    out.view_from_world = (view64 * DMat4::from_translation(origin)).as_mat4();
    out.clip_from_view = camera.clip_from_view(width as f32 / height as f32);
    check_camera_matrices(out)?;
    out.camera_space_instances = camera_space_instances;
    out.world_from_instance = if camera_space_instances {
        view64.inverse().as_mat4()
    } else {
        DMat4::from_translation(origin).as_mat4()
    };
    out.states = scene.states;
    out.target_alpha = true;
    out.mirrored = false;
    let s = &scene.states;
    out.fog = crate::fog::FogSource::of(
        s.fog_enable,
        s.fog_vertex_mode,
        s.fog_table_mode,
        s.range_fog_enable,
        &out.clip_from_view,
    );
    out.clear_color = scene.clear_color;
    out.clear_stencil = scene.clear_stencil;
    out.clear_depth = if scene.clear_depth.is_nan() {
        1.0
    } else {
        scene.clear_depth.clamp(0.0, 1.0)
    };
    extract_lights(&scene.world, &view64, &mut out.lights);
    extract_objects(scene, origin, out)?;
    Ok(())
}

/// A camera whose f32 matrices are not finite would draw nothing (NaN clip positions):
/// an error instead of a blank frame.
fn check_camera_matrices(out: &ExtractedFrame) -> Result<(), RenderError> {
    let (view, clip) = (&out.view_from_world, &out.clip_from_view);
    let problem = if !view.is_finite() {
        "its view matrix (relative to the render origin) is not finite in f32"
    } else if !clip.is_finite() {
        "its projection is not finite in f32 at this aspect ratio"
    } else if !(*clip * *view).is_finite() {
        "its view-projection product overflows f32"
    } else {
        return Ok(());
    };
    Err(RenderError::Camera(format!(
        "{problem} ({}x{} target)",
        out.width, out.height
    )))
}

/// The lights in camera space, in entity order.
fn extract_lights(world: &hecs::World, view_from_world: &DMat4, out: &mut Vec<ExtractedLight>) {
    out.clear();
    out.extend(
        world
            .query::<(hecs::Entity, &Light)>()
            .iter()
            .map(|(e, l)| extract_light(e, l, view_from_world)),
    );
    // Entity ids are unique, so an unstable sort is the entity order (and allocates nothing).
    if !out.is_sorted_by_key(|l| l.entity.id()) {
        out.sort_unstable_by_key(|l| l.entity.id());
    }
}

/// The drawables, their distinct meshes and materials, and their wave sources, with world
/// matrices made relative to `origin`.
fn extract_objects(
    scene: &Scene,
    origin: DVec3,
    out: &mut ExtractedFrame,
) -> Result<(), RenderError> {
    let time = scene.time.seconds;
    let shifted = origin != DVec3::ZERO;
    out.objects.clear();
    out.waves.clear();
    out.vs_constants.clear();
    out.shadows.clear();
    let mut meshes = MeshInterner::new(&mut out.meshes, &mut out.mesh_index);
    let mut materials = MaterialInterner::new(&mut out.materials, &mut out.material_index);
    let mut texture_sets =
        TextureSetInterner::new(&mut out.texture_sets, &mut out.texture_set_index);
    let mut draws = super::interners::DrawInterner::new(&mut out.draws, &mut out.draw_index);
    let mut query = scene.world.query::<(
        hecs::Entity,
        &Mesh,
        Option<&Transform>,
        Option<&Material>,
        Option<&ShaderProgram>,
        Option<&WaterWaves>,
        Option<&SinCos>,
        Option<&Textures>,
        Option<&crate::DrawStates>,
        Option<&crate::ShaderConstants>,
        Option<&crate::ShadowFlags>,
    )>();
    for (
        entity,
        mesh,
        transform,
        material,
        program,
        water,
        sincos,
        textures,
        draw,
        constants,
        shadow_flags,
    ) in query.iter()
    {
        let draw = match draw {
            Some(d) => draws
                .index_of(d)
                .map_err(|error| RenderError::DrawStates { entity, error })?,
            None => 0,
        };
        let mut world = transform.map_or(Mat4::IDENTITY, |t| t.world_from_object);
        if shifted {
            world = (DMat4::from_translation(-origin) * world.as_dmat4()).as_mat4();
        }
        let program = program.copied().unwrap_or_default();
        let reach =
            super::extract_program_data::program_reach(scene, program, water, time, &mut out.waves);
        let (wave_offset, wave_count, bounds_growth, min_stages) = reach;
        out.objects.push(ExtractedObject {
            entity,
            mesh: meshes.index_of(mesh),
            program,
            world_from_object: world,
            material: materials.index_of(material.copied().unwrap_or_default()),
            texture_set: texture_sets
                .index_of(entity, textures, min_stages)
                .map_err(RenderError::BadSamplerStates)?,
            sincos: sincos.copied().unwrap_or_default(),
            wave_offset,
            wave_count,
            bounds_growth,
            draw,
            constant_offset: constants.and_then(|c| {
                super::extract_program_data::entity_constants(
                    scene,
                    program,
                    c,
                    &mut out.vs_constants,
                )
            }),
            shadow_flags: shadow_flags.copied().unwrap_or_default(),
        });
    }
    if out.materials.is_empty() {
        out.materials.push(Material::default());
    }
    // Entity order (creation order, ids reused after despawn). hecs iterates a world built
    // in order already sorted, so check before sorting.
    if !out.objects.is_sorted_by_key(|o| o.entity.id()) {
        out.objects.sort_unstable_by_key(|o| o.entity.id());
    }
    Ok(())
}

#[cfg(test)]
#[path = "extract_tests.rs"]
mod tests;
