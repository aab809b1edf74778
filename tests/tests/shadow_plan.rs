//! The shadow plan on the CPU (`engine::render::shadow::plan`), no GPU: the world bounding
//! spheres and effective flags every map is planned from, the culling of receivers to the
//! main camera's six planes, and the spot lights that get no map. The numbers are derived
//! by hand: a unit cube's bounding sphere has radius sqrt(3) / 2 (its corners at +-0.5),
//! scaled by the largest axis scale; the test camera's frustum is a 90 degree square
//! pyramid along +z from z = 1 to z = 20, so a point at depth z is inside when |x|, |y| < z.

use engine::glam::{DVec3, Quat, Vec3, Vec4};
use engine::render::shadow::plan::{plan, spheres, PlannedShadow, Sphere};
use engine::{
    Camera, Light, LightKind, Mesh, MeshData, Scene, ShaderProgram, ShadowFlags, ShadowSettings,
    Transform,
};

const HALF_DIAGONAL: f64 = 0.866_025_403_784_438_6; // sqrt(3) / 2

fn cube() -> Mesh {
    Mesh::new(engine::primitives::cube(1.0))
}

fn at(x: f32) -> Transform {
    Transform::from_translation(Vec3::new(x, 0.0, 0.0))
}

/// The sphere (and flags) of the entity whose centre has this x, if `spheres` kept it.
fn find(all: &[(Sphere, ShadowFlags)], x: f64) -> Option<(Sphere, ShadowFlags)> {
    all.iter()
        .find(|(s, _)| (s.centre.x - x).abs() < 1e-9)
        .copied()
}

/// A unit cube scaled by `scale` about its centre, placed at `centre`.
fn scaled_cube_at(scale: f32, centre: Vec3) -> Transform {
    Transform::from_scale_rotation_translation(Vec3::splat(scale), Quat::IDENTITY, centre)
}

/// A white directional light along `direction` that casts shadows.
fn casting_sun(direction: Vec3) -> Light {
    Light {
        casts_shadows: true,
        ..Light::directional(direction, Vec4::ONE)
    }
}

fn flags(casts_shadow: bool, receives_shadow: bool) -> ShadowFlags {
    ShadowFlags {
        casts_shadow,
        receives_shadow,
    }
}

#[test]
fn spheres_are_world_bounds_with_the_effective_flags() {
    let mut s = Scene::new();
    let scaled = Transform::from_scale_rotation_translation(
        Vec3::new(3.0, 1.0, 2.0),
        Quat::IDENTITY,
        Vec3::new(0.0, 2.0, 3.0),
    );
    s.world.spawn((cube(), scaled));
    s.world.spawn((cube(), at(10.0), ShaderProgram::UNLIT));
    s.world.spawn((cube(), at(20.0), flags(false, false)));
    s.world.spawn((cube(), at(30.0), flags(true, false)));
    let point = engine::Vertex::new(Vec3::ZERO, Vec3::Y);
    let points = Mesh::new(MeshData::points(&[point], false, false).unwrap());
    s.world.spawn((points, at(40.0)));
    let screen = engine::mesh::PretransformedVertex {
        position: Vec4::new(1.0, 1.0, 0.5, 1.0),
        ..Default::default()
    };
    let pretransformed = MeshData::pretransformed(&[screen; 3], vec![0, 1, 2], false, false);
    s.world.spawn((Mesh::new(pretransformed), at(50.0)));
    let empty = MeshData::new(Vec::new(), Vec::new(), false, false);
    s.world.spawn((Mesh::new(empty), at(60.0)));
    // a centre at infinity with a finite radius (the translation is infinite)
    s.world.spawn((cube(), at(f32::INFINITY)));

    let all = spheres(&s);
    assert_eq!(all.len(), 5, "{all:?}");
    let (scaled, f) = find(&all, 0.0).unwrap();
    assert_eq!(scaled.centre, DVec3::new(0.0, 2.0, 3.0));
    assert!(
        (scaled.radius - 3.0 * HALF_DIAGONAL).abs() < 1e-6,
        "{scaled:?}"
    );
    assert_eq!(f, flags(true, true), "the fixed-function program is lit");
    assert_eq!(find(&all, 10.0).unwrap().1, flags(true, false), "unlit");
    assert_eq!(find(&all, 20.0).unwrap().1, flags(false, false));
    assert_eq!(find(&all, 30.0).unwrap().1, flags(true, false));
    let (sprite, f) = find(&all, 40.0).unwrap();
    assert_eq!(
        f,
        flags(false, true),
        "point sprites receive but do not cast"
    );
    assert_eq!(sprite.radius, 0.0);
    for gone in [50.0, 60.0] {
        assert!(find(&all, gone).is_none(), "{gone}: {all:?}");
    }

    // with lighting off nothing is lit, so nothing receives
    s.states.lighting = false;
    let all = spheres(&s);
    assert_eq!(all.len(), 5);
    assert!(all.iter().all(|(_, f)| !f.receives_shadow), "{all:?}");
    assert_eq!(find(&all, 0.0).unwrap().1, flags(true, false));
}

/// A casting spot at the camera with a range that reaches everything (a map is planned as
/// soon as a visible receiver lies within its range, whatever its cone).
fn spot_at_the_camera() -> Light {
    Light {
        kind: LightKind::Spot,
        position: Vec3::new(0.0, 0.0, 0.5),
        direction: Vec3::Z,
        range: 100.0,
        attenuation0: 1.0,
        theta: 0.5,
        phi: 1.0,
        casts_shadows: true,
        ..Light::default()
    }
}

/// The camera at the origin looking along +z: 90 degrees, z from 1 to 20 (planned for a
/// square picture here).
fn square_camera() -> Camera {
    scene_tests::shadow_scenes::forward_camera()
}

#[test]
fn a_receiver_outside_any_of_the_camera_s_six_planes_plans_no_map() {
    let camera = square_camera();
    let settings = ShadowSettings::default();
    let planned = |centre: Vec3| {
        let mut s = Scene::new();
        s.world.spawn((spot_at_the_camera(),));
        s.world.spawn((cube(), scaled_cube_at(0.2, centre)));
        plan(&s, &camera, 1.0, &settings).len()
    };
    // the cube's sphere has radius 0.17: at depth 10 the side planes are at |x|, |y| = 10
    assert_eq!(planned(Vec3::new(0.0, 0.0, 10.0)), 1);
    for inside in [
        Vec3::new(-9.9, 0.0, 10.0),
        Vec3::new(9.9, 0.0, 10.0),
        Vec3::new(0.0, 9.9, 10.0),
        Vec3::new(0.0, -9.9, 10.0),
        Vec3::new(0.0, 0.0, 1.1),
        Vec3::new(0.0, 0.0, 19.9),
    ] {
        assert_eq!(planned(inside), 1, "{inside}");
    }
    for outside in [
        Vec3::new(-10.5, 0.0, 10.0),
        Vec3::new(10.5, 0.0, 10.0),
        Vec3::new(0.0, 10.5, 10.0),
        Vec3::new(0.0, -10.5, 10.0),
        Vec3::new(0.0, 0.0, 0.7),
        Vec3::new(0.0, 0.0, 20.3),
    ] {
        assert_eq!(planned(outside), 0, "{outside}");
    }
}

#[test]
fn a_spot_light_without_range_or_direction_plans_no_map() {
    // the light sits inside the floor's bounding sphere (radius 5 sqrt 2), so the receiver
    // is within any range >= 0 (a NaN range reaches nothing: every comparison is false)
    let camera = Camera::look_at_perspective(
        Vec3::new(0.0, 8.0, -6.0),
        Vec3::ZERO,
        Vec3::Y,
        1.0,
        0.5,
        50.0,
    );
    let planned = |light: Light| {
        let mut s = Scene::new();
        s.world.spawn((light,));
        let floor = Transform::from_scale_rotation_translation(
            Vec3::ONE,
            Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
            Vec3::ZERO,
        );
        let grid = engine::primitives::grid(2, 2, 10.0, 10.0);
        s.world.spawn((Mesh::new(grid), floor));
        plan(&s, &camera, 1.0, &ShadowSettings::default())
    };
    let light = Light {
        position: Vec3::new(0.0, 1.0, 0.0),
        direction: Vec3::NEG_Y,
        range: 10.0,
        ..spot_at_the_camera()
    };
    let kept = planned(light);
    assert_eq!(kept.len(), 1);
    assert!(engine::render::shadow::plan::is_finite(&kept[0]));
    for (what, light) in [
        (
            "range 0",
            Light {
                range: 0.0,
                ..light
            },
        ),
        (
            "negative range",
            Light {
                range: -1.0,
                ..light
            },
        ),
        (
            "NaN range",
            Light {
                range: f32::NAN,
                ..light
            },
        ),
        (
            "zero direction",
            Light {
                direction: Vec3::ZERO,
                ..light
            },
        ),
    ] {
        assert!(planned(light).is_empty(), "{what}");
    }
}

/// The largest map array the settings allow, by hand: 8 lights' maps of 4096 x 4096
/// `Depth32Float` texels (4 bytes) is 512 MiB (a compile-time assertion holds it to the
/// target memory budget), so only the device's limits are checked when the array grows.
#[test]
fn the_largest_shadow_map_array_is_512_mib() {
    use engine::render::shadow::LARGEST_ARRAY_BYTES;
    assert_eq!(LARGEST_ARRAY_BYTES, 8 * 4096 * 4096 * 4);
    assert_eq!(LARGEST_ARRAY_BYTES, 512 << 20);
    assert_eq!(engine::shadow::MAX_SHADOWED_LIGHTS, 8);
    assert_eq!(*engine::shadow::MAP_SIZES.end(), 4096);
}

/// A spot map's near plane by hand: 0.9 of the distance from the light to the nearest
/// caster's bounding sphere, within 0.002 and 0.5 of the range (`SPOT_NEAR_SHARE`); its far
/// plane the range. The receiver (visible, not casting) sits at depth 10; the caster (not
/// receiving, anywhere) is a cube scaled by 0.2 (radius 0.2 sqrt 3 / 2) or 0.02.
#[test]
fn a_spot_map_s_near_plane_is_nine_tenths_of_the_way_to_the_nearest_caster() {
    let camera = square_camera();
    let near_with = |caster_z: f32, scale: f32| {
        let mut s = Scene::new();
        s.world.spawn((spot_at_the_camera(),));
        let receiver = Transform::from_translation(Vec3::new(0.0, 0.0, 10.0));
        s.world.spawn((cube(), receiver, flags(false, true)));
        let caster = scaled_cube_at(scale, Vec3::new(0.0, 0.0, caster_z));
        s.world.spawn((cube(), caster, flags(true, false)));
        let planned = plan(&s, &camera, 1.0, &ShadowSettings::default());
        assert_eq!(planned.len(), 1);
        match planned[0].camera.projection {
            engine::Projection::Perspective { near, far, .. } => {
                assert_eq!(far, 100.0);
                f64::from(near)
            }
            other => panic!("{other:?}"),
        }
    };
    // the light is at z = 0.5: a caster at 10.5 of radius 0.2 sqrt 3 / 2 is 9.827 away
    let want = 0.9 * (10.0 - 0.2 * HALF_DIAGONAL);
    assert!(
        (near_with(10.5, 0.2) - want).abs() < 1e-5,
        "{}",
        near_with(10.5, 0.2)
    );
    // farther than 0.5 x 100 / 0.9: the upper bound
    assert_eq!(near_with(70.5, 0.2), 50.0);
    // nearer than 0.002 x 100 / 0.9: the lower bound
    assert!((near_with(0.6, 0.02) - 0.2).abs() < 1e-7);
}

/// A receiver is within a spot's range when the nearest point of its bounding sphere is:
/// a cube centred 10.1 from a spot of range 10 (its sphere reaching to 9.927) gets a map,
/// one centred 10.3 (reaching to 10.127) none.
#[test]
fn a_receiver_whose_bounds_reach_into_the_spot_s_range_gets_a_map() {
    let camera = square_camera();
    let planned = |z: f32| {
        let mut s = Scene::new();
        s.world.spawn((Light {
            range: 10.0,
            ..spot_at_the_camera()
        },));
        s.world
            .spawn((cube(), scaled_cube_at(0.2, Vec3::new(0.0, 0.0, z + 0.5))));
        plan(&s, &camera, 1.0, &ShadowSettings::default()).len()
    };
    assert_eq!(planned(10.1), 1);
    assert_eq!(planned(10.3), 0);
}

/// A sun along +z (its light space is world space: `look_along(+z)` is the identity) over
/// one receiver cube at (3.3, 2.2, 8), radius sqrt 3 / 2, seen by the square camera.
fn sun_plan(casters: &[Vec3]) -> PlannedShadow {
    let mut s = Scene::new();
    s.world.spawn((casting_sun(Vec3::Z),));
    s.world.spawn((
        cube(),
        Transform::from_translation(Vec3::new(3.3, 2.2, 8.0)),
    ));
    for c in casters {
        s.world
            .spawn((cube(), Transform::from_translation(*c), flags(true, false)));
    }
    let planned = plan(&s, &square_camera(), 1.0, &ShadowSettings::default());
    assert_eq!(planned.len(), 1, "{casters:?}");
    planned[0]
}

/// The sun's map by hand: the receiver's half extent 0.866 rounds up to the step 2^0 = 1
/// (a map 2 wide, texel 2 / 1024 = 1 / 512); the map's centre is the receiver's on whole
/// texels (within half a texel); its near plane lies 2 to 3 texels before the nearest of
/// the receiver's bounds (z = 8 - 0.866) and the casters in its footprint (x and y within
/// 1 + 0.866 of the centre), on whole texels; its far plane 2 to 3 texels past the
/// receiver (z = 8.866); the normal offset 1.5 texels.
#[test]
fn a_sun_map_is_fitted_to_the_receivers_and_reaches_back_to_the_casters_over_them() {
    let texel = 1.0 / 512.0;
    let whole = |z: f64| ((z / texel) - (z / texel).round()).abs() < 1e-6;
    let check = |p: PlannedShadow, z_near: f64| {
        let Camera {
            origin,
            projection,
            view_from_world,
        } = p.camera;
        assert_eq!(view_from_world, engine::glam::Mat4::IDENTITY);
        let engine::Projection::Orthographic { height, near, far } = projection else {
            panic!("{projection:?}");
        };
        assert_eq!((height, near), (2.0, 0.0));
        assert!(
            whole(origin.x) && (origin.x - 3.3).abs() <= texel / 2.0,
            "{origin}"
        );
        assert!(
            whole(origin.y) && (origin.y - 2.2).abs() <= texel / 2.0,
            "{origin}"
        );
        let z0 = origin.z;
        assert!(whole(z0), "{z0}");
        assert!(
            z0 <= z_near - 2.0 * texel && z0 > z_near - 3.0 * texel,
            "{z0} {z_near}"
        );
        let z1 = z0 + f64::from(far);
        assert!(whole(z1), "{z1}");
        let hi = 8.0 + HALF_DIAGONAL;
        assert!(
            z1 >= hi + 2.0 * texel - 1e-6 && z1 < hi + 3.0 * texel,
            "{z1}"
        );
        assert!((f64::from(p.raw.normal_offset) - 1.5 * texel).abs() < 1e-9);
    };
    let receiver_near = 8.0 - HALF_DIAGONAL;
    check(sun_plan(&[]), receiver_near);
    // casters at z = 1 (their bounds reach to 1 - 0.866), dx and dy from the centre
    let caster = |dx: f32, dy: f32| Vec3::new(3.3 + dx, 2.2 + dy, 1.0);
    let caster_near = 1.0 - HALF_DIAGONAL;
    for (dx, dy) in [(1.5, 0.0), (-1.5, 0.0), (0.0, 1.5), (0.0, -1.5), (1.5, 1.5)] {
        check(sun_plan(&[caster(dx, dy)]), caster_near);
    }
    for (dx, dy) in [(2.0, 0.0), (0.0, -2.0), (1.5, 2.0), (2.0, 1.5)] {
        check(sun_plan(&[caster(dx, dy)]), receiver_near);
    }
}

/// A sun without a direction, or whose receivers are all out of view, plans no map.
#[test]
fn a_sun_without_direction_or_visible_receivers_plans_no_map() {
    let planned = |direction: Vec3, receiver: Vec3| {
        let mut s = Scene::new();
        s.world.spawn((casting_sun(direction),));
        s.world
            .spawn((cube(), Transform::from_translation(receiver)));
        plan(&s, &square_camera(), 1.0, &ShadowSettings::default()).len()
    };
    let seen = Vec3::new(0.0, 0.0, 8.0);
    assert_eq!(planned(Vec3::Z, seen), 1);
    assert_eq!(planned(Vec3::ZERO, seen), 0);
    assert_eq!(planned(Vec3::Z, Vec3::new(0.0, 0.0, -8.0)), 0);
}

/// Two receivers 3 apart along x (or y): the map's half extent (3 + 2 x 0.866) / 2 = 2.366
/// rounds up to the step 2^(5/4) = 2.378, a map 4.757 wide.
#[test]
fn a_sun_map_s_extent_is_its_receivers_widest_spread_rounded_up_to_a_quarter_octave() {
    for apart in [Vec3::X, Vec3::Y] {
        let mut s = Scene::new();
        s.world.spawn((casting_sun(Vec3::Z),));
        let at = Vec3::new(0.3, 0.2, 8.0);
        s.world.spawn((cube(), Transform::from_translation(at)));
        s.world
            .spawn((cube(), Transform::from_translation(at + 3.0 * apart)));
        let planned = plan(&s, &square_camera(), 1.0, &ShadowSettings::default());
        let engine::Projection::Orthographic { height, .. } = planned[0].camera.projection else {
            panic!("{planned:?}");
        };
        let want = 2.0 * 2f64.powf(5.0 / 4.0);
        assert!((f64::from(height) - want).abs() < 1e-6, "{apart}: {height}");
    }
}

/// A plan is finite only when all of its camera, its clip matrix, its light position and
/// its normal offset are: each one alone non-finite makes it not.
#[test]
fn a_plan_with_any_non_finite_part_is_not_finite() {
    use engine::render::shadow::plan::is_finite;
    let good = sun_plan(&[]);
    assert!(is_finite(&good));
    type Break = fn(&mut PlannedShadow);
    let breaks: [(&str, Break); 5] = [
        ("view", |p| p.camera.view_from_world.z_axis.y = f32::NAN),
        ("origin", |p| p.camera.origin.x = f64::INFINITY),
        ("clip", |p| p.raw.clip_from_view[3][2] = f32::NAN),
        ("light position", |p| {
            p.raw.light_position[1] = f32::NEG_INFINITY
        }),
        ("normal offset", |p| p.raw.normal_offset = f32::NAN),
    ];
    for (what, break_it) in breaks {
        let mut p = good;
        break_it(&mut p);
        assert!(!is_finite(&p), "{what}");
    }
}
