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

use std::ops::Range;
use std::sync::Arc;

use glam::{Mat3, Mat4, Vec3, Vec4};

use crate::mesh::MeshData;
use crate::render::extract::{is_affine, mat, normal_matrix, packed_sources, ExtractedFrame};
use crate::render::pipelines::PipelineKey;
use crate::render::raw::{InstanceRaw, HAS_COLOR1, HAS_COLOR2};
use crate::render::shaders::Features;
use crate::shader_program::ShaderProgram;
use rustc_hash::FxHashMap;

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
    /// The entity of each instance (`Entity::DANGLING` for unused slots).
    pub entities: Vec<hecs::Entity>,
    /// Light lists (indices into the frame's lights); the full list comes first.
    pub light_indices: Vec<u32>,
    /// The draws.
    pub draws: Vec<DrawItem>,
    /// Objects skipped by frustum culling.
    pub frustum_culled: usize,
    /// Light-list entries over all instances (lights x objects actually evaluated).
    pub light_refs: usize,
    /// Instances drawn (the instance array also holds unused slots of bucket ranges).
    pub drawn: usize,
}

/// Camera-space bounding sphere of an object (centre, radius, largest axis scale), `None`
/// when `view_from_object` is not affine (a projective matrix has no bounded image).
fn view_sphere(view_from_object: &Mat4, mesh: &MeshData) -> Option<(Vec3, f32, f32)> {
    if !is_affine(view_from_object) {
        return None;
    }
    let (centre, radius) = mesh.bounding_sphere();
    let scale2 = view_from_object
        .x_axis
        .truncate()
        .length_squared()
        .max(view_from_object.y_axis.truncate().length_squared())
        .max(view_from_object.z_axis.truncate().length_squared());
    let scale = scale2.sqrt();
    Some((
        view_from_object.transform_point3(centre),
        radius * scale,
        scale,
    ))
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

/// Planes scaled to unit normals (degenerate planes become always-inside).
fn normalized(planes: [Vec4; 6]) -> [Vec4; 6] {
    planes.map(|p| {
        let len = p.truncate().length();
        if len > 0.0 && len.is_finite() {
            p / len
        } else {
            Vec4::new(0.0, 0.0, 0.0, 1.0)
        }
    })
}

fn outside(planes: &[Vec4; 6], centre: Vec3, radius: f32) -> bool {
    planes
        .iter()
        .any(|p| p.truncate().dot(centre) + p.w < -radius * (1.0 + 1e-4) - 1e-6)
}

/// Lights sorted by camera-space x, for culling by a sweep: an object tests only the
/// point and spot lights whose x lies within its radius plus the largest reach.
struct LightSweep {
    /// (x, reach, index) of point and spot lights, by x.
    local: Vec<(f32, f32, u32)>,
    /// Positions by light index.
    positions: Vec<Vec3>,
    /// Directional lights (always kept).
    directional: Vec<u32>,
    max_reach: f32,
}

impl LightSweep {
    fn new(lights: &[crate::render::raw::LightRaw]) -> Self {
        let mut local = Vec::new();
        let mut directional = Vec::new();
        let mut max_reach = 0.0f32;
        let positions = lights
            .iter()
            .map(|l| Vec3::from_slice(&l.position[..3]))
            .collect::<Vec<_>>();
        for (i, l) in lights.iter().enumerate() {
            if l.kind == 3 {
                directional.push(i as u32);
            } else {
                // D3D9 lights a vertex at d <= range; the margin covers f32 rounding.
                let reach = l.range * (1.0 + 1e-5) + 1e-5;
                max_reach = max_reach.max(reach);
                local.push((positions[i].x, reach, i as u32));
            }
        }
        local.sort_by(|a, b| a.0.total_cmp(&b.0));
        Self {
            local,
            positions,
            directional,
            max_reach,
        }
    }

    /// The indices (ascending, as the unculled order, so sums match bit for bit) of the
    /// lights reaching the sphere. `mask` is scratch: one bit per light.
    fn reaching(&self, centre: Vec3, radius: f32, mask: &mut Vec<u64>, out: &mut Vec<u32>) {
        mask.clear();
        mask.resize(self.positions.len().div_ceil(64), 0);
        for &i in &self.directional {
            mask[i as usize / 64] |= 1 << (i % 64);
        }
        let lo = centre.x - radius - self.max_reach;
        let hi = centre.x + radius + self.max_reach;
        let start = self.local.partition_point(|l| l.0 < lo);
        for &(x, reach, i) in &self.local[start..] {
            if x > hi {
                break;
            }
            let r = reach + radius;
            if self.positions[i as usize].distance_squared(centre) <= r * r {
                mask[i as usize / 64] |= 1 << (i % 64);
            }
        }
        out.clear();
        for (w, &word) in mask.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                out.push(w as u32 * 64 + bits.trailing_zeros());
                bits &= bits - 1;
            }
        }
    }
}

/// Per-object facts gathered in the first pass (sorted by index, so never moved).
#[derive(Clone, Copy)]
struct Staged {
    object: u32,
    group: u32,
    material: u32,
    light_offset: u32,
    light_count: u32,
    rank: u32,
    sources: u32,
}

/// What the batcher derived for an entity last time, reused while its world matrix, mesh
/// and the view are unchanged (change detection by comparison with these copies).
#[derive(Clone)]
struct Derived {
    entity: u64,
    world: Mat4,
    mesh: u64,
    generation: u64,
    sphere: Option<(Vec3, f32, f32)>,
    normal: Mat3,
}

/// Marks an unused instance slot in the draw order.
const HOLE: u32 = u32::MAX;

/// Where a (pipeline, mesh) bucket's instances live, kept across frames.
#[derive(Clone, Copy, Debug)]
struct BucketSlot {
    base: u32,
    capacity: u32,
}

/// Orders the staged objects for drawing.
///
/// Grouped: by (group, mesh rank), entity order inside a bucket (a stable counting sort;
/// the number of buckets is small). Each bucket owns a range of instance slots with slack,
/// kept from frame to frame while its count fits, so removing an entity shifts only the
/// rest of its own bucket and adding one at the end of a bucket shifts nothing; unused
/// slots are `HOLE`. A new or outgrown bucket gets a new range after the others; ranges are
/// compacted when they hold more than twice what is drawn.
/// Not grouped: entity order.
fn group_order(
    order: &mut Vec<(u64, u32)>,
    staged: &[Staged],
    counts: &mut Vec<u32>,
    slots: &mut FxHashMap<(PipelineKey, u64), BucketSlot>,
    (group_keys, rank_meshes): (&[PipelineKey], &[u64]),
    grouped: bool,
) {
    let ranks = rank_meshes.len().max(1);
    let buckets = group_keys.len().max(1) * ranks;
    if !grouped || buckets > 4 * staged.len() + 64 {
        if !order.is_sorted_by_key(|(k, _)| *k) {
            order.sort_unstable_by_key(|(k, _)| *k);
        }
        return;
    }
    let dense = |st: &Staged| st.group as usize * ranks + st.rank as usize;
    // The persistent id of dense bucket b: its group's pipeline key and its mesh's id.
    let id = |b: usize| (group_keys[b / ranks], rank_meshes[b % ranks]);
    counts.clear();
    counts.resize(buckets, 0);
    for st in staged {
        counts[dense(st)] += 1;
    }
    // Keep every bucket that still fits where it is; a new or outgrown bucket gets a fresh
    // range after the others. When the ranges hold more than twice what is drawn, compact.
    let drawn: u32 = counts.iter().sum();
    let end = slots
        .values()
        .map(|s| s.base + s.capacity)
        .max()
        .unwrap_or(0);
    if end > 2 * drawn + 64 {
        slots.clear();
    }
    let mut next = slots
        .values()
        .map(|s| s.base + s.capacity)
        .max()
        .unwrap_or(0);
    for (b, &count) in counts.iter().enumerate() {
        if count > 0 && slots.get(&id(b)).is_none_or(|s| s.capacity < count) {
            let capacity = count + count / 4 + 4;
            slots.insert(
                id(b),
                BucketSlot {
                    base: next,
                    capacity,
                },
            );
            next += capacity;
        }
    }
    let len = slots
        .values()
        .map(|s| s.base + s.capacity)
        .max()
        .unwrap_or(0);
    // Reuse `counts` as each bucket's next free slot.
    for (b, count) in counts.iter_mut().enumerate() {
        if *count > 0 {
            *count = slots[&id(b)].base;
        }
    }
    order.clear();
    order.resize(len as usize, (0, HOLE));
    for (i, st) in staged.iter().enumerate() {
        let next = &mut counts[dense(st)];
        order[*next as usize] = (0, i as u32);
        *next += 1;
    }
}

/// The batching system, with scratch storage reused across frames (no per-frame
/// allocation once sizes settle).
#[derive(Default)]
pub struct Batcher {
    out: Batch,
    order: Vec<(u64, u32)>,
    staged: Vec<Staged>,
    lists: FxHashMap<Vec<u32>, u32>,
    keys: FxHashMap<(u32, bool, bool), (u32, PipelineKey)>,
    group_keys: Vec<PipelineKey>,
    mesh_rank: FxHashMap<u64, u32>,
    list: Vec<u32>,
    mask: Vec<u64>,
    counts: Vec<u32>,
    bucket_slots: FxHashMap<(PipelineKey, u64), BucketSlot>,
    rank_meshes: Vec<u64>,
    last_view: Mat4,
    last_camera_space: bool,
    view_generation: u64,
    /// Indexed by entity id (dense in hecs), so the walk in entity order is sequential.
    derived: Vec<Derived>,
    /// Entities whose derived data was recomputed in the last batch.
    pub recomputed: usize,
}

impl Batcher {
    /// Builds the frame's instanced draws. `main_key` gives the pipeline key of a program
    /// with a feature set.
    pub fn batch(
        &mut self,
        frame: &ExtractedFrame,
        options: RenderOptions,
        main_key: impl Fn(ShaderProgram, Features) -> PipelineKey,
    ) -> &Batch {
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
        let planes = normalized(frustum_planes(
            &frame.clip_from_view,
            Vec3::new(3.0 / width, 3.0 / height, 1e-6),
        ));
        let sweep = LightSweep::new(lights);
        let out = &mut self.out;
        out.instances.clear();
        out.entities.clear();
        out.draws.clear();
        out.light_indices.clear();
        out.light_indices.extend(0..lights.len() as u32);
        out.frustum_culled = 0;
        out.light_refs = 0;
        out.drawn = 0;
        self.order.clear();
        self.staged.clear();
        self.lists.clear();
        self.keys.clear();
        self.group_keys.clear();
        self.mesh_rank.clear();
        // Runs of equal groups and recent meshes skip their maps (mesh ids start at 1).
        let mut last_group: Option<((u32, bool, bool), u32, u32)> = None;
        let mut recent_meshes = [(0u64, 0u32); 4];
        // Derived data is valid for the view it was made with: a view change starts a new
        // generation (generation 0 is never current, so fresh slots always recompute).
        if self.view_generation == 0
            || self.last_view != frame.view_from_world
            || self.last_camera_space != frame.camera_space_instances
        {
            self.view_generation += 1;
            self.last_view = frame.view_from_world;
            self.last_camera_space = frame.camera_space_instances;
        }
        let generation = self.view_generation;
        self.recomputed = 0;
        for (index, object) in frame.objects.iter().enumerate() {
            let mesh = &frame.meshes[object.mesh as usize];
            let slot = object.entity.id() as usize;
            if slot >= self.derived.len() {
                self.derived.resize(
                    (slot + 1).next_power_of_two(),
                    Derived {
                        entity: 0,
                        world: Mat4::NAN,
                        mesh: 0,
                        generation: 0,
                        sphere: None,
                        normal: Mat3::IDENTITY,
                    },
                );
            }
            let bits = object.entity.to_bits().get();
            let derived = &mut self.derived[slot];
            if derived.entity != bits
                || derived.world != object.world_from_object
                || derived.mesh != mesh.id()
                || derived.generation != generation
            {
                let view_from_object = frame.view_from_world * object.world_from_object;
                let instance_from = if frame.camera_space_instances {
                    view_from_object
                } else {
                    object.world_from_object
                };
                *derived = Derived {
                    entity: bits,
                    world: object.world_from_object,
                    mesh: mesh.id(),
                    generation,
                    sphere: view_sphere(&view_from_object, mesh),
                    normal: normal_matrix(&instance_from),
                };
                self.recomputed += 1;
            }
            // Programs that move vertices (water) grow the bounds by their reach.
            let sphere = derived
                .sphere
                .map(|(c, r, scale)| (c, r + object.bounds_growth * scale));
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
                    sweep.reaching(centre, radius, &mut self.mask, &mut self.list);
                    let list = &self.list;
                    if list.len() == lights.len() {
                        (0, lights.len() as u32)
                    } else if let Some(&offset) = self.lists.get(list) {
                        (offset, list.len() as u32)
                    } else {
                        let offset = out.light_indices.len() as u32;
                        out.light_indices.extend_from_slice(list);
                        self.lists.insert(list.clone(), offset);
                        (offset, list.len() as u32)
                    }
                }
                _ => (0, lights.len() as u32),
            };
            out.light_refs += light_count as usize;
            let material = object.material;
            let (c1, c2) = (mesh.has_color1, mesh.has_color2);
            let next_group = self.group_keys.len() as u32;
            let group_keys = &mut self.group_keys;
            let group_id = (object.program.0 .0, c1, c2);
            let (group, sources) = match last_group {
                Some((id, g, src)) if id == group_id => (g, src),
                _ => {
                    let (g, _) = *self.keys.entry(group_id).or_insert_with(|| {
                        let features = if options.specialisation
                            && object.program == ShaderProgram::FIXED_FUNCTION
                        {
                            Features {
                                color1: c1,
                                color2: c2,
                                sources: packed_sources(states, c1, c2),
                                ..scene_features
                            }
                        } else {
                            Features::ALL
                        };
                        let key = main_key(object.program, features.normalized());
                        group_keys.push(key);
                        (next_group, key)
                    });
                    let src = packed_sources(states, c1, c2);
                    last_group = Some((group_id, g, src));
                    (g, src)
                }
            };
            let rank = match recent_meshes.iter().find(|(id, _)| *id == mesh.id()) {
                Some((_, r)) => *r,
                None => {
                    let next_rank = self.mesh_rank.len() as u32;
                    let r = *self.mesh_rank.entry(mesh.id()).or_insert(next_rank);
                    recent_meshes.rotate_right(1);
                    recent_meshes[0] = (mesh.id(), r);
                    r
                }
            };
            let sort_key = if options.batching && states.z_enable {
                ((group as u64) << 56) | ((rank as u64) << 32) | index as u64
            } else {
                // naive, or painter's order: merge only consecutive runs below
                index as u64
            };
            self.order.push((sort_key, self.staged.len() as u32));
            self.staged.push(Staged {
                object: index as u32,
                group,
                material,
                light_offset,
                light_count,
                rank,
                sources,
            });
        }

        self.rank_meshes.clear();
        self.rank_meshes.resize(self.mesh_rank.len(), 0);
        for (&mesh, &rank) in &self.mesh_rank {
            self.rank_meshes[rank as usize] = mesh;
        }
        group_order(
            &mut self.order,
            &self.staged,
            &mut self.counts,
            &mut self.bucket_slots,
            (&self.group_keys, &self.rank_meshes),
            options.batching && states.z_enable,
        );
        out.instances.reserve(self.order.len());
        out.entities.reserve(self.order.len());
        let mut last_draw: Option<(u32, u32)> = None;
        for &(_, at) in &self.order {
            if at == HOLE {
                // an unused slot of a bucket's range: never drawn
                out.instances.push(InstanceRaw::default());
                out.entities.push(hecs::Entity::DANGLING);
                last_draw = None;
                continue;
            }
            let st = self.staged[at as usize];
            let object = &frame.objects[st.object as usize];
            let i = out.instances.len() as u32;
            let same = options.batching && last_draw == Some((st.group, st.rank));
            match out.draws.last_mut() {
                Some(d) if same => d.instances.end = i + 1,
                _ => out.draws.push(DrawItem {
                    key: self.group_keys[st.group as usize],
                    mesh: frame.meshes[object.mesh as usize].clone(),
                    instances: i..i + 1,
                }),
            }
            last_draw = Some((st.group, st.rank));
            let instance_from = if frame.camera_space_instances {
                frame.view_from_world * object.world_from_object
            } else {
                object.world_from_object
            };
            let mesh = &frame.meshes[object.mesh as usize];
            let (c1, c2) = (mesh.has_color1, mesh.has_color2);
            out.instances.push(InstanceRaw {
                world_from_object: mat(&instance_from),
                normal_from_object: mat(&Mat4::from_mat3(
                    self.derived[object.entity.id() as usize].normal,
                )),
                material: st.material,
                flags: if c1 { HAS_COLOR1 } else { 0 } | if c2 { HAS_COLOR2 } else { 0 },
                sources: st.sources,
                light_offset: st.light_offset,
                light_count: st.light_count,
                id: i,
                base_vertex: 0,
                sincos: object.sincos,
                wave_offset: object.wave_offset,
                wave_count: object.wave_count,
                _pad: [0; 2],
            });
            out.entities.push(object.entity);
            out.drawn += 1;
        }
        &self.out
    }

    /// The last batch, mutable (prepare fills in mesh base vertices).
    pub fn last_mut(&mut self) -> &mut Batch {
        &mut self.out
    }
}
