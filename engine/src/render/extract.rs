//! Extract: a system over the world that gathers what one frame draws into plain data.

use std::sync::Arc;

use glam::{DMat4, DVec3, Mat3, Mat4, Vec4};

use crate::camera::Camera;
use crate::error::RenderError;
use crate::light::{Light, LightKind};
use crate::material::Material;
use crate::mesh::{Mesh, MeshData};
use crate::render::raw::*;
use crate::render_states::RenderStates;
use crate::scene::Scene;
use crate::shader_program::ShaderProgram;
use crate::transform::Transform;
use crate::water::{SinCos, WaterWaves};
use rustc_hash::FxHashMap;

/// One drawable as the world holds it this frame.
pub struct ExtractedObject {
    /// The entity it came from.
    pub entity: hecs::Entity,
    /// Index of its mesh in [`ExtractedFrame::meshes`].
    pub mesh: u32,
    /// Which program draws it.
    pub program: ShaderProgram,
    /// Its world transform (column vectors).
    pub world_from_object: Mat4,
    /// Index of its material (D3D9's zero material when absent) in
    /// [`ExtractedFrame::materials`].
    pub material: u32,
    /// `SINCOS_*` mode (water programs).
    pub sincos: u32,
    /// First of its wave sources in [`ExtractedFrame::waves`].
    pub wave_offset: u32,
    /// Number of wave sources.
    pub wave_count: u32,
    /// How far the program may move vertices from the mesh (bounds grow by it).
    pub bounds_growth: f32,
}

/// Everything one frame needs, detached from the world.
#[derive(Default)]
pub struct ExtractedFrame {
    /// Frame uniform block.
    pub frame: FrameRaw,
    /// Lights in camera space, in entity order.
    pub lights: Vec<LightRaw>,
    /// Drawables, in entity order.
    pub objects: Vec<ExtractedObject>,
    /// Wave sources of the water entities, in object space, phases wrapped in f64.
    pub waves: Vec<WaveRaw>,
    /// The distinct meshes of the drawn entities.
    pub meshes: Vec<Arc<MeshData>>,
    /// The distinct materials of the drawn entities (at least one).
    pub materials: Vec<MaterialRaw>,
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
    /// Clear colour.
    pub clear_color: Vec4,
}

/// The active camera: the `Camera` entity with the lowest id.
pub fn active_camera(world: &hecs::World) -> Option<Camera> {
    let mut cams: Vec<(hecs::Entity, Camera)> = world
        .query::<(hecs::Entity, &Camera)>()
        .iter()
        .map(|(e, c)| (e, *c))
        .collect();
    cams.sort_by_key(|(e, _)| e.id());
    cams.first().map(|(_, c)| *c)
}

/// Whether `m`'s last row is (0, 0, 0, 1): no projective part.
pub fn is_affine(m: &Mat4) -> bool {
    m.x_axis.w == 0.0 && m.y_axis.w == 0.0 && m.z_axis.w == 0.0 && m.w_axis.w == 1.0
}

/// Normal matrix: upper 3x3 of the inverse transpose of the full 4x4 `view_from_object`.
/// A singular matrix is used unchanged (as Wine does), so normals never become NaN.
pub fn normal_matrix(view_from_object: &Mat4) -> Mat3 {
    let m = view_from_object;
    if is_affine(m) {
        // Affine: the upper 3x3 of the 4x4 inverse transpose is the 3x3's inverse transpose.
        let m3 = Mat3::from_mat4(*m);
        if m3 == Mat3::IDENTITY {
            return m3;
        }
        let det = m3.determinant();
        if det != 0.0 && det.is_finite() {
            let inv_t = m3.inverse().transpose();
            if inv_t.is_finite() {
                return inv_t;
            }
        }
        return m3;
    }
    let det = view_from_object.determinant();
    if det != 0.0 && det.is_finite() {
        let inv_t = view_from_object.inverse().transpose();
        if inv_t.is_finite() {
            return Mat3::from_mat4(inv_t);
        }
    }
    Mat3::from_mat4(*view_from_object)
}

/// Camera-space GPU form of a light.
pub fn light_to_raw(light: &Light, view_from_world: &DMat4) -> LightRaw {
    // f64: a light far from the world origin keeps its camera-space precision.
    let position = (*view_from_world * light.position.as_dvec3().extend(1.0)).as_vec4();
    let direction = view_from_world
        .transform_vector3(light.direction.as_dvec3())
        .as_vec3()
        .normalize_or_zero();
    LightRaw {
        diffuse: light.diffuse.to_array(),
        specular: light.specular.to_array(),
        ambient: light.ambient.to_array(),
        position: position.to_array(),
        direction: direction.extend(0.0).to_array(),
        range: light.range,
        falloff: light.falloff,
        att0: light.attenuation0,
        att1: light.attenuation1,
        att2: light.attenuation2,
        cos_half_theta: (light.theta * 0.5).cos(),
        cos_half_phi: (light.phi * 0.5).cos(),
        kind: match light.kind {
            LightKind::Point => 1,
            LightKind::Spot => 2,
            LightKind::Directional => 3,
        },
    }
}

/// Column-major array form of a matrix.
pub fn mat(m: &Mat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d()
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

/// GPU form of a material.
pub fn material_raw(m: &crate::material::Material) -> MaterialRaw {
    MaterialRaw {
        diffuse: m.diffuse.to_array(),
        ambient: m.ambient.to_array(),
        specular: m.specular.to_array(),
        emissive: m.emissive.to_array(),
        power: m.power,
        _pad: [0; 3],
    }
}

/// A material's exact bits (dedupe key).
pub fn material_bits(m: &crate::material::Material) -> [u32; 17] {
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

/// [`extract`] into `out`, reusing its allocations (the renderer keeps one across frames).
pub fn extract_into(
    scene: &Scene,
    width: u32,
    height: u32,
    pixel_center_fixup: bool,
    out: &mut ExtractedFrame,
) -> Result<(), RenderError> {
    let camera = active_camera(&scene.world).ok_or(RenderError::NoCamera)?;
    let clip_from_view = camera.clip_from_view(width as f32 / height as f32);
    let states = scene.states;
    let time = scene.time.seconds;

    let view64 = camera.view_from_world_f64();
    let mut lights: Vec<(hecs::Entity, LightRaw)> = scene
        .world
        .query::<(hecs::Entity, &Light)>()
        .iter()
        .map(|(e, l)| (e, light_to_raw(l, &view64)))
        .collect();
    lights.sort_by_key(|(e, _)| e.id());

    let camera_space_instances = !is_rigid(&camera.view_from_world);
    let origin = if camera_space_instances {
        DVec3::ZERO
    } else {
        let eye = view64.inverse().w_axis.truncate();
        (eye / RENDER_ORIGIN_CELL).round() * RENDER_ORIGIN_CELL
    };
    let shifted = origin != DVec3::ZERO;
    // view relative to the render origin: V * T(origin), in f64
    let view_from_world = (view64 * DMat4::from_translation(origin)).as_mat4();

    let mut objects = std::mem::take(&mut out.objects);
    objects.clear();
    let mut waves = std::mem::take(&mut out.waves);
    waves.clear();
    let mut meshes = std::mem::take(&mut out.meshes);
    meshes.clear();
    let mut mesh_index = std::mem::take(&mut out.mesh_index);
    mesh_index.clear();
    // recent meshes by address: a hit needs no reference-count traffic
    let mut recent_meshes = [(std::ptr::null::<MeshData>(), 0u32); 4];
    let mut materials = std::mem::take(&mut out.materials);
    materials.clear();
    let mut material_index = std::mem::take(&mut out.material_index);
    material_index.clear();
    // A few recent materials skip the map (materials are validated finite, so float
    // equality is bit equality up to the sign of zero, which lights alike; NaN never matches).
    let mut recent = [(
        Material {
            power: f32::NAN,
            ..Default::default()
        },
        0u32,
    ); 8];
    let mut query = scene.world.query::<(
        hecs::Entity,
        &Mesh,
        Option<&Transform>,
        Option<&Material>,
        Option<&ShaderProgram>,
        Option<&WaterWaves>,
        Option<&SinCos>,
    )>();
    for (entity, mesh, transform, material, program, water, sincos) in query.iter() {
        let mut world = transform.map_or(Mat4::IDENTITY, |t| t.world_from_object);
        if shifted {
            world = (DMat4::from_translation(-origin) * world.as_dmat4()).as_mat4();
        }
        let program = program.copied().unwrap_or_default();
        let (wave_offset, wave_count, mut bounds_growth) = match water {
            Some(w) => {
                let offset = waves.len() as u32;
                waves.extend(
                    w.sources
                        .iter()
                        .take(WaterWaves::MAX_SOURCES)
                        .map(|s| WaveRaw {
                            a: [
                                s.position.x,
                                s.position.y,
                                s.amplitude_at(time) as f32,
                                s.wavenumber,
                            ],
                            b: [s.phase_at(time) as f32, s.spatial_damping, 0.0, 0.0],
                        }),
                );
                (
                    offset,
                    waves.len() as u32 - offset,
                    w.max_displacement(time),
                )
            }
            None => (0, 0, 0.0),
        };
        if program == ShaderProgram::RIPPLE {
            bounds_growth = bounds_growth.max(0.05); // Ripple.vsh's height scale c7.w
        }
        objects.push(ExtractedObject {
            entity,
            mesh: {
                let ptr = Arc::as_ptr(&mesh.0);
                match recent_meshes.iter().find(|(p, _)| *p == ptr) {
                    Some((_, i)) => *i,
                    None => {
                        let next = meshes.len() as u32;
                        let i = *mesh_index.entry(mesh.id()).or_insert_with(|| {
                            meshes.push(mesh.0.clone());
                            next
                        });
                        recent_meshes.rotate_right(1);
                        recent_meshes[0] = (ptr, i);
                        i
                    }
                }
            },
            program,
            world_from_object: world,
            material: {
                let m = material.copied().unwrap_or_default();
                match recent.iter().find(|(r, _)| *r == m) {
                    Some((_, i)) => *i,
                    None => {
                        let next = materials.len() as u32;
                        let i = *material_index.entry(material_bits(&m)).or_insert_with(|| {
                            materials.push(material_raw(&m));
                            next
                        });
                        recent.rotate_right(1);
                        recent[0] = (m, i);
                        i
                    }
                }
            },
            sincos: sincos.copied().unwrap_or_default().index(),
            wave_offset,
            wave_count,
            bounds_growth,
        });
    }
    // Entity order (creation order, ids reused after despawn). hecs iterates a world built
    // in order already sorted, so check before sorting.
    if !objects.is_sorted_by_key(|o| o.entity.id()) {
        objects.sort_unstable_by_key(|o| o.entity.id());
    }

    let (view, normal_view) = if camera_space_instances {
        (Mat4::IDENTITY, Mat4::IDENTITY)
    } else {
        (
            view_from_world,
            Mat4::from_mat3(normal_matrix(&view_from_world)),
        )
    };
    let flags = [
        (states.lighting, STATE_LIGHTING),
        (states.specular_enable, STATE_SPECULAR_ENABLE),
        (states.local_viewer, STATE_LOCAL_VIEWER),
        (states.normalize_normals, STATE_NORMALIZE_NORMALS),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .fold(0, |acc, (_, bit)| acc | bit);
    *out = ExtractedFrame {
        frame: FrameRaw {
            view_from_world: mat(&view),
            clip_from_world: mat(&(clip_from_view * view)),
            normal_view_from_world: mat(&normal_view),
            global_ambient: states.ambient.to_array(),
            viewport: [
                width as f32,
                height as f32,
                1.0 / width as f32,
                1.0 / height as f32,
            ],
            light_count: lights.len() as u32,
            flags,
            pixel_center_fixup: pixel_center_fixup as u32,
            time: time as f32,
        },
        lights: lights.into_iter().map(|(_, l)| l).collect(),
        objects,
        waves,
        meshes,
        mesh_index,
        materials: if materials.is_empty() {
            vec![MaterialRaw::default()]
        } else {
            materials
        },
        material_index,
        view_from_world,
        clip_from_view,
        camera_space_instances,
        states,
        clear_color: scene.clear_color,
    };
    Ok(())
}
