//! The f64 reference of shadowing (`crate::shadow`): a surface point is shadowed for a
//! light when the segment from it to the light (a spot light's position; for a directional
//! light, a ray against its direction) hits a caster's triangle. Casters are the meshes
//! with `ShadowFlags::casts_shadow` (their own triangles as stored, world space; vertex
//! programs that displace them, water and assembly, are not modelled here).

use glam::{DMat4, DVec3};

use crate::light::{Light, LightKind};
use crate::mesh::Mesh;
use crate::scene::Scene;
use crate::shadow::ShadowFlags;
use crate::transform::Transform;

/// A world-space triangle (f64).
pub type Triangle = [DVec3; 3];

/// Every caster triangle of `scene` in world space (entities with a `Mesh` whose
/// `ShadowFlags` cast; pre-transformed and point meshes do not).
pub fn caster_triangles(scene: &Scene) -> Vec<Triangle> {
    let mut out = Vec::new();
    let mut q = scene
        .world
        .query::<(&Mesh, Option<&Transform>, Option<&ShadowFlags>)>();
    for (mesh, t, f) in q.iter() {
        if !f.copied().unwrap_or_default().casts_shadow || mesh.pretransformed || mesh.points {
            continue;
        }
        let m = t.map_or(DMat4::IDENTITY, |t| t.world_from_object.as_dmat4());
        let p = |i: u32| {
            mesh.vertices
                .get(i as usize)
                .map(|v| m.project_point3(v.position.as_dvec3()))
        };
        for tri in mesh.indices.chunks_exact(3) {
            if let (Some(a), Some(b), Some(c)) = (p(tri[0]), p(tri[1]), p(tri[2])) {
                out.push([a, b, c]);
            }
        }
    }
    out
}

/// Where the segment `origin + t dir`, `t` in (`t_min`, `t_max`), first crosses `tri`
/// (Moller-Trumbore, either face), if it does.
pub fn hit(origin: DVec3, dir: DVec3, (t_min, t_max): (f64, f64), tri: &Triangle) -> Option<f64> {
    let e1 = tri[1] - tri[0];
    let e2 = tri[2] - tri[0];
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - tri[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > t_min && t < t_max).then_some(t)
}

/// The reference shadow factor (0 shadowed, 1 lit) of world point `p` for `light`: 0 when
/// the segment from `p` (moved `lift` along the light direction, so its own surface does
/// not count) to the light crosses a triangle of `casters`. Point lights are never
/// shadowed (no cube maps).
pub fn shadow_factor(p: DVec3, light: &Light, casters: &[Triangle], lift: f64) -> f64 {
    let (dir, length) = match light.kind {
        LightKind::Point => return 1.0,
        LightKind::Directional => (-light.direction.as_dvec3().normalize(), f64::MAX),
        LightKind::Spot => {
            let to = light.position.as_dvec3() - p;
            let d = to.length();
            if d == 0.0 {
                return 1.0;
            }
            (to / d, d)
        }
    };
    let blocked = casters
        .iter()
        .any(|tri| hit(p, dir, (lift, length), tri).is_some());
    if blocked {
        0.0
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_segment_hits_a_triangle_between_its_ends_only() {
        let tri = [
            DVec3::new(-1.0, 1.0, -1.0),
            DVec3::new(1.0, 1.0, -1.0),
            DVec3::new(0.0, 1.0, 1.0),
        ];
        let up = DVec3::Y;
        assert_eq!(hit(DVec3::ZERO, up, (0.0, 2.0), &tri), Some(1.0));
        assert_eq!(hit(DVec3::ZERO, up, (0.0, 0.5), &tri), None);
        assert_eq!(hit(DVec3::new(5.0, 0.0, 0.0), up, (0.0, 2.0), &tri), None);
        // a directional light straight down: the point below is shadowed, one beside lit
        let light = Light::directional(-DVec3::Y.as_vec3(), glam::Vec4::ONE);
        assert_eq!(shadow_factor(DVec3::ZERO, &light, &[tri], 1e-6), 0.0);
        assert_eq!(
            shadow_factor(DVec3::new(3.0, 0.0, 0.0), &light, &[tri], 1e-6),
            1.0
        );
    }
}
