//! Shadow maps across frames and the constant depth bias, on the GPU: a renderer whose map
//! array grows (more lights, a larger or smaller map) draws what a fresh renderer draws; a
//! depth bias of `b` map depth units lights every receiver within `b` times the map's
//! depth range of its caster, as the ray cast with its segments shortened by that much.

use engine::glam::{Vec3, Vec4};
use engine::render::shadow::plan::plan;
use engine::{Light, Projection, ShadowSettings};
use scene_tests::renderer;
use scene_tests::shadow_scenes::*;

/// The spot of `spot()` mirrored to the right of the box.
fn right_spot() -> Light {
    let mut l = spot();
    l.position.x = -l.position.x;
    l.direction.x = -l.direction.x;
    l
}

/// One frame with one map, then three maps (the array grows from 1 to 4 layers), then
/// three of half the size (a new array of the same layers): each later frame equals the
/// same scene drawn by a fresh renderer, so no bind group keeps the array it replaced.
#[test]
fn a_second_frame_with_more_or_larger_maps_equals_a_fresh_render() {
    let Some(mut r) = renderer() else { return };
    let one = scene(spot(), ShadowSettings::default());
    r.render(&one, W, H).unwrap();
    assert_eq!(r.stats().shadow_maps, 1);
    // a third of white each, so one light's shadow shows under the other two
    let dim = |l: Light| Light {
        diffuse: Vec4::splat(0.3),
        ..l
    };
    let three = |map_size| {
        let settings = ShadowSettings {
            map_size,
            ..ShadowSettings::default()
        };
        let mut s = scene(dim(spot()), settings);
        s.world.spawn((dim(right_spot()),));
        s.world.spawn((dim(sun(35.0)),));
        s
    };
    for (what, map_size) in [("three maps", 1024), ("smaller maps", 512)] {
        let s = three(map_size);
        let second = r.render(&s, W, H).unwrap();
        assert_eq!(r.stats().shadow_maps, 3, "{what}");
        let mut fresh = renderer().unwrap();
        let want = fresh.render(&s, W, H).unwrap();
        // the same device and input draw the same bytes
        assert_eq!(scene_tests::max_lsb_diff(&second, &want, 4), 0, "{what}");
        // and each light's map is in the picture: without it, other pixels are lit
        let lights: Vec<_> = s
            .world
            .query::<(engine::hecs::Entity, &Light)>()
            .iter()
            .map(|(e, _)| e)
            .collect();
        for e in lights {
            s.world.get::<&mut Light>(e).unwrap().casts_shadows = false;
            let without = fresh.render(&s, W, H).unwrap();
            s.world.get::<&mut Light>(e).unwrap().casts_shadows = true;
            let lit_more = second
                .pixels()
                .zip(without.pixels())
                .filter(|(a, b)| i32::from(b.0[0]) - i32::from(a.0[0]) > 20)
                .count();
            assert!(lit_more > 50, "{what}: {lit_more}");
        }
    }
}

/// Sun maps with a depth bias of 0.07 and of 0.1 (of a depth range of about 14 world
/// units): the floor within the bias times the range of the box, along the light, is lit,
/// as the ray cast whose segments start that far from the floor says. The ray from a floor
/// point under the box's shadow leaves the box through its top 1 / 0.807 = 1.24 world
/// units on (sun(35)'s direction has |y| / |d| = 0.807), so the shadow stays at 0.07 (0.99
/// units) but for the strips where rays leave through a side, and is gone at 0.1 (1.42
/// units), where the unbiased ray cast disagrees with most of the ~100 pixels of the
/// shadow. (The range must lie in 1.24 / 0.1 = 12.4 .. 1.24 / 0.07 = 17.7 for that.)
#[test]
fn a_depth_bias_lights_the_receivers_within_it_of_their_caster() {
    let Some(mut r) = renderer() else { return };
    let light = sun(35.0);
    for (depth_bias, gone) in [(0.07, false), (0.1, true)] {
        let settings = ShadowSettings {
            depth_bias,
            ..ShadowSettings::default()
        };
        let s = scene(light, settings);
        let planned = plan(&s, &camera(), W as f32 / H as f32, &settings);
        assert_eq!(planned.len(), 1);
        let Projection::Orthographic { near, far, .. } = planned[0].camera.projection else {
            panic!("a sun's map is orthographic: {:?}", planned[0].camera);
        };
        let lift = f64::from(depth_bias) * f64::from(far - near);
        assert!((12.5..17.5).contains(&(far - near)), "{near}..{far}");
        let lit = r
            .render(&scene(not_casting(light), settings), W, H)
            .unwrap();
        let img = r.render(&s, W, H).unwrap();
        assert_eq!(r.stats().shadow_maps, 1);
        let band = texel_world(&settings) * 3.5;
        let c = compare_lifted(&s, (&img, &lit), &light, band, lift);
        let unbiased = compare(&s, (&img, &lit), &light, band);
        println!("bias {depth_bias} (lift {lift:.3}): {c:?}, unbiased {unbiased:?}");
        assert!(c.compared > 5000, "{c:?}");
        // against a shadow of about 100 pixels, an absolute count
        assert!(c.disagree <= 10, "{c:?}");
        assert_eq!(c.lit_error, 0.0, "{c:?}");
        if gone {
            assert_eq!(c.shadowed, 0, "{c:?}");
            assert!(unbiased.disagree > 60, "{unbiased:?}");
        } else {
            assert!(c.shadowed > 50, "{c:?}");
        }
    }
}

/// A light moved between frames moves its shadow: the second frame of a renderer equals a
/// fresh render of the moved light.
#[test]
fn a_moved_light_s_map_is_redrawn() {
    let Some(mut r) = renderer() else { return };
    let mut s = scene(spot(), ShadowSettings::default());
    r.render(&s, W, H).unwrap();
    for l in s.world.query_mut::<&mut Light>() {
        l.position += Vec3::new(1.0, 0.0, 0.5);
    }
    let second = r.render(&s, W, H).unwrap();
    let want = renderer().unwrap().render(&s, W, H).unwrap();
    assert_eq!(scene_tests::max_lsb_diff(&second, &want, 4), 0);
}

/// What does not cast draws no map: the floor and the box with `casts_shadow` off, and a
/// point sprite of 40 pixels above the floor (point sprites never cast), leave the light's
/// frustum without a caster, so the pass is culled and the picture is the unshadowed one.
#[test]
fn meshes_that_do_not_cast_and_point_sprites_draw_no_shadow() {
    let Some(mut r) = renderer() else { return };
    let mut s = scene(sun(35.0), ShadowSettings::default());
    let meshes: Vec<_> = s
        .world
        .query::<(engine::hecs::Entity, &engine::Mesh)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    for e in meshes {
        let receives = engine::ShadowFlags {
            casts_shadow: false,
            receives_shadow: true,
        };
        s.world.insert_one(e, receives).unwrap();
    }
    s.states.points.size = 40.0;
    let sprite = engine::Vertex::new(Vec3::new(1.0, 1.5, 0.0), Vec3::Y);
    let points = engine::MeshData::points(&[sprite], false, false).unwrap();
    s.world.spawn((engine::Mesh::new(points), white()));
    let img = r.render(&s, W, H).unwrap();
    assert_eq!(r.stats().shadow_maps, 0);
    let lit = render_unshadowed(&mut r, &mut s);
    assert_eq!(scene_tests::max_lsb_diff(&img, &lit, 4), 0);
}

/// The receivers a map is planned for are those the picture shows, at its aspect: a 90
/// degree camera over a 4:3 picture sees x up to 4/3 of the depth: a cube at depth 10 and
/// x = 12.5 (outside a square picture's x <= z) gets a map, and one at x = 15.5 none (its
/// bounding sphere, radius 0.866, reaches the plane x = 4/3 z only from x = 14.78).
#[test]
fn a_receiver_beside_a_wide_picture_s_edge_gets_a_map_only_when_in_it() {
    let Some(mut r) = renderer() else { return };
    for (x, maps) in [(12.5, 1), (15.5, 0)] {
        let mut s = engine::Scene::new();
        s.world.spawn((forward_camera(),));
        let at = Vec3::new(x, 0.0, 10.0);
        s.world.spawn((Light {
            kind: engine::LightKind::Spot,
            position: Vec3::ZERO,
            direction: at,
            range: 100.0,
            attenuation0: 1.0,
            theta: 0.3,
            phi: 0.6,
            casts_shadows: true,
            ..Light::default()
        },));
        let cube = engine::Mesh::new(engine::primitives::cube(1.0));
        s.world
            .spawn((cube, white(), engine::Transform::from_translation(at)));
        r.render(&s, 160, 120).unwrap();
        assert_eq!(r.stats().shadow_maps, maps, "x = {x}");
    }
}
