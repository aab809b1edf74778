//! `FrameStats`: what the last frame did (counts and CPU times), for tests, benches and
//! the app's frame hook.

/// What the last frame did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// Draw calls recorded (the main view's).
    pub draws: usize,
    /// Render-target views drawn before the main view (targets something sampled).
    pub target_views: usize,
    /// Shadow maps drawn (lights whose map was kept: not culled).
    pub shadow_maps: usize,
    /// Lights uploaded.
    pub lights: usize,
    /// Instances (entities drawn, after frustum culling).
    pub instances: usize,
    /// Instances whose data was (re)written to the GPU this frame.
    pub instances_uploaded: usize,
    /// Entities whose derived data (camera-space bounding sphere, normal matrix) was
    /// recomputed this frame; the others came from the cache (their world matrix, mesh and
    /// the view were unchanged).
    pub derived_recomputed: usize,
    /// Objects skipped by frustum culling.
    pub frustum_culled: usize,
    /// Light-list entries over all instances (lights evaluated per vertex or pixel).
    pub light_refs: usize,
    /// Graph passes that ran, in order.
    pub passes: Vec<&'static str>,
    /// GPU milliseconds of each pass in `passes` (frames asked with
    /// [`FrameRequest::time_passes`](super::FrameRequest::time_passes) on a device with timestamp queries; else empty).
    pub pass_gpu_ms: Vec<f64>,
    /// CPU seconds: extracting from the world.
    pub extract_seconds: f64,
    /// CPU seconds: batching (grouping, culling, instance data).
    pub batch_seconds: f64,
    /// CPU seconds: uploading changes and building pipelines/draws.
    pub upload_seconds: f64,
}
