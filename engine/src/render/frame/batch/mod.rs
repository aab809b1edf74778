//! Batching: a system that turns the extracted drawables into instanced draws.
//!
//! Objects are grouped by what forces a separate draw: the pipeline (program, shader
//! variant with its specialisation features, render states) and the mesh. Everything else
//! (transform, material, light list) lives per instance in storage buffers, so the number
//! of draws is the number of distinct (pipeline, mesh) pairs, not the number of entities.
//! With depth testing off the draw order is the picture, so only consecutive runs of the
//! entity order are merged then.
//!
//! The stages, one module each: per-entity derived data kept across frames (`derived`),
//! frustum culling by bounding sphere with the planes widened by the half-pixel offset
//! (`cull`), light culling (`lights`: an object keeps only the lights whose range reaches
//! its bounding sphere, in camera space where D3D9 measures range: exact, since a light
//! beyond range adds exactly 0), pipeline groups and mesh ranks (`groups`), the draw order
//! with each bucket's persistent instance slots (`buckets`), and the draws and instances
//! themselves (`instances`). The output is typed; prepare makes the GPU `InstanceRaw`s.

mod buckets;
mod cull;
mod derived;
mod groups;

pub use groups::GroupId;
mod instances;
mod lights;

use std::ops::Range;
use std::sync::Arc;

use glam::{Mat3, Mat4};

use crate::mesh::MeshData;
use crate::render::frame::extract::{ExtractedFrame, ExtractedObject};
use crate::render::frame::texture_sets::Texturing;
use crate::render::shaders::pipelines::PipelineKey;
use crate::render::shaders::Features;
use crate::water::SinCos;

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
    /// The texture set every instance binds ([`ExtractedFrame::texture_sets`]; 0: none).
    pub texture_set: u32,
    /// Instance range in [`Batch::instances`].
    pub instances: Range<u32>,
}

/// What one drawn entity's instance holds (prepare makes its GPU form).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    /// `world_from_object`, or `view_from_object` when the frame's instances are in camera
    /// space ([`ExtractedFrame::camera_space_instances`]).
    pub instance_from_object: Mat4,
    /// The normal matrix of `instance_from_object` (see
    /// [`normal_matrix`](crate::render::frame::extract::normal_matrix)).
    pub normal_from_object: Mat3,
    /// Index into the frame's materials.
    pub material: u32,
    /// The mesh has colour1.
    pub has_color1: bool,
    /// The mesh has colour2.
    pub has_color2: bool,
    /// Effective material sources (see
    /// [`packed_sources`](crate::render::frame::extract::packed_sources)).
    pub sources: u32,
    /// First entry of its light list in [`Batch::light_indices`].
    pub light_offset: u32,
    /// Number of lights in the list.
    pub light_count: u32,
    /// How the water programs evaluate sin and cos.
    pub sincos: SinCos,
    /// First of its wave sources in the frame's waves.
    pub wave_offset: u32,
    /// Number of wave sources.
    pub wave_count: u32,
    /// First of its vertex-shader constants in the frame's constant blocks.
    pub constant_offset: u32,
}

/// A frame's instanced draws and the data their instances index.
#[derive(Default)]
pub struct Batch {
    /// Per-instance data in draw order; `None` for the unused slots of bucket ranges, which
    /// no draw covers.
    pub instances: Vec<Option<Instance>>,
    /// The entity of each instance (`Entity::DANGLING` for unused slots).
    pub entities: Vec<hecs::Entity>,
    /// Light lists (indices into the frame's lights); the full list comes first.
    pub light_indices: Vec<u32>,
    /// The draws: the opaque phase, then from [`Batch::transparent_start`] the blended
    /// draws (the transparent phase).
    pub draws: Vec<DrawItem>,
    /// The first draw of the transparent phase (`draws.len()` when there is none).
    pub transparent_start: usize,
    /// Objects skipped by frustum culling.
    pub frustum_culled: usize,
    /// Light-list entries over all instances (lights x objects actually evaluated).
    pub light_refs: usize,
    /// Instances drawn (the instance array also holds unused slots of bucket ranges).
    pub drawn: usize,
}

/// One object that survived culling: its bucket and its instance (kept in object order, so
/// the draw order can refer to it by index).
#[derive(Clone, Copy)]
struct Staged {
    /// Index in [`ExtractedFrame::objects`].
    object: u32,
    /// Its pipeline group.
    group: u32,
    /// Its mesh's rank.
    rank: u32,
    /// It blends: drawn in the transparent phase (not in a bucket).
    blended: bool,
    /// Its instance.
    instance: Instance,
}

/// The batching system, with scratch storage reused across frames (no per-frame
/// allocation once sizes settle).
#[derive(Default)]
pub struct Batcher {
    out: Batch,
    /// (sort key, index into `staged`) in draw order (`buckets::HOLE` for unused slots).
    order: Vec<(u64, u32)>,
    /// The same for the transparent phase (its objects are not in `order`).
    blended: Vec<(u64, u32)>,
    staged: Vec<Staged>,
    derived: derived::DerivedCache,
    lights: lights::LightCuller,
    groups: groups::Groups,
    buckets: buckets::Buckets,
    /// The texturing of each of the frame's texture sets.
    texturings: Vec<Texturing>,
    /// Entities whose derived data was recomputed in the last batch.
    pub recomputed: usize,
    /// Whether the device has wgpu's CLAMP_TO_BORDER (else BORDER samples manually).
    pub border_native: bool,
}

impl Batcher {
    /// Builds the frame's instanced draws. `main_key` gives the pipeline key of a group
    /// ([`GroupId`]) with its feature set.
    pub fn batch(
        &mut self,
        frame: &ExtractedFrame,
        options: RenderOptions,
        main_key: impl Fn(&GroupId, Features) -> PipelineKey,
    ) -> &Batch {
        self.out.reset(frame.lights.len());
        // each texture set's shader texturing, once per frame (set 0, the empty set: none);
        // unspecialised, the stage chain is evaluated at run time
        let border = self.border_native;
        self.texturings.clear();
        self.texturings.extend(
            frame
                .texture_sets
                .iter()
                .map(|s| match options.specialisation {
                    true => s.texturing(border),
                    false => s.texturing(border).dynamic(),
                }),
        );
        self.order.clear();
        self.blended.clear();
        self.staged.clear();
        self.derived.begin_frame(frame);
        self.lights.begin_frame(&frame.lights);
        self.groups.begin_frame(frame);
        self.stage_objects(frame, options, &main_key);
        self.recomputed = self.derived.recomputed;
        self.groups.finish_frame();
        // With ZENABLE off (or an order-dependent opaque draw) the entity order is the
        // picture: merge consecutive runs only.
        let grouped = grouped_order(frame, options);
        self.buckets
            .order(&mut self.order, &self.staged, &self.groups, grouped);
        let keys = self.groups.keys();
        self.out
            .emit(&self.order, &self.staged, frame, keys, options.batching);
        // the transparent phase after the opaque one: entity order, or back to front
        self.out.transparent_start = self.out.draws.len();
        self.blended.sort_unstable_by_key(|(k, _)| *k);
        self.out
            .emit(&self.blended, &self.staged, frame, keys, options.batching);
        &self.out
    }

    /// The last batch.
    pub fn last(&self) -> &Batch {
        &self.out
    }

    /// Culls every object and stages the survivors with their light list, pipeline group,
    /// mesh rank and instance, in object order.
    fn stage_objects(
        &mut self,
        frame: &ExtractedFrame,
        options: RenderOptions,
        main_key: &groups::MainKey,
    ) {
        let planes = cull::frustum_planes_of(frame);
        let grouped = grouped_order(frame, options);
        for (index, object) in frame.objects.iter().enumerate() {
            let mesh = &frame.meshes[object.mesh as usize];
            let (derived, computed_instance_from) = self.derived.get(frame, object, mesh);
            // Programs that move vertices (water) grow the bounds by their reach.
            // (an unbounded program, a vertex shader, and points, whose squares are pixels
            // across, have no sphere: never culled)
            let sphere = derived
                .sphere
                .filter(|_| object.bounds_growth.is_finite() && !mesh.points)
                .map(|(c, r, scale)| (c, r + object.bounds_growth * scale));
            let normal_from_object = derived.normal;
            if options.frustum_culling {
                if let Some((centre, radius)) = sphere {
                    if cull::outside(&planes, centre, radius) {
                        self.out.frustum_culled += 1;
                        continue;
                    }
                }
            }
            let instance_from_object =
                computed_instance_from.unwrap_or_else(|| instance_from(frame, object));
            let culling_sphere = sphere.filter(|_| options.light_culling);
            let (light_offset, light_count) = self
                .lights
                .list_for(culling_sphere, &mut self.out.light_indices);
            self.out.light_refs += light_count as usize;
            let (c1, c2) = (mesh.has_color1, mesh.has_color2);
            let texturing = self.texturings[object.texture_set as usize];
            let id = groups::GroupId {
                program: object.program,
                color1: c1,
                color2: c2,
                pretransformed: mesh.pretransformed,
                draw: object.draw,
                texturing,
                entity_constants: object.constant_offset.is_some(),
                points: mesh.points,
                // only a receiver that a light with a map reaches draws the SHADOWS variant
                receives_shadow: object.shadow_flags.receives_shadow
                    && !frame.shadows.is_empty()
                    && self.out.light_indices
                        [light_offset as usize..(light_offset + light_count) as usize]
                        .iter()
                        .any(|&l| frame.lights.get(l as usize).is_some_and(|l| l.shadow != 0)),
            };
            let (group, sources) = self.groups.group_of(id, options.specialisation, main_key);
            let rank = self.groups.rank_of((mesh.id(), object.texture_set));
            // With ZENABLE off every draw keeps the entity order (the order is the
            // picture); else blended objects are the transparent phase.
            let blended = frame.states.z_enable && frame.draws[object.draw as usize].key.blended();
            let slot = self.staged.len() as u32;
            if blended {
                // the mesh's own bounds (points and vertex shaders too: culling skips them)
                let depth = derived.sphere.map_or(f32::NEG_INFINITY, |(c, _, _)| c.z);
                self.blended
                    .push((transparent_key(frame, depth, index), slot));
            } else {
                let sort_key = if grouped {
                    ((group as u64) << 56) | ((rank as u64) << 32) | index as u64
                } else {
                    // naive, or painter's order: merge only consecutive runs
                    index as u64
                };
                self.order.push((sort_key, slot));
            }
            self.staged.push(Staged {
                object: index as u32,
                group,
                rank,
                blended,
                instance: Instance {
                    instance_from_object,
                    normal_from_object,
                    material: object.material,
                    has_color1: c1,
                    has_color2: c2,
                    sources,
                    light_offset,
                    light_count,
                    sincos: object.sincos,
                    wave_offset: object.wave_offset,
                    wave_count: object.wave_count,
                    constant_offset: object.constant_offset.unwrap_or(0),
                },
            });
        }
    }
}

/// Whether the opaque phase may be drawn grouped by pipeline and mesh: batching on,
/// ZENABLE on, and no opaque draw whose result depends on its order (stencil, no depth
/// writes, partial colour writes: `DrawKey::order_dependent`); else entity order.
fn grouped_order(frame: &ExtractedFrame, options: RenderOptions) -> bool {
    let dependent = frame.draws.iter().any(|d| {
        !d.key.blended()
            && d.key
                .order_dependent(d.z_write.unwrap_or(frame.states.z_write))
    });
    options.batching && frame.states.z_enable && !dependent
}

/// The sort key of a blended object (entity number `index`, its bounding sphere's centre at
/// camera-space `depth`): the entity order, or with `RenderStates::sort_blended` farthest
/// first (larger camera-space z first; objects without a sphere, pre-transformed or under
/// a projective transform, count as at the eye and come last), ties in entity order.
fn transparent_key(frame: &ExtractedFrame, depth: f32, index: usize) -> u64 {
    if !frame.states.sort_blended {
        return index as u64;
    }
    // f32 to an order-preserving u32, then reversed: far first
    let bits = depth.to_bits();
    let ordered = if bits & 0x8000_0000 != 0 {
        !bits
    } else {
        bits | 0x8000_0000
    };
    (u64::from(!ordered) << 32) | index as u64
}

/// The matrix an object's instance carries: `view_from_object` when the frame's instances
/// are in camera space, else `world_from_object`.
fn instance_from(frame: &ExtractedFrame, object: &ExtractedObject) -> Mat4 {
    if frame.camera_space_instances {
        frame.view_from_world * object.world_from_object
    } else {
        object.world_from_object
    }
}
