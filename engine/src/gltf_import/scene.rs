//! Whole glTF scenes ([`load_gltf_scene`]): every mesh node as an object with its material
//! and textures, every camera node as a [`Camera`], every `KHR_lights_punctual` light node
//! as a [`Light`], with the handedness rule of the mesh import (z mirrored).
//!
//! # The mapping to D3D9
//!
//! - **Materials**: `baseColorFactor` is the diffuse and ambient colour; `emissiveFactor`
//!   times `KHR_materials_emissive_strength` the emissive colour. `baseColorTexture` is
//!   stage 0 (D3D9's default MODULATE with the lit colour) and the emissive texture stage 1,
//!   which adds texel x emissive colour after it (glTF's `emissiveTexture x
//!   emissiveFactor`): the material's emissive term is then 0 and stage 1 is
//!   MULTIPLYADD(CURRENT, TEXTURE, CONSTANT = emissive); an emissive channel above 1 (the
//!   strength extension) goes through MODULATE4X(TEXTURE, CONSTANT = emissive / 4) into
//!   TEMP and an ADD(CURRENT, TEMP) stage, exact up to 4 (CONSTANT is a D3DCOLOR; higher
//!   channels saturate). Textures are sampled as stored
//!   (no sRGB decode: the engine writes UNORM as D3D9). glTF's UV origin is the image's top
//!   left, as D3D9's: coordinates are not flipped. `TEXCOORD_1` is texture-coordinate set 1.
//! - **Samplers**: REPEAT / MIRRORED_REPEAT / CLAMP_TO_EDGE are WRAP / MIRROR / CLAMP;
//!   NEAREST / LINEAR are POINT / LINEAR; the `*_MIPMAP_*` minification filters set
//!   MIPFILTER POINT or LINEAR; an absent filter is LINEAR (trilinear for minification).
//! - **Cameras**: perspective `yfov` (radians), `znear`, `zfar` (absent: 1e4 x `znear`);
//!   the aspect is the target's (glTF's `aspectRatio` is a hint). Orthographic `ymag` is
//!   half the view height. The camera looks along its node's -z, which the mirror makes +z.
//! - **Lights**: the colour times the intensity (point and spot: candela, so with D3D9's
//!   `att2 = 1` the lit colour at distance d is intensity / d^2 lux; directional: lux), one
//!   D3D9 colour unit per lux. Spot cones are half angles in glTF: `theta = 2 inner`,
//!   `phi = 2 outer`; glTF's smooth falloff (the cosine ramp squared) is D3D9's with
//!   `falloff = 2` exactly. `range` is D3D9's range, a hard cut; glTF's window
//!   `max(0, 1 - (d / range)^4)` is not expressible, so the engine's light is too bright by
//!   a factor up to 1 / that window (at d = range / 2: 6.7 %, at 0.9 range: 2.9x, 0 past
//!   range in both); without `range` the light reaches `f32::MAX`.
//!
//! Not imported (errors when the file marks them required): extensions other than
//! `KHR_lights_punctual`, `KHR_materials_emissive_strength`.

use std::path::Path;

use glam::{Mat4, Vec3, Vec4};

use super::{walk_nodes, GltfError};
use crate::camera::{Camera, Projection};
use crate::light::{Light, LightKind};
use crate::material::Material;
use crate::mesh::Mesh;
use crate::sampler::{SamplerStates, TextureAddress, TextureFilter, Textures};
use crate::texture::{load_texture, load_texture_bytes, Texture, TextureLoadOptions};
use crate::transform::Transform;

/// The extensions the import reads; any other one marked required is an error.
pub const SUPPORTED_EXTENSIONS: [&str; 2] =
    ["KHR_lights_punctual", "KHR_materials_emissive_strength"];

/// D3D9 colour units per lux of glTF light (module docs).
pub const COLOUR_PER_LUX: f32 = 1.0;

/// One mesh node's primitive as an entity's components.
#[derive(Debug)]
pub struct GltfObject {
    /// `node name / mesh name / primitive index`.
    pub name: String,
    /// The mesh.
    pub mesh: Mesh,
    /// Its world transform.
    pub transform: Transform,
    /// Its material (module docs).
    pub material: Material,
    /// Its textures (base colour at stage 0, emissive at stage 1), if any.
    pub textures: Option<Textures>,
}

/// A whole imported scene.
#[derive(Debug, Default)]
pub struct GltfScene {
    /// The mesh objects, in node traversal order.
    pub objects: Vec<GltfObject>,
    /// The cameras, in node traversal order (the first is the scene's active camera).
    pub cameras: Vec<Camera>,
    /// The lights.
    pub lights: Vec<Light>,
    /// The external files read besides the glTF itself: buffers, then images (what a
    /// viewer watches).
    pub files: Vec<std::path::PathBuf>,
}

impl GltfScene {
    /// Moves everything by `m` (`world_from_object` of the whole scene): objects' transforms,
    /// light positions and directions, camera views.
    pub fn transform(&mut self, m: &Mat4) {
        for o in &mut self.objects {
            o.transform.world_from_object = *m * o.transform.world_from_object;
        }
        for l in &mut self.lights {
            l.position = m.transform_point3(l.position);
            l.direction = m.transform_vector3(l.direction).normalize_or_zero();
        }
        let inverse = m.inverse();
        for c in &mut self.cameras {
            c.view_from_world *= inverse;
        }
    }

    /// Spawns everything into `world`: cameras first (so the file's first camera is the
    /// active one unless the world already has one), then lights, then objects.
    pub fn spawn(&self, world: &mut hecs::World) -> Vec<hecs::Entity> {
        let mut out = Vec::new();
        out.extend(self.cameras.iter().map(|c| world.spawn((*c,))));
        out.extend(self.lights.iter().map(|l| world.spawn((*l,))));
        for o in &self.objects {
            let e = world.spawn((o.mesh.clone(), o.transform, o.material));
            if let Some(t) = &o.textures {
                let _ = world.insert_one(e, t.clone());
            }
            out.push(e);
        }
        out
    }
}

/// Loads a whole `.gltf` / `.glb` scene (module docs). Errors name the file and the glTF
/// element: everything [`super::load_gltf`] checks, plus images (missing files, bad data,
/// which image), unsupported required extensions, and non-finite light or camera values.
pub fn load_gltf_scene(path: impl AsRef<Path>) -> Result<GltfScene, GltfError> {
    let path = path.as_ref();
    let err = |message: String| GltfError {
        path: path.to_path_buf(),
        message,
    };
    let bytes = crate::file_input::read_gltf(path).map_err(|e| err(format!("cannot read: {e}")))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let gltf = super::parse(&bytes).map_err(err)?;
    check_extensions(&gltf.document).map_err(err)?;
    let buffers = super::load_buffers(&gltf, Some(dir)).map_err(err)?;
    let images = Images {
        document: &gltf.document,
        buffers: &buffers,
        dir,
        name: path.display().to_string(),
        loaded: std::cell::RefCell::new(Default::default()),
    };
    let mut scene = GltfScene {
        files: super::external_buffers(&gltf, Some(dir)),
        ..Default::default()
    };
    scene
        .files
        .extend(gltf.document.images().filter_map(|i| match i.source() {
            gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
                Some(dir.join(uri))
            }
            _ => None,
        }));
    let mirror = Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0));
    walk_nodes(&gltf.document, |node, world_rh| {
        let world = mirror * world_rh * mirror;
        if let Some(mesh) = node.mesh() {
            for primitive in mesh.primitives() {
                let mut part = super::read_part(node, &mesh, &primitive, &buffers)?;
                part.world_from_object = world;
                let site = format!("mesh {} primitive {}", mesh.index(), primitive.index());
                super::check_world_positions(&part, node.index(), &site)?;
                let object = GltfObject {
                    name: part.name,
                    mesh: Mesh::new(part.mesh),
                    transform: Transform {
                        world_from_object: world,
                    },
                    material: material(&primitive.material()),
                    textures: images.textures(&primitive.material())?,
                };
                scene
                    .objects
                    .push(emissive_stages(object, &primitive.material()));
            }
        }
        if let Some(camera) = node.camera() {
            scene.cameras.push(camera_of(&camera, world, node.index())?);
        }
        if let Some(light) = node.light() {
            scene.lights.push(light_of(&light, world, node.index())?);
        }
        Ok(())
    })
    .map_err(err)?;
    Ok(scene)
}

/// Refuses a required extension the import does not read.
fn check_extensions(document: &gltf::Document) -> Result<(), String> {
    for ext in document.extensions_required() {
        if !SUPPORTED_EXTENSIONS.contains(&ext) {
            return Err(format!(
                "extensionsRequired names {ext:?}, which this import does not support \
                 (supported: {})",
                SUPPORTED_EXTENSIONS.join(", ")
            ));
        }
    }
    Ok(())
}

/// The D3D9 material of a glTF material (module docs).
fn material(m: &gltf::Material) -> Material {
    let base = Vec4::from_array(m.pbr_metallic_roughness().base_color_factor());
    let strength = m.emissive_strength().unwrap_or(1.0);
    let emissive = Vec3::from_array(m.emissive_factor()) * strength;
    Material {
        diffuse: base,
        ambient: base,
        emissive: emissive.extend(1.0),
        ..Default::default()
    }
}

/// With an emissive texture at stage 1, the emissive colour moves from the material into
/// the texture stages (module docs).
fn emissive_stages(mut object: GltfObject, m: &gltf::Material) -> GltfObject {
    use crate::stage_ops::{ArgSource, ResultArg, StageOps, TextureArg, TextureOp};
    let Some(textures) = object.textures.as_mut() else {
        return object;
    };
    if m.emissive_texture().is_none() || textures.stages[1].is_none() {
        return object;
    }
    let emissive = object.material.emissive.truncate();
    object.material.emissive = Vec4::new(0.0, 0.0, 0.0, 1.0);
    let arg = TextureArg::new;
    let (tex, cur, constant) = (
        arg(ArgSource::Texture),
        arg(ArgSource::Current),
        arg(ArgSource::Constant),
    );
    let mut add = StageOps::default_for(1);
    if emissive.max_element() <= 1.0 {
        add.color_op = TextureOp::MultiplyAdd;
        add.color_args = [cur, tex, constant];
        add.constant = emissive.max(Vec3::ZERO).extend(1.0);
        textures.set_ops(1, add);
    } else {
        let mut scaled = add.color(TextureOp::Modulate4x, tex, constant);
        scaled.constant = (emissive / 4.0).clamp(Vec3::ZERO, Vec3::ONE).extend(1.0);
        scaled.result = ResultArg::Temp;
        let sum = StageOps::default_for(2).color(TextureOp::Add, cur, arg(ArgSource::Temp));
        textures.set_ops(1, scaled).set_ops(2, sum);
    }
    object
}

/// A camera node's camera: the inverse of its (mirrored) world transform, its projection.
fn camera_of(c: &gltf::Camera, world: Mat4, node: usize) -> Result<Camera, String> {
    let projection = match c.projection() {
        gltf::camera::Projection::Perspective(p) => Projection::Perspective {
            fov_y: p.yfov(),
            near: p.znear(),
            far: p.zfar().unwrap_or(p.znear() * 1e4),
        },
        gltf::camera::Projection::Orthographic(o) => Projection::Orthographic {
            height: 2.0 * o.ymag(),
            near: o.znear(),
            far: o.zfar(),
        },
    };
    let camera = Camera {
        view_from_world: world.inverse(),
        origin: glam::DVec3::ZERO,
        projection,
    };
    if !camera.view_from_world.is_finite() {
        return Err(format!(
            "node {node}: camera transform is singular or not finite"
        ));
    }
    projection
        .validate()
        .map_err(|e| format!("node {node}: camera {}: {e}", c.index()))?;
    Ok(camera)
}

/// A light node's light (module docs).
fn light_of(
    l: &gltf::khr_lights_punctual::Light,
    world: Mat4,
    node: usize,
) -> Result<Light, String> {
    use gltf::khr_lights_punctual::Kind;
    let colour = Vec3::from_array(l.color()) * l.intensity() * COLOUR_PER_LUX;
    if !colour.is_finite() {
        return Err(format!(
            "node {node}: light {} colour x intensity is not finite",
            l.index()
        ));
    }
    // glTF lights shine along their node's -z; the mirror makes that +z
    let direction = world.transform_vector3(Vec3::Z).normalize_or_zero();
    let mut light = Light {
        diffuse: colour.extend(1.0),
        specular: colour.extend(1.0),
        position: world.transform_point3(Vec3::ZERO),
        direction,
        range: l.range().unwrap_or(f32::MAX),
        attenuation2: 1.0,
        ..Default::default()
    };
    match l.kind() {
        Kind::Directional => {
            light.kind = LightKind::Directional;
            light.attenuation2 = 0.0;
        }
        Kind::Point => light.kind = LightKind::Point,
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => {
            light.kind = LightKind::Spot;
            light.theta = 2.0 * inner_cone_angle;
            light.phi = 2.0 * outer_cone_angle;
            light.falloff = 2.0;
        }
    }
    if light.direction == Vec3::ZERO && light.kind != LightKind::Point {
        return Err(format!(
            "node {node}: its transform collapses the light's direction"
        ));
    }
    Ok(light)
}

/// The file's images, each loaded once when a material first uses it.
struct Images<'a> {
    document: &'a gltf::Document,
    buffers: &'a [Vec<u8>],
    dir: &'a Path,
    name: String,
    loaded: std::cell::RefCell<rustc_hash::FxHashMap<usize, Texture>>,
}

impl Images<'_> {
    /// Stage 0: the base colour texture; stage 1: the emissive texture.
    fn textures(&self, m: &gltf::Material) -> Result<Option<Textures>, String> {
        let infos = [
            m.pbr_metallic_roughness().base_color_texture(),
            m.emissive_texture(),
        ];
        let mut textures = Textures::default();
        for (stage, info) in infos.iter().enumerate() {
            let Some(info) = info else { continue };
            let texture = info.texture();
            let image = self.image(texture.source().index())?;
            textures.set(stage, image, sampler(&texture.sampler()));
            if let Some(s) = textures.stages[stage].as_mut() {
                s.texcoord_index = info.tex_coord().min(7);
            }
        }
        Ok((textures.stage_count() > 0).then_some(textures))
    }

    /// Image `index`, loaded on first use.
    fn image(&self, index: usize) -> Result<Texture, String> {
        if let Some(t) = self.loaded.borrow().get(&index) {
            return Ok(t.clone());
        }
        let image = self
            .document
            .images()
            .nth(index)
            .ok_or_else(|| format!("image {index} does not exist"))?;
        let what = format!("image {index}");
        let data = match image.source() {
            gltf::image::Source::View { view, .. } => {
                let buffer = &self.buffers[view.buffer().index()];
                let (start, len) = (view.offset(), view.length());
                let bytes = buffer
                    .get(start..start.saturating_add(len))
                    .ok_or_else(|| {
                        format!("{what}: buffer view {} is past its buffer", view.index())
                    })?;
                load_texture_bytes(bytes, &format!("{} {what}", self.name), Default::default())
            }
            gltf::image::Source::Uri { uri, .. } => match super::data_uri(uri) {
                Some(bytes) => {
                    let bytes = bytes.map_err(|e| format!("{what}: {e}"))?;
                    load_texture_bytes(&bytes, &format!("{} {what}", self.name), Default::default())
                }
                None => load_texture(&self.dir.join(uri), TextureLoadOptions::default()),
            },
        }
        .map_err(|e| format!("{what}: {e}"))?;
        let texture = Texture::new(data);
        self.loaded.borrow_mut().insert(index, texture.clone());
        Ok(texture)
    }
}

/// The D3D9 sampler states of a glTF sampler (module docs).
fn sampler(s: &gltf::texture::Sampler) -> SamplerStates {
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::ClampToEdge => TextureAddress::Clamp,
        WrappingMode::MirroredRepeat => TextureAddress::Mirror,
        WrappingMode::Repeat => TextureAddress::Wrap,
    };
    let mag = match s.mag_filter() {
        Some(MagFilter::Nearest) => TextureFilter::Point,
        Some(MagFilter::Linear) | None => TextureFilter::Linear,
    };
    use TextureFilter::{Linear, None as NoMip, Point};
    let (min, mip) = match s.min_filter() {
        Some(MinFilter::Nearest) => (Point, NoMip),
        Some(MinFilter::Linear) => (Linear, NoMip),
        Some(MinFilter::NearestMipmapNearest) => (Point, Point),
        Some(MinFilter::LinearMipmapNearest) => (Linear, Point),
        Some(MinFilter::NearestMipmapLinear) => (Point, Linear),
        Some(MinFilter::LinearMipmapLinear) | None => (Linear, Linear),
    };
    SamplerStates {
        address_u: wrap(s.wrap_s()),
        address_v: wrap(s.wrap_t()),
        mag_filter: mag,
        min_filter: min,
        mip_filter: mip,
        ..SamplerStates::default()
    }
}
