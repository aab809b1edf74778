//! Engine scene -> shared description: what `peer-engine export` writes.
//!
//! Only what both peers can draw is exported; anything else (vertex colours, programs other
//! than the fixed function and lit water, non-perspective cameras, render states the Bevy
//! side cannot mirror) is an error naming the entity, so the two programs never silently
//! draw different scenes.

use anyhow::{bail, Context, Result};
use engine::glam::{Vec3, Vec4};
use engine::{
    Camera, Light, LightKind, Material, Mesh, Projection, RenderStates, Scene, ShaderProgram,
    Transform, WaterWaves,
};
use peer_scene::{
    PeerCamera, PeerLight, PeerLightKind, PeerMaterial, PeerMesh, PeerObject, PeerScene, PeerWave,
};
use std::collections::HashMap;

fn v4(v: Vec4) -> [f32; 4] {
    v.to_array()
}

/// The states the description carries; every other state must be at its default.
fn check_states(states: &RenderStates) -> Result<()> {
    let carried = RenderStates {
        ambient: states.ambient,
        specular_enable: states.specular_enable,
        local_viewer: states.local_viewer,
        normalize_normals: states.normalize_normals,
        lighting_mode: states.lighting_mode,
        ..RenderStates::default()
    };
    if carried != *states {
        bail!("the scene sets render states the description does not carry: {states:?}");
    }
    Ok(())
}

fn camera(scene: &Scene) -> Result<PeerCamera> {
    let c = Camera::active(&scene.world).context("the scene has no camera")?;
    let Projection::Perspective { fov_y, near, far } = c.projection else {
        bail!("the camera is not a perspective camera");
    };
    let world_from_view = c.view_from_world.inverse();
    let eye = c.origin.as_vec3() + world_from_view.transform_point3(Vec3::ZERO);
    Ok(PeerCamera {
        eye: eye.to_array(),
        forward: world_from_view
            .transform_vector3(Vec3::Z)
            .normalize()
            .to_array(),
        up: world_from_view
            .transform_vector3(Vec3::Y)
            .normalize()
            .to_array(),
        fov_y,
        near,
        far,
    })
}

fn light(l: &Light) -> PeerLight {
    PeerLight {
        kind: match l.kind {
            LightKind::Directional => PeerLightKind::Directional,
            LightKind::Point => PeerLightKind::Point,
            LightKind::Spot => PeerLightKind::Spot,
        },
        diffuse: v4(l.diffuse),
        specular: v4(l.specular),
        ambient: v4(l.ambient),
        position: l.position.to_array(),
        direction: l.direction.to_array(),
        range: l.range,
        attenuation: [l.attenuation0, l.attenuation1, l.attenuation2],
        theta: l.theta,
        phi: l.phi,
        falloff: l.falloff,
    }
}

fn mesh(name: String, m: &Mesh) -> Result<PeerMesh> {
    if (m.has_color1 || m.has_color2) && !m.vertices.is_empty() {
        bail!("mesh {name} has vertex colours, which the description does not carry");
    }
    Ok(PeerMesh {
        name,
        positions: m.vertices.iter().map(|v| v.position.to_array()).collect(),
        normals: m.vertices.iter().map(|v| v.normal.to_array()).collect(),
        indices: m.indices.clone(),
    })
}

/// The waves at the scene's instant (amplitude and phase evaluated in f64, as the engine's
/// extract does).
fn waves(w: &WaterWaves, time: f64) -> Vec<PeerWave> {
    w.sources
        .iter()
        .map(|s| PeerWave {
            position: s.position.to_array(),
            amplitude: s.amplitude_at(time) as f32,
            wavenumber: s.wavenumber,
            phase: s.phase_at(time) as f32,
            spatial_damping: s.spatial_damping,
        })
        .collect()
}

/// Describes `scene` (its active camera, every drawn entity and light) as `name`.
pub fn describe(name: &str, scene: &Scene) -> Result<PeerScene> {
    check_states(&scene.states)?;
    let mut meshes = Vec::new();
    let mut mesh_index: HashMap<u64, usize> = HashMap::new();
    let mut objects = Vec::new();
    let mut query = scene.world.query::<(
        engine::hecs::Entity,
        &Mesh,
        Option<&Transform>,
        Option<&Material>,
        Option<&ShaderProgram>,
        Option<&WaterWaves>,
    )>();
    let mut rows: Vec<_> = query.iter().collect();
    rows.sort_by_key(|r| r.0.id());
    let mut textured = scene
        .world
        .query::<(engine::hecs::Entity, &engine::Textures)>();
    if let Some((e, _)) = textured.iter().next() {
        bail!("entity {e:?} is textured: the shared description has no textures yet");
    }
    for (entity, m, transform, material, program, water) in rows {
        let water = match program {
            None | Some(&ShaderProgram::FIXED_FUNCTION) => None,
            Some(&ShaderProgram::WATER) => Some(waves(
                water.with_context(|| format!("water entity {entity:?} has no WaterWaves"))?,
                scene.time.seconds,
            )),
            Some(p) => bail!("entity {entity:?}: program {p:?} has no peer equivalent"),
        };
        let next = meshes.len();
        let index = *mesh_index.entry(m.id()).or_insert(next);
        if index == next {
            meshes.push(mesh(format!("mesh{next}"), m)?);
        }
        let material = material.copied().unwrap_or_default();
        objects.push(PeerObject {
            mesh: index,
            world: transform
                .copied()
                .unwrap_or_default()
                .world_from_object
                .to_cols_array(),
            material: PeerMaterial {
                diffuse: v4(material.diffuse),
                ambient: v4(material.ambient),
                specular: v4(material.specular),
                emissive: v4(material.emissive),
                power: material.power,
            },
            water,
        });
    }
    let mut lights: Vec<(u32, PeerLight)> = scene
        .world
        .query::<(engine::hecs::Entity, &Light)>()
        .iter()
        .map(|(e, l)| (e.id(), light(l)))
        .collect();
    lights.sort_by_key(|(id, _)| *id);
    let s = scene.states;
    let out = PeerScene {
        name: name.to_string(),
        clear_color: v4(scene.clear_color),
        ambient: v4(s.ambient),
        specular_enable: s.specular_enable,
        local_viewer: s.local_viewer,
        normalize_normals: s.normalize_normals,
        camera: camera(scene)?,
        meshes,
        objects,
        lights: lights.into_iter().map(|(_, l)| l).collect(),
    };
    out.check().map_err(anyhow::Error::msg)?;
    Ok(out)
}
