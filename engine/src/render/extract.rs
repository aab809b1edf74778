//! Extract: a system over the world that gathers what one frame draws into plain data.

use std::sync::Arc;

use glam::{Mat3, Mat4, Vec4};

use crate::camera::Camera;
use crate::error::RenderError;
use crate::light::{Light, LightKind};
use crate::material::Material;
use crate::mesh::{Mesh, MeshData};
use crate::render::raw::*;
use crate::render_states::RenderStates;
use crate::scene::Scene;
use crate::shader_program::ShaderProgram;
use crate::transform::Transform;

/// One drawable, ready for upload.
pub struct ExtractedDraw {
    /// The entity it came from.
    pub entity: hecs::Entity,
    /// Shared mesh data.
    pub mesh: Arc<MeshData>,
    /// Which program draws it.
    pub program: ShaderProgram,
    /// Its uniform block.
    pub raw: DrawRaw,
}

/// Everything one frame needs, detached from the world.
pub struct ExtractedFrame {
    /// Frame uniform block.
    pub frame: FrameRaw,
    /// Lights in camera space.
    pub lights: Vec<LightRaw>,
    /// Drawables, in entity order.
    pub draws: Vec<ExtractedDraw>,
    /// Render states.
    pub states: RenderStates,
    /// Clear colour.
    pub clear_color: Vec4,
}

/// The active camera: the `Camera` entity with the lowest id.
pub fn active_camera(world: &hecs::World) -> Option<Camera> {
    let mut cams: Vec<(hecs::Entity, Camera)> = world
        .query::<(hecs::Entity, &Camera)>()
        .iter()
        .map(|(e, c)| (e, *c))
        .collect();
    cams.sort_by_key(|(e, _)| e.id());
    cams.first().map(|(_, c)| *c)
}

/// Normal matrix: upper 3x3 of the inverse transpose of the full 4x4 `view_from_object`.
/// A singular matrix is used unchanged (as Wine does), so normals never become NaN.
pub fn normal_matrix(view_from_object: &Mat4) -> Mat3 {
    let det = view_from_object.determinant();
    if det != 0.0 && det.is_finite() {
        let inv_t = view_from_object.inverse().transpose();
        if inv_t.is_finite() {
            return Mat3::from_mat4(inv_t);
        }
    }
    Mat3::from_mat4(*view_from_object)
}

/// Camera-space GPU form of a light.
pub fn light_to_raw(light: &Light, view_from_world: &Mat4) -> LightRaw {
    let position = *view_from_world * light.position.extend(1.0);
    let direction = view_from_world
        .transform_vector3(light.direction)
        .normalize_or_zero();
    LightRaw {
        diffuse: light.diffuse.to_array(),
        specular: light.specular.to_array(),
        ambient: light.ambient.to_array(),
        position: position.to_array(),
        direction: direction.extend(0.0).to_array(),
        range: light.range,
        falloff: light.falloff,
        att0: light.attenuation0,
        att1: light.attenuation1,
        att2: light.attenuation2,
        cos_half_theta: (light.theta * 0.5).cos(),
        cos_half_phi: (light.phi * 0.5).cos(),
        kind: match light.kind {
            LightKind::Point => 1,
            LightKind::Spot => 2,
            LightKind::Directional => 3,
        },
    }
}

fn mat(m: &Mat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d()
}

/// Packs the effective material sources of a mesh under the given states.
pub fn packed_sources(states: &RenderStates, has_color1: bool, has_color2: bool) -> u32 {
    let r = |s: crate::material::MaterialSource| {
        s.resolve(states.color_vertex, has_color1, has_color2)
            .index()
    };
    r(states.diffuse_source)
        | (r(states.specular_source) << 2)
        | (r(states.ambient_source) << 4)
        | (r(states.emissive_source) << 6)
}

/// Extracts the frame for a `width x height` target. Entities need `Mesh`; `Transform`
/// defaults to identity, `Material` to D3D9's zero material, `ShaderProgram` to fixed function.
pub fn extract(
    scene: &Scene,
    width: u32,
    height: u32,
    pixel_center_fixup: bool,
) -> Result<ExtractedFrame, RenderError> {
    let camera = active_camera(&scene.world).ok_or(RenderError::NoCamera)?;
    let view_from_world = camera.view_from_world;
    let clip_from_view = camera.clip_from_view(width as f32 / height as f32);
    let states = scene.states;

    let mut lights: Vec<(hecs::Entity, LightRaw)> = scene
        .world
        .query::<(hecs::Entity, &Light)>()
        .iter()
        .map(|(e, l)| (e, light_to_raw(l, &view_from_world)))
        .collect();
    lights.sort_by_key(|(e, _)| e.id());

    let mut draws = Vec::new();
    let mut query = scene.world.query::<(
        hecs::Entity,
        &Mesh,
        Option<&Transform>,
        Option<&Material>,
        Option<&ShaderProgram>,
    )>();
    for (entity, mesh, transform, material, program) in query.iter() {
        let world_from_object = transform.copied().unwrap_or_default().world_from_object;
        let material = material.copied().unwrap_or_default();
        let view_from_object = view_from_world * world_from_object;
        let normal = Mat4::from_mat3(normal_matrix(&view_from_object));
        let flags = if mesh.has_color1 { HAS_COLOR1 } else { 0 }
            | if mesh.has_color2 { HAS_COLOR2 } else { 0 };
        draws.push(ExtractedDraw {
            entity,
            mesh: mesh.0.clone(),
            program: program.copied().unwrap_or_default(),
            raw: DrawRaw {
                clip_from_object: mat(&(clip_from_view * view_from_object)),
                view_from_object: mat(&view_from_object),
                normal_from_object: mat(&normal),
                diffuse: material.diffuse.to_array(),
                ambient: material.ambient.to_array(),
                specular: material.specular.to_array(),
                emissive: material.emissive.to_array(),
                power: material.power,
                flags,
                sources: packed_sources(&states, mesh.has_color1, mesh.has_color2),
                id: 0,
            },
        });
    }
    draws.sort_by_key(|d| d.entity.id());
    for (i, d) in draws.iter_mut().enumerate() {
        d.raw.id = i as u32;
    }

    let flags = [
        (states.lighting, STATE_LIGHTING),
        (states.specular_enable, STATE_SPECULAR_ENABLE),
        (states.local_viewer, STATE_LOCAL_VIEWER),
        (states.normalize_normals, STATE_NORMALIZE_NORMALS),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .fold(0, |acc, (_, bit)| acc | bit);
    Ok(ExtractedFrame {
        frame: FrameRaw {
            global_ambient: states.ambient.to_array(),
            viewport: [
                width as f32,
                height as f32,
                1.0 / width as f32,
                1.0 / height as f32,
            ],
            light_count: lights.len() as u32,
            flags,
            pixel_center_fixup: pixel_center_fixup as u32,
            _pad: 0,
        },
        lights: lights.into_iter().map(|(_, l)| l).collect(),
        draws,
        states,
        clear_color: scene.clear_color,
    })
}
