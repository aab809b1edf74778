//! Engine error types.

use std::path::PathBuf;

/// A shader failed to parse or validate.
#[derive(Debug, thiserror::Error)]
#[error("shader `{program}` ({variant}): {line}:{column}: {message}")]
pub struct ShaderError {
    /// Program name.
    pub program: String,
    /// Which variant (e.g. `gouraud`, `flat`).
    pub variant: String,
    /// 1-based line in the program's own source (0 when unknown or in the shared interface).
    pub line: u32,
    /// 1-based column.
    pub column: u32,
    /// What naga said.
    pub message: String,
}

/// Errors from rendering.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU adapter (not even a software one such as lavapipe) was found.
    #[error("no wgpu adapter found (install mesa-vulkan-drivers for a CPU rasteriser): {0}")]
    NoAdapter(String),
    /// The device could not be created.
    #[error("could not create a wgpu device: {0}")]
    Device(String),
    /// The target size is unusable.
    #[error("invalid target size {width}x{height} (each side 1..={max})")]
    BadSize {
        /// Width requested.
        width: u32,
        /// Height requested.
        height: u32,
        /// Largest side supported.
        max: u32,
    },
    /// A shader failed to preprocess, parse or validate (at registration or, for a
    /// variant first needed by a frame, at draw time).
    #[error(transparent)]
    Shader(#[from] ShaderError),
    /// The scene references a program that is not in its library.
    #[error("entity uses shader program {0} which is not registered")]
    UnknownProgram(u32),
    /// A pre-transformed (`D3DFVF_XYZRHW`) mesh is drawn by a program that is not lit: only
    /// lit programs (the fixed-function one) draw screen-space vertices.
    #[error(
        "a pre-transformed (XYZRHW) mesh is drawn by shader program `{0}`, which is not a lit \
         program: only lit programs (such as the fixed-function one) draw pre-transformed vertices"
    )]
    PretransformedProgram(String),
    /// A point list is drawn by a program with its own entry points (WGSL `Raw`), which
    /// cannot spread points into squares.
    #[error(
        "a point list is drawn by shader program `{0}`, whose own entry points cannot draw \
         points: use a lit, unlit or vertex-shader program"
    )]
    PointListProgram(String),
    /// An entity's draw states are refused.
    #[error("entity {entity:?}: draw states: {error}")]
    DrawStates {
        /// The entity.
        entity: hecs::Entity,
        /// What is wrong.
        error: crate::draw_states::DrawStatesError,
    },
    /// A pipeline key names a program source the scene's library does not hold.
    #[error("no program with source hash {0:016x} in the scene's library")]
    UnknownProgramSource(u64),
    /// A pass needs entry points the program does not define.
    #[error("shader `{program}` ({variant}) has no {entry_points} entry points")]
    MissingEntryPoints {
        /// Program name.
        program: String,
        /// Which variant.
        variant: String,
        /// The vertex/fragment entry points the pass needs, e.g. `vs_probe/fs_probe`.
        entry_points: String,
    },
    /// An engine pass shader (overlay, present) failed naga validation.
    #[error("{pass} shader: {message}")]
    PassShader {
        /// The pass.
        pass: String,
        /// naga's report.
        message: String,
    },
    /// The entity asked for (vertex probe) has no `Mesh`.
    #[error("entity {0} has no Mesh")]
    MissingMesh(String),
    /// wgpu reported a validation error for the frame.
    #[error("wgpu validation error: {0}")]
    Validation(String),
    /// Waiting for the GPU, or mapping a readback buffer, failed.
    #[error("GPU readback failed: {0}")]
    Readback(String),
    /// The window surface reported a validation error.
    #[error("surface validation error")]
    Surface,
    /// The render graph could not schedule the frame's passes.
    #[error("render graph: {0}")]
    Graph(#[from] crate::render::graph::GraphError),
    /// An internal invariant of the renderer did not hold (a bug: please report it).
    #[error("internal renderer error: {0}")]
    Internal(&'static str),
    /// The shadow settings or maps are refused (a setting's range, a size past the
    /// device's limits or the target memory budget).
    #[error("shadow maps: {0}")]
    ShadowMaps(String),
    /// The scene has no camera entity.
    #[error("the scene has no Camera")]
    NoCamera,
    /// The GPU (or the driver, for its host-side copies) ran out of memory: wgpu reported
    /// an out-of-memory error for the frame (caught by an `ErrorFilter::OutOfMemory` scope
    /// pushed with the validation scope).
    #[error("out of GPU memory: {0}")]
    OutOfMemory(String),
    /// A mesh does not fit the device's largest buffer (`max_buffer_size`): checked before
    /// any buffer is created.
    #[error(
        "mesh of entity {entity} ({vertices} vertices, {indices} indices) needs a {needed}-byte \
         {buffer} buffer, more than the device's max_buffer_size of {limit} bytes"
    )]
    MeshTooLarge {
        /// The (first) entity drawing the mesh.
        entity: String,
        /// Vertices of the mesh.
        vertices: u64,
        /// Indices of the mesh.
        indices: u64,
        /// Which shared buffer (`vertex` or `index`) would overflow.
        buffer: &'static str,
        /// Bytes that buffer would need (every resident mesh plus this one).
        needed: u64,
        /// The device's `max_buffer_size`.
        limit: u64,
    },
    /// The targets and readback buffers of a frame would exceed the target memory budget
    /// ([`crate::render::TARGET_MEMORY_BUDGET`]) or one readback buffer the device's
    /// `max_buffer_size`: checked before anything is allocated.
    #[error(
        "a {width}x{height} {pass} needs {needed} bytes of targets and readback buffers, \
         more than the {limit}-byte {what}"
    )]
    TargetTooLarge {
        /// Which frame: `frame`, `vertex probe` or `G-buffer`.
        pass: &'static str,
        /// Width requested.
        width: u32,
        /// Height requested.
        height: u32,
        /// Bytes needed (all targets, or the largest readback buffer).
        needed: u64,
        /// The budget or limit exceeded.
        limit: u64,
        /// Which one: `target memory budget` or `max_buffer_size of one readback buffer`.
        what: &'static str,
    },
    /// An entity's texture stage has sampler states D3D9 refuses (set from Rust).
    #[error("entity {:?}, texture stage {}: {}", .0.entity, .0.stage, .0.error)]
    BadSamplerStates(crate::render::frame::texture_sets::BadSamplerStates),
    /// A texture that cannot be prepared for the device (e.g. too large once decoded).
    #[error("{0}")]
    Texture(#[from] crate::texture::TextureError),
    /// A texture that the device cannot hold (larger than `max_texture_dimension_2d`),
    /// named by its source file (or `pixels`).
    #[error(
        "texture {source_name} is {width}x{height}, more than the device's {limit} texels a side"
    )]
    TextureTooLarge {
        /// The texture's file, or `pixels`.
        source_name: String,
        /// Width of level 0.
        width: u32,
        /// Height of level 0.
        height: u32,
        /// The device's `max_texture_dimension_2d`.
        limit: u32,
    },
    /// The active camera's matrices are not finite at this target size (e.g. an explicit
    /// projection whose product overflows, or a field of view so small its cotangent is
    /// infinite): the frame would be blank.
    #[error("the camera cannot render: {0}")]
    Camera(String),
    /// The scene's time is outside the range frames are drawn at.
    #[error(transparent)]
    Time(#[from] crate::scene::TimeRangeError),
    /// The point states are not finite and non-negative.
    #[error("render states: {0}")]
    PointStates(String),
}

/// Errors writing images.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// Encoding or writing failed.
    #[error("could not write {path}: {message}")]
    Write {
        /// Destination.
        path: PathBuf,
        /// Cause.
        message: String,
    },
}
