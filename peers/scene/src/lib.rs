//! The scene description both peer programs read (`peers/README.md`): the engine's runner
//! (`peers/engine`) and Bevy's (`peers/bevy`). One file per scene, written by
//! `peer-engine export` from the engine's own scene builders (the batching bench's cube
//! scenes, the game's level 1), so a scene is defined once.
//!
//! Everything is in D3D9's frame, the engine's: **left-handed**, y up, the camera looks
//! along +z, clockwise front faces, world units. A right-handed reader (Bevy) mirrors z
//! with [`mirror_z`] and reverses each triangle's winding; the picture is unchanged.

pub mod measure;
pub mod options;

pub use options::parse_size;

use std::path::Path;

use serde::{Deserialize, Serialize};

/// Most meshes, objects and lights a description may hold (checked before anything is
/// built): 1,000,000 objects, 4,096 meshes, 4,096 lights, 2^24 vertices per mesh.
pub const LIMITS: Limits = Limits {
    objects: 1_000_000,
    meshes: 4096,
    lights: 4096,
    vertices_per_mesh: 1 << 24,
    waves_per_water: 32,
};

/// Size limits of a description (see [`LIMITS`]).
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Objects.
    pub objects: usize,
    /// Meshes.
    pub meshes: usize,
    /// Lights.
    pub lights: usize,
    /// Vertices in one mesh.
    pub vertices_per_mesh: usize,
    /// Wave sources on one water object.
    pub waves_per_water: usize,
}

/// A whole scene: what to draw, how it is lit, where the camera is.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeerScene {
    /// Short name (the results table's row label).
    pub name: String,
    /// Background colour, RGBA 0..1.
    pub clear_color: [f32; 4],
    /// D3D9's `D3DRS_AMBIENT`, RGBA (unbounded).
    pub ambient: [f32; 4],
    /// D3D9's `D3DRS_SPECULARENABLE`.
    pub specular_enable: bool,
    /// D3D9's `D3DRS_LOCALVIEWER`.
    pub local_viewer: bool,
    /// D3D9's `D3DRS_NORMALIZENORMALS`.
    pub normalize_normals: bool,
    /// The one view.
    pub camera: PeerCamera,
    /// Meshes the objects share.
    pub meshes: Vec<PeerMesh>,
    /// Drawn objects.
    pub objects: Vec<PeerObject>,
    /// Lights (D3D9 parameters).
    pub lights: Vec<PeerLight>,
}

/// A perspective camera.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeerCamera {
    /// Eye position, world units.
    pub eye: [f32; 3],
    /// Unit view direction.
    pub forward: [f32; 3],
    /// Unit up vector (orthogonal to `forward`).
    pub up: [f32; 3],
    /// Vertical field of view, radians, (0, pi).
    pub fov_y: f32,
    /// Near plane distance, world units, > 0.
    pub near: f32,
    /// Far plane distance, world units, > near.
    pub far: f32,
}

/// An indexed triangle list.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeerMesh {
    /// Name (for messages).
    pub name: String,
    /// Object-space positions.
    pub positions: Vec<[f32; 3]>,
    /// Object-space normals, one per position.
    pub normals: Vec<[f32; 3]>,
    /// Three indices per triangle, clockwise front faces.
    pub indices: Vec<u32>,
}

/// D3D9's material (`D3DMATERIAL9`): colours RGBA, unbounded.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeerMaterial {
    /// Diffuse reflectance.
    pub diffuse: [f32; 4],
    /// Ambient reflectance.
    pub ambient: [f32; 4],
    /// Specular reflectance.
    pub specular: [f32; 4],
    /// Emitted colour.
    pub emissive: [f32; 4],
    /// Specular exponent, >= 0.
    pub power: f32,
}

/// One drawn object.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeerObject {
    /// Index into [`PeerScene::meshes`].
    pub mesh: usize,
    /// `world_from_object`, column-major (column-vector form: the 16 numbers of D3D9's
    /// row-vector `_11.._44` in order).
    pub world: [f32; 16],
    /// Its material.
    pub material: PeerMaterial,
    /// Present on a water surface: its mesh is displaced in the vertex shader.
    pub water: Option<Vec<PeerWave>>,
}

/// One damped travelling wave at the scene's instant, in the water's object xz plane:
/// `height = amplitude * exp(-spatial_damping * d) * sin(wavenumber * d + phase)`, `d` the
/// distance from `position`; normals from the analytic gradient.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeerWave {
    /// Centre (object x, object z).
    pub position: [f32; 2],
    /// Peak height now, world units.
    pub amplitude: f32,
    /// Radians per unit distance, > 0.
    pub wavenumber: f32,
    /// Phase now, radians, [-pi, pi).
    pub phase: f32,
    /// Amplitude decay per unit distance, >= 0.
    pub spatial_damping: f32,
}

/// D3D9's light types.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
pub enum PeerLightKind {
    /// `D3DLIGHT_DIRECTIONAL`.
    Directional,
    /// `D3DLIGHT_POINT`.
    Point,
    /// `D3DLIGHT_SPOT`.
    Spot,
}

/// D3D9's light (`D3DLIGHT9`), world space.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeerLight {
    /// Type.
    pub kind: PeerLightKind,
    /// Diffuse colour, RGBA.
    pub diffuse: [f32; 4],
    /// Specular colour, RGBA.
    pub specular: [f32; 4],
    /// Ambient colour, RGBA.
    pub ambient: [f32; 4],
    /// Position (point, spot).
    pub position: [f32; 3],
    /// Direction the light shines along (directional, spot).
    pub direction: [f32; 3],
    /// Range, world units (point, spot).
    pub range: f32,
    /// Constant, linear, quadratic attenuation.
    pub attenuation: [f32; 3],
    /// Spot inner cone angle, radians.
    pub theta: f32,
    /// Spot outer cone angle, radians.
    pub phi: f32,
    /// Spot falloff exponent.
    pub falloff: f32,
}

/// The mirror a right-handed reader applies to positions and directions: `(x, y, -z)`.
pub fn mirror_z(v: [f32; 3]) -> [f32; 3] {
    [v[0], v[1], -v[2]]
}

/// Why a description cannot be used: the file, where, and what is wrong.
#[derive(Debug)]
pub struct SceneError(pub String);

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SceneError {}

/// Most bytes [`PeerScene::load`] reads: 256 MiB.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

impl PeerScene {
    /// Reads and checks a description (RON). Errors name the file, the line and column,
    /// and the field.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let shown = path.display();
        let meta = std::fs::metadata(path)
            .map_err(|e| SceneError(format!("{shown}: cannot read: {e}")))?;
        if !meta.is_file() {
            return Err(SceneError(format!("{shown}: not a regular file")));
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(SceneError(format!(
                "{shown}: {} bytes, more than the {MAX_FILE_BYTES}-byte cap",
                meta.len()
            )));
        }
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError(format!("{shown}: cannot read: {e}")))?;
        // syntax errors start with "line:column:", content errors with the field
        Self::parse(&text).map_err(|e| {
            let sep = if e.starts_with(|c: char| c.is_ascii_digit()) {
                ":"
            } else {
                ": "
            };
            SceneError(format!("{shown}{sep}{e}"))
        })
    }

    /// Parses and checks RON text. Syntax errors start with `line:column:`, errors in the
    /// content with the field (`objects[3].mesh: ...`).
    pub fn parse(text: &str) -> Result<Self, String> {
        let scene: PeerScene = ron::from_str(text)
            .map_err(|e| format!("{}:{}: {}", e.position.line, e.position.col, e.code))?;
        scene.check()?;
        Ok(scene)
    }

    /// Writes the description as RON (compact: one object per line).
    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(2)
            .compact_arrays(true);
        ron::ser::to_string_pretty(self, config).expect("plain data serialises")
    }

    /// Checks sizes, indices and numbers (finite, in range).
    pub fn check(&self) -> Result<(), String> {
        let over = |what: &str, n: usize, max: usize| {
            (n > max).then(|| format!("{what}: {n}, more than the limit of {max}"))
        };
        if let Some(e) = [
            over("objects", self.objects.len(), LIMITS.objects),
            over("meshes", self.meshes.len(), LIMITS.meshes),
            over("lights", self.lights.len(), LIMITS.lights),
        ]
        .into_iter()
        .flatten()
        .next()
        {
            return Err(e);
        }
        let c = &self.camera;
        finite("camera", &[c.eye, c.forward, c.up].concat())?;
        if !(c.fov_y > 0.0 && c.fov_y < std::f32::consts::PI) {
            return Err(format!("camera.fov_y: {} is not in (0, pi)", c.fov_y));
        }
        check_camera_basis(c)?;
        if !(c.near > 0.0 && c.far > c.near && c.far.is_finite()) {
            return Err(format!(
                "camera: near {} and far {} need 0 < near < far",
                c.near, c.far
            ));
        }
        for (i, m) in self.meshes.iter().enumerate() {
            check_mesh(m).map_err(|e| format!("meshes[{i}] ({}): {e}", m.name))?;
        }
        for (i, o) in self.objects.iter().enumerate() {
            check_object(o, self.meshes.len()).map_err(|e| format!("objects[{i}].{e}"))?;
        }
        for (i, l) in self.lights.iter().enumerate() {
            let numbers = [
                &l.diffuse[..],
                &l.specular,
                &l.ambient,
                &l.position,
                &l.direction,
                &l.attenuation,
                &[l.range, l.theta, l.phi, l.falloff],
            ]
            .concat();
            finite(&format!("lights[{i}]"), &numbers)?;
            check_light(l).map_err(|e| format!("lights[{i}].{e}"))?;
        }
        Ok(())
    }
}

fn finite(what: &str, values: &[f32]) -> Result<(), String> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(format!("{what}: value {k} ({}) is not finite", values[k])),
        None => Ok(()),
    }
}

/// The ranges the light's fields document (beyond being finite).
fn check_light(l: &PeerLight) -> Result<(), String> {
    if l.range < 0.0 {
        return Err(format!("range: {} is negative", l.range));
    }
    if let Some(k) = l.attenuation.iter().position(|&a| a < 0.0) {
        return Err(format!(
            "attenuation[{k}]: {} is negative",
            l.attenuation[k]
        ));
    }
    let pi = std::f32::consts::PI;
    if l.kind == PeerLightKind::Spot && !(0.0 <= l.theta && l.theta <= l.phi && l.phi <= pi) {
        return Err(format!(
            "theta, phi: {} and {} need 0 <= theta <= phi <= pi",
            l.theta, l.phi
        ));
    }
    Ok(())
}

/// Whether `v` is a unit vector (to 1e-3).
fn unit(v: [f32; 3]) -> bool {
    let len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    (len2 - 1.0).abs() < 2e-3
}

/// The camera's direction vectors: unit length and orthogonal (to 1e-3).
fn check_camera_basis(c: &PeerCamera) -> Result<(), String> {
    let dot = c.forward[0] * c.up[0] + c.forward[1] * c.up[1] + c.forward[2] * c.up[2];
    if !unit(c.forward) || !unit(c.up) || dot.abs() > 1e-3 {
        return Err(format!(
            "camera: forward {:?} and up {:?} must be orthogonal unit vectors",
            c.forward, c.up
        ));
    }
    Ok(())
}

fn check_mesh(m: &PeerMesh) -> Result<(), String> {
    if m.positions.len() > LIMITS.vertices_per_mesh {
        return Err(format!(
            "positions: {} vertices, more than the limit of {}",
            m.positions.len(),
            LIMITS.vertices_per_mesh
        ));
    }
    if m.normals.len() != m.positions.len() {
        return Err(format!(
            "normals: {} normals for {} positions",
            m.normals.len(),
            m.positions.len()
        ));
    }
    if !m.indices.len().is_multiple_of(3) {
        return Err(format!(
            "indices: {} is not a multiple of 3",
            m.indices.len()
        ));
    }
    if let Some(k) = m
        .indices
        .iter()
        .position(|&i| i as usize >= m.positions.len())
    {
        return Err(format!(
            "indices[{k}]: {} is out of range ({} vertices)",
            m.indices[k],
            m.positions.len()
        ));
    }
    finite("positions", &m.positions.concat())?;
    finite("normals", &m.normals.concat())
}

fn check_object(o: &PeerObject, meshes: usize) -> Result<(), String> {
    if o.mesh >= meshes {
        return Err(format!(
            "mesh: {} is out of range ({meshes} meshes)",
            o.mesh
        ));
    }
    finite("world", &o.world)?;
    let m = &o.material;
    finite(
        "material",
        &[
            &m.diffuse[..],
            &m.ambient,
            &m.specular,
            &m.emissive,
            &[m.power],
        ]
        .concat(),
    )?;
    if m.power < 0.0 {
        return Err(format!("material.power: {} is negative", m.power));
    }
    if let Some(waves) = &o.water {
        if waves.len() > LIMITS.waves_per_water {
            return Err(format!(
                "water: {} waves, more than the limit of {}",
                waves.len(),
                LIMITS.waves_per_water
            ));
        }
        for (k, w) in waves.iter().enumerate() {
            let v = [
                w.position[0],
                w.position[1],
                w.amplitude,
                w.wavenumber,
                w.phase,
                w.spatial_damping,
            ];
            finite(&format!("water[{k}]"), &v)?;
            if w.wavenumber <= 0.0 || w.spatial_damping < 0.0 {
                return Err(format!(
                    "water[{k}]: needs wavenumber > 0 and spatial_damping >= 0"
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> PeerScene {
        PeerScene {
            name: "tiny".into(),
            clear_color: [0.0, 0.0, 0.0, 1.0],
            ambient: [0.1; 4],
            specular_enable: false,
            local_viewer: true,
            normalize_normals: false,
            camera: PeerCamera {
                eye: [0.0, 0.0, -5.0],
                forward: [0.0, 0.0, 1.0],
                up: [0.0, 1.0, 0.0],
                fov_y: 1.0,
                near: 0.5,
                far: 100.0,
            },
            meshes: vec![PeerMesh {
                name: "tri".into(),
                positions: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                normals: vec![[0.0, 0.0, -1.0]; 3],
                indices: vec![0, 2, 1],
            }],
            objects: vec![PeerObject {
                mesh: 0,
                world: [
                    1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
                ],
                material: PeerMaterial {
                    diffuse: [1.0; 4],
                    ambient: [1.0; 4],
                    specular: [0.0; 4],
                    emissive: [0.0; 4],
                    power: 0.0,
                },
                water: None,
            }],
            lights: vec![],
        }
    }

    #[test]
    fn round_trips_through_ron() {
        let s = tiny();
        assert_eq!(PeerScene::parse(&s.to_ron()).unwrap(), s);
    }

    #[test]
    fn bad_input_names_line_and_field() {
        let mut s = tiny();
        s.meshes[0].indices[1] = 7;
        let e = PeerScene::parse(&s.to_ron()).unwrap_err();
        assert!(
            e.contains("meshes[0] (tri): indices[1]: 7 is out of range"),
            "{e}"
        );
        let mut s = tiny();
        s.objects[0].material.power = -1.0;
        let e = PeerScene::parse(&s.to_ron()).unwrap_err();
        assert!(
            e.starts_with("objects[0].material.power: -1 is negative"),
            "{e}"
        );
        assert_eq!(parse_size("640x360"), Ok((640, 360)));
        assert!(parse_size("0x360").is_err() && parse_size("640").is_err());
        let text = tiny().to_ron().replace("fov_y", "fov_why");
        let e = PeerScene::parse(&text).unwrap_err();
        assert!(e.contains("fov_why"), "{e}");
        let line = text.lines().position(|l| l.contains("fov_why")).unwrap() + 1;
        assert!(e.starts_with(&format!("{line}:")), "{e}");
    }
}
