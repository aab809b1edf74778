//! The shadow test scenes (`tests/tests/shadows.rs`, `benches/shadows.rs`): a white floor
//! at y = 0 lit by one white light, a box standing on it, and the comparison of a picture
//! with the f64 ray cast (`engine::reference::shadow`). The floor's red channel is
//! `255 S N.L`, so the GPU's shadow factor `S` is read back from the picture; a pixel's world
//! point is the floor point under its D3D9 centre (`2 x / w - 1`).

use engine::glam::{DVec3, Quat, Vec3, Vec4};
use engine::reference::shadow::{caster_triangles, shadow_factor};
use engine::{
    Camera, Light, LightKind, LightingMode, Material, Mesh, Scene, ShadowFlags, ShadowSettings,
    Transform,
};

/// Test picture width.
pub const W: u32 = 160;
/// Test picture height.
pub const H: u32 = 120;

/// A white material.
pub fn white() -> Material {
    Material {
        diffuse: Vec4::ONE,
        ..Material::default()
    }
}

/// A `size` floor at y = 0 (normal +y) in `tiles` x `tiles` separate entities.
pub fn floor(s: &mut Scene, size: f32, tiles: u32) {
    let tile = size / tiles as f32;
    let mesh = Mesh::new(engine::primitives::grid(2, 2, tile, tile));
    for i in 0..tiles {
        for j in 0..tiles {
            let at = Vec3::new(
                (i as f32 + 0.5) * tile - size * 0.5,
                0.0,
                (j as f32 + 0.5) * tile - size * 0.5,
            );
            let t = Transform::from_scale_rotation_translation(
                Vec3::ONE,
                Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
                at,
            );
            s.world.spawn((mesh.clone(), white(), t));
        }
    }
}

/// A unit box standing on the floor at `x, z`: a caster that does not receive (its own
/// faces stay out of the comparison).
pub fn boxed(s: &mut Scene, x: f32, z: f32) {
    let t = Transform::from_translation(Vec3::new(x, 0.5, z));
    let flags = ShadowFlags {
        casts_shadow: true,
        receives_shadow: false,
    };
    s.world
        .spawn((Mesh::new(engine::primitives::cube(1.0)), white(), t, flags));
}

/// The test camera (above and in front of the box).
pub fn camera() -> Camera {
    Camera::look_at_perspective(
        Vec3::new(0.0, 7.0, -5.0),
        Vec3::new(0.0, 0.0, 0.5),
        Vec3::Y,
        50f32.to_radians(),
        0.5,
        50.0,
    )
}

/// A camera at the origin looking along +z: 90 degrees vertically, z from 1 to 20 (the
/// shadow plan's culling tests).
pub fn forward_camera() -> Camera {
    Camera::look_at_perspective(
        Vec3::ZERO,
        Vec3::Z,
        Vec3::Y,
        std::f32::consts::FRAC_PI_2,
        1.0,
        20.0,
    )
}

/// The floor (one entity) and the box, per-pixel mode, lit by `light` with `settings`.
pub fn scene(light: Light, settings: ShadowSettings) -> Scene {
    let mut s = Scene::new();
    s.states.cull_mode = engine::CullMode::None;
    s.states.lighting_mode = LightingMode::PerPixel;
    s.states.shadows = settings;
    s.world.spawn((camera(),));
    s.world.spawn((light,));
    floor(&mut s, 10.0, 1);
    boxed(&mut s, 0.0, 0.0);
    s
}

/// A casting directional light `tilt_deg` from the vertical.
pub fn sun(tilt_deg: f32) -> Light {
    let t = tilt_deg.to_radians();
    Light {
        casts_shadows: true,
        ..Light::directional(Vec3::new(t.sin(), -t.cos(), 0.3 * t.sin()), Vec4::ONE)
    }
}

/// A casting spot light above and left of the box.
pub fn spot() -> Light {
    Light {
        kind: LightKind::Spot,
        position: Vec3::new(-2.5, 6.0, 1.0),
        direction: Vec3::new(2.5, -6.0, -1.0),
        range: 30.0,
        attenuation0: 1.0,
        theta: 1.2,
        phi: 1.6,
        falloff: 1.0,
        casts_shadows: true,
        ..Light::default()
    }
}

/// The floor point under pixel `(x, y)`'s D3D9 centre, if the pixel shows the floor.
pub fn floor_point(c: &Camera, x: u32, y: u32) -> Option<DVec3> {
    let clip = c.clip_from_view(W as f32 / H as f32).as_dmat4();
    let inv = (clip * c.view_from_world_f64()).inverse();
    let ndc = |z: f64| {
        inv.project_point3(DVec3::new(
            2.0 * x as f64 / W as f64 - 1.0,
            1.0 - 2.0 * y as f64 / H as f64,
            z,
        ))
    };
    let (a, b) = (ndc(0.0), ndc(1.0));
    let t = a.y / (a.y - b.y);
    let p = a + (b - a) * t;
    (t > 0.0 && p.x.abs() < 4.9 && p.z.abs() < 4.9).then_some(p)
}

/// What the picture and the ray cast say about the floor: pixels compared (lit enough in
/// the shadow-free picture to tell), pixels that disagree outside a band of `band` world
/// units around shadow edges, the largest error in lit regions (away from edges) and the
/// mean error everywhere, in shadow-factor units.
#[derive(Debug)]
pub struct Comparison {
    /// Floor pixels compared outside the band.
    pub compared: usize,
    /// Of those, where the GPU and the ray cast disagree by more than 0.5.
    pub disagree: usize,
    /// Of those, where the ray cast says shadowed.
    pub shadowed: usize,
    /// The largest |S - 1| where the ray cast says lit (outside the band).
    pub lit_error: f64,
    /// The mean |S_gpu - S_ref| over every floor pixel, edges included.
    pub mean_error: f64,
}

/// The GPU's shadow factor at each pixel: `img` over the shadow-free `lit` (`None` where
/// `lit` is too dark to tell, red below 40).
fn factor(img: &image::RgbaImage, lit: &image::RgbaImage, x: u32, y: u32) -> Option<f64> {
    let (a, b) = (img.get_pixel(x, y).0[0], lit.get_pixel(x, y).0[0]);
    (b >= 40).then(|| (f64::from(a) / f64::from(b)).min(1.0))
}

/// Compares the floor of `img` (one casting `light`) with the ray cast of `s`'s casters
/// (the drawn scene, or one with the casters where a vertex program moved them); `lit` is
/// the picture without shadows.
pub fn compare(
    s: &Scene,
    imgs: (&image::RgbaImage, &image::RgbaImage),
    light: &Light,
    band: f64,
) -> Comparison {
    compare_lifted(s, imgs, light, band, 1e-6)
}

/// [`compare`] with the ray cast's segments starting `lift` world units along the light
/// from the floor (a caster nearer than that does not count: what a depth bias of `lift`
/// world units does).
pub fn compare_lifted(
    s: &Scene,
    (img, lit): (&image::RgbaImage, &image::RgbaImage),
    light: &Light,
    band: f64,
    lift: f64,
) -> Comparison {
    let casters = caster_triangles(s);
    let c = camera();
    let eye = c.origin;
    let mut out = Comparison {
        compared: 0,
        disagree: 0,
        shadowed: 0,
        lit_error: 0.0,
        mean_error: 0.0,
    };
    let (mut sum, mut all) = (0.0, 0usize);
    for y in 0..H {
        for x in 0..W {
            let Some(p) = floor_point(&c, x, y) else {
                continue;
            };
            // the floor hidden behind (or under) a caster
            let to_eye = eye - p;
            let hidden = casters
                .iter()
                .any(|t| engine::reference::shadow::hit(p, to_eye, (1e-6, 1.0), t).is_some());
            if hidden {
                continue;
            }
            let Some(gpu) = factor(img, lit, x, y) else {
                continue;
            };
            let reference = shadow_factor(p, light, &casters, lift);
            sum += (gpu - reference).abs();
            all += 1;
            let near_edge = [(band, 0.0), (-band, 0.0), (0.0, band), (0.0, -band)]
                .iter()
                .any(|(dx, dz)| {
                    shadow_factor(p + DVec3::new(*dx, 0.0, *dz), light, &casters, lift) != reference
                });
            if near_edge {
                continue;
            }
            out.compared += 1;
            out.shadowed += usize::from(reference == 0.0);
            if (gpu - reference).abs() > 0.5 {
                out.disagree += 1;
            }
            if reference == 1.0 {
                out.lit_error = out.lit_error.max((gpu - 1.0).abs());
            }
        }
    }
    out.mean_error = sum / all.max(1) as f64;
    out
}

/// `l` not casting shadows.
pub fn not_casting(l: Light) -> Light {
    Light {
        casts_shadows: false,
        ..l
    }
}

/// `s` drawn with no light casting shadows (restored after).
pub fn render_unshadowed(r: &mut engine::Renderer, s: &mut Scene) -> image::RgbaImage {
    let casting: Vec<(engine::hecs::Entity, bool)> = s
        .world
        .query::<(engine::hecs::Entity, &Light)>()
        .iter()
        .map(|(e, l)| (e, l.casts_shadows))
        .collect();
    for l in s.world.query_mut::<&mut Light>() {
        l.casts_shadows = false;
    }
    let img = r.render(s, W, H).unwrap();
    for (e, on) in casting {
        if let Ok(mut l) = s.world.get::<&mut Light>(e) {
            l.casts_shadows = on;
        }
    }
    img
}

/// One shadow texel on the floor for the directional map fitted to the receivers.
pub fn texel_world(settings: &ShadowSettings) -> f64 {
    // the floor's bounding sphere (radius 5 sqrt 2) sets the map's half extent, rounded up
    // to a step of 2^(1/4)
    let half = 5.0 * 2f64.sqrt();
    let half = 2f64.powf((half.log2() * 4.0).ceil() / 4.0);
    2.0 * half / f64::from(settings.map_size)
}
