//! The frame's dedupe tables: meshes by id and materials by their exact bits, each with a
//! few recent entries that skip the map (runs of entities share them).

use std::sync::Arc;

use crate::material::Material;
use crate::mesh::{Mesh, MeshData};
use crate::render::frame::extract::{material_bits, ExtractedDraw};
use rustc_hash::FxHashMap;

/// Dedupes the frame's meshes by id.
pub(crate) struct MeshInterner<'a> {
    meshes: &'a mut Vec<Arc<MeshData>>,
    index: &'a mut FxHashMap<u64, u32>,
    /// Recent meshes by address: a hit needs no reference-count traffic.
    recent: [(*const MeshData, u32); 4],
}

impl<'a> MeshInterner<'a> {
    pub(crate) fn new(
        meshes: &'a mut Vec<Arc<MeshData>>,
        index: &'a mut FxHashMap<u64, u32>,
    ) -> Self {
        meshes.clear();
        index.clear();
        Self {
            meshes,
            index,
            recent: [(std::ptr::null(), 0); 4],
        }
    }

    /// The index of `mesh` in the frame's meshes (added when new).
    pub(crate) fn index_of(&mut self, mesh: &Mesh) -> u32 {
        let ptr = Arc::as_ptr(&mesh.0);
        if let Some((_, i)) = self.recent.iter().find(|(p, _)| *p == ptr) {
            return *i;
        }
        let next = self.meshes.len() as u32;
        let meshes = &mut *self.meshes;
        let i = *self.index.entry(mesh.id()).or_insert_with(|| {
            meshes.push(mesh.0.clone());
            next
        });
        self.recent.rotate_right(1);
        self.recent[0] = (ptr, i);
        i
    }
}

/// Dedupes the frame's materials by their exact bits.
pub(crate) struct MaterialInterner<'a> {
    materials: &'a mut Vec<Material>,
    index: &'a mut FxHashMap<[u32; 17], u32>,
    /// A few recent materials skip the map (materials are validated finite, so float
    /// equality is bit equality up to the sign of zero, which lights alike; NaN never
    /// matches, so the initial entries never do).
    recent: [(Material, u32); 8],
}

impl<'a> MaterialInterner<'a> {
    pub(crate) fn new(
        materials: &'a mut Vec<Material>,
        index: &'a mut FxHashMap<[u32; 17], u32>,
    ) -> Self {
        materials.clear();
        index.clear();
        let never = Material {
            power: f32::NAN,
            ..Default::default()
        };
        Self {
            materials,
            index,
            recent: [(never, 0); 8],
        }
    }

    /// The index of `m` in the frame's materials (added when new).
    pub(crate) fn index_of(&mut self, m: Material) -> u32 {
        if let Some((_, i)) = self.recent.iter().find(|(r, _)| *r == m) {
            return *i;
        }
        let next = self.materials.len() as u32;
        let materials = &mut *self.materials;
        let i = *self.index.entry(material_bits(&m)).or_insert_with(|| {
            materials.push(m);
            next
        });
        self.recent.rotate_right(1);
        self.recent[0] = (m, i);
        i
    }
}

/// Dedupes the frame's draw states (index 0: D3D9's defaults, always present).
pub(crate) struct DrawInterner<'a> {
    draws: &'a mut Vec<ExtractedDraw>,
    index: &'a mut FxHashMap<ExtractedDraw, u32>,
    /// The last lookup (runs of entities share their states).
    last: Option<(crate::DrawStates, u32)>,
}

impl<'a> DrawInterner<'a> {
    pub(crate) fn new(
        draws: &'a mut Vec<ExtractedDraw>,
        index: &'a mut FxHashMap<ExtractedDraw, u32>,
    ) -> Self {
        draws.clear();
        index.clear();
        let default = ExtractedDraw::of(&crate::DrawStates::default());
        draws.push(default);
        index.insert(default, 0);
        Self {
            draws,
            index,
            last: None,
        }
    }

    /// The index of `states` in the frame's draws (added when new), or why they are refused.
    pub(crate) fn index_of(
        &mut self,
        states: &crate::DrawStates,
    ) -> Result<u32, crate::draw_states::DrawStatesError> {
        if let Some((last, i)) = self.last {
            if last == *states {
                return Ok(i);
            }
        }
        states.check()?;
        let e = ExtractedDraw::of(states);
        let next = self.draws.len() as u32;
        let draws = &mut *self.draws;
        let i = *self.index.entry(e).or_insert_with(|| {
            draws.push(e);
            next
        });
        self.last = Some((*states, i));
        Ok(i)
    }
}
