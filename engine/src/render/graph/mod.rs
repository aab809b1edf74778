//! The render graph: passes declare the resource versions they read and write; the graph
//! orders them by those dependencies, culls the passes (and the transient targets) no
//! requested output needs, takes the transient targets it keeps from the pool, and hands
//! each pass its resolved views.
//!
//! ```text
//! let color = graph.create_texture(desc);                   // version 0: not yet written
//! let mut main = graph.add_pass("main");
//! let color = main.write(color);                            // version 1
//! main.record(move |ctx| { /* ctx.view(color), ctx.encoder */ });
//! let mut overlay = graph.add_pass("overlay");
//! let color = overlay.modify(color);                        // reads 1, writes 2
//! ...
//! graph.execute(device, pool, encoder, &[color.into()])?;
//! ```
//!
//! Ordering: a pass runs after the writers of what it reads, after the previous writer of
//! what it writes, and after the passes that read the version it overwrites (one texture
//! holds every version). See `schedule.rs`.

mod resource;
mod schedule;

pub use resource::{BufferHandle, Resource, TextureHandle};
pub use schedule::Schedule;

use resource::{Origin, ResourceNode};

use crate::render::resources::targets::{TargetDesc, TargetPool};

/// Why a graph cannot run.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum GraphError {
    /// A pass (or a requested output) reads a version nobody writes.
    #[error("pass `{pass}` reads `{resource}` version {version}, which no pass writes")]
    UnwrittenRead {
        /// The reading pass (`output` for a requested output).
        pass: &'static str,
        /// The resource.
        resource: &'static str,
        /// The version read.
        version: u32,
    },
    /// A pass writes a version that is not the resource's latest.
    #[error("pass `{pass}` writes `{resource}` version {version}, but version {latest} exists")]
    StaleWrite {
        /// The writing pass.
        pass: &'static str,
        /// The resource.
        resource: &'static str,
        /// The version it was given.
        version: u32,
        /// The latest version.
        latest: u32,
    },
    /// A handle from another graph.
    #[error("pass `{pass}` uses a resource handle of another graph")]
    ForeignHandle {
        /// The pass.
        pass: &'static str,
    },
}

/// The code that records one pass.
type Record<'a> = Box<dyn FnOnce(&mut PassContext<'_>) + 'a>;

pub(crate) struct PassNode<'a> {
    pub(crate) name: &'static str,
    pub(crate) reads: Vec<Resource>,
    pub(crate) writes: Vec<Resource>,
    record: Option<Record<'a>>,
}

/// A frame's passes and resources.
#[derive(Default)]
pub struct RenderGraph<'a> {
    pub(crate) resources: Vec<ResourceNode<'a>>,
    pub(crate) passes: Vec<PassNode<'a>>,
    error: Option<GraphError>,
}

/// Declares one pass's reads and writes; [`PassBuilder::record`] gives its code.
pub struct PassBuilder<'g, 'a> {
    graph: &'g mut RenderGraph<'a>,
    pass: usize,
}

/// What a pass records with: the encoder and the resolved resources.
pub struct PassContext<'r> {
    /// The frame's command encoder.
    pub encoder: &'r mut wgpu::CommandEncoder,
    /// The GPU objects of the graph's resources (views stay borrowable while the encoder
    /// is borrowed mutably).
    pub resources: Resources<'r>,
}

/// The resolved GPU objects of a graph's resources.
#[derive(Clone, Copy)]
pub struct Resources<'r> {
    resolved: &'r [Option<Resolved>],
}

#[derive(Clone)]
enum Resolved {
    Texture {
        texture: Option<wgpu::Texture>,
        view: wgpu::TextureView,
    },
    Buffer(wgpu::Buffer),
}

impl<'r> PassContext<'r> {
    /// The view of a texture the pass declared (see [`Resources::view`]).
    pub fn view(&self, h: TextureHandle) -> &'r wgpu::TextureView {
        self.resources.view(h)
    }

    /// The texture of a handle (see [`Resources::texture`]).
    pub fn texture(&self, h: TextureHandle) -> Option<&'r wgpu::Texture> {
        self.resources.texture(h)
    }

    /// The buffer of a handle (see [`Resources::buffer`]).
    pub fn buffer(&self, h: BufferHandle) -> &'r wgpu::Buffer {
        self.resources.buffer(h)
    }
}

impl<'r> Resources<'r> {
    /// The view of a texture the pass declared.
    ///
    /// # Panics
    /// If the pass did not declare the handle (a bug in the pass, caught by every test
    /// that runs it).
    pub fn view(&self, h: TextureHandle) -> &'r wgpu::TextureView {
        match &self.resolved[h.id as usize] {
            Some(Resolved::Texture { view, .. }) => view,
            _ => panic!("texture {} was not declared by this pass", h.id),
        }
    }

    /// The texture of a handle, when the graph knows it (transient targets and imports
    /// given with their texture).
    pub fn texture(&self, h: TextureHandle) -> Option<&'r wgpu::Texture> {
        match &self.resolved[h.id as usize] {
            Some(Resolved::Texture { texture, .. }) => texture.as_ref(),
            _ => None,
        }
    }

    /// The buffer of a handle the pass declared.
    ///
    /// # Panics
    /// If the pass did not declare the handle.
    pub fn buffer(&self, h: BufferHandle) -> &'r wgpu::Buffer {
        match &self.resolved[h.id as usize] {
            Some(Resolved::Buffer(b)) => b,
            _ => panic!("buffer {} was not declared by this pass", h.id),
        }
    }
}

impl<'a> RenderGraph<'a> {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    fn add_resource(&mut self, name: &'static str, origin: Origin<'a>) -> u32 {
        self.resources.push(ResourceNode {
            name,
            origin,
            writers: vec![None],
        });
        self.resources.len() as u32 - 1
    }

    /// A render target the graph allocates from the pool if a pass that runs uses it.
    /// Version 0 holds nothing: the first pass must write it.
    pub fn create_texture(&mut self, desc: TargetDesc) -> TextureHandle {
        let id = self.add_resource(desc.name, Origin::Transient(desc));
        TextureHandle { id, version: 0 }
    }

    /// A texture view that exists before the graph runs (version 0 holds its contents).
    pub fn import_texture(
        &mut self,
        name: &'static str,
        texture: Option<&'a wgpu::Texture>,
        view: &'a wgpu::TextureView,
    ) -> TextureHandle {
        let id = self.add_resource(name, Origin::ImportedTexture { texture, view });
        TextureHandle { id, version: 0 }
    }

    /// A buffer that exists before the graph runs (e.g. a readback buffer).
    pub fn import_buffer(&mut self, name: &'static str, buffer: &'a wgpu::Buffer) -> BufferHandle {
        let id = self.add_resource(name, Origin::ImportedBuffer(buffer));
        BufferHandle { id, version: 0 }
    }

    /// Starts declaring a pass.
    pub fn add_pass(&mut self, name: &'static str) -> PassBuilder<'_, 'a> {
        self.passes.push(PassNode {
            name,
            reads: Vec::new(),
            writes: Vec::new(),
            record: None,
        });
        let pass = self.passes.len() - 1;
        PassBuilder { graph: self, pass }
    }

    fn fail(&mut self, e: GraphError) {
        self.error.get_or_insert(e);
    }

    /// Orders and culls the passes for `outputs` (see [`Schedule`]).
    pub fn compile(&self, outputs: &[Resource]) -> Result<Schedule, GraphError> {
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        schedule::compile(self, outputs)
    }

    /// A readable description of the graph for `outputs`: every pass with the versions it
    /// reads and writes, every resource with its versions, the order, and what is culled.
    pub fn dump(&self, outputs: &[Resource]) -> Result<String, GraphError> {
        let schedule = self.compile(outputs)?;
        Ok(schedule::describe(self, &schedule, outputs))
    }

    /// Compiles, takes the kept transient targets from `pool`, and records the scheduled
    /// passes in order into `encoder`; returns the names of the passes that ran.
    pub fn execute(
        self,
        device: &wgpu::Device,
        pool: &mut TargetPool,
        encoder: &mut wgpu::CommandEncoder,
        outputs: &[Resource],
    ) -> Result<Vec<&'static str>, GraphError> {
        self.execute_timed(device, pool, encoder, outputs, None)
    }

    /// [`RenderGraph::execute`], writing a timestamp into `timestamps` (a timestamp query
    /// set of `count` queries) before the first pass and after each pass, while they fit
    /// (query `i + 1` follows pass `i`).
    pub fn execute_timed(
        mut self,
        device: &wgpu::Device,
        pool: &mut TargetPool,
        encoder: &mut wgpu::CommandEncoder,
        outputs: &[Resource],
        timestamps: Option<(&wgpu::QuerySet, u32)>,
    ) -> Result<Vec<&'static str>, GraphError> {
        let schedule = self.compile(outputs)?;
        let mut resolved: Vec<Option<Resolved>> = vec![None; self.resources.len()];
        for &id in &schedule.resources {
            let node = &self.resources[id as usize];
            resolved[id as usize] = Some(match &node.origin {
                Origin::Transient(desc) => {
                    let (texture, view) = pool.get(device, *desc);
                    Resolved::Texture {
                        texture: Some(texture),
                        view,
                    }
                }
                Origin::ImportedTexture { texture, view } => Resolved::Texture {
                    texture: texture.cloned(),
                    view: (*view).clone(),
                },
                Origin::ImportedBuffer(b) => Resolved::Buffer((*b).clone()),
            });
        }
        let mut ran = Vec::with_capacity(schedule.order.len());
        let stamp = |encoder: &mut wgpu::CommandEncoder, i: usize| match timestamps {
            Some((set, count)) if (i as u32) < count => encoder.write_timestamp(set, i as u32),
            _ => {}
        };
        stamp(encoder, 0);
        for &p in &schedule.order {
            let pass = &mut self.passes[p];
            if let Some(record) = pass.record.take() {
                let mut ctx = PassContext {
                    encoder,
                    resources: Resources {
                        resolved: &resolved,
                    },
                };
                record(&mut ctx);
            }
            ran.push(pass.name);
            stamp(encoder, ran.len());
        }
        Ok(ran)
    }
}

impl<'a> PassBuilder<'_, 'a> {
    fn node(&self, r: Resource) -> Option<&ResourceNode<'a>> {
        self.graph.resources.get(r.key().0 as usize)
    }

    /// Declares a read of `h` (any version that exists and holds data).
    pub fn read(&mut self, h: impl Into<Resource>) -> &mut Self {
        let r = h.into();
        let name = self.graph.passes[self.pass].name;
        match self.node(r) {
            None => self.graph.fail(GraphError::ForeignHandle { pass: name }),
            Some(node) => {
                let (_, v) = r.key();
                if v > node.latest() || (v == 0 && !node.imported()) {
                    let e = GraphError::UnwrittenRead {
                        pass: name,
                        resource: node.name,
                        version: v,
                    };
                    self.graph.fail(e);
                }
            }
        }
        self.graph.passes[self.pass].reads.push(r);
        self
    }

    fn write_key(&mut self, id: u32, version: u32) -> u32 {
        let name = self.graph.passes[self.pass].name;
        let Some(node) = self.graph.resources.get_mut(id as usize) else {
            self.graph.fail(GraphError::ForeignHandle { pass: name });
            return version + 1;
        };
        if version != node.latest() {
            let e = GraphError::StaleWrite {
                pass: name,
                resource: node.name,
                version,
                latest: node.latest(),
            };
            self.graph.fail(e);
            return version + 1;
        }
        node.writers.push(Some(self.pass));
        version + 1
    }

    /// Declares a write of texture `h` (its latest version); returns the version it makes.
    pub fn write(&mut self, h: TextureHandle) -> TextureHandle {
        let version = self.write_key(h.id, h.version);
        let out = TextureHandle { id: h.id, version };
        self.graph.passes[self.pass].writes.push(out.into());
        out
    }

    /// Declares a write of buffer `h`; returns the version it makes.
    pub fn write_buffer(&mut self, h: BufferHandle) -> BufferHandle {
        let version = self.write_key(h.id, h.version);
        let out = BufferHandle { id: h.id, version };
        self.graph.passes[self.pass].writes.push(out.into());
        out
    }

    /// Reads `h` and writes the next version (drawing over a target).
    pub fn modify(&mut self, h: TextureHandle) -> TextureHandle {
        self.read(h);
        self.write(h)
    }

    /// The code that records the pass (without one the pass only orders others).
    pub fn record(self, f: impl FnOnce(&mut PassContext<'_>) + 'a) {
        self.graph.passes[self.pass].record = Some(Box::new(f));
    }
}
