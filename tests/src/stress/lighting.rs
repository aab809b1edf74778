//! The lighting stage of the stress suite: random scenes of lights, materials, matrices,
//! normals and render states, with vertices placed on the discontinuities (a light's range,
//! both cone edges, N.L = 0, at the light) and normals parallel, anti-parallel and
//! perpendicular to the light, every vertex's GPU outputs held to the f64 reference's
//! enclosure ([`engine::reference::enclosure`]).

use engine::glam::{DMat3, DMat4, DVec3, Mat4, Vec3, Vec4};
use engine::{
    Camera, Light, LightKind, Material, MaterialSource, Mesh, MeshData, Projection, Renderer,
    Scene, Transform, Vertex,
};

use super::draw::Draw;
use super::Stats;

/// Entities per scene and vertices per entity (a multiple of 3: whole triangles).
pub const ENTITIES: usize = 12;
/// Vertices per entity.
pub const VERTICES: usize = 66;

fn light(d: &mut Draw) -> Light {
    let kind = [LightKind::Point, LightKind::Spot, LightKind::Directional][d.below(3)];
    let phi = match d.below(5) {
        0 => 0.0,
        1 => std::f64::consts::PI,
        _ => d.uniform(0.0, std::f64::consts::PI),
    } as f32;
    let theta = match d.below(4) {
        0 => phi,
        1 => 0.0,
        _ => d.uniform(0.0, phi as f64) as f32,
    };
    let mut direction = (d.unit() * d.magnitude().max(1e-30)).as_vec3();
    if direction == Vec3::ZERO || !direction.is_finite() {
        direction = Vec3::Z;
    }
    let range = match d.below(6) {
        0 => f32::MAX,
        _ => d.magnitude() as f32,
    };
    let falloff = match d.below(5) {
        0 => 0.0,
        1 => 1.0,
        2 => -(d.magnitude() as f32),
        _ => d.uniform(0.0, 4.0).exp2() as f32 - 1.0,
    };
    Light {
        kind,
        diffuse: d.colour(),
        specular: d.colour(),
        ambient: d.colour(),
        position: if d.chance(0.7) {
            (d.unit() * d.uniform(0.0, 10.0)).as_vec3()
        } else {
            d.point()
        },
        direction,
        range,
        falloff,
        attenuation0: d.magnitude() as f32,
        attenuation1: if d.chance(0.5) {
            0.0
        } else {
            d.magnitude() as f32
        },
        attenuation2: if d.chance(0.5) {
            0.0
        } else {
            d.magnitude() as f32
        },
        theta,
        phi,
        casts_shadows: false,
    }
}

fn material(d: &mut Draw) -> Material {
    let power = match d.below(6) {
        0 => 0.0,
        1 => 1e4,
        2 => 1.0,
        _ => d.decades(-3.0, 4.0) as f32,
    };
    Material {
        diffuse: d.colour(),
        ambient: d.colour(),
        specular: d.colour(),
        emissive: d.colour(),
        power,
    }
}

fn source(d: &mut Draw) -> MaterialSource {
    [
        MaterialSource::Material,
        MaterialSource::Color1,
        MaterialSource::Color2,
    ][d.below(3)]
}

/// A world matrix: identity, rotation with uniform (1e-20 .. 1e20) or extreme per-axis
/// (1e-10 .. 1e10) scale, shear, or singular, translated by up to 1e6 units.
fn world(d: &mut Draw) -> Mat4 {
    let rotation = engine::glam::DQuat::from_scaled_axis(d.unit() * d.uniform(0.0, 6.3));
    let r = DMat3::from_quat(rotation);
    let scale = match d.below(6) {
        0 => return Mat4::IDENTITY,
        // to 1e20: past where an axis length squared overflows f32 (the culling sphere)
        1 => DVec3::splat(d.decades(-20.0, 20.0)),
        2 => DVec3::new(
            d.decades(-10.0, 10.0),
            d.decades(-10.0, 10.0),
            d.decades(-10.0, 10.0),
        ),
        3 => DVec3::new(1.0, 1.0, 0.0), // singular: flattened
        _ => DVec3::ONE,
    };
    let mut m = r * DMat3::from_diagonal(scale);
    if d.chance(0.2) {
        m.y_axis += m.x_axis * d.uniform(-3.0, 3.0); // shear
    }
    if d.chance(0.05) {
        m.z_axis = m.x_axis + m.y_axis; // singular: rank 2, no zero entry
    }
    let t = if d.chance(0.3) {
        (d.unit() * d.decades(0.0, 6.0)).as_vec3()
    } else {
        (d.unit() * d.uniform(0.0, 5.0)).as_vec3()
    };
    let mut out = Mat4::from_mat3(m.as_mat3());
    out.w_axis = t.extend(1.0);
    out
}

/// A vertex of the entity: positions on the discontinuities of `light`, normals at the
/// degenerate angles to it, in object space of `world` (f64, then rounded to f32).
fn vertex(d: &mut Draw, light: &Light, view: &DMat4, world: &Mat4) -> Vertex {
    let w = world.as_dmat4();
    let invertible = w.determinant().abs() > 1e-200 && w.inverse().is_finite();
    let lp = light.position.as_dvec3();
    let dir = light.direction.as_dvec3().normalize();
    let around = |d: &mut Draw, half_angle: f64| {
        let r = (light.range as f64).min(1e6) * d.uniform(0.01, 1.0);
        let perp = d.perpendicular(dir);
        lp + r * (half_angle.cos() * dir + half_angle.sin() * perp)
    };
    let p_world = match d.below(6) {
        0 if light.kind != LightKind::Directional && light.range <= 1e30 => {
            lp + d.unit() * light.range as f64
        }
        1 if light.kind == LightKind::Spot => around(d, light.theta as f64 * 0.5),
        2 if light.kind == LightKind::Spot => around(d, light.phi as f64 * 0.5),
        3 if light.kind != LightKind::Directional => lp + d.unit() * 1e-30,
        _ => lp + d.unit() * d.uniform(0.0, 20.0),
    };
    let position = if invertible {
        w.inverse().transform_point3(p_world)
    } else {
        p_world
    };
    let to_light_world = if light.kind == LightKind::Directional {
        -dir
    } else {
        lp - p_world
    };
    let m = *view * w;
    let delta = if invertible {
        w.inverse().transform_vector3(to_light_world)
    } else {
        to_light_world
    };
    let parallel = DMat3::from_mat4(m.transpose() * m) * delta;
    let normal = match d.below(7) {
        0 if delta.length() > 0.0 => d.perpendicular(delta.normalize()),
        1 => parallel.normalize_or_zero() + d.unit() * 1e-7,
        2 => -parallel.normalize_or_zero(),
        3 => DVec3::ZERO,
        4 => d.unit() * d.magnitude(),
        _ => d.unit(),
    };
    let position = position.as_vec3();
    let position = if position.is_finite() {
        position
    } else {
        Vec3::ZERO
    };
    Vertex {
        position,
        normal: normal.as_vec3(),
        color1: d.colour(),
        color2: d.colour(),
        texcoord: Default::default(),
    }
}

fn camera(d: &mut Draw) -> Camera {
    let projection = Projection::Perspective {
        fov_y: 1.0,
        near: 0.1,
        far: 1000.0,
    };
    if d.chance(0.2) {
        // An explicit, non-rigid view (scaled and sheared): instances go to camera space.
        let mut v = Mat4::from_scale(Vec3::new(
            d.uniform(0.1, 10.0) as f32,
            d.uniform(0.1, 10.0) as f32,
            d.uniform(0.1, 10.0) as f32,
        ));
        v.y_axis.x = d.uniform(-1.0, 1.0) as f32;
        v.w_axis = Vec4::new(0.5, -1.0, 3.0, 1.0);
        return Camera {
            view_from_world: v,
            origin: engine::glam::DVec3::ZERO,
            projection,
        };
    }
    let eye = (d.unit() * d.decades(-1.0, 6.0)).as_vec3();
    let target = eye + d.unit().as_vec3();
    Camera::look_at(eye, target, Vec3::Y, projection)
}

/// One random scene (its seed picks everything) and its mesh entities.
pub fn scene(seed: u64) -> (Scene, Vec<hecs::Entity>) {
    let mut d = Draw::new(seed);
    let mut scene = Scene::new();
    let cam = camera(&mut d);
    let view = cam.view_from_world_f64();
    scene.world.spawn((cam,));
    let s = &mut scene.states;
    s.lighting = d.chance(0.95);
    s.specular_enable = d.chance(0.7);
    s.local_viewer = d.chance(0.5);
    s.normalize_normals = d.chance(0.5);
    s.color_vertex = d.chance(0.5);
    s.diffuse_source = source(&mut d);
    s.specular_source = source(&mut d);
    s.ambient_source = source(&mut d);
    s.emissive_source = source(&mut d);
    s.ambient = d.colour();
    let lights: Vec<Light> = (0..1 + d.below(3)).map(|_| light(&mut d)).collect();
    for l in &lights {
        scene.world.spawn((*l,));
    }
    let mut entities = Vec::new();
    for _ in 0..ENTITIES {
        let w = world(&mut d);
        let target = &lights[d.below(lights.len())];
        let vertices: Vec<Vertex> = (0..VERTICES)
            .map(|_| vertex(&mut d, target, &view, &w))
            .collect();
        let indices = (0..VERTICES as u32).collect();
        let (c1, c2) = (d.chance(0.5), d.chance(0.5));
        let mesh = Mesh::new(MeshData::new(vertices, indices, c1, c2));
        entities.push(scene.world.spawn((
            mesh,
            material(&mut d),
            Transform {
                world_from_object: w,
            },
        )));
    }
    (scene, entities)
}

/// Draws scene `seed` through the vertex probe and holds every output to its enclosure.
pub fn run(r: &mut Renderer, seed: u64, stats: &mut Stats, rejected: &mut Vec<String>) {
    let (scene, entities) = scene(seed);
    for (ei, e) in entities.into_iter().enumerate() {
        let gpu = match r.probe_vertices(&scene, e) {
            Ok(g) => g,
            Err(err) => {
                rejected.push(format!("seed {seed}: {err}"));
                continue;
            }
        };
        let reference = engine::reference::enclose_entity(&scene, e).expect("fixed function");
        for (i, (g, ((c0, c1), enc))) in gpu.iter().zip(&reference).enumerate() {
            let values: Vec<_> = (0..8)
                .map(|k| {
                    let (gv, rv, iv) = if k < 4 {
                        (g.color0, c0, &enc.color0)
                    } else {
                        (g.color1, c1, &enc.color1)
                    };
                    (gv[k % 4] as f64, rv[k % 4], iv[k % 4])
                })
                .collect();
            let what = |k: usize| {
                format!(
                    "seed {seed} entity {ei} vertex {i} color{}[{}]",
                    k / 4,
                    k % 4
                )
            };
            stats.record(&values, &enc.edges, what);
        }
    }
}

/// Draws the scenes `seeds` ([`run`] each): their statistics and the scenes the engine
/// refused.
pub fn run_scenes(r: &mut Renderer, seeds: std::ops::Range<u64>) -> (Stats, Vec<String>) {
    let mut stats = Stats::default();
    let mut rejected = Vec::new();
    let mut progress =
        crate::progress::Progress::new("stress: lighting", seeds.end.saturating_sub(seeds.start));
    for seed in seeds {
        run(r, seed, &mut stats, &mut rejected);
        progress.inc(1);
    }
    (stats, rejected)
}
