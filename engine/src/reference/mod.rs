//! The f64 CPU reference of the engine's equations, independent of the GPU path.
//!
//! Independent in its arithmetic (f64, written from the D3D9 documentation and Wine's
//! tests, not from the WGSL), it still shares a few pieces of the engine with the GPU path.
//! A bug there would be in both and cancel out in a GPU-vs-reference test, so each shared
//! piece is checked by a test that does not go through it:
//!
//! | shared piece | what the reference takes from it | checked independently by |
//! |---|---|---|
//! | `Camera::active` | which camera a frame renders from | `camera::tests::the_active_camera_is_the_lowest_id_without_a_render_target` (hand-checked ids) |
//! | `Camera::view_from_world_f64`, `Camera::clip_from_view` | the view and projection | Wine's pixel positions: `wine_conformance::lighting_test_world_matrices`, `test_lighting_matrices`; `camera::tests::look_at_is_unchanged_for_ordinary_input` (bits of `look_at_lh`) |
//! | `render::frame::extract::render_origin` | the f64 origin camera-relative positions use | `water::water_a_million_units_from_the_origin_does_not_jitter` (the exact surface, not the reference's origin) |
//! | `MaterialSource::resolve` | where each material colour comes from | Wine's `test_color_vertex` table (`wine_conformance::test_color_vertex`) |
//! | `WaveSource::amplitude_at`, `phase_at` | a wave's damped amplitude and phase at a time | `water::a_damped_late_wave_has_the_closed_form_height` (the formula written out) |
//! | `fog::linear_scale` | LINEAR fog's 1 / (end - start) | Wine's fog tables (`wine_fog::fog_test_parts_1_to_5`, `test_table_fog_zw_all_rows`) |
//! | `stage_ops::OP_TABLE` | what each texture op computes | Wine's `texop_test` (`wine_texops::texop_test_every_op`) |
//! | `vs_asm::isa`, `ps_asm::isa` (the parsed program) | the instructions the interpreters run | Wine's shader tests (`wine_ps`, `vs_asm` tests with hand-derived outputs) |
//! | the scene loader (`load_scene_file`) | the scene both sides see | `scene_errors` and `scene::tests` (fields round-trip to components built in Rust), the example goldens |
//! | texture decoding (`texture::`) | texels the f64 sampler reads | `texture_formats::bc_textures_sample_the_same_compressed_and_decoded_on_the_cpu` (the GPU's own BC decode) |

pub mod blend;
pub mod combiner;
pub mod cube;
pub mod enclosure;
pub mod fog;
pub mod interval;
pub mod lighting;
pub mod ps_interp;
pub mod sampler;
pub mod shadow;
pub mod sincos;
pub mod texcoord;
pub mod vs_interp;
pub mod water;

use glam::{DMat4, DVec3, DVec4};

use crate::light::Light;
use crate::material::Material;
use crate::mesh::Mesh;
use crate::render_states::RenderStates;
use crate::scene::Scene;
use crate::shader_program::ShaderProgram;
use crate::transform::Transform;

pub use lighting::{light_vertex, RefLight, RefVertex};

/// The lights of a scene in camera space (entity order, as the renderer uploads them).
pub fn scene_lights(scene: &Scene, view_from_world: &DMat4) -> Vec<RefLight> {
    let mut lights: Vec<(hecs::Entity, Light)> = scene
        .world
        .query::<(hecs::Entity, &Light)>()
        .iter()
        .map(|(e, l)| (e, *l))
        .collect();
    lights.sort_by_key(|(e, _)| e.id());
    lights
        .iter()
        .map(|(_, l)| lighting::light_to_view(l, view_from_world))
        .collect()
}

/// Camera-space position as the shader computes it (divided by w unless w is 0).
pub fn view_position(view_from_object: &DMat4, position: DVec3) -> DVec3 {
    let p = *view_from_object * position.extend(1.0);
    if p.w != 0.0 {
        return p.truncate() / p.w;
    }
    p.truncate()
}

/// What the built-in programs see of one entity, in f64.
#[derive(Clone, Debug)]
pub struct EntityInputs {
    /// The entity's program.
    pub program: ShaderProgram,
    /// Its material (D3D9's zero material when absent).
    pub material: Material,
    /// The scene's lights in camera space.
    pub lights: Vec<RefLight>,
    /// Per vertex: camera-space position and normal, colours defaulted when absent.
    pub vertices: Vec<RefVertex>,
}

/// The f64 lighting inputs of every vertex of `entity`'s mesh. `None` if the entity has no
/// mesh or the scene no camera.
pub fn entity_inputs(scene: &Scene, entity: hecs::Entity) -> Option<EntityInputs> {
    let camera = crate::Camera::active(&scene.world)?;
    let view_from_world = camera.view_from_world_f64();
    let lights = scene_lights(scene, &view_from_world);
    let mesh = scene.world.get::<&Mesh>(entity).ok()?;
    let world_from_object = scene
        .world
        .get::<&Transform>(entity)
        .map(|t| t.world_from_object)
        .unwrap_or(glam::Mat4::IDENTITY)
        .as_dmat4();
    let material = scene
        .world
        .get::<&Material>(entity)
        .map(|m| *m)
        .unwrap_or_default();
    let program = scene
        .world
        .get::<&ShaderProgram>(entity)
        .map(|p| *p)
        .unwrap_or_default();
    let view_from_object = view_from_world * world_from_object;
    let normal_from_object = lighting::normal_matrix(&view_from_object);
    let vertices = mesh
        .vertices
        .iter()
        .map(|vtx| RefVertex {
            position: view_position(&view_from_object, vtx.position.as_dvec3()),
            normal: normal_from_object * vtx.normal.as_dvec3(),
            color1: if mesh.has_color1 {
                vtx.color1.as_dvec4()
            } else {
                DVec4::ONE
            },
            color2: if mesh.has_color2 {
                vtx.color2.as_dvec4()
            } else {
                DVec4::ZERO
            },
            has_color1: mesh.has_color1,
            has_color2: mesh.has_color2,
        })
        .collect();
    Some(EntityInputs {
        program,
        material,
        lights,
        vertices,
    })
}

/// Vertex outputs (colour0, colour1) of every vertex of `entity`'s mesh in f64, for the
/// built-in programs (fixed function: D3D9 lighting, also under a pixel shader; unlit: colour1 or material diffuse,
/// colour1 output 0). `None` if the entity has no mesh, the scene no camera, or the
/// entity uses a custom program (which has no reference here).
pub fn light_entity(scene: &Scene, entity: hecs::Entity) -> Option<Vec<(DVec4, DVec4)>> {
    let inputs = entity_inputs(scene, entity)?;
    if inputs.program == ShaderProgram::UNLIT {
        let diffuse = inputs.material.diffuse.as_dvec4();
        let colour = |v: &RefVertex| {
            let c = if v.has_color1 { v.color1 } else { diffuse };
            (lighting::saturate(c), DVec4::ZERO)
        };
        return Some(inputs.vertices.iter().map(colour).collect());
    }
    if !fixed_function_vertex(scene, inputs.program) {
        return None;
    }
    Some(
        inputs
            .vertices
            .iter()
            .map(|v| light_vertex(v, &inputs.material, &scene.states, &inputs.lights))
            .collect(),
    )
}

/// Per-pixel lighting of one fragment (shader: `lit_pixel`): the interpolated inputs with
/// the normal renormalised to the interpolated length `normal_length`.
pub fn light_pixel(
    inputs: &EntityInputs,
    states: &RenderStates,
    interpolated: &RefVertex,
    normal_length: f64,
) -> (DVec4, DVec4) {
    let pixel = RefVertex {
        normal: lighting::pixel_normal(interpolated.normal, normal_length),
        ..*interpolated
    };
    light_vertex(&pixel, &inputs.material, states, &inputs.lights)
}

/// The default texture stages' pixel colour from the two interpolated vertex colours:
/// rgb = saturate(colour0 + colour1 when SPECULARENABLE), alpha = colour0's.
pub fn pixel_color(color0: DVec4, color1: DVec4, specular_enable: bool) -> DVec4 {
    let rgb = if specular_enable {
        color0.truncate() + color1.truncate()
    } else {
        color0.truncate()
    };
    lighting::saturate(rgb.extend(color0.w))
}

/// D3D9's default texture stages with a texel at stage 0, in f64 (WGSL:
/// `texture_stages_modulated`): COLOROP MODULATE(TEXTURE, CURRENT) on the saturated
/// diffuse, ALPHAOP SELECTARG1(TEXTURE), the stage saturated, then colour1 added
/// (SPECULARENABLE) and saturated.
pub fn textured_pixel_color(
    color0: DVec4,
    color1: DVec4,
    texel: DVec4,
    specular_enable: bool,
) -> DVec4 {
    let c0 = color0.truncate().clamp(glam::DVec3::ZERO, glam::DVec3::ONE);
    let stage0 = lighting::saturate((c0 * texel.truncate()).extend(texel.w));
    pixel_color(stage0, color1, specular_enable)
}

/// The matrices of `entity` on the GPU path, for sizing its f32 error
/// ([`enclosure::vertex_error`]). `None` without a camera.
pub fn gpu_matrices(scene: &Scene, entity: hecs::Entity) -> Option<enclosure::GpuMatrices> {
    let camera = crate::Camera::active(&scene.world)?;
    let view = camera.view_from_world_f64();
    let world32 = scene
        .world
        .get::<&Transform>(entity)
        .map(|t| t.world_from_object)
        .unwrap_or(glam::Mat4::IDENTITY);
    let world = world32.as_dmat4();
    let Some(origin) = crate::render::frame::extract::render_origin(&camera) else {
        // Camera-space instances: the CPU multiplies the f32 view and world matrices.
        let instance = (view.as_mat4() * world32).as_dmat4();
        return Some(enclosure::GpuMatrices {
            view,
            world,
            frame_view: DMat4::IDENTITY,
            instance,
        });
    };
    let frame_view = (view * DMat4::from_translation(origin))
        .as_mat4()
        .as_dmat4();
    let instance = if origin == DVec3::ZERO {
        world
    } else {
        (DMat4::from_translation(-origin) * world)
            .as_mat4()
            .as_dmat4()
    };
    Some(enclosure::GpuMatrices {
        view: frame_view,
        world: instance,
        frame_view,
        instance,
    })
}

/// For each vertex of `entity`'s mesh (fixed-function program), the f64 reference's
/// outputs and their [`enclosure::Enclosure`]: every value an f32 GPU may output. `None`
/// as [`light_entity`], or for any other program.
pub fn enclose_entity(
    scene: &Scene,
    entity: hecs::Entity,
) -> Option<Vec<((DVec4, DVec4), enclosure::Enclosure)>> {
    let inputs = entity_inputs(scene, entity)?;
    if inputs.program != ShaderProgram::FIXED_FUNCTION {
        return None;
    }
    let matrices = gpu_matrices(scene, entity)?;
    let mesh = scene.world.get::<&Mesh>(entity).ok()?;
    let out = inputs
        .vertices
        .iter()
        .zip(&mesh.vertices)
        .map(|(v, m)| {
            let error = enclosure::vertex_error(
                &matrices,
                m.position.as_dvec3(),
                m.normal.as_dvec3(),
                v.normal,
            );
            let value = light_vertex(v, &inputs.material, &scene.states, &inputs.lights);
            let e = enclosure::enclose_vertex(
                v,
                &error,
                &inputs.material,
                &scene.states,
                &inputs.lights,
            );
            (value, e)
        })
        .collect();
    Some(out)
}

/// Whether `program` runs D3D9's fixed-function vertex stage: the built-in program, or a
/// pixel shader registered without a vertex shader (`ProgramLibrary::register_assembly`).
pub fn fixed_function_vertex(scene: &Scene, program: ShaderProgram) -> bool {
    program == ShaderProgram::FIXED_FUNCTION
        || scene.programs.get(program.0).is_some_and(|p| {
            p.pixel_asm.is_some() && p.vertex_asm.is_none() && p.kind == crate::ProgramKind::Lit
        })
}
