//! The G-buffer: per-pixel lighting's exact inputs and outputs, read back as f32, so tests
//! can evaluate the same equations in f64 per pixel without a CPU rasteriser.

use glam::{Vec3, Vec4};

use crate::error::RenderError;
use crate::render::frame::extract::extract;
use crate::render::limits::{ErrorScopes, TargetKind};
use crate::render::passes::probe::{texel, FloatPass};
use crate::render::renderer::Renderer;
use crate::render::shaders::pipelines::{self, PassKind};
use crate::scene::Scene;

/// Per-pixel lighting inputs and outputs of one frame, row-major, `width * height` each.
#[derive(Clone, Debug)]
pub struct GBuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The entity whose fragment is visible at each pixel (`None`: background).
    pub entity: Vec<Option<hecs::Entity>>,
    /// Interpolated camera-space position.
    pub view_position: Vec<Vec3>,
    /// Interpolated camera-space normal (xyz, as transformed) and interpolated length of the
    /// vertex normals (w).
    pub view_normal: Vec<Vec4>,
    /// Interpolated vertex colour1 (white where the mesh has none).
    pub color1: Vec<Vec4>,
    /// Interpolated vertex colour2 (black where the mesh has none).
    pub color2: Vec<Vec4>,
    /// The lit colour0 the fragment computed (saturated).
    pub lit0: Vec<Vec4>,
    /// The lit colour1 (specular) the fragment computed (saturated).
    pub lit1: Vec<Vec4>,
    /// Texture stages 0 and 1: the interpolated texture coordinates the stage reads (zero
    /// past the entity's layout, where a stage in it without a texture still has its
    /// coordinates; all zero, and not rendered, when nothing in the frame is textured).
    pub texcoord: [Vec<Vec4>; 2],
    /// Texture stages 0 and 1: the value the stage sampled, before its operation (zero
    /// where the stage is not bound).
    pub sample: [Vec<Vec4>; 2],
    /// The texture stages' combined colour (after SPECULARENABLE's add and fog), as f32
    /// before the 8-bit target.
    pub output: Vec<Vec4>,
    /// The fog factor the pixel applied (1 without fog).
    pub fog: Vec<f32>,
}

impl Renderer {
    /// Renders the per-pixel G-buffer of `scene` at `width x height` (six passes over
    /// the same geometry with the scene's depth test, so each pixel shows the same fragment
    /// in all). Every drawn program needs the `fs_gbuffer0..4` entry points in its
    /// per-pixel variant (the fixed-function program has them).
    pub fn gbuffer(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<GBuffer, RenderError> {
        self.check_size(TargetKind::GBuffer, width, height)?;
        let scopes = ErrorScopes::push(&self.gpu.device);
        // a frame like any other: pipelines unused for a while are evicted (bounded memory
        // however many probes run)
        self.pipelines.begin_frame();
        let mut frame = extract(scene, width, height, true)?;
        // the texture probes (passes 3, 4, drawn last) only when something is textured
        let textured = frame.texture_sets.len() > 1;
        let all = [
            PassKind::GBuffer(0),
            PassKind::GBuffer(1),
            PassKind::GBuffer(2),
            PassKind::GBuffer(5),
            PassKind::GBuffer(3),
            PassKind::GBuffer(4),
        ];
        let kinds = &all[..if textured { 6 } else { 4 }];
        // the shadow maps first (as a frame's): the lit colours read them
        let (mut shadows, assignments) = self.prepare_shadows(scene, &frame)?;
        crate::render::shadow::views::assign_shadows(&mut frame, &assignments);
        let relocations = self.meshes.relocations();
        self.bind_shadow_maps = true;
        let prepared = self.prepare(scene, &frame, kinds, pipelines::per_pixel, None);
        self.bind_shadow_maps = false;
        let prepared = prepared?;
        if !shadows.is_empty() && self.meshes.relocations() != relocations {
            let stats = self.stats.clone();
            shadows = self.prepare_shadows(scene, &frame)?.0;
            self.stats = stats;
        }
        // position.w = -1 marks the background
        let clear = wgpu::Color {
            r: 0.0,
            g: 0.0,
            b: 0.0,
            a: -1.0,
        };
        let pass = |kind: usize, label, targets| FloatPass {
            label,
            targets,
            kind,
            triangles: true,
            clear,
        };
        let passes = [
            pass(0, "gbuffer0", ["gbuffer0.0", "gbuffer0.1"]),
            pass(1, "gbuffer1", ["gbuffer1.0", "gbuffer1.1"]),
            pass(2, "gbuffer2", ["gbuffer2.0", "gbuffer2.1"]),
            pass(3, "gbuffer5", ["gbuffer5.0", "gbuffer5.1"]),
            pass(4, "gbuffer3", ["gbuffer3.0", "gbuffer3.1"]),
            pass(5, "gbuffer4", ["gbuffer4.0", "gbuffer4.1"]),
        ];
        let out = self.float_frame(
            (width, height),
            (&prepared, &shadows),
            &passes[..kinds.len()],
        );
        scopes.pop()?;
        let out = out?;
        let n = (width * height) as usize;
        let column = |pass: usize, target: usize| -> Vec<Vec4> {
            match out.get(pass) {
                Some(out) => (0..n).map(|i| texel(&out[target], i)).collect(),
                None => vec![Vec4::ZERO; n], // an untextured frame's texture probes
            }
        };
        let position = column(0, 0);
        let entities = self.instance_entities();
        let entity = position
            .iter()
            .map(|p| {
                (p.w >= 0.0)
                    .then(|| entities.get(p.w as usize).copied())
                    .flatten()
            })
            .collect();
        Ok(GBuffer {
            width,
            height,
            entity,
            view_position: position.iter().map(|p| p.truncate()).collect(),
            view_normal: column(0, 1),
            color1: column(1, 0),
            color2: column(1, 1),
            lit0: column(2, 0),
            lit1: column(2, 1),
            texcoord: [column(4, 0), column(5, 0)],
            sample: [column(4, 1), column(5, 1)],
            output: column(3, 0),
            fog: column(3, 1).iter().map(|v| v.x).collect(),
        })
    }
}
