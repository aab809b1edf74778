//! The night sky behind the sea: a pre-transformed (`D3DFVF_XYZRHW`) quad strip covering the
//! screen at the far depth, as D3D9 games drew their backdrops. Its vertices are not
//! transformed or lit; under the sea mist's vertex fog a pre-transformed vertex's fog factor
//! is its specular alpha (Wine's `fog_test`), so the strip fades from the deep night at the
//! top (alpha 1, unfogged) into the mist colour [`MIST`](crate::sea::MIST) towards the
//! horizon (alpha 0 from [`MIST_LINE`] of the height down, fully fogged). Its stars are a
//! pre-transformed point list (`D3DPT_POINTLIST`, one pixel each at D3D9's default
//! POINTSIZE) above the mist line, fading into the mist the same way.

use engine::glam::Vec4;
use engine::{Mesh, MeshData, PretransformedVertex, Scene};

/// The night's colour at the top of the screen (linear 0..1, no sRGB).
pub const NIGHT: Vec4 = Vec4::new(0.004, 0.005, 0.02, 1.0);

/// Where the mist is complete: this fraction of the screen height from the top.
pub const MIST_LINE: f32 = 0.42;

/// Stars in the sky.
pub const STARS: u32 = 180;

/// The sky's and its stars' entities and the screen size their vertices were built for.
#[derive(Clone, Copy, Debug)]
pub struct Sky {
    entity: hecs::Entity,
    stars: hecs::Entity,
    size: (u32, u32),
}

/// The stars for a `size` target: [`STARS`] points scattered (the same in every run) above
/// the mist line, just in front of the sky strip, dimmer and more fogged towards the mist.
pub fn star_mesh(size: (u32, u32)) -> Mesh {
    let (w, h) = (size.0 as f32, size.1 as f32);
    let hash = |k: u32, salt: f32| {
        let s = (k as f32 * 12.9898 + salt * 78.233).sin() * 43758.545;
        s - s.floor()
    };
    let points: Vec<PretransformedVertex> = (0..STARS)
        .map(|k| {
            let (x, y) = (hash(k, 1.0) * w, hash(k, 2.0) * h * MIST_LINE);
            let height = 1.0 - y / (h * MIST_LINE);
            let brightness = 0.35 + 0.65 * hash(k, 3.0);
            PretransformedVertex {
                position: Vec4::new(x.floor(), y.floor(), 0.999_9, 1.0),
                color1: Vec4::new(0.8, 0.85, 1.0, 1.0) * brightness,
                color2: Vec4::new(0.0, 0.0, 0.0, height),
                ..Default::default()
            }
        })
        .collect();
    // STARS is far within the mesh budget
    let data = MeshData::pretransformed_points(&points, true, true)
        .unwrap_or_else(|| MeshData::pretransformed(&[], Vec::new(), true, true));
    Mesh::new(data)
}

/// The sky strip for a `size` (pixels) target: rows at the top, at [`MIST_LINE`] and at the
/// bottom, depth 1 (behind everything: ZFUNC LESSEQUAL passes against the cleared 1).
pub fn sky_mesh(size: (u32, u32)) -> Mesh {
    let (w, h) = (size.0 as f32, size.1 as f32);
    let v = |x: f32, y: f32, alpha: f32| PretransformedVertex {
        position: Vec4::new(x, y, 1.0, 1.0),
        color1: NIGHT,
        color2: Vec4::new(0.0, 0.0, 0.0, alpha),
        ..Default::default()
    };
    let rows = [(0.0, 1.0), (h * MIST_LINE, 0.0), (h, 0.0)];
    let vertices: Vec<_> = rows
        .iter()
        .flat_map(|&(y, a)| [v(0.0, y, a), v(w, y, a)])
        .collect();
    // two quads, clockwise on screen (y down): (0, 1, 3), (0, 3, 2), ...
    let indices = vec![0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4];
    Mesh::new(MeshData::pretransformed(&vertices, indices, true, true))
}

/// Keeps the sky fitted to a `size` target: spawns it the first time, rebuilds its mesh when
/// the size changed.
pub fn fit(scene: &mut Scene, sky: &mut Option<Sky>, size: (u32, u32)) {
    let size = (size.0.max(1), size.1.max(1));
    match sky {
        Some(s) if s.size == size => {}
        Some(s) => {
            if let Ok(mut mesh) = scene.world.get::<&mut Mesh>(s.entity) {
                *mesh = sky_mesh(size);
            }
            if let Ok(mut mesh) = scene.world.get::<&mut Mesh>(s.stars) {
                *mesh = star_mesh(size);
            }
            s.size = size;
        }
        None => {
            // the sky neither casts nor receives shadows
            let none = engine::ShadowFlags {
                casts_shadow: false,
                receives_shadow: false,
            };
            let entity = scene.world.spawn((sky_mesh(size), none));
            let stars = scene.world.spawn((star_mesh(size), none));
            *sky = Some(Sky {
                entity,
                stars,
                size,
            });
        }
    }
}

/// Removes the sky (the peer comparison's shared scene has no fog and no backdrop).
pub fn remove(scene: &mut Scene, sky: &mut Option<Sky>) {
    if let Some(s) = sky.take() {
        let _ = scene.world.despawn(s.entity);
        let _ = scene.world.despawn(s.stars);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sky_covers_the_screen_with_front_faces_and_fits_resizes() {
        let mesh = sky_mesh((640, 360));
        assert!(mesh.pretransformed && mesh.vertices.len() == 6);
        // every triangle clockwise on screen (y down: a positive cross product)
        for t in mesh.indices.chunks(3) {
            let p = |i: u32| mesh.vertices[i as usize].position.truncate();
            let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
            let cross = (b - a).x * (c - a).y - (b - a).y * (c - a).x;
            assert!(cross > 0.0, "{t:?}");
        }
        let mut scene = Scene::new();
        let mut sky = None;
        fit(&mut scene, &mut sky, (640, 360));
        fit(&mut scene, &mut sky, (1280, 720));
        let e = sky.unwrap().entity;
        let mesh = scene.world.get::<&Mesh>(e).unwrap();
        assert_eq!(mesh.vertices[5].position.x, 1280.0);
        drop(mesh);
        let stars = scene.world.get::<&Mesh>(sky.unwrap().stars).unwrap();
        assert!(stars.points && stars.pretransformed);
        assert_eq!(stars.vertices.len(), 4 * STARS as usize);
        assert!(stars
            .vertices
            .iter()
            .all(|v| v.position.x < 1280.0 && v.position.y <= 720.0 * MIST_LINE));
        drop(stars);
        remove(&mut scene, &mut sky);
        assert!(sky.is_none() && scene.world.is_empty());
    }
}
