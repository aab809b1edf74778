//! Structure-aware: `arbitrary` builds a valid scene (every value in its documented domain,
//! extremes included: colours and positions to +-1e30, zero and huge attenuation, any
//! cone, power 0 to 1e4, scaled and singular world matrices) and renders it on the GPU
//! through the vertex probe: no panic, no error, no NaN or inf, and every output within
//! the f64 reference's enclosure (`engine::reference::enclosure`). Slower than the parsers
//! (a GPU frame per input): run it for a smaller count.
#![no_main]

use std::cell::RefCell;

use arbitrary::Arbitrary;
use engine::glam::{Mat4, Vec3, Vec4};
use engine::{Camera, Light, LightKind, Material, MaterialSource, Mesh, MeshData, Renderer};
use libfuzzer_sys::fuzz_target;

/// A float squeezed into the domain `[-1e30, 1e30]` (finite: the loader rejects the rest).
#[derive(Arbitrary, Debug, Clone, Copy)]
struct F(f32);

impl F {
    fn get(self) -> f32 {
        if self.0.is_finite() {
            self.0.clamp(-1e30, 1e30)
        } else {
            0.0
        }
    }
    fn non_negative(self) -> f32 {
        self.get().abs()
    }
    fn v3(a: [F; 3]) -> Vec3 {
        Vec3::new(a[0].get(), a[1].get(), a[2].get())
    }
    fn v4(a: [F; 4]) -> Vec4 {
        Vec4::new(a[0].get(), a[1].get(), a[2].get(), a[3].get())
    }
}

#[derive(Arbitrary, Debug)]
struct LightIn {
    kind: u8,
    colours: [[F; 4]; 3],
    position: [F; 3],
    direction: [F; 3],
    range: F,
    falloff: F,
    att: [F; 3],
    cones: [F; 2],
}

#[derive(Arbitrary, Debug)]
struct SceneIn {
    flags: u8,
    sources: u8,
    ambient: [F; 4],
    lights: Vec<LightIn>,
    material: [[F; 4]; 4],
    power: F,
    world: [F; 12],
    vertices: Vec<([F; 3], [F; 3])>,
}

fn light(l: &LightIn) -> Light {
    let kind = [LightKind::Point, LightKind::Spot, LightKind::Directional][l.kind as usize % 3];
    let [a, b] = l.cones.map(|c| c.non_negative() % std::f32::consts::PI);
    let mut direction = F::v3(l.direction);
    if direction == Vec3::ZERO {
        direction = Vec3::Z;
    }
    Light {
        kind,
        diffuse: F::v4(l.colours[0]),
        specular: F::v4(l.colours[1]),
        ambient: F::v4(l.colours[2]),
        position: F::v3(l.position),
        direction,
        range: l.range.non_negative(),
        falloff: l.falloff.get(),
        attenuation0: l.att[0].non_negative(),
        attenuation1: l.att[1].non_negative(),
        attenuation2: l.att[2].non_negative(),
        theta: a.min(b),
        phi: a.max(b),
        // a bit above the kind's: spot and directional lights cast shadow maps
        casts_shadows: l.kind & 4 != 0,
    }
}

fn build(input: &SceneIn) -> Option<(engine::Scene, engine::hecs::Entity)> {
    if input.vertices.len() > 300 || input.lights.len() > 8 {
        return None;
    }
    let mut scene = engine::Scene::new();
    scene.world.spawn((Camera::look_at_perspective(
        Vec3::new(0.0, 1.0, -5.0),
        Vec3::ZERO,
        Vec3::Y,
        1.0,
        0.1,
        100.0,
    ),));
    let s = &mut scene.states;
    let f = input.flags;
    (s.lighting, s.specular_enable, s.local_viewer) = (f & 1 == 0, f & 2 != 0, f & 4 != 0);
    (s.normalize_normals, s.color_vertex) = (f & 8 != 0, f & 16 != 0);
    let src = |k: u8| {
        [
            MaterialSource::Material,
            MaterialSource::Color1,
            MaterialSource::Color2,
        ][(k % 3) as usize]
    };
    let q = input.sources;
    (s.diffuse_source, s.specular_source) = (src(q), src(q / 3));
    (s.ambient_source, s.emissive_source) = (src(q / 9), src(q / 27));
    s.ambient = F::v4(input.ambient);
    for l in &input.lights {
        scene.world.spawn((light(l),));
    }
    let w = input.world.map(F::get);
    let world = Mat4::from_cols_array(&[
        w[0], w[1], w[2], 0.0, w[3], w[4], w[5], 0.0, w[6], w[7], w[8], 0.0, w[9], w[10], w[11],
        1.0,
    ]);
    // Whole triangles: the input's vertices, padded from a default triangle.
    let pad = [Vec3::X, Vec3::Y, Vec3::Z];
    let mut vertices: Vec<engine::Vertex> = input
        .vertices
        .iter()
        .map(|(p, nrm)| engine::Vertex::new(F::v3(*p), F::v3(*nrm)))
        .collect();
    while vertices.len() % 3 != 0 || vertices.is_empty() {
        vertices.push(engine::Vertex::new(pad[vertices.len() % 3], Vec3::NEG_Z));
    }
    if !vertices
        .iter()
        .all(|v| world.transform_point3(v.position).is_finite())
    {
        return None;
    }
    let indices = (0..vertices.len() as u32).collect();
    let m = input.material.map(F::v4);
    let entity = scene.world.spawn((
        Mesh::new(MeshData::new(vertices, indices, f & 32 != 0, f & 64 != 0)),
        Material {
            diffuse: m[0],
            ambient: m[1],
            specular: m[2],
            emissive: m[3],
            power: input.power.non_negative().min(1e4),
        },
        engine::Transform {
            world_from_object: world,
        },
    ));
    Some((scene, entity))
}

thread_local! {
    static RENDERER: RefCell<Renderer> = RefCell::new(Renderer::headless().expect("a GPU adapter"));
    static INPUTS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// Every input may need new pipeline variants (about 2.7 MB each on lavapipe); the cache
/// keeps unused ones for `EVICT_AFTER_FRAMES` (a minute of a game), which at hundreds of
/// inputs a second would hold thousands. Dropping all but the current input's every 32
/// inputs bounds the fuzzer's memory (measured: flat at about 230 MB over 800 probes).
fn evict_now_and_then(r: &mut Renderer) {
    let n = INPUTS.with(|c| {
        c.set(c.get() + 1);
        c.get()
    });
    if n.is_multiple_of(32) {
        r.evict_unused_shaders(0);
    }
}

fuzz_target!(|input: SceneIn| {
    let Some((scene, entity)) = build(&input) else {
        return;
    };
    if std::env::var_os("FUZZ_EXPLAIN").is_some() {
        // replaying one input: what it built
        let inputs = engine::reference::entity_inputs(&scene, entity);
        eprintln!("states {:?}\ninputs {inputs:#?}", scene.states);
        let m = engine::reference::gpu_matrices(&scene, entity);
        eprintln!("matrices {m:?}");
        let mesh = scene.world.get::<&Mesh>(entity).unwrap();
        if let (Some(m), Some(i)) = (m, inputs.as_ref()) {
            for (v, r) in mesh.vertices.iter().zip(&i.vertices) {
                let e = engine::reference::enclosure::vertex_error(
                    &m,
                    v.position.as_dvec3(),
                    v.normal.as_dvec3(),
                    r.normal,
                );
                eprintln!("object {:?} error {e:?}", v.position);
            }
        }
    }
    let gpu = RENDERER.with(|r| {
        let mut r = r.borrow_mut();
        evict_now_and_then(&mut r);
        let out = r.probe_vertices(&scene, entity);
        if std::env::var_os("FUZZ_EXPLAIN").is_some() {
            eprintln!("gpu {out:?}\nstats {:?}", r.stats());
        }
        out
    });
    let gpu = match gpu {
        Ok(g) => g,
        // A valid scene the f32 path refuses must say why (e.g. bounds beyond f32); never
        // an internal error.
        Err(engine::RenderError::Internal(what)) => panic!("internal error: {what}"),
        Err(_) => return,
    };
    let reference = engine::reference::enclose_entity(&scene, entity).expect("fixed function");
    for (i, (g, (_, enc))) in gpu.iter().zip(&reference).enumerate() {
        assert!(
            g.color0.is_finite() && g.color1.is_finite(),
            "vertex {i}: NaN/inf"
        );
        for k in 0..4 {
            assert!(
                enc.color0[k].contains(g.color0[k] as f64),
                "vertex {i} color0[{k}]: {g:?} {enc:?}"
            );
            assert!(
                enc.color1[k].contains(g.color1[k] as f64),
                "vertex {i} color1[{k}]: {g:?} {enc:?}"
            );
        }
    }
});
