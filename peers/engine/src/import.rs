//! Shared description -> engine scene: what `peer-engine run` draws.

use anyhow::Result;
use engine::glam::{Mat4, Vec2, Vec3, Vec4};
use engine::{
    Camera, Light, LightKind, Material, Mesh, MeshData, Scene, ShaderProgram, SinCos, Transform,
    Vertex, WaterWaves, WaveSource,
};
use peer_scene::{PeerLightKind, PeerScene};

fn mesh(m: &peer_scene::PeerMesh) -> Mesh {
    let vertices = m
        .positions
        .iter()
        .zip(&m.normals)
        .map(|(p, n)| Vertex::new(Vec3::from_array(*p), Vec3::from_array(*n)))
        .collect();
    Mesh::new(MeshData::new(vertices, m.indices.clone(), false, false))
}

fn light(l: &peer_scene::PeerLight) -> Light {
    Light {
        kind: match l.kind {
            PeerLightKind::Directional => LightKind::Directional,
            PeerLightKind::Point => LightKind::Point,
            PeerLightKind::Spot => LightKind::Spot,
        },
        diffuse: Vec4::from_array(l.diffuse),
        specular: Vec4::from_array(l.specular),
        ambient: Vec4::from_array(l.ambient),
        position: Vec3::from_array(l.position),
        direction: Vec3::from_array(l.direction),
        range: l.range,
        attenuation0: l.attenuation[0],
        attenuation1: l.attenuation[1],
        attenuation2: l.attenuation[2],
        theta: l.theta,
        phi: l.phi,
        falloff: l.falloff,
        casts_shadows: false,
    }
}

/// Water the way the game draws it: its waves frozen at the described instant (time 0, no
/// travel or decay), the range-reduced sin/cos the game uses.
fn water(waves: &[peer_scene::PeerWave]) -> WaterWaves {
    let mut out = WaterWaves::default();
    for w in waves {
        out.add(WaveSource {
            position: Vec2::from_array(w.position),
            amplitude: w.amplitude,
            wavenumber: w.wavenumber,
            angular_frequency: 0.0,
            phase: w.phase,
            spatial_damping: w.spatial_damping,
            temporal_damping: 0.0,
            start_time: 0.0,
        });
    }
    out
}

/// Builds the engine scene a description describes (time 0).
pub fn build(d: &PeerScene) -> Result<Scene> {
    let mut scene = Scene::new();
    scene.clear_color = Vec4::from_array(d.clear_color);
    let s = &mut scene.states;
    s.ambient = Vec4::from_array(d.ambient);
    s.specular_enable = d.specular_enable;
    s.local_viewer = d.local_viewer;
    s.normalize_normals = d.normalize_normals;
    let c = &d.camera;
    let eye = Vec3::from_array(c.eye);
    scene.world.spawn((Camera::try_look_at(
        eye,
        eye + Vec3::from_array(c.forward),
        Vec3::from_array(c.up),
        engine::Projection::Perspective {
            fov_y: c.fov_y,
            near: c.near,
            far: c.far,
        },
    )
    .map_err(|e| anyhow::anyhow!("camera: {e}"))?,));
    let meshes: Vec<Mesh> = d.meshes.iter().map(mesh).collect();
    for o in &d.objects {
        let m = &o.material;
        let components = (
            meshes[o.mesh].clone(),
            Transform {
                world_from_object: Mat4::from_cols_array(&o.world),
            },
            Material {
                diffuse: Vec4::from_array(m.diffuse),
                ambient: Vec4::from_array(m.ambient),
                specular: Vec4::from_array(m.specular),
                emissive: Vec4::from_array(m.emissive),
                power: m.power,
            },
        );
        match &o.water {
            None => {
                scene.world.spawn(components);
            }
            Some(waves) => {
                let e = scene.world.spawn(components);
                scene.world.insert(
                    e,
                    (ShaderProgram::WATER, SinCos::RangeReduced, water(waves)),
                )?;
            }
        }
    }
    for l in &d.lights {
        scene.world.spawn((light(l),));
    }
    Ok(scene)
}
