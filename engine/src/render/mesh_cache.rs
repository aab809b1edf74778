//! `MeshCache`: GPU vertex and index buffers of shared meshes, uploaded once per mesh.

use std::collections::HashMap;
use std::sync::{Arc, Weak};

use wgpu::util::DeviceExt;

use crate::mesh::MeshData;
use crate::render::raw::VertexRaw;

/// A mesh's GPU buffers.
pub struct GpuMesh {
    /// Vertex buffer ([`crate::mesh::Vertex`] layout).
    pub vertices: wgpu::Buffer,
    /// u32 index buffer.
    pub indices: wgpu::Buffer,
    /// Number of indices.
    pub index_count: u32,
    /// Number of vertices.
    pub vertex_count: u32,
}

/// Uploads each [`MeshData`] once; entries are dropped when the last handle is.
#[derive(Default)]
pub struct MeshCache {
    meshes: HashMap<u64, (Weak<MeshData>, Arc<GpuMesh>)>,
    uploads: usize,
}

impl MeshCache {
    /// The GPU buffers of `mesh`, uploading on first use.
    pub fn get(&mut self, device: &wgpu::Device, mesh: &Arc<MeshData>) -> Arc<GpuMesh> {
        if let Some((_, gpu)) = self.meshes.get(&mesh.id()) {
            return gpu.clone();
        }
        self.uploads += 1;
        // An empty buffer is not allowed; pad empty meshes with one zero element.
        let raw: Vec<VertexRaw> = mesh.vertices.iter().map(VertexRaw::from).collect();
        let vertex_bytes: &[u8] = bytemuck::cast_slice(&raw);
        let index_bytes: &[u8] = bytemuck::cast_slice(&mesh.indices);
        let pad = [0u8; 64];
        let gpu = Arc::new(GpuMesh {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("mesh vertices"),
                contents: if vertex_bytes.is_empty() {
                    &pad
                } else {
                    vertex_bytes
                },
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("mesh indices"),
                contents: if index_bytes.is_empty() {
                    &pad[..4]
                } else {
                    index_bytes
                },
                usage: wgpu::BufferUsages::INDEX,
            }),
            index_count: mesh.indices.len() as u32,
            vertex_count: mesh.vertices.len() as u32,
        });
        self.meshes
            .insert(mesh.id(), (Arc::downgrade(mesh), gpu.clone()));
        gpu
    }

    /// Drops buffers whose mesh no longer exists.
    pub fn prune(&mut self) {
        self.meshes.retain(|_, (weak, _)| weak.strong_count() > 0);
    }

    /// How many uploads happened in total.
    pub fn uploads(&self) -> usize {
        self.uploads
    }
}
