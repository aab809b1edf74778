//! vs_1_1 programs in the f64 raster: each vertex run through the f64 interpreter
//! (`engine::reference::vs_interp`) with the inputs, constants and bindings the WGSL
//! translation (`engine::vs_asm::wgsl`) gives it.

use engine::glam::{DMat4, DVec4};
use engine::reference::vs_interp;
use engine::vs_asm::bindings::BoundValues;
use engine::vs_asm::{Usage, VsAsm};
use engine::{Mesh, Scene, ShaderConstants};

use crate::raster::Shading;

/// The value of input `v{k}` for vertex `i` of `mesh` (wgsl.rs's `input_expr`).
fn input(asm: &VsAsm, mesh: &Mesh, i: usize, k: u16) -> [f64; 4] {
    let v = &mesh.vertices[i];
    let w1 = |a: [f32; 3]| [a[0], a[1], a[2], 1.0].map(f64::from);
    match asm.program.input_usage(k) {
        Some((Usage::Position, 0)) => w1(v.position.to_array()),
        Some((Usage::Normal, 0)) => w1(v.normal.to_array()),
        Some((Usage::Color, 0)) if mesh.has_color1 => v.color1.as_dvec4().to_array(),
        Some((Usage::Color, 0)) => [1.0; 4],
        Some((Usage::Color, 1)) if mesh.has_color2 => v.color2.as_dvec4().to_array(),
        Some((Usage::Color, 1)) => [0.0; 4],
        Some((Usage::Texcoord, 0)) => [v.texcoord.x, v.texcoord.y, 0.0, 1.0].map(f64::from),
        Some((Usage::Texcoord, n)) => mesh
            .texcoord_sets
            .get(n as usize - 1)
            .map_or([0.0, 0.0, 0.0, 1.0], |s| s.read(i).as_dvec4().to_array()),
        _ => [0.0, 0.0, 0.0, 1.0],
    }
}

/// A vertex shader's outputs past its position and colours, per vertex.
pub(crate) struct AsmVaryings {
    /// oT0..oT7 as written.
    pub tex: Vec<[DVec4; 8]>,
    /// oFog as written (0 when unwritten).
    pub fog: Vec<f64>,
    /// oPts as written (D3DRS_POINTSIZE when unwritten), before the clamp.
    pub point_size: Vec<f64>,
}

/// The clip positions, colours (oD0, oD1, saturated) and other outputs of `entity`'s
/// `mesh` drawn by `asm` with `clip_from_object`, `world` and `view_from_world` (its
/// constants as `VsAsm::constant_file` resolves them).
pub(crate) fn asm_inputs(
    scene: &Scene,
    entity: engine::hecs::Entity,
    asm: &VsAsm,
    mesh: &Mesh,
    (clip_from_object, world, view_from_world): (&DMat4, &DMat4, &DMat4),
) -> (Vec<DVec4>, Shading, AsmVaryings) {
    let values =
        BoundValues::of_entity(scene, entity, view_from_world, (*clip_from_object, *world));
    let constants = scene.world.get::<&ShaderConstants>(entity).ok();
    let c = asm.constant_file(constants.as_deref(), &values);
    let n = mesh.vertices.len();
    let mut clip = Vec::with_capacity(n);
    let mut lit = Vec::with_capacity(n);
    let mut varyings = AsmVaryings {
        tex: Vec::with_capacity(n),
        fog: Vec::with_capacity(n),
        point_size: Vec::with_capacity(n),
    };
    let writes_pts = asm.program.writes(engine::vs_asm::RegFile::PointSize, 0);
    for i in 0..n {
        let v = std::array::from_fn(|k| input(asm, mesh, i, k as u16));
        let out = vs_interp::run_with_constants(&asm.program, &v, &c);
        clip.push(DVec4::from_array(out.pos));
        lit.push((
            DVec4::from_array(out.color[0]),
            DVec4::from_array(out.color[1]),
        ));
        varyings.tex.push(out.tex.map(DVec4::from_array));
        varyings.fog.push(out.fog);
        varyings.point_size.push(match writes_pts {
            true => out.point_size,
            false => f64::from(scene.states.points.size),
        });
    }
    (clip, Shading::PerVertex(lit), varyings)
}
