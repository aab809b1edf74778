//! Per-entity derived data (bounding sphere, normal matrix), kept across frames and
//! recomputed only when the entity's world matrix, its mesh or the view changed (change
//! detection by comparison with the copies kept here).

use glam::{Mat3, Mat4, Vec3};

use super::cull::view_sphere;
use crate::mesh::MeshData;
use crate::render::frame::extract::{normal_matrix, ExtractedFrame, ExtractedObject};

/// What the batcher derived for an entity, valid while `entity`, `world`, `mesh` and
/// `generation` match.
#[derive(Clone)]
pub(super) struct Derived {
    entity: u64,
    world: Mat4,
    mesh: u64,
    generation: u64,
    /// Camera-space bounding sphere: centre, radius, largest axis scale (`None` when the
    /// object's view matrix is projective).
    pub sphere: Option<(Vec3, f32, f32)>,
    /// Normal matrix of the instance matrix.
    pub normal: Mat3,
}

impl Derived {
    /// A slot no entity matches.
    const EMPTY: Self = Self {
        entity: 0,
        world: Mat4::NAN,
        mesh: 0,
        generation: 0,
        sphere: None,
        normal: Mat3::IDENTITY,
    };
}

/// The derived data of every entity, indexed by entity id (dense in hecs, so the walk in
/// entity order is sequential).
#[derive(Default)]
pub(super) struct DerivedCache {
    entries: Vec<Derived>,
    last_view: Mat4,
    last_camera_space: bool,
    /// Current view generation (0 is never current, so fresh slots always recompute).
    generation: u64,
    /// Entities recomputed this frame.
    pub recomputed: usize,
}

impl DerivedCache {
    /// Starts a frame: derived data is valid for the view it was made with, so a view
    /// change starts a new generation.
    pub fn begin_frame(&mut self, frame: &ExtractedFrame) {
        if self.generation == 0
            || self.last_view != frame.view_from_world
            || self.last_camera_space != frame.camera_space_instances
        {
            self.generation += 1;
            self.last_view = frame.view_from_world;
            self.last_camera_space = frame.camera_space_instances;
        }
        self.recomputed = 0;
    }

    /// The derived data of `object`, recomputed when stale; then also the instance matrix
    /// it was computed from (see `super::instance_from`), so that is computed only once.
    pub fn get(
        &mut self,
        frame: &ExtractedFrame,
        object: &ExtractedObject,
        mesh: &MeshData,
    ) -> (&Derived, Option<Mat4>) {
        let slot = object.entity.id() as usize;
        if slot >= self.entries.len() {
            self.entries
                .resize((slot + 1).next_power_of_two(), Derived::EMPTY);
        }
        let bits = object.entity.to_bits().get();
        let generation = self.generation;
        let derived = &mut self.entries[slot];
        if derived.entity == bits
            && derived.world == object.world_from_object
            && derived.mesh == mesh.id()
            && derived.generation == generation
        {
            return (derived, None);
        }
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
        (derived, Some(instance_from))
    }
}
