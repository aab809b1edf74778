//! Batching: a system that turns the extracted drawables into instanced draws.
//!
//! Objects are grouped by what forces a separate draw: the pipeline (program, shader
//! variant with its specialisation features, render states) and the mesh. Everything else
//! (transform, material, light list) lives per instance in storage buffers, so the number
//! of draws is the number of distinct (pipeline, mesh) pairs, not the number of entities.
//! With depth testing off the draw order is the picture, so only consecutive runs of the
//! entity order are merged then.
//!
//! Also here: light culling (an object keeps only the lights whose range reaches its
//! bounding sphere, in camera space where D3D9 measures range: exact, since a light beyond
//! range adds exactly 0) and frustum culling by bounding sphere (planes widened by the
//! half-pixel offset).

use std::collections::HashMap;
use std::ops::Range;
use std::sync::Arc;

use glam::{Mat4, Vec3, Vec4};

use crate::mesh::MeshData;
use crate::render::extract::{mat, normal_matrix, packed_sources, ExtractedFrame};
use crate::render::fast_hash::FastMap;
use crate::render::pipelines::PipelineKey;
use crate::render::raw::{InstanceRaw, MaterialRaw, HAS_COLOR1, HAS_COLOR2};
use crate::render::shaders::Features;
use crate::shader_program::ShaderProgram;

/// Which optimisations a frame uses. [`RenderOptions::default`] turns all on; every
/// combination renders the same picture (within 1/255, tested).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderOptions {
    /// Merge entities that share a pipeline and mesh into one instanced draw.
    pub batching: bool,
    /// Build each pipeline's shader from only the features its draws use.
    pub specialisation: bool,
    /// Give each object only the lights whose range reaches it.
    pub light_culling: bool,
    /// Skip objects whose bounding sphere is outside the view frustum.
    pub frustum_culling: bool,
}

impl RenderOptions {
    /// Every optimisation on.
    pub const OPTIMISED: Self = Self {
        batching: true,
        specialisation: true,
        light_culling: true,
        frustum_culling: true,
    };
    /// The naive path: one draw per entity, one shader with every feature, all lights
    /// everywhere, nothing culled.
    pub const NAIVE: Self = Self {
        batching: false,
        specialisation: false,
        light_culling: false,
        frustum_culling: false,
    };
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self::OPTIMISED
    }
}

/// One instanced draw.
pub struct DrawItem {
    /// The main-pass pipeline key.
    pub key: PipelineKey,
    /// The mesh every instance draws.
    pub mesh: Arc<MeshData>,
    /// Instance range in [`Batch::instances`].
    pub instances: Range<u32>,
}

/// A frame's instanced draws and the data their instances index.
#[derive(Default)]
pub struct Batch {
    /// Per-instance data, in draw order (`base_vertex` filled in at upload).
    pub instances: Vec<InstanceRaw>,
    /// The entity of each instance.
    pub entities: Vec<hecs::Entity>,
    /// Distinct materials.
    pub materials: Vec<MaterialRaw>,
    /// Light lists (indices into the frame's lights); the full list comes first.
    pub light_indices: Vec<u32>,
    /// The draws.
    pub draws: Vec<DrawItem>,
    /// Objects skipped by frustum culling.
    pub frustum_culled: usize,
    /// Light-list entries over all instances (lights x objects actually evaluated).
    pub light_refs: usize,
}

fn material_raw(m: &crate::material::Material) -> MaterialRaw {
    MaterialRaw {
        diffuse: m.diffuse.to_array(),
        ambient: m.ambient.to_array(),
        specular: m.specular.to_array(),
        emissive: m.emissive.to_array(),
        power: m.power,
        _pad: [0; 3],
    }
}

fn is_affine(m: &Mat4) -> bool {
    m.x_axis.w == 0.0 && m.y_axis.w == 0.0 && m.z_axis.w == 0.0 && m.w_axis.w == 1.0
}

/// Camera-space bounding sphere of an object, `None` when `view_from_object` is not affine
/// (a projective matrix has no bounded image to test).
fn view_sphere(view_from_object: &Mat4, mesh: &MeshData) -> Option<(Vec3, f32)> {
    if !is_affine(view_from_object) {
        return None;
    }
    let (centre, radius) = mesh.bounding_sphere();
    let scale = view_from_object
        .x_axis
        .truncate()
        .length()
        .max(view_from_object.y_axis.truncate().length())
        .max(view_from_object.z_axis.truncate().length());
    Some((view_from_object.transform_point3(centre), radius * scale))
}

/// Frustum planes (camera space, unnormalised `a x + b y + c z + d >= 0` inside) of
/// `clip_from_view`, x/y widened by `margin` of w (the half-pixel shift plus rounding).
fn frustum_planes(clip_from_view: &Mat4, margin: Vec3) -> [Vec4; 6] {
    let r = clip_from_view.transpose(); // rows as columns
    let (r0, r1, r2, r3) = (r.x_axis, r.y_axis, r.z_axis, r.w_axis);
    [
        r3 * (1.0 + margin.x) + r0,
        r3 * (1.0 + margin.x) - r0,
        r3 * (1.0 + margin.y) + r1,
        r3 * (1.0 + margin.y) - r1,
        r2 + r3 * margin.z,
        r3 * (1.0 + margin.z) - r2,
    ]
}

fn outside(planes: &[Vec4; 6], centre: Vec3, radius: f32) -> bool {
    planes.iter().any(|p| {
        let len = p.truncate().length();
        len > 0.0 && p.truncate().dot(centre) + p.w < -radius * len * (1.0 + 1e-4) - 1e-6 * len
    })
}

/// Builds the frame's instanced draws. `main_key` gives the pipeline key of a program
/// with a feature set.
pub fn batch(
    frame: &ExtractedFrame,
    options: RenderOptions,
    main_key: impl Fn(ShaderProgram, Features) -> PipelineKey,
) -> Batch {
    let states = &frame.states;
    let lights = &frame.lights;
    let scene_features = Features {
        lit: states.lighting,
        specular: states.specular_enable,
        attenuation: lights.iter().any(|l| l.kind != 3),
        spot: lights.iter().any(|l| l.kind == 2),
        dynamic: false,
        color1: false,
        color2: false,
        sources: 0,
    };
    let width = frame.frame.viewport[0].max(1.0);
    let height = frame.frame.viewport[1].max(1.0);
    let planes = frustum_planes(
        &frame.clip_from_view,
        Vec3::new(3.0 / width, 3.0 / height, 1e-6),
    );
    let mut out = Batch {
        light_indices: (0..lights.len() as u32).collect(),
        ..Default::default()
    };
    let mut materials: FastMap<[u32; 17], u32> = FastMap::default();
    let mut lists: FastMap<Vec<u32>, u32> = FastMap::default();
    let mut keys: HashMap<(ShaderProgram, bool, bool), (u32, PipelineKey)> = HashMap::new();
    let mut list = Vec::with_capacity(lights.len());
    // (sort key, instance) for every object drawn
    let mut staged: Vec<(u64, InstanceRaw, usize, u32)> = Vec::with_capacity(frame.objects.len());
    let mut mesh_rank: FastMap<u64, u32> = FastMap::default();
    for (index, object) in frame.objects.iter().enumerate() {
        let mesh = &object.mesh;
        let view_from_object = frame.view_from_world * object.world_from_object;
        let sphere = view_sphere(&view_from_object, mesh);
        if options.frustum_culling {
            if let Some((centre, radius)) = sphere {
                if outside(&planes, centre, radius) {
                    out.frustum_culled += 1;
                    continue;
                }
            }
        }
        let (light_offset, light_count) = match sphere {
            Some((centre, radius)) if options.light_culling => {
                list.clear();
                for (i, l) in lights.iter().enumerate() {
                    let reach = l.kind == 3 || {
                        let d = Vec3::from_slice(&l.position[..3]).distance(centre);
                        d - radius <= l.range * (1.0 + 1e-5) + 1e-5
                    };
                    if reach {
                        list.push(i as u32);
                    }
                }
                if list.len() == lights.len() {
                    (0, lights.len() as u32)
                } else {
                    let next = out.light_indices.len() as u32;
                    let offset = *lists.entry(list.clone()).or_insert_with(|| {
                        out.light_indices.extend_from_slice(&list);
                        next
                    });
                    (offset, list.len() as u32)
                }
            }
            _ => (0, lights.len() as u32),
        };
        out.light_refs += light_count as usize;
        let m = &object.material;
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
        let next = out.materials.len() as u32;
        let material = *materials.entry(bits).or_insert_with(|| {
            out.materials.push(material_raw(m));
            next
        });
        let (c1, c2) = (mesh.has_color1, mesh.has_color2);
        let next_group = keys.len() as u32;
        let (group, _) = *keys.entry((object.program, c1, c2)).or_insert_with(|| {
            let features =
                if options.specialisation && object.program == ShaderProgram::FIXED_FUNCTION {
                    Features {
                        color1: c1,
                        color2: c2,
                        sources: packed_sources(states, c1, c2),
                        ..scene_features
                    }
                } else {
                    Features::ALL
                };
            (next_group, main_key(object.program, features.normalized()))
        });
        let next_rank = mesh_rank.len() as u32;
        let rank = *mesh_rank.entry(mesh.id()).or_insert(next_rank);
        let instance_from = if frame.camera_space_instances {
            view_from_object
        } else {
            object.world_from_object
        };
        let sort_key = if !options.batching {
            index as u64
        } else if states.z_enable {
            ((group as u64) << 56) | ((rank as u64) << 32) | index as u64
        } else {
            index as u64 // painter's order: merge only consecutive runs below
        };
        staged.push((
            sort_key,
            InstanceRaw {
                world_from_object: mat(&instance_from),
                normal_from_object: mat(&Mat4::from_mat3(normal_matrix(&instance_from))),
                material,
                flags: if c1 { HAS_COLOR1 } else { 0 } | if c2 { HAS_COLOR2 } else { 0 },
                sources: packed_sources(states, c1, c2),
                light_offset,
                light_count,
                id: 0,
                base_vertex: 0,
                _pad: 0,
            },
            index,
            group,
        ));
    }
    staged.sort_unstable_by_key(|(k, _, _, _)| *k);
    let key_of: Vec<PipelineKey> = {
        let mut v = vec![None; keys.len()];
        for (group, key) in keys.values() {
            v[*group as usize] = Some(*key);
        }
        v.into_iter().flatten().collect()
    };
    out.instances.reserve(staged.len());
    out.entities.reserve(staged.len());
    for (_, mut instance, index, group) in staged {
        let object = &frame.objects[index];
        let i = out.instances.len() as u32;
        instance.id = i;
        let same = options.batching
            && out.draws.last().is_some_and(|d: &DrawItem| {
                d.key == key_of[group as usize] && Arc::ptr_eq(&d.mesh, &object.mesh)
            });
        if same {
            if let Some(d) = out.draws.last_mut() {
                d.instances.end = i + 1;
            }
        } else {
            out.draws.push(DrawItem {
                key: key_of[group as usize],
                mesh: object.mesh.clone(),
                instances: i..i + 1,
            });
        }
        out.instances.push(instance);
        out.entities.push(object.entity);
    }
    if out.materials.is_empty() {
        out.materials.push(MaterialRaw::default());
    }
    out
}
