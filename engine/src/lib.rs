//! A small ECS game engine with Direct3D 9's fixed-function lighting and shader-stage model,
//! exact against an f64 reference, running on wgpu (headless on a CPU rasteriser too).
//!
//! Conventions (D3D9's): left-handed, y up, the camera looks along +z; matrices in files are
//! row-vector (`v * World * View * Proj`, see [`d3d_matrix`]); lighting runs in camera
//! space; NDC depth 0..1; clockwise front faces; D3D9 pixel centres; colours are unbounded
//! floats in, saturated out, written to 8-bit UNORM without sRGB encoding.

#![warn(missing_docs)]

pub mod app;
pub mod audio;
pub mod camera;
pub mod d3d_matrix;
pub mod debug_view;
pub mod draw_states;
pub mod error;
pub mod file_input;
pub mod file_output;
pub mod fog;
pub mod gltf_import;
pub mod golden;
pub mod image_io;
pub mod light;
pub mod material;
pub mod mesh;
pub mod overlay;
pub mod points;
pub mod primitives;
pub mod program_library;
pub mod ps_asm;
pub mod reference;
pub mod render;
pub mod render_states;
pub mod render_target;
pub mod sampler;
pub mod scene;
pub mod shader_constants;
pub mod shader_program;
pub mod shadow;
pub mod stage_ops;
pub mod texcoord;
pub mod texture;
pub mod transform;
pub mod vs_asm;
pub mod water;

pub use camera::{Camera, CameraError, Projection};
pub use d3d_matrix::{d3d_from_mat4, mat4_from_d3d, D3dMatrix};
pub use debug_view::DebugView;
pub use draw_states::{BlendFactor, BlendOp, DrawStates, DrawStatesError, StencilFace, StencilOp};
pub use error::{RenderError, ShaderError};
pub use fog::{FogMode, FogSource};
pub use gltf_import::{
    load_gltf, load_gltf_bytes, load_gltf_scene, GltfError, GltfModel, GltfPart, GltfScene,
};
pub use light::{Light, LightKind};
pub use material::{Material, MaterialSource};
pub use mesh::{Mesh, MeshData, PretransformedVertex, TexcoordSet, TexcoordSetError, Vertex};
pub use points::PointStates;
pub use program_library::{
    ProgramKind, ProgramLibrary, ProgramSource, PsSource, SourceHash, VsSource,
};
pub use render::{FrameRequest, GBuffer, GpuContext, ProbedVertex, RenderOptions, Renderer};
pub use render_states::{CompareFunc, CullMode, LightingMode, RenderStates, ShadeMode};
pub use render_target::RenderTarget;
pub use sampler::{SamplerStates, TextureAddress, TextureFilter, TextureStage, Textures};
pub use scene::{
    load_scene_file, load_scene_file_tracked, load_scene_str, LoadedScene, Scene, SceneError,
    SceneWarning, Time, TimeRangeError,
};
pub use shader_constants::{ConstantError, ShaderConstants};
pub use shader_program::{ProgramId, ShaderProgram};
pub use shadow::{ShadowFilter, ShadowFlags, ShadowSettings};
pub use stage_ops::{ArgSource, BumpEnv, ResultArg, StageOps, StageStates, TextureArg, TextureOp};
pub use texcoord::{StageCoords, TexCoordGen, TextureTransform, TransformCount};
pub use texture::{
    load_texture, TexelFormat, Texture, TextureData, TextureError, TextureLoadOptions,
};
pub use transform::Transform;
pub use water::{SinCos, WaterWaves, WaveSource};

pub use glam;
pub use hecs;
/// The wgpu the engine renders with (for bare-wgpu code beside the engine).
pub use wgpu;

#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
mod readme {}
