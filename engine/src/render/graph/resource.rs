//! Graph resources: typed, versioned handles to textures and buffers.
//!
//! A handle names one version of a resource. Creating a transient texture gives version 0,
//! which nothing may read until a pass writes it; importing gives version 0 already
//! written (its contents come from outside the graph). Every write produces the next
//! version, and only the latest version may be written, so the writes of one resource form
//! a chain that orders the passes making them, and no pass can depend on its own output:
//! a cycle cannot be built.

use crate::render::resources::targets::TargetDesc;

/// A version of a graph texture (a render target or an imported view).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TextureHandle {
    pub(crate) id: u32,
    pub(crate) version: u32,
}

/// A version of a graph buffer (e.g. a readback buffer the frame copies into).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BufferHandle {
    pub(crate) id: u32,
    pub(crate) version: u32,
}

/// Any resource version: what passes read and write and what a frame asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Resource {
    /// A texture version.
    Texture(TextureHandle),
    /// A buffer version.
    Buffer(BufferHandle),
}

impl Resource {
    /// (resource index, version).
    pub(crate) fn key(self) -> (u32, u32) {
        match self {
            Resource::Texture(h) => (h.id, h.version),
            Resource::Buffer(h) => (h.id, h.version),
        }
    }
}

impl From<TextureHandle> for Resource {
    fn from(h: TextureHandle) -> Self {
        Resource::Texture(h)
    }
}

impl From<BufferHandle> for Resource {
    fn from(h: BufferHandle) -> Self {
        Resource::Buffer(h)
    }
}

impl TextureHandle {
    /// The version this handle names (0: as created or imported).
    pub fn version(&self) -> u32 {
        self.version
    }
}

impl BufferHandle {
    /// The version this handle names (0: as imported).
    pub fn version(&self) -> u32 {
        self.version
    }
}

/// Where a resource's GPU object comes from.
pub(crate) enum Origin<'a> {
    /// A render target the graph takes from the pool when a pass that runs uses it.
    Transient(TargetDesc),
    /// A texture view that exists before the graph runs (a surface, a kept target).
    ImportedTexture {
        texture: Option<&'a wgpu::Texture>,
        view: &'a wgpu::TextureView,
    },
    /// A buffer that exists before the graph runs.
    ImportedBuffer(&'a wgpu::Buffer),
}

/// One resource of a graph and the history of its versions.
pub(crate) struct ResourceNode<'a> {
    pub(crate) name: &'static str,
    pub(crate) origin: Origin<'a>,
    /// `writers[v]`: the pass that produced version `v` (`None` for version 0).
    pub(crate) writers: Vec<Option<usize>>,
}

impl ResourceNode<'_> {
    /// The latest version.
    pub(crate) fn latest(&self) -> u32 {
        self.writers.len() as u32 - 1
    }

    /// Whether version 0 holds data (imported resources do, created ones do not).
    pub(crate) fn imported(&self) -> bool {
        !matches!(self.origin, Origin::Transient(_))
    }

    /// A short description for dumps.
    pub(crate) fn describe(&self) -> String {
        match &self.origin {
            Origin::Transient(d) => format!("transient {}x{} {:?}", d.width, d.height, d.format),
            Origin::ImportedTexture { .. } => "imported texture".into(),
            Origin::ImportedBuffer(b) => format!("imported buffer ({} bytes)", b.size()),
        }
    }
}
