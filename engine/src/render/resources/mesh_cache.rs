//! `MeshCache`: every mesh's vertices and indices in one shared vertex buffer and one shared
//! index buffer, and its extra texture-coordinate sets (1..=7, `vec4<f32>` per vertex and
//! set, vertex-major) in one shared storage buffer, uploaded once per mesh (static geometry
//! is never re-sent). Draws address a
//! mesh by its slot (base vertex, index range). Space of dropped meshes is reclaimed by
//! compaction when it exceeds the live data; growth re-packs every live mesh.

use std::collections::HashMap;
use std::sync::{Arc, Weak};

use crate::mesh::MeshData;
use crate::render::frame::raw::VertexRaw;
use crate::render::resources::grow_buffer::GrowBuffer;

const VERTEX_SIZE: u64 = std::mem::size_of::<VertexRaw>() as u64;
/// Bytes of one extra texture coordinate (`vec4<f32>`).
const TEXCOORD_SIZE: u64 = 16;

/// A mesh that does not fit the shared buffers (checked before any buffer is created).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeshTooLarge {
    /// The mesh ([`MeshData::id`]).
    pub mesh: u64,
    /// Its vertices.
    pub vertices: u64,
    /// Its indices.
    pub indices: u64,
    /// `vertex`, `index` or `texcoord`: the shared buffer that would overflow.
    pub buffer: &'static str,
    /// Bytes that buffer would need.
    pub needed: u64,
    /// Most bytes it may have: the device's `max_buffer_size` (and no more elements than a
    /// u32 draw can address).
    pub limit: u64,
}

/// Checks that shared buffers of `vertices` and `indices` elements can exist, blaming
/// `mesh` when they cannot.
fn check_fits(
    mesh: &MeshData,
    (vertices, indices, texcoords): (u64, u64, u64),
    (max_buffer_size, max_binding): (u64, u64),
) -> Result<(), MeshTooLarge> {
    let u32_elems = u64::from(u32::MAX);
    for (buffer, elems, size, cap) in [
        ("vertex", vertices, VERTEX_SIZE, max_buffer_size),
        ("index", indices, 4, max_buffer_size),
        // a storage binding: also within max_storage_buffer_binding_size
        (
            "texcoord",
            texcoords,
            TEXCOORD_SIZE,
            max_buffer_size.min(max_binding),
        ),
    ] {
        let limit = cap.min(u32_elems * size);
        let needed = elems.saturating_mul(size);
        if needed > limit {
            return Err(MeshTooLarge {
                mesh: mesh.id(),
                vertices: mesh.vertices.len() as u64,
                indices: mesh.indices.len() as u64,
                buffer,
                needed,
                limit,
            });
        }
    }
    Ok(())
}

/// Extra texture-coordinate values of a mesh (vertices x sets).
fn texcoords_of(mesh: &Arc<MeshData>) -> u64 {
    mesh.vertices.len() as u64 * mesh.texcoord_sets.len() as u64
}

/// Where a mesh lives in the shared buffers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshSlot {
    /// First vertex in the vertex buffer.
    pub base_vertex: u32,
    /// Vertex count.
    pub vertex_count: u32,
    /// First index in the index buffer.
    pub first_index: u32,
    /// Index count.
    pub index_count: u32,
    /// First value of the mesh's extra texture-coordinate sets in the texcoord buffer
    /// (`vec4` units; vertex-major, `texcoord_sets.len()` values per vertex).
    pub texcoord_base: u32,
    /// First index of the copy for flat shading (each triangle rotated so its first vertex
    /// comes last, for backends whose provoking vertex is the last: GL); `first_index` when
    /// no copy is kept.
    pub flat_first_index: u32,
}

/// The shared buffers and which mesh is where.
pub struct MeshCache {
    /// Shared vertex buffer.
    pub vertices: GrowBuffer,
    /// Shared u32 index buffer.
    pub indices: GrowBuffer,
    /// Shared storage buffer of the meshes' extra texture-coordinate sets.
    pub texcoords: GrowBuffer,
    slots: HashMap<u64, (Weak<MeshData>, MeshSlot)>,
    next_vertex: u32,
    next_index: u32,
    next_texcoord: u32,
    uploads: usize,
    relocations: usize,
    /// Keep a rotated index copy per mesh (see [`MeshSlot::flat_first_index`]).
    rotate_for_flat: bool,
}

impl MeshCache {
    /// Empty shared buffers; `rotate_for_flat` keeps the rotated index copies flat shading
    /// needs where the provoking vertex is the last one (GL).
    pub fn new(device: &wgpu::Device, rotate_for_flat: bool) -> Self {
        Self {
            vertices: GrowBuffer::new(
                device,
                "mesh vertices",
                1024 * VERTEX_SIZE,
                wgpu::BufferUsages::VERTEX,
            ),
            indices: GrowBuffer::new(device, "mesh indices", 4096 * 4, wgpu::BufferUsages::INDEX),
            texcoords: GrowBuffer::new(
                device,
                "mesh texcoord sets",
                256 * TEXCOORD_SIZE,
                wgpu::BufferUsages::STORAGE,
            ),
            slots: HashMap::new(),
            next_vertex: 0,
            next_index: 0,
            next_texcoord: 0,
            uploads: 0,
            relocations: 0,
            rotate_for_flat,
        }
    }

    fn write(&self, queue: &wgpu::Queue, mesh: &MeshData, slot: MeshSlot) {
        if !mesh.texcoord_sets.is_empty() {
            let values: Vec<[f32; 4]> = (0..mesh.vertices.len())
                .flat_map(|v| mesh.texcoord_sets.iter().map(move |s| s.read(v).to_array()))
                .collect();
            queue.write_buffer(
                &self.texcoords.buffer,
                slot.texcoord_base as u64 * TEXCOORD_SIZE,
                bytemuck::cast_slice(&values),
            );
        }
        if slot.vertex_count > 0 {
            let raw: Vec<VertexRaw> = mesh.vertices.iter().map(VertexRaw::from).collect();
            queue.write_buffer(
                &self.vertices.buffer,
                slot.base_vertex as u64 * VERTEX_SIZE,
                bytemuck::cast_slice(&raw),
            );
        }
        if slot.index_count > 0 {
            queue.write_buffer(
                &self.indices.buffer,
                slot.first_index as u64 * 4,
                bytemuck::cast_slice(&mesh.indices),
            );
            if slot.flat_first_index != slot.first_index {
                // D3D9's flat colour is the first vertex's; GL takes the last one's.
                let rotated: Vec<u32> = mesh
                    .indices
                    .chunks_exact(3)
                    .flat_map(|t| [t[1], t[2], t[0]])
                    .collect();
                queue.write_buffer(
                    &self.indices.buffer,
                    slot.flat_first_index as u64 * 4,
                    bytemuck::cast_slice(&rotated),
                );
            }
        }
    }

    /// Makes every mesh of `meshes` resident (uploading new ones). Returns true when the
    /// shared buffers were replaced (bind groups and earlier slots are then stale). A mesh
    /// that cannot fit the device's `max_buffer_size` (alone, or with the resident ones)
    /// is an error before any buffer is created or written; growth with room to spare is
    /// capped at that limit.
    pub fn ensure<'a>(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        meshes: impl Iterator<Item = &'a Arc<MeshData>>,
    ) -> Result<bool, MeshTooLarge> {
        let mut new: Vec<Arc<MeshData>> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for mesh in meshes {
            if !self.slots.contains_key(&mesh.id()) && seen.insert(mesh.id()) {
                new.push(mesh.clone());
            }
        }
        if new.is_empty() {
            return Ok(false);
        }
        let copies = if self.rotate_for_flat { 2 } else { 1 };
        let limits = device.limits();
        let caps = (
            limits.max_buffer_size,
            limits.max_storage_buffer_binding_size,
        );
        for m in &new {
            let size = (
                m.vertices.len() as u64,
                copies * m.indices.len() as u64,
                texcoords_of(m),
            );
            check_fits(m, size, caps)?;
        }
        let need_v: u64 =
            new.iter().map(|m| m.vertices.len() as u64).sum::<u64>() + self.next_vertex as u64;
        let need_i: u64 = new
            .iter()
            .map(|m| copies * m.indices.len() as u64)
            .sum::<u64>()
            + self.next_index as u64;
        let need_t: u64 = new.iter().map(texcoords_of).sum::<u64>() + self.next_texcoord as u64;
        let mut replaced = false;
        if need_v * VERTEX_SIZE > self.vertices.capacity()
            || need_i * 4 > self.indices.capacity()
            || need_t * TEXCOORD_SIZE > self.texcoords.capacity()
        {
            // Grow (with room to spare) and re-pack the live meshes.
            let live: Vec<Arc<MeshData>> = self
                .slots
                .values()
                .filter_map(|(w, _)| w.upgrade())
                .collect();
            let live_v: u64 = live.iter().map(|m| m.vertices.len() as u64).sum();
            let live_i: u64 = live.iter().map(|m| copies * m.indices.len() as u64).sum();
            let live_t: u64 = live.iter().map(texcoords_of).sum();
            let total_v = live_v + need_v - self.next_vertex as u64;
            let total_i = live_i + need_i - self.next_index as u64;
            let total_t = live_t + need_t - self.next_texcoord as u64;
            let largest = new
                .iter()
                .max_by_key(|m| m.vertices.len() + m.indices.len() + texcoords_of(m) as usize);
            if let Some(m) = largest {
                check_fits(m, (total_v, total_i, total_t), caps)?;
            }
            let max_buffer_size = caps.0;
            // Twice the room, but never past the limit when the data itself fits.
            let room = |elems: u64, size: u64| {
                (elems.saturating_mul(2).max(1))
                    .saturating_mul(size)
                    .min(max_buffer_size.max(elems * size))
            };
            self.vertices.reserve(device, room(total_v, VERTEX_SIZE));
            self.indices.reserve(device, room(total_i, 4));
            // bound whole as a storage buffer: never past max_storage_buffer_binding_size
            // (the data itself was checked against it above)
            self.texcoords.reserve_within(
                device,
                room(total_t, TEXCOORD_SIZE).min(caps.1.max(total_t * TEXCOORD_SIZE)),
                caps.1,
            );
            self.repack(queue, &live);
            replaced = true;
        }
        for mesh in &new {
            self.place(queue, mesh);
            self.uploads += 1;
        }
        Ok(replaced)
    }

    fn place(&mut self, queue: &wgpu::Queue, mesh: &Arc<MeshData>) {
        let index_count = mesh.indices.len() as u32;
        let rotate = self.rotate_for_flat && index_count.is_multiple_of(3) && index_count > 0;
        let slot = MeshSlot {
            base_vertex: self.next_vertex,
            vertex_count: mesh.vertices.len() as u32,
            first_index: self.next_index,
            index_count,
            flat_first_index: self.next_index + if rotate { index_count } else { 0 },
            texcoord_base: self.next_texcoord,
        };
        self.next_vertex += slot.vertex_count;
        self.next_texcoord += texcoords_of(mesh) as u32;
        self.next_index += if rotate { 2 * index_count } else { index_count };
        self.write(queue, mesh, slot);
        self.slots.insert(mesh.id(), (Arc::downgrade(mesh), slot));
    }

    /// The slot of a resident mesh.
    pub fn slot(&self, mesh: &MeshData) -> Option<MeshSlot> {
        self.slots.get(&mesh.id()).map(|(_, s)| *s)
    }

    /// Forgets meshes that no longer exist; compacts (re-packs) when their space exceeds the
    /// live data. Returns true when the buffers were rewritten (slots moved).
    pub fn prune(&mut self, queue: &wgpu::Queue) -> bool {
        self.slots.retain(|_, (weak, _)| weak.strong_count() > 0);
        let live: u64 = self
            .slots
            .values()
            .map(|(_, s)| s.vertex_count as u64)
            .sum();
        if (self.next_vertex as u64) < 2 * live + 4096 {
            return false;
        }
        let live: Vec<Arc<MeshData>> = self
            .slots
            .values()
            .filter_map(|(w, _)| w.upgrade())
            .collect();
        self.repack(queue, &live);
        true
    }

    /// Writes `live` again from the start of the buffers (growth or compaction).
    fn repack(&mut self, queue: &wgpu::Queue, live: &[Arc<MeshData>]) {
        self.slots.clear();
        self.next_vertex = 0;
        self.next_index = 0;
        self.next_texcoord = 0;
        self.relocations += 1;
        for mesh in live {
            self.place(queue, mesh);
        }
    }

    /// How many meshes were uploaded in total (re-packing does not count).
    pub fn uploads(&self) -> usize {
        self.uploads
    }

    /// How many times the live meshes were re-packed (growth or compaction).
    pub fn relocations(&self) -> usize {
        self.relocations
    }
}
