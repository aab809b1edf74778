//! Size limits checked before anything is allocated, and the error scopes that turn what
//! wgpu still reports (validation, out of memory) into [`RenderError`]s.
//!
//! - Targets: one frame's transient targets and readback buffers together stay within
//!   [`TARGET_MEMORY_BUDGET`], and each readback buffer within the device's
//!   `max_buffer_size` ([`check_target_memory`]).
//! - Buffers: growth to the next power of two is capped at `max_buffer_size`
//!   ([`grown_capacity`]); a mesh that cannot fit is a [`RenderError::MeshTooLarge`].
//! - Meshes on the CPU: [`crate::mesh::MAX_MESH_VERTICES`] / [`crate::mesh::MAX_MESH_INDICES`].

use crate::error::RenderError;
use crate::render::passes::readback::padded_row_bytes;

/// The target memory budget: most bytes one frame's transient targets (colour, depth,
/// float targets) and readback buffers may take together, 4 GiB. The largest main frame
/// a device allows (16384 x 16384: RGBA8 colour + 32-bit depth + RGBA8 readback, 12 bytes
/// a pixel) is 3 GiB and fits; the f32 G-buffer (ten Rgba32Float targets and their ten
/// readbacks, 324 bytes a pixel) fits up to about 13 million pixels (e.g. 3840 x 2160),
/// where 16384 x 16384 would ask for 81 GiB of host memory on a CPU rasteriser.
pub const TARGET_MEMORY_BUDGET: u64 = 4 << 30;

/// Which kind of frame allocates the targets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TargetKind {
    /// [`crate::Renderer::render_frame`]: colour, depth, one RGBA8 readback.
    Frame,
    /// [`crate::Renderer::probe_vertices`]: two Rgba32Float targets and readbacks, depth.
    Probe,
    /// [`crate::Renderer::gbuffer`]: six Rgba32Float targets and readbacks, depth.
    GBuffer,
}

impl TargetKind {
    fn name(self) -> &'static str {
        match self {
            TargetKind::Frame => "frame",
            TargetKind::Probe => "vertex probe",
            TargetKind::GBuffer => "G-buffer",
        }
    }

    /// (target bytes per pixel, readback buffers, readback bytes per texel).
    fn layout(self) -> (u64, u64, u32) {
        match self {
            TargetKind::Frame => (4 + 4, 1, 4),
            TargetKind::Probe => (2 * 16 + 4, 2, 16),
            TargetKind::GBuffer => (10 * 16 + 4, 10, 16),
        }
    }
}

/// Bytes of one readback buffer: rows padded to wgpu's copy alignment (saturating: any
/// size past u64 is over every limit anyway).
pub(crate) fn readback_bytes(width: u32, height: u32, bytes_per_texel: u32) -> u64 {
    padded_row_bytes(width, bytes_per_texel).saturating_mul(u64::from(height))
}

/// (all targets and readbacks, the largest single readback buffer) in bytes for a
/// `width x height` frame of `kind`, in checked (saturating) u64 arithmetic.
pub(crate) fn target_bytes(kind: TargetKind, width: u32, height: u32) -> (u64, u64) {
    let (per_pixel, readbacks, texel) = kind.layout();
    let one = readback_bytes(width, height, texel);
    let targets = (u64::from(width) * u64::from(height)).saturating_mul(per_pixel);
    (targets.saturating_add(readbacks.saturating_mul(one)), one)
}

/// Checks a frame's targets against [`TARGET_MEMORY_BUDGET`] and each readback buffer
/// against `max_buffer_size`, before anything is allocated.
pub(crate) fn check_target_memory(
    kind: TargetKind,
    width: u32,
    height: u32,
    max_buffer_size: u64,
) -> Result<(), RenderError> {
    let (total, readback) = target_bytes(kind, width, height);
    let error = |needed, limit, what| RenderError::TargetTooLarge {
        pass: kind.name(),
        width,
        height,
        needed,
        limit,
        what,
    };
    if total > TARGET_MEMORY_BUDGET {
        return Err(error(total, TARGET_MEMORY_BUDGET, "target memory budget"));
    }
    if readback > max_buffer_size {
        return Err(error(
            readback,
            max_buffer_size,
            "max_buffer_size of one readback buffer",
        ));
    }
    Ok(())
}

/// The capacity a growing buffer takes for `size` bytes: the next power of two, capped at
/// `limit` (`max_buffer_size`) when `size` itself fits; `None` when it does not.
pub fn grown_capacity(size: u64, limit: u64) -> Option<u64> {
    (size <= limit).then(|| size.checked_next_power_of_two().unwrap_or(limit).min(limit))
}

/// The validation and out-of-memory error scopes around one frame's GPU work. Dropped
/// without [`ErrorScopes::pop`] (an early error return), both are popped, innermost first.
pub(crate) struct ErrorScopes {
    // Fields drop in declaration order: the inner (out-of-memory) scope first.
    out_of_memory: wgpu::ErrorScopeGuard,
    validation: wgpu::ErrorScopeGuard,
}

impl ErrorScopes {
    /// Pushes a validation scope, then an out-of-memory scope inside it.
    pub(crate) fn push(device: &wgpu::Device) -> Self {
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let out_of_memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        Self {
            out_of_memory,
            validation,
        }
    }

    /// Pops both scopes (innermost first); out of memory wins over validation.
    pub(crate) fn pop(self) -> Result<(), RenderError> {
        let Self {
            out_of_memory,
            validation,
        } = self;
        let oom = pollster::block_on(out_of_memory.pop());
        let invalid = pollster::block_on(validation.pop());
        scope_result(oom, invalid)
    }
}

/// The error a frame reports for what its scopes caught.
pub(crate) fn scope_result(
    out_of_memory: Option<wgpu::Error>,
    validation: Option<wgpu::Error>,
) -> Result<(), RenderError> {
    if let Some(e) = out_of_memory {
        return Err(RenderError::OutOfMemory(e.to_string()));
    }
    if let Some(e) = validation {
        return Err(RenderError::Validation(e.to_string()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_budget_is_checked_with_exact_sizes() {
        let huge = u64::MAX;
        // 16384^2 RGBA8 + depth + readback: 3 GiB, within the budget.
        let (total, rb) = target_bytes(TargetKind::Frame, 16384, 16384);
        assert_eq!(total, 3 << 30);
        assert_eq!(rb, 1 << 30);
        check_target_memory(TargetKind::Frame, 16384, 16384, huge).unwrap();
        // The same frame with a 256 MiB max_buffer_size: its readback does not fit.
        let e = check_target_memory(TargetKind::Frame, 16384, 16384, 1 << 28).unwrap_err();
        assert!(e.to_string().contains("max_buffer_size"), "{e}");
        // G-buffers: 2560x1600 fits, 16384^2 (81 GiB) is refused before allocating.
        check_target_memory(TargetKind::GBuffer, 2560, 1600, huge).unwrap();
        let e = check_target_memory(TargetKind::GBuffer, 16384, 16384, huge).unwrap_err();
        match &e {
            RenderError::TargetTooLarge { needed, limit, .. } => {
                assert_eq!(*needed, 16384 * 16384 * 324);
                assert_eq!(*limit, TARGET_MEMORY_BUDGET);
            }
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains("16384x16384 G-buffer"), "{e}");
        // u32::MAX sides: the products stay exact in u64.
        let (total, _) = target_bytes(TargetKind::Probe, u32::MAX, u32::MAX);
        assert!(total > TARGET_MEMORY_BUDGET);
        // Rows are padded to 256 bytes: a 1-pixel frame reads back 256 bytes.
        assert_eq!(readback_bytes(1, 1, 4), 256);
    }

    #[test]
    fn growth_is_capped_at_the_limit() {
        let limit = (1u64 << 31) - 1;
        // A 1.02 GB mesh doubled for slack asks for 2^31 bytes, one over the limit.
        assert_eq!(grown_capacity(2_040_000_000, limit), Some(limit));
        assert_eq!(grown_capacity(1_020_000_000, limit), Some(1 << 30));
        assert_eq!(grown_capacity(limit, limit), Some(limit));
        assert_eq!(grown_capacity(limit + 1, limit), None);
        assert_eq!(grown_capacity(u64::MAX, u64::MAX), Some(u64::MAX));
        assert_eq!(grown_capacity(100, 1 << 20), Some(128));
    }

    #[test]
    fn out_of_memory_wins_over_validation() {
        let oom = || wgpu::Error::OutOfMemory {
            source: Box::new(std::io::Error::other("no room")),
        };
        let invalid = || wgpu::Error::Validation {
            source: Box::new(std::io::Error::other("bad")),
            description: "bad".into(),
        };
        assert!(matches!(
            scope_result(Some(oom()), Some(invalid())),
            Err(RenderError::OutOfMemory(_))
        ));
        assert!(matches!(
            scope_result(None, Some(invalid())),
            Err(RenderError::Validation(_))
        ));
        assert!(scope_result(None, None).is_ok());
        let shown = RenderError::OutOfMemory("x".into()).to_string();
        assert!(shown.contains("out of GPU memory"), "{shown}");
    }
}
