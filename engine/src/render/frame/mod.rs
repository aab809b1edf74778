//! The frame's data, phase by phase: [`extract`] copies what is drawn out of the ECS into
//! typed render-world data, [`batch`] groups, culls and lays out instances, [`prepare`]
//! builds the GPU structs ([`raw`]) and uploads what changed into bind group 0
//! ([`bindings`], one [`storage_array::StorageArray`] per storage binding).

pub mod batch;
pub mod bindings;
pub mod extract;
mod extract_program_data;
pub mod extracted_draw;
mod interners;
pub mod prepare;
pub mod prepared;
pub mod raw;
pub mod staging;
pub mod storage_array;
pub mod texture_sets;
pub mod texture_staging;
