//! Shared description -> Bevy entities.
//!
//! The description is left-handed (D3D9's); Bevy is right-handed. Every position and
//! direction is mirrored in z (`peer_scene::mirror_z`), world matrices become `S * W * S`
//! with `S = diag(1, 1, -1, 1)`, and each triangle's winding is reversed: the picture is the
//! same, front faces stay front faces.
//!
//! D3D9's light model has no physical units; Bevy's has. The mapping below makes a D3D9
//! colour of 1 reach the same order of radiance in Bevy (camera exposure fixed at 1): a
//! directional light's illuminance is `pi` (Lambert's 1/pi cancels), a point or spot light's
//! luminous intensity matches D3D9's attenuation at a third of its range, spot cone angles
//! halve (D3D9's theta and phi are full angles), the material's specular power maps to a
//! roughness. The comparison is of work (same meshes, lights, resolution, one view), not of
//! pictures.

use std::f32::consts::PI;

use bevy::asset::RenderAssetUsages;
use bevy::camera::RenderTarget;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use bevy::render::view::Msaa;

use peer_scene::{mirror_z, PeerLight, PeerLightKind, PeerMaterial, PeerMesh, PeerScene};

use crate::water::{Water, WaterMaterial};

fn v3(v: [f32; 3]) -> Vec3 {
    Vec3::from_array(mirror_z(v))
}

fn rgb(c: [f32; 4]) -> LinearRgba {
    LinearRgba::rgb(c[0], c[1], c[2])
}

fn mesh(m: &PeerMesh) -> Mesh {
    let positions: Vec<[f32; 3]> = m.positions.iter().map(|&p| mirror_z(p)).collect();
    let normals: Vec<[f32; 3]> = m.normals.iter().map(|&n| mirror_z(n)).collect();
    let indices: Vec<u32> = m
        .indices
        .chunks_exact(3)
        .flat_map(|t| [t[0], t[2], t[1]])
        .collect();
    Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::RENDER_WORLD,
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
    .with_inserted_indices(Indices::U32(indices))
}

fn material(m: &PeerMaterial, specular: bool) -> StandardMaterial {
    let spec = (m.specular[0] + m.specular[1] + m.specular[2]) / 3.0;
    StandardMaterial {
        base_color: Color::LinearRgba(rgb(m.diffuse)),
        emissive: rgb(m.emissive),
        // Blinn-Phong exponent n ~ roughness: alpha^2 = 2 / (n + 2), roughness = sqrt(alpha)
        perceptual_roughness: (2.0 / (m.power.max(0.0) + 2.0))
            .sqrt()
            .sqrt()
            .clamp(0.089, 1.0),
        metallic: 0.0,
        reflectance: if specular { spec.clamp(0.0, 1.0) } else { 0.0 },
        ..default()
    }
}

/// D3D9's attenuation at a third of the range, times that distance squared: the Bevy
/// intensity whose inverse-square falloff agrees there.
fn intensity_at_third(l: &PeerLight) -> f32 {
    let d = (l.range / 3.0).max(1e-3);
    let [a0, a1, a2] = l.attenuation;
    let att = a0 + a1 * d + a2 * d * d;
    let candela = PI * d * d / att.max(1e-6);
    4.0 * PI * candela
}

fn spawn_light(commands: &mut Commands, l: &PeerLight) {
    let color = Color::LinearRgba(rgb(l.diffuse));
    let at = v3(l.position);
    let dir = v3(l.direction).normalize_or(Vec3::NEG_Y);
    let up = if dir.abs().y > 0.99 { Vec3::Z } else { Vec3::Y };
    match l.kind {
        PeerLightKind::Directional => {
            commands.spawn((
                DirectionalLight {
                    color,
                    illuminance: PI,
                    shadow_maps_enabled: false,
                    ..default()
                },
                Transform::default().looking_to(dir, up),
            ));
        }
        PeerLightKind::Point => {
            commands.spawn((
                PointLight {
                    color,
                    intensity: intensity_at_third(l),
                    range: l.range,
                    radius: 0.0,
                    shadow_maps_enabled: false,
                    ..default()
                },
                Transform::from_translation(at),
            ));
        }
        PeerLightKind::Spot => {
            commands.spawn((
                SpotLight {
                    color,
                    intensity: intensity_at_third(l),
                    range: l.range,
                    radius: 0.0,
                    shadow_maps_enabled: false,
                    inner_angle: (l.theta * 0.5).min(l.phi * 0.5),
                    outer_angle: l.phi * 0.5,
                    ..default()
                },
                Transform::from_translation(at).looking_to(dir, up),
            ));
        }
    }
}

/// The handles the description's entities need.
pub struct Stores<'a> {
    /// Meshes.
    pub meshes: &'a mut Assets<Mesh>,
    /// Standard materials.
    pub materials: &'a mut Assets<StandardMaterial>,
    /// Water materials.
    pub water: &'a mut Assets<WaterMaterial>,
}

/// Spawns the description's camera (rendering into `target`), objects and lights.
pub fn spawn(commands: &mut Commands, d: &PeerScene, stores: Stores<'_>, target: Handle<Image>) {
    let c = &d.camera;
    commands.spawn((
        Camera3d::default(),
        Camera {
            clear_color: ClearColorConfig::Custom(Color::LinearRgba(rgb(d.clear_color))),
            ..default()
        },
        RenderTarget::Image(target.into()),
        Projection::Perspective(PerspectiveProjection {
            fov: c.fov_y,
            near: c.near,
            far: c.far,
            ..default()
        }),
        Transform::from_translation(v3(c.eye)).looking_to(v3(c.forward), v3(c.up)),
        Msaa::Off,
        Tonemapping::None,
        DebandDither::Disabled,
        // exposure 1: ev100 = -log2(1.2)
        bevy::camera::Exposure {
            ev100: -(1.2f32).log2(),
        },
    ));
    commands.insert_resource(GlobalAmbientLight {
        color: Color::LinearRgba(rgb(d.ambient)),
        brightness: 1.0,
        affects_lightmapped_meshes: true,
    });
    let meshes: Vec<Handle<Mesh>> = d
        .meshes
        .iter()
        .map(|m| stores.meshes.add(mesh(m)))
        .collect();
    // one material asset per distinct material, as a Bevy user would share them
    let mut shared: Vec<(PeerMaterial, Handle<StandardMaterial>)> = Vec::new();
    let s = Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0));
    for o in &d.objects {
        let world = Transform::from_matrix(s * Mat4::from_cols_array(&o.world) * s);
        let mesh = Mesh3d(meshes[o.mesh].clone());
        if let Some(waves) = &o.water {
            let m = stores.water.add(WaterMaterial {
                base: material(&o.material, d.specular_enable),
                extension: Water::new(waves),
            });
            commands.spawn((mesh, MeshMaterial3d(m), world));
            continue;
        }
        let handle = match shared.iter().find(|(m, _)| *m == o.material) {
            Some((_, h)) => h.clone(),
            None => {
                let h = stores
                    .materials
                    .add(material(&o.material, d.specular_enable));
                shared.push((o.material, h.clone()));
                h
            }
        };
        commands.spawn((mesh, MeshMaterial3d(handle), world));
    }
    for l in &d.lights {
        spawn_light(commands, l);
    }
}
