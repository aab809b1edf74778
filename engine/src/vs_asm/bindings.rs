//! The values the engine writes into a vertex shader's constant registers ([`VsBindings`],
//! opt-in per program), one table ([`Bound::ROWS`]) that the checker, the WGSL translation
//! (`wgsl.rs`) and the f64 side ([`BoundValues`], `VsAsm::constant_file`) all read.
//!
//! Precedence of a register's value, lowest first: the host's constants (as
//! SetVertexShaderConstantF at registration), the entity's `ShaderConstants`, the
//! bindings, and the program's `def`s (D3D9: a `def` overrides the API's value).

use glam::DMat4;

use super::isa;

/// A value the engine knows, bound to consecutive constant registers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Bound {
    /// The transposed world-view-projection (the DirectX SDK samples' c0..c3: `m4x4 oPos,
    /// v0, c0` gives the clip position).
    WorldViewProjection,
    /// The transposed world matrix (`m4x3 r, v0, c[n]` gives the world position).
    World,
    /// The transposed world-view matrix (D3D9 lights in camera space: `m4x3 r, v0, c[n]`
    /// gives the camera-space position, and the light binding is in camera space).
    WorldView,
    /// The scene time in seconds in `.x` (y, z, w keep their constant values).
    Time,
    /// The entity's material: diffuse, ambient, specular, emissive, (power, 0, 0, 0).
    Material,
    /// Light `k` of the scene (entity order; zeros when there are fewer): its camera-space
    /// position (w 1), camera-space direction (w 0), diffuse, specular, ambient, (att0,
    /// att1, att2, range).
    Light(u8),
}

impl Bound {
    /// Registers each binding takes.
    pub fn rows(self) -> u16 {
        match self {
            Bound::WorldViewProjection | Bound::World | Bound::WorldView => 4,
            Bound::Time => 1,
            Bound::Material => 5,
            Bound::Light(_) => 6,
        }
    }

    /// The WGSL of row `k` (a WGSL `u32` expression) in `shader_vertex` (its lets `wvp`,
    /// `world`, `wv`, `mat`; time: `.x` only, the caller fills y, z, w).
    pub fn wgsl_row(self, k: &str) -> String {
        match self {
            Bound::WorldViewProjection => format!("vsasm_row(wvp, {k})"),
            Bound::World => format!("vsasm_row(world, {k})"),
            Bound::WorldView => format!("vsasm_row(wv, {k})"),
            Bound::Time => "vec4<f32>(frame.time, 0.0, 0.0, 0.0)".into(),
            Bound::Material => format!("vsasm_material(mat, {k})"),
            Bound::Light(l) => format!("vsasm_light({l}u, {k})"),
        }
    }
}

/// Which values the engine binds to which registers (`None`: not bound). Bindings lie in
/// c0..c95 and do not overlap ([`VsBindings::check`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct VsBindings {
    /// `c[n..n+4]`: [`Bound::WorldViewProjection`].
    pub world_view_projection: Option<u16>,
    /// `c[n].x`: [`Bound::Time`].
    pub time: Option<u16>,
    /// `c[n..n+4]`: [`Bound::World`] (a rigid transform's `m3x3 r, v3, c[n]` is the world
    /// normal).
    pub world: Option<u16>,
    /// `c[n..n+4]`: [`Bound::WorldView`].
    pub world_view: Option<u16>,
    /// `c[n..n+5]`: [`Bound::Material`].
    pub material: Option<u16>,
    /// `c[n..n+6]` and the light's number `k`: [`Bound::Light`].
    pub light: Option<(u16, u8)>,
}

impl VsBindings {
    /// Every binding that is on: (name, value, first register).
    pub fn ranges(&self) -> Vec<(&'static str, Bound, u16)> {
        let light = self.light.map(|(n, k)| (n, Bound::Light(k)));
        [
            (
                "world_view_projection",
                self.world_view_projection
                    .map(|n| (n, Bound::WorldViewProjection)),
            ),
            ("world", self.world.map(|n| (n, Bound::World))),
            ("world_view", self.world_view.map(|n| (n, Bound::WorldView))),
            ("time", self.time.map(|n| (n, Bound::Time))),
            ("material", self.material.map(|n| (n, Bound::Material))),
            ("light", light),
        ]
        .into_iter()
        .filter_map(|(name, b)| b.map(|(n, bound)| (name, bound, n)))
        .collect()
    }

    /// Checks that every binding lies within c0..c95 and that no two overlap.
    pub fn check(&self) -> Result<(), String> {
        let ranges: Vec<(&str, u32, u32)> = self
            .ranges()
            .into_iter()
            .map(|(name, b, n)| (name, u32::from(n), u32::from(n) + u32::from(b.rows())))
            .collect();
        for &(name, start, end) in &ranges {
            if end > u32::from(isa::CONSTANTS) {
                return Err(format!("the {name} binding c{start}.. passes c95"));
            }
        }
        for (k, a) in ranges.iter().enumerate() {
            if let Some(b) = ranges[k + 1..].iter().find(|b| a.1 < b.2 && b.1 < a.2) {
                return Err(format!("the {} and {} bindings overlap", a.0, b.0));
            }
        }
        Ok(())
    }

    /// The binding of register `i` and its row, if bound.
    pub fn at(&self, i: u16) -> Option<(Bound, u16)> {
        self.ranges()
            .into_iter()
            .find(|(_, b, n)| (*n..*n + b.rows()).contains(&i))
            .map(|(_, b, n)| (b, i - n))
    }
}

/// What the bound values are for one entity, in f64 (the raster's and tests' side).
#[derive(Clone, Debug, Default)]
pub struct BoundValues {
    /// Clip from object (row-vector form transposed: the glam matrix).
    pub clip_from_object: DMat4,
    /// World from object.
    pub world_from_object: DMat4,
    /// Camera from object.
    pub view_from_object: DMat4,
    /// Scene time, seconds (as the GPU reads it: an f32).
    pub time: f64,
    /// The material's rows ([`Bound::Material`]).
    pub material: [[f64; 4]; 5],
    /// Each scene light's rows ([`Bound::Light`]), in entity order.
    pub lights: Vec<[[f64; 4]; 6]>,
}

impl BoundValues {
    /// Row `k` of `bound` (time: `.x` only, the caller keeps y, z, w).
    pub fn row(&self, bound: Bound, k: u16) -> [f64; 4] {
        let k = k as usize;
        match bound {
            Bound::WorldViewProjection => self.clip_from_object.row(k).to_array(),
            Bound::World => self.world_from_object.row(k).to_array(),
            Bound::WorldView => self.view_from_object.row(k).to_array(),
            Bound::Time => [self.time, 0.0, 0.0, 0.0],
            Bound::Material => self.material[k],
            Bound::Light(l) => self.lights.get(l as usize).map_or([0.0; 4], |r| r[k]),
        }
    }
}

impl BoundValues {
    /// The values `entity` of `scene` binds, seen through `view_from_world` (f64), its
    /// object at `clip_from_object` and `world_from_object`; material and lights as the GPU
    /// reads them (their f32 values; lights in camera space as the frame extracts them).
    pub fn of_entity(
        scene: &crate::Scene,
        entity: hecs::Entity,
        view_from_world: &DMat4,
        (clip_from_object, world_from_object): (DMat4, DMat4),
    ) -> Self {
        let m = scene
            .world
            .get::<&crate::Material>(entity)
            .map(|m| *m)
            .unwrap_or_default();
        let v = |c: glam::Vec4| c.as_dvec4().to_array();
        let material = [
            v(m.diffuse),
            v(m.ambient),
            v(m.specular),
            v(m.emissive),
            [f64::from(m.power), 0.0, 0.0, 0.0],
        ];
        let mut lights: Vec<(hecs::Entity, crate::Light)> = scene
            .world
            .query::<(hecs::Entity, &crate::Light)>()
            .iter()
            .map(|(e, l)| (e, *l))
            .collect();
        lights.sort_by_key(|(e, _)| e.id());
        let lights = lights
            .iter()
            .map(|(e, l)| {
                let x = crate::render::frame::extract::extract_light(*e, l, view_from_world);
                let [a0, a1, a2] = x.attenuation.map(f64::from);
                [
                    x.position.as_dvec3().extend(1.0).to_array(),
                    x.direction.as_dvec3().extend(0.0).to_array(),
                    v(x.diffuse),
                    v(x.specular),
                    v(x.ambient),
                    [a0, a1, a2, f64::from(x.range)],
                ]
            })
            .collect();
        Self {
            clip_from_object,
            world_from_object,
            view_from_object: *view_from_world * world_from_object,
            // the GPU reads the frame's f32 time
            time: f64::from(scene.time.seconds as f32),
            material,
            lights,
        }
    }
}

/// The helpers the bindings' WGSL calls (`vsasm_row`, `vsasm_material`, `vsasm_light`).
pub const BINDING_HELPERS: &str = "
fn vsasm_row(m: mat4x4<f32>, k: u32) -> vec4<f32> {
    return vec4<f32>(m[0][k], m[1][k], m[2][k], m[3][k]);
}
fn vsasm_material(m: MaterialData, row: u32) -> vec4<f32> {
    switch row {
        case 0u: { return m.diffuse; }
        case 1u: { return m.ambient; }
        case 2u: { return m.specular; }
        case 3u: { return m.emissive; }
        default: { return vec4<f32>(m.power, 0.0, 0.0, 0.0); }
    }
}
fn vsasm_light(index: u32, row: u32) -> vec4<f32> {
    if (index >= frame.light_count) {
        return vec4<f32>(0.0);
    }
    let l = lights[index];
    switch row {
        case 0u: { return vec4<f32>(l.position.xyz, 1.0); }
        case 1u: { return vec4<f32>(l.direction.xyz, 0.0); }
        case 2u: { return l.diffuse; }
        case 3u: { return l.specular; }
        case 4u: { return l.ambient; }
        default: { return vec4<f32>(l.att0, l.att1, l.att2, l.range); }
    }
}
";
