//! Tests of `extract.rs`.

use super::*;

#[test]
fn far_lights_stay_finite_and_tiny_directions_normalise() {
    let mut light = Light::directional(Vec3::new(0.0, 1e-30, 0.0), Vec4::ONE);
    light.position = Vec3::new(3e38, 0.0, 0.0);
    // The eye at -3e38: the light is 6e38 away, beyond f32.
    let view = DMat4::from_translation(DVec3::new(3e38, 0.0, 0.0));
    let e = extract_light(hecs::Entity::DANGLING, &light, &view);
    assert!(e.position.is_finite(), "{}", e.position);
    assert_eq!(e.position.x, f32::MAX);
    assert_eq!(e.direction, Vec3::Y);
    light.direction = Vec3::new(0.0, 3e38, 3e38);
    let e = extract_light(hecs::Entity::DANGLING, &light, &DMat4::IDENTITY);
    assert!((e.direction - Vec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-7);
}
