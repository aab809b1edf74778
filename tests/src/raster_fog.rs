//! Fog in the f64 raster (`engine::reference::fog`): which fog the scene's states and
//! projection select, each vertex's factor (vertex fog from its camera-space position, or
//! its specular alpha) interpolated perspective-correct, or per pixel from the depth z or
//! the clip w (table fog).

use engine::glam::{DMat4, DVec4};
use engine::reference::fog::{apply_fog, fog_factor, table_fog, vertex_fog};
use engine::{FogSource, Mesh, Scene};

/// The fog of one entity in the raster.
pub struct RasterFog {
    /// The fog source of the frame.
    pub source: FogSource,
    /// Per vertex: its factor (vertex fog, specular alpha), its z (screen-z table fog),
    /// else 1.
    pub per_vertex: Vec<f64>,
}

impl RasterFog {
    /// The fog of an entity drawing `mesh` whose vertices are at `clip` (a pre-transformed
    /// mesh: vertex fog from the specular alpha, table fog from the vertex z; a vertex
    /// shader's, `shader_fog` its oFog per vertex: vertex fog from it, table fog from z).
    pub fn new(
        scene: &Scene,
        clip_from_view: &DMat4,
        clip: &[DVec4],
        mesh: &Mesh,
        shader_fog: Option<&[f64]>,
    ) -> RasterFog {
        let s = &scene.states;
        let mut source = FogSource::of(
            s.fog_enable,
            s.fog_vertex_mode,
            s.fog_table_mode,
            s.range_fog_enable,
            &clip_from_view.as_mat4(),
        );
        if mesh.pretransformed {
            source = source.pretransformed();
        }
        if shader_fog.is_some() {
            source = source.vertex_shader();
        }
        // the specular alpha (0 without the stream: D3D9's black default)
        let specular_alpha = |v: usize| match mesh.has_color2 {
            true => f64::from(mesh.vertices[v].color2.w).clamp(0.0, 1.0),
            false => 0.0,
        };
        let view_from_clip = clip_from_view.inverse();
        let per_vertex = (0..clip.len())
            .map(|v| match source {
                FogSource::Vertex { mode, range } => {
                    // camera space from clip space (the raster's projections are invertible;
                    // a singular one gives NaN, and the pixel is then not compared)
                    let eye = view_from_clip * clip[v];
                    vertex_fog(s, mode, range, eye.truncate() / eye.w)
                }
                FogSource::Specular => specular_alpha(v),
                // the vertex z as given, interpolated
                FogSource::ScreenZ { .. } => f64::from(mesh.vertices[v].position.z),
                // the shader's oFog, saturated per vertex
                FogSource::Shader => shader_fog.map_or(0.0, |f| f[v].clamp(0.0, 1.0)),
                _ => 1.0,
            })
            .collect();
        RasterFog { source, per_vertex }
    }

    /// The factor at a pixel: `interpolated` the perspective-correct interpolation of
    /// [`RasterFog::per_vertex`], `z` the depth and `w` the clip w there.
    pub fn factor(&self, scene: &Scene, interpolated: f64, z: f64, w: f64) -> f64 {
        match self.source {
            FogSource::Off => 1.0,
            FogSource::Specular | FogSource::Vertex { .. } | FogSource::Shader => {
                interpolated.clamp(0.0, 1.0)
            }
            FogSource::Table { mode, w: from_w } => table_fog(&scene.states, mode, from_w, z, w),
            FogSource::ScreenZ { mode } => fog_factor(&scene.states, mode, interpolated, true),
        }
    }

    /// `c` fogged by `f` (unchanged without fog).
    pub fn apply(&self, scene: &Scene, c: DVec4, f: f64) -> DVec4 {
        if self.source == FogSource::Off {
            c
        } else {
            apply_fog(&scene.states, c, f)
        }
    }
}
