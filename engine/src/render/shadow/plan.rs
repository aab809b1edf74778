//! Which lights get a shadow map this frame and from where (CPU, f64): each casting spot or
//! directional light that reaches a receiver the main camera sees gets a light camera; a
//! directional light's orthographic map is fitted to those receivers, its extent quantised
//! and its centre and depth range snapped to whole texels in a light space fixed by the
//! light's direction, so a moving camera does not make the shadow shimmer: while the
//! extent keeps its step (of 2^(1/4)), every stored and compared depth is the same; when
//! the visible receivers' bounds cross a step, the map's resolution changes once (a pop,
//! not a crawl).

use glam::{DMat4, DVec3, DVec4, Mat4, Vec3};

use crate::camera::{Camera, Projection};
use crate::light::{Light, LightKind};
use crate::mesh::Mesh;
use crate::render::frame::raw::ShadowRaw;
use crate::scene::Scene;
use crate::shadow::{ShadowFlags, ShadowSettings, MAX_SPOT_SHADOW_ANGLE};
use crate::transform::Transform;

/// A world-space bounding sphere (f64).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre, world units.
    pub centre: DVec3,
    /// Radius, world units.
    pub radius: f64,
}

/// One light's planned shadow map: its camera and the block the receivers read (layer 0
/// until the pass is kept).
#[derive(Clone, Copy, Debug)]
pub struct PlannedShadow {
    /// The light's entity.
    pub light: hecs::Entity,
    /// The camera the depth pass draws from (square target).
    pub camera: Camera,
    /// The receivers' block (`clip_from_view` from the main camera space).
    pub raw: ShadowRaw,
}

/// The bounds of a spot light's near plane as shares of its range (the plane itself sits at
/// 0.9 of the distance to the nearest caster's bounds; the farther, the finer the depth
/// precision). A caster nearer the light than 0.2 % of its range casts nothing: a nearer
/// plane would spend the map's depth precision (and the constant depth bias, in map depth
/// units) on it.
pub const SPOT_NEAR_SHARE: (f64, f64) = (0.002, 0.5);

/// The steps an orthographic map's half extent is rounded up to: powers of 2^(1/4).
const EXTENT_STEPS_PER_OCTAVE: f64 = 4.0;

/// Every entity's world bounding sphere with its effective flags (f64; meshes without
/// vertices and screen-space meshes skip): only a lit program (lighting on) receives, and
/// point sprites do not cast.
pub fn spheres(scene: &Scene) -> Vec<(Sphere, ShadowFlags)> {
    let mut q = scene.world.query::<(
        &Mesh,
        Option<&Transform>,
        Option<&ShadowFlags>,
        Option<&crate::ShaderProgram>,
    )>();
    let lit = |p: Option<&crate::ShaderProgram>| {
        let p = p.copied().unwrap_or_default();
        scene.states.lighting
            && scene
                .programs
                .get(p.0)
                .is_some_and(|s| s.kind == crate::ProgramKind::Lit)
    };
    q.iter()
        .filter(|(m, _, _, _)| !m.vertices.is_empty() && !m.pretransformed)
        .map(|(mesh, t, f, program)| {
            let m = t.map_or(DMat4::IDENTITY, |t| t.world_from_object.as_dmat4());
            let (c, r) = mesh.bounding_sphere();
            let centre = m.transform_point3(c.as_dvec3());
            let scale = [m.x_axis, m.y_axis, m.z_axis]
                .iter()
                .map(|a| a.truncate().length())
                .fold(0.0, f64::max);
            let sphere = Sphere {
                centre,
                radius: f64::from(r) * scale,
            };
            let f = f.copied().unwrap_or_default();
            let flags = ShadowFlags {
                casts_shadow: f.casts_shadow && !mesh.points,
                receives_shadow: f.receives_shadow && lit(program),
            };
            (sphere, flags)
        })
        .filter(|(s, _)| s.centre.is_finite() && s.radius.is_finite())
        .collect()
}

/// The six planes (a, b, c, d with a x + b y + c z + d >= 0 inside) of `clip_from_world`.
fn planes(clip_from_world: &DMat4) -> [DVec4; 6] {
    let r = |i| clip_from_world.row(i);
    let p = [
        r(3) + r(0),
        r(3) - r(0),
        r(3) + r(1),
        r(3) - r(1),
        r(2),
        r(3) - r(2),
    ];
    p.map(|p| p / p.truncate().length().max(f64::MIN_POSITIVE))
}

fn inside(planes: &[DVec4; 6], s: &Sphere) -> bool {
    planes
        .iter()
        .all(|p| p.truncate().dot(s.centre) + p.w >= -s.radius)
}

/// A rotation looking along `dir` (any finite non-zero vector), `up` world y unless
/// `dir` is nearly vertical (then world z).
fn look_along(dir: DVec3) -> Mat4 {
    let d = dir.normalize();
    let up = if d.y.abs() > 0.99 { DVec3::Z } else { DVec3::Y };
    DMat4::look_at_lh(DVec3::ZERO, d, up).as_mat4()
}

/// Plans the shadow maps of `scene`'s casting lights for the main `camera` at `aspect`, in
/// entity order (the views keep the first [`crate::shadow::MAX_SHADOWED_LIGHTS`] that have
/// casters).
pub fn plan(
    scene: &Scene,
    camera: &Camera,
    aspect: f32,
    settings: &ShadowSettings,
) -> Vec<PlannedShadow> {
    let mut lights: Vec<(hecs::Entity, Light)> = scene
        .world
        .query::<(hecs::Entity, &Light)>()
        .iter()
        .filter(|(_, l)| l.casts_shadows && l.kind != LightKind::Point)
        .map(|(e, l)| (e, *l))
        .collect();
    if lights.is_empty() {
        return Vec::new();
    }
    lights.sort_by_key(|(e, _)| e.id());
    let all = spheres(scene);
    let view = camera.view_from_world_f64();
    let clip = camera.clip_from_view(aspect).as_dmat4();
    let frustum = planes(&(clip * view));
    let receivers: Vec<Sphere> = all
        .iter()
        .filter(|(s, f)| f.receives_shadow && inside(&frustum, s))
        .map(|(s, _)| *s)
        .collect();
    let casters: Vec<Sphere> = all
        .iter()
        .filter(|(_, f)| f.casts_shadow)
        .map(|(s, _)| *s)
        .collect();
    let world_from_view = view.inverse();
    let mut out = Vec::new();
    for (entity, light) in lights {
        let planned = match light.kind {
            LightKind::Spot => spot_camera(&light, (&receivers, &casters), settings),
            _ => directional_camera(&light, &receivers, &casters, settings),
        };
        let Some((light_camera, normal_offset)) = planned else {
            continue;
        };
        let light_clip = light_camera.clip_from_view(1.0).as_dmat4()
            * light_camera.view_from_world_f64()
            * world_from_view;
        let position = view.transform_point3(light.position.as_dvec3()).as_vec3();
        out.push(PlannedShadow {
            light: entity,
            camera: light_camera,
            // layer 0 (the default) until the views keep the pass
            raw: ShadowRaw {
                clip_from_view: light_clip.as_mat4().to_cols_array_2d(),
                kernel: settings.filter.code(),
                perspective: u32::from(light.kind == LightKind::Spot),
                texel: 1.0 / settings.map_size as f32,
                normal_offset,
                depth_bias: settings.depth_bias,
                light_position: position.extend(1.0).to_array(),
                ..ShadowRaw::default()
            },
        });
    }
    out
}

/// A spot light's camera (its cone up to [`MAX_SPOT_SHADOW_ANGLE`], far at its range, near
/// at 0.9 of the distance to the nearest caster's bounds, within [`SPOT_NEAR_SHARE`] of
/// its range: nothing nearer can shadow, so a receiver nearer than that is rightly lit) and
/// normal offset per unit distance; `None` when no receiver lies within its range.
fn spot_camera(
    light: &Light,
    (receivers, casters): (&[Sphere], &[Sphere]),
    settings: &ShadowSettings,
) -> Option<(Camera, f32)> {
    let range = f64::from(light.range);
    let p = light.position.as_dvec3();
    let dir = light.direction.as_dvec3();
    // a NaN range reaches no receiver below (every comparison with it is false)
    if range <= 0.0 || dir == DVec3::ZERO {
        return None;
    }
    if !receivers
        .iter()
        .any(|s| (s.centre - p).length() - s.radius <= range)
    {
        return None;
    }
    let fov = light.phi.clamp(1e-3, MAX_SPOT_SHADOW_ANGLE);
    let nearest = casters
        .iter()
        .map(|s| (s.centre - p).length() - s.radius)
        .fold(f64::MAX, f64::min);
    let near = (0.9 * nearest).clamp(range * SPOT_NEAR_SHARE.0, range * SPOT_NEAR_SHARE.1) as f32;
    let camera = Camera {
        view_from_world: look_along(dir),
        origin: p,
        projection: Projection::Perspective {
            fov_y: fov,
            near,
            far: light.range,
        },
    };
    let texel_per_distance = 2.0 * (fov * 0.5).tan() / settings.map_size as f32;
    Some((camera, settings.normal_offset * texel_per_distance))
}

/// A directional light's orthographic camera fitted to `receivers` (extent rounded up to a
/// step of 2^(1/4), centre on whole texels of the light space) reaching back to every
/// caster, and its normal offset in world units; `None` without receivers.
fn directional_camera(
    light: &Light,
    receivers: &[Sphere],
    casters: &[Sphere],
    settings: &ShadowSettings,
) -> Option<(Camera, f32)> {
    let dir = light.direction.as_dvec3();
    if receivers.is_empty() || dir == DVec3::ZERO {
        return None;
    }
    let rotation = look_along(dir).as_dmat4();
    let to_light = |c: DVec3| rotation.transform_point3(c);
    let (mut lo, mut hi) = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
    for s in receivers {
        let c = to_light(s.centre);
        lo = lo.min(c - s.radius);
        hi = hi.max(c + s.radius);
    }
    let centre = (lo + hi) * 0.5;
    let half = ((hi.x - lo.x).max(hi.y - lo.y) * 0.5).max(1e-6);
    let steps = (half.log2() * EXTENT_STEPS_PER_OCTAVE).ceil();
    let half = 2f64.powf(steps / EXTENT_STEPS_PER_OCTAVE);
    let texel = 2.0 * half / f64::from(settings.map_size);
    let snap = |x: f64| (x / texel).round() * texel;
    // the near plane reaches back to every caster in the map's footprint
    let mut z_near = lo.z;
    for s in casters {
        let c = to_light(s.centre);
        let footprint =
            (c.x - centre.x).abs() <= half + s.radius && (c.y - centre.y).abs() <= half + s.radius;
        if footprint {
            z_near = z_near.min(c.z - s.radius);
        }
    }
    // the depth range on whole texels too: a pan that keeps the extent and the casters'
    // reach keeps every stored and compared depth
    let margin = texel * 2.0;
    let z0 = ((z_near - margin) / texel).floor() * texel;
    let z1 = ((hi.z + margin) / texel).ceil() * texel;
    let eye_light = DVec3::new(snap(centre.x), snap(centre.y), z0);
    let origin = rotation.inverse().transform_point3(eye_light);
    let depth = z1 - z0;
    let camera = Camera {
        view_from_world: rotation.as_mat4(),
        origin,
        projection: Projection::Orthographic {
            height: (2.0 * half) as f32,
            near: 0.0,
            far: depth as f32,
        },
    };
    Some((camera, settings.normal_offset * texel as f32))
}

/// Checks a plan's numbers are finite (a NaN matrix would blank every receiver).
pub fn is_finite(p: &PlannedShadow) -> bool {
    p.camera.view_from_world.is_finite()
        && p.camera.origin.is_finite()
        && Mat4::from_cols_array_2d(&p.raw.clip_from_view).is_finite()
        && Vec3::from_slice(&p.raw.light_position[..3]).is_finite()
        && p.raw.normal_offset.is_finite()
}
