//! The fog stage of the stress suite: seeded random fog states (every vertex and table
//! mode, RANGEFOGENABLE, densities from 0 to 1e6, FOGSTART == FOGEND, START > END, ranges
//! from 1e-3 to 1e4) over quads from just beyond the near plane (w near 0) to the far
//! distance, under perspective (table fog from w) and orthographic cameras (from z), some
//! with the camera inside the fog. Every pixel's fog factor must be finite and in [0, 1];
//! table fog (evaluated per pixel, so comparable per pixel) must match the f64 mirror
//! within 1e-4 plus the factor's spread over a relative 2^-18 error of its coordinate (the
//! f32 interpolation of z or w). Vertex fog is interpolated from per-vertex factors, so its
//! pixels are held to [0, 1] only (the table counts them as ill-conditioned).

use engine::glam::{Vec3, Vec4};
use engine::reference::fog::table_fog;
use engine::reference::interval::Interval;
use engine::{
    Camera, FogMode, FogSource, Mesh, MeshData, Projection, RenderStates, Renderer, Scene, Vertex,
};

use super::{Rng, Stats};

const SIZE: u32 = 48;

impl Rng {
    fn fog_unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn fog_pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[(self.next() % items.len() as u64) as usize]
    }
}

fn random_states(rng: &mut Rng, ortho: bool) -> RenderStates {
    let modes = [FogMode::None, FogMode::Exp, FogMode::Exp2, FogMode::Linear];
    let scale = if ortho {
        1.0
    } else {
        rng.fog_pick(&[1e-3f32, 1.0, 30.0, 1e4])
    };
    let start = rng.fog_unit() * scale;
    let end = match rng.next() % 4 {
        0 => start,                  // START == END
        1 => start * rng.fog_unit(), // START > END
        _ => start + rng.fog_unit() * scale,
    };
    RenderStates {
        lighting: false,
        z_enable: false,
        cull_mode: engine::CullMode::None,
        fog_enable: true,
        fog_color: Vec4::new(0.2, 0.5, 0.8, 1.0),
        fog_vertex_mode: rng.fog_pick(&modes),
        fog_table_mode: rng.fog_pick(&modes),
        range_fog_enable: rng.next().is_multiple_of(2),
        fog_start: start,
        fog_end: end,
        fog_density: rng.fog_pick(&[0.0f32, 1e-3, 0.5, 10.0, 1e6]) * (0.5 + rng.fog_unit()),
        ..RenderStates::default()
    }
}

/// One seed: one scene of quads at random depths, each pixel recorded.
pub fn run(r: &mut Renderer, seed: u64, stats: &mut Stats) {
    let mut rng = Rng(seed.wrapping_mul(0x2545_f491_4f6c_dd1d) | 1);
    let ortho = rng.next().is_multiple_of(3);
    let near = rng.fog_pick(&[1e-4f32, 0.01, 0.5]);
    let projection = if ortho {
        Projection::Orthographic {
            height: 4.0,
            near,
            far: 100.0,
        }
    } else {
        Projection::Perspective {
            fov_y: 1.2,
            near,
            far: 1e4,
        }
    };
    let mut scene = Scene::new();
    scene.states = random_states(&mut rng, ortho);
    scene
        .world
        .spawn((Camera::look_at(Vec3::ZERO, Vec3::Z, Vec3::Y, projection),));
    for k in 0..4 {
        // from just past the near plane to far away
        let z = near * (1.0 + 1e-3)
            + rng.fog_unit().powi(3) * [0.01, 1.0, 50.0, 5e3][k] * if ortho { 0.01 } else { 1.0 };
        let (x0, y0) = (-2.5 + 2.5 * (k % 2) as f32, -2.5 + 2.5 * (k / 2) as f32);
        let s = if ortho { 1.0 } else { z.max(1e-3) };
        let v = |x: f32, y: f32| Vertex::new(Vec3::new(x * s, y * s, z), Vec3::ZERO);
        let quad = vec![
            v(x0, y0),
            v(x0, y0 + 2.5),
            v(x0 + 2.5, y0),
            v(x0 + 2.5, y0 + 2.5),
        ];
        let mesh = MeshData::new(quad, engine::mesh::strip_to_list(4), false, false);
        scene.world.spawn((Mesh::new(mesh),));
    }
    let g = r.gbuffer(&scene, SIZE, SIZE).unwrap();
    let camera = Camera::active(&scene.world).unwrap();
    let clip_from_view = camera.clip_from_view(1.0);
    let st = scene.states;
    let source = FogSource::of(
        st.fog_enable,
        st.fog_vertex_mode,
        st.fog_table_mode,
        st.range_fog_enable,
        &clip_from_view,
    );
    let clip_from_view = clip_from_view.as_dmat4();
    for p in 0..(SIZE * SIZE) as usize {
        if g.entity[p].is_none() {
            continue;
        }
        let got = f64::from(g.fog[p]);
        let enclosure = match source {
            FogSource::Table { mode, w } => {
                let clip = clip_from_view * g.view_position[p].as_dvec3().extend(1.0);
                let d = if w { clip.w } else { clip.z / clip.w };
                let f = |d: f64| table_fog(&st, mode, w, d, d);
                let e = d.abs() * 2f64.powi(-18) + 1e-12;
                let (a, b, c) = (f(d - e), f(d), f(d + e));
                Interval::new(a.min(b).min(c) - 1e-4, a.max(b).max(c) + 1e-4)
            }
            // per vertex, interpolated: any factor in [0, 1]
            _ => Interval::new(0.0, 1.0),
        };
        let reference = (enclosure.lo + enclosure.hi) / 2.0;
        stats.record(&[(got, reference, enclosure)], &[], |_| {
            format!("seed {seed} pixel {p}: {source:?}, states {st:?}")
        });
    }
}
