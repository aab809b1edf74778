//! Scenes: the world container, and the RON scene-file format with its loader.

pub mod checked;
pub mod error;
pub mod file;
pub mod load;
mod load_asm;
mod locate;
mod mesh_file;
mod parse;
mod texture_file;
pub mod world;

#[cfg(test)]
mod tests;

pub use error::{SceneError, SceneWarning};
pub use load::{load_scene_file, load_scene_file_tracked, load_scene_str, LoadedScene};
pub use world::{Scene, Time, TimeRangeError};
