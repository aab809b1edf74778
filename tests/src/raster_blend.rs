//! The pixel pipeline's end in the f64 raster (`engine::reference::blend`): each entity's
//! `DrawStates` (alpha test, depth bias, blending against the 8-bit target, colour writes),
//! and the draw order of the transparent phase.

use engine::glam::{DMat4, DVec2, DVec4};
use engine::reference::blend::{alpha_passes, biased_depth, quantize, write_pixel};
use engine::{DrawStates, Mesh, Scene};

/// How far (8-bit steps) a texture-filtered alpha may be from the f64 one before the
/// alpha test: llvmpipe filters in 8-bit fixed point (weights and texels), about 1 step,
/// plus the f32 rounding of the shader's `round` at a tie.
pub const ALPHA_MARGIN: f64 = 1.5;

/// One entity's draw states in the raster.
pub struct RasterOutput {
    /// The states (D3D9's defaults without the component).
    pub states: DrawStates,
}

impl RasterOutput {
    /// The draw states of entity `e`.
    pub fn of(scene: &Scene, e: hecs::Entity) -> Self {
        let states = scene
            .world
            .get::<&DrawStates>(e)
            .map(|d| *d)
            .unwrap_or_default();
        Self { states }
    }

    /// The depth a pixel at depth `z` tests and writes on a triangle at screen points `p`
    /// with depths `zs` (D3D9's bias, when set).
    pub fn depth(&self, z: f64, p: [DVec2; 3], zs: [f64; 3]) -> f64 {
        if !self.states.biased() {
            return z;
        }
        // the plane's screen gradient: z = z0 + a (x - x0) + b (y - y0)
        let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
        let det = e1.perp_dot(e2);
        if det == 0.0 {
            return z;
        }
        let (d1, d2) = (zs[1] - zs[0], zs[2] - zs[0]);
        let a = (d1 * e2.y - d2 * e1.y) / det;
        let b = (e1.x * d2 - e2.x * d1) / det;
        biased_depth(&self.states, z, a, b)
    }

    /// Whether a pixel of alpha `a` (the range `lo..hi` the GPU may produce) survives the
    /// alpha test: `Some(pass)`, or `None` when the decision is not certain (the pixel is
    /// then not compared): the range widened by [`ALPHA_MARGIN`] straddles the reference.
    pub fn alpha_test(&self, a: f64, lo: f64, hi: f64) -> Option<bool> {
        let Some((func, reference)) = self.states.alpha_test() else {
            return Some(true);
        };
        let pass = alpha_passes(func, reference, a);
        let m = ALPHA_MARGIN / 255.0;
        let agree = [lo - m, a - m, a + m, hi + m]
            .iter()
            .all(|&x| alpha_passes(func, reference, x) == pass);
        agree.then_some(pass)
    }

    /// The target's new value, and its range, for a pixel `px` (with its range) written
    /// over what the target holds (8-bit: the f64 values are quantized first).
    pub fn write(
        &self,
        px: DVec4,
        range: (DVec4, DVec4),
        dst: (DVec4, (DVec4, DVec4)),
    ) -> (DVec4, (DVec4, DVec4)) {
        let d = quantize(dst.0);
        let value = write_pixel(&self.states, px, d);
        if self.states.blend().is_none() && self.states.color_write_enable == 0xf {
            return (value, range);
        }
        let a = write_pixel(&self.states, range.0, quantize(dst.1 .0));
        let b = write_pixel(&self.states, range.1, quantize(dst.1 .1));
        let lo = value.min(a).min(b);
        let hi = value.max(a).max(b);
        (value, (lo, hi))
    }
}

/// `entities` (in entity order) in D3D9's draw order with the transparent phase: with
/// ZENABLE, the blending entities after the others, back to front by the camera-space z of
/// their bounding sphere's centre when `sort_blended` (ties and pre-transformed meshes as
/// the engine: entity order, at the eye); without ZENABLE, entity order.
pub fn draw_order(
    scene: &Scene,
    view_from_world: &DMat4,
    entities: Vec<(hecs::Entity, Mesh, engine::glam::Mat4)>,
) -> Vec<(hecs::Entity, Mesh, engine::glam::Mat4)> {
    if !scene.states.z_enable {
        return entities;
    }
    let blended = |e: hecs::Entity| RasterOutput::of(scene, e).states.alpha_blend_enable;
    let (mut opaque, mut transparent): (Vec<_>, Vec<_>) =
        entities.into_iter().partition(|(e, ..)| !blended(*e));
    if scene.states.sort_blended {
        let depth = |m: &Mesh, world: &engine::glam::Mat4| {
            if m.pretransformed {
                return f64::NEG_INFINITY;
            }
            let (c, _) = m.bounding_sphere();
            (*view_from_world * world.as_dmat4())
                .transform_point3(c.as_dvec3())
                .z
        };
        transparent.sort_by(|a, b| depth(&b.1, &b.2).total_cmp(&depth(&a.1, &a.2)));
    }
    opaque.append(&mut transparent);
    opaque
}
