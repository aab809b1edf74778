//! The end of every frame, in the render world: optionally copy the target into a mapped
//! buffer, then wait until the GPU finished (`device.poll`), so each `app.update()` is one
//! frame timed to completion, as the engine's `render_and_wait` is.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use bevy::prelude::*;
use bevy::render::extract_resource::{ExtractResource, ExtractResourcePlugin};
use bevy::render::render_asset::RenderAssets;
use bevy::render::render_resource::{
    Buffer, BufferDescriptor, BufferUsages, CommandEncoderDescriptor, MapMode, PollType,
    TexelCopyBufferInfo, TexelCopyBufferLayout,
};
use bevy::render::renderer::{RenderDevice, RenderQueue};
use bevy::render::texture::GpuImage;
use bevy::render::{Render, RenderApp, RenderSystems};

/// Shared between the runner and the render world.
#[derive(Clone, Default)]
pub struct Shared {
    /// Set by the runner: read this frame back.
    pub read_back: Arc<AtomicBool>,
    /// The frame's pixels (RGBA8, rows unpadded), when it was read back.
    pub pixels: Arc<Mutex<Option<Vec<u8>>>>,
}

/// The target and what to do with it (extracted every frame).
#[derive(Resource, Clone, ExtractResource)]
pub struct Capture {
    /// The camera's target image.
    pub target: Handle<Image>,
    /// Shared state.
    pub shared: Shared,
    /// Width, height in pixels.
    pub size: (u32, u32),
}

#[derive(Resource)]
struct ReadbackBuffer(Buffer);

/// Adds the end-of-frame system.
pub struct CapturePlugin;

impl Plugin for CapturePlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins(ExtractResourcePlugin::<Capture>::default());
        app.sub_app_mut(RenderApp)
            .add_systems(Render, end_of_frame.after(RenderSystems::Render));
    }
}

fn end_of_frame(
    mut commands: Commands,
    capture: Option<Res<Capture>>,
    buffer: Option<Res<ReadbackBuffer>>,
    images: Res<RenderAssets<GpuImage>>,
    device: Res<RenderDevice>,
    queue: Res<RenderQueue>,
) {
    let Some(capture) = capture else { return };
    let (w, h) = capture.size;
    let row = RenderDevice::align_copy_bytes_per_row(w as usize * 4) as u32;
    let mut copied = None;
    if capture.shared.read_back.load(Ordering::Relaxed) {
        if let Some(image) = images.get(&capture.target) {
            let buf = match &buffer {
                Some(b) => b.0.clone(),
                None => {
                    let b = device.create_buffer(&BufferDescriptor {
                        label: Some("peer readback"),
                        size: row as u64 * h as u64,
                        usage: BufferUsages::MAP_READ | BufferUsages::COPY_DST,
                        mapped_at_creation: false,
                    });
                    commands.insert_resource(ReadbackBuffer(b.clone()));
                    b
                }
            };
            let mut encoder = device.create_command_encoder(&CommandEncoderDescriptor::default());
            encoder.copy_texture_to_buffer(
                image.texture.as_image_copy(),
                TexelCopyBufferInfo {
                    buffer: &buf,
                    layout: TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(row),
                        rows_per_image: None,
                    },
                },
                image.texture_descriptor.size,
            );
            queue.submit([encoder.finish()]);
            buf.slice(..)
                .map_async(MapMode::Read, |r| r.expect("map the readback buffer"));
            copied = Some(buf);
        }
    }
    if let Err(e) = device.poll(PollType::wait_indefinitely()) {
        eprintln!("error: waiting for the GPU: {e}");
        return;
    }
    if let Some(buf) = copied {
        let data = buf.slice(..).get_mapped_range();
        let mut pixels = Vec::with_capacity((w * h * 4) as usize);
        for r in data.chunks(row as usize).take(h as usize) {
            pixels.extend_from_slice(&r[..(w * 4) as usize]);
        }
        drop(data);
        buf.unmap();
        if let Ok(mut slot) = capture.shared.pixels.lock() {
            *slot = Some(pixels);
        }
    }
}
