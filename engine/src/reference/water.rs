//! f64 references of the water programs: Ripple.vsh's vertex outputs, and the lit water's
//! displaced surface (height, normal), as lighting inputs for the CPU raster.

use glam::DVec3;

use crate::mesh::Mesh;
use crate::reference::{lighting, sincos::seed_sincos_f64, EntityInputs};
use crate::scene::Scene;
use crate::water::WaterWaves;

/// Ripple.vsh at grid position (x, z) and `time`, in f64: (height, colour, theta). `exact`
/// uses the true sin/cos instead of the seed's wrapped Taylor series.
pub fn ripple_vertex(x: f64, z: f64, time: f64, exact: bool) -> (f64, f64, f64) {
    let d = (x * x + z * z).sqrt();
    let theta = d * time;
    let (s, c) = if exact {
        (theta.sin(), theta.cos())
    } else {
        seed_sincos_f64(theta)
    };
    (s * 0.05, (1.0 - c) * 0.5, theta)
}

/// The displaced water surface at object-space grid point `p` (y = 0 plane) and `time`:
/// position and unit normal (object space), phases in f64 from the sources' parameters.
/// `exact`: true sin/cos (the ideal surface); else the seed's wrapped Taylor series (what
/// the GPU's default mode computes).
pub fn water_surface(waves: &WaterWaves, time: f64, p: DVec3, exact: bool) -> (DVec3, DVec3) {
    let (mut h, mut gx, mut gz) = (0.0, 0.0, 0.0);
    for s in waves.drawn() {
        let (dx, dz) = (p.x - s.position.x as f64, p.z - s.position.y as f64);
        let d = (dx * dx + dz * dz).sqrt();
        let age = (time - s.start_time).max(0.0);
        let k = s.wavenumber as f64;
        let alpha = s.spatial_damping as f64;
        let envelope = s.amplitude_at(time) * (-alpha * d).exp();
        let arg = k * d - s.angular_frequency as f64 * age + s.phase as f64;
        let (sin, cos) = if exact {
            (arg.sin(), arg.cos())
        } else {
            seed_sincos_f64(arg)
        };
        h += envelope * sin;
        if d > 0.0 {
            let slope = envelope * (k * cos - alpha * sin) / d;
            gx += slope * dx;
            gz += slope * dz;
        }
    }
    (
        DVec3::new(p.x, p.y + h, p.z),
        DVec3::new(-gx, 1.0, -gz).normalize(),
    )
}

/// Lighting inputs of a water entity's displaced vertices (camera space, f64), for the
/// CPU raster and per-vertex reference: the flat mesh with [`water_surface`] applied.
pub fn water_inputs(scene: &Scene, entity: hecs::Entity, exact: bool) -> Option<EntityInputs> {
    let mut inputs = crate::reference::entity_inputs(scene, entity)?;
    let waves = scene.world.get::<&WaterWaves>(entity).ok()?;
    let mesh = scene.world.get::<&Mesh>(entity).ok()?;
    let camera = crate::Camera::active(&scene.world)?;
    let world = scene
        .world
        .get::<&crate::Transform>(entity)
        .map(|t| t.world_from_object)
        .unwrap_or(glam::Mat4::IDENTITY)
        .as_dmat4();
    let view_from_object = camera.view_from_world_f64() * world;
    let normal_from_object = lighting::normal_matrix(&view_from_object);
    for (v, vtx) in inputs.vertices.iter_mut().zip(&mesh.vertices) {
        let (p, n) = water_surface(&waves, scene.time.seconds, vtx.position.as_dvec3(), exact);
        v.position = crate::reference::view_position(&view_from_object, p);
        v.normal = normal_from_object * n;
    }
    Some(inputs)
}
