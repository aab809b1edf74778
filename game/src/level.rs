//! Building a level's scene through the engine's public API: water, lighthouse, rocks,
//! harbour, lights.

use std::path::Path;

use engine::glam::{Quat, Vec2, Vec3, Vec4};
use engine::hecs;
use engine::{
    load_texture, primitives, Camera, Light, LightKind, Material, Mesh, SamplerStates, Scene,
    ShaderProgram, SinCos, Texture, TextureLoadOptions, Textures, Transform, WaterWaves,
    WaveSource,
};

use crate::rng::Rng;

/// Where things are (world units; the sea is the y = 0 plane, boats come from +z).
pub const LIGHTHOUSE: Vec3 = Vec3::new(-8.0, 0.0, -15.0);
/// The lamp at the top of the lighthouse.
pub const LAMP: Vec3 = Vec3::new(-8.0, 7.5, -15.0);
/// Where the camera is.
pub const CAMERA_EYE: Vec3 = Vec3::new(0.0, 17.0, -31.0);
/// What the camera looks at.
pub const CAMERA_TARGET: Vec3 = Vec3::new(0.0, 0.0, 1.0);
/// A boat lantern's glow, world units across.
pub const LANTERN_GLOW: f32 = 2.4;
/// Centre of the harbour mouth boats must reach.
pub const HARBOUR: Vec2 = Vec2::new(0.0, -13.0);
/// Half-width of the harbour mouth.
pub const HARBOUR_HALF_WIDTH: f32 = 3.5;
/// Half-size of the sea.
pub const SEA: f32 = 20.0;

/// A rock boats must avoid.
#[derive(Clone, Copy, Debug)]
pub struct Rock {
    /// Centre on the water.
    pub position: Vec2,
    /// Collision radius.
    pub radius: f32,
}

/// The entities a level's systems update.
pub struct Level {
    /// Which level (1 or 2).
    pub number: u32,
    /// The scene.
    pub scene: Scene,
    /// The water surface.
    pub water: hecs::Entity,
    /// The lighthouse beam (the player's spot light).
    pub beam: hecs::Entity,
    /// Harbour lamps that sweep by themselves (level 2).
    pub lamps: Vec<(hecs::Entity, Vec3, f32)>,
    /// Rocks.
    pub rocks: Vec<Rock>,
    /// The boat mesh (one upload, many boats).
    pub boat_mesh: Mesh,
    /// The boats' planks texture (one upload, many boats: one draw).
    pub boat_textures: Textures,
    /// The light halos (`None` once stripped for the peer comparison).
    pub glows: Option<crate::glow::Glows>,
    /// The sea drawn by the assembly pair instead (key P swaps them).
    pub asm_sea: crate::sea_asm::AsmSea,
}

impl Level {
    /// Spawns a boat of `colour` (planks texture, shared mesh: one draw for all boats), its
    /// lantern and the lantern's glow; returns (boat, lantern, glow).
    pub fn spawn_boat(
        &mut self,
        colour: Vec4,
    ) -> (hecs::Entity, hecs::Entity, Option<hecs::Entity>) {
        let glow = self.glows.as_ref().map(|g| {
            let warm = Vec4::new(1.0, 0.72, 0.35, 1.0) * 0.9;
            g.spawn(&mut self.scene, Vec3::ZERO, LANTERN_GLOW, warm)
        });
        let world = &mut self.scene.world;
        let boat = world.spawn((
            self.boat_mesh.clone(),
            self.boat_textures.clone(),
            Material {
                diffuse: colour,
                ambient: colour,
                specular: Vec4::splat(0.4),
                power: 20.0,
                ..Default::default()
            },
            Transform::default(),
        ));
        let lantern = world.spawn((Light {
            kind: LightKind::Point,
            diffuse: Vec4::new(1.0, 0.7, 0.3, 1.0),
            specular: Vec4::new(1.0, 0.8, 0.5, 1.0),
            range: 4.0,
            attenuation0: 0.4,
            attenuation2: 0.4,
            ..Default::default()
        },));
        (boat, lantern, glow)
    }

    /// Removes every texture from the level, and gives boats that come later none: the
    /// form of the level the peer comparison shares with Bevy (its scene description has no
    /// textures yet; `peers/README.md`).
    pub fn strip_textures(&mut self) {
        // the glows are textured blended quads: gone too
        crate::glow::remove_all(&mut self.scene);
        self.glows = None;
        let world = &mut self.scene.world;
        let textured: Vec<hecs::Entity> = world
            .query::<(hecs::Entity, &Textures)>()
            .iter()
            .map(|(e, _)| e)
            .collect();
        for e in textured {
            let _ = world.remove_one::<Textures>(e);
        }
        self.boat_textures = Textures::default();
    }
}

/// The game's textures (assets/textures, made by make_textures.py), trilinear and wrapping.
struct LevelTextures {
    rock: Textures,
    stone: Textures,
    tower: Textures,
    wood: Textures,
    /// The night-sky cube map along the reflection vector: the sea's environment map.
    sky: Textures,
}

impl LevelTextures {
    fn load(assets: &Path) -> Result<Self, String> {
        let load = |name: &str| -> Result<Textures, String> {
            let path = assets.join("textures").join(name);
            let data =
                load_texture(&path, TextureLoadOptions::default()).map_err(|e| e.to_string())?;
            Ok(Textures::single(
                Texture::new(data),
                SamplerStates::trilinear(),
            ))
        };
        let faces = ["px", "nx", "py", "ny", "pz", "nz"]
            .map(|f| assets.join("textures").join(format!("sky_{f}.png")));
        let cube = engine::texture::load_cube_faces(
            &faces.each_ref().map(|p| p.as_path()),
            TextureLoadOptions::default(),
        )
        .map_err(|e| e.to_string())?;
        let mut sky = Textures::single(Texture::new(cube), SamplerStates::trilinear());
        sky.set_coords(
            0,
            engine::StageCoords {
                generate: engine::TexCoordGen::CameraSpaceReflectionVector,
                ..Default::default()
            },
        );
        Ok(Self {
            sky,
            rock: load("rock.png")?,
            stone: load("stone.png")?,
            tower: load("lighthouse.png")?,
            wood: load("wood.png")?,
        })
    }
}

/// Side of the cove's reflection target in pixels (16:9, as the game's frames).
const REFLECTION_SIZE: (u32, u32) = (480, 270);

/// The cove's planar reflection: the water's texture stage (the target, sampled along the
/// projected camera-space position) and the mirrored camera with its render target. The
/// mirrored camera is the main one looking at the world reflected in the sea plane
/// (`V' = V S`, S = diag(1, -1, 1)): a point of the water plane is its own reflection, so
/// projecting it with the mirrored camera's matrices finds the reflected scene there;
/// `T = B P V' V^-1` takes the main camera space to the target's texture space (B: NDC to
/// texel centres, v down, D3D9 pixel centres). The engine flips CULLMODE for a mirrored
/// target view, as D3D9 games flip it for reflections.
fn planar_reflection(scene: &Scene) -> Result<(Textures, (Camera, engine::RenderTarget)), String> {
    let main = Camera::active(&scene.world).ok_or("the level has no camera")?;
    let s = engine::glam::Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0));
    let reflected = Camera {
        view_from_world: main.view_from_world * s,
        origin: main.origin * engine::glam::DVec3::new(1.0, -1.0, 1.0),
        projection: main.projection,
    };
    let (w, h) = REFLECTION_SIZE;
    let mut target = engine::RenderTarget::new(w, h).map_err(|e| e.to_string())?;
    target.clear_color = Vec4::new(0.01, 0.01, 0.03, 1.0);
    let bias = engine::glam::Mat4::from_cols(
        Vec4::new(0.5, 0.0, 0.0, 0.0),
        Vec4::new(0.0, -0.5, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 0.0),
        Vec4::new(0.5 + 0.5 / w as f32, 0.5 + 0.5 / h as f32, 0.0, 1.0),
    );
    let view_to_target = bias.as_dmat4()
        * reflected.clip_from_view(w as f32 / h as f32).as_dmat4()
        * reflected.view_from_world_f64()
        * main.view_from_world_f64().inverse();
    let sampler = SamplerStates {
        mag_filter: engine::TextureFilter::Linear,
        min_filter: engine::TextureFilter::Linear,
        ..SamplerStates::default()
    }
    .with_address(engine::TextureAddress::Clamp);
    let mut textures = Textures::single(target.texture().clone(), sampler);
    textures.set_coords(
        0,
        engine::StageCoords {
            generate: engine::TexCoordGen::CameraSpacePosition,
            transform: engine::TextureTransform::new(
                view_to_target.as_mat4(),
                engine::TransformCount::Count4,
            )
            .projected(),
        },
    );
    Ok((textures, (reflected, target)))
}

/// The boat hull's texture coordinates: projected from the side (u along the length, v up),
/// so the planks run along the hull; the glTF file carries none.
fn plank_coordinates(mut mesh: engine::MeshData) -> engine::MeshData {
    for v in &mut mesh.vertices {
        v.texcoord =
            engine::glam::Vec2::new(v.position.z * 1.5 + v.position.x * 0.5, -v.position.y * 2.0);
    }
    mesh
}

fn material(rgb: [f32; 3], spec: f32, power: f32) -> Material {
    let c = Vec4::new(rgb[0], rgb[1], rgb[2], 1.0);
    Material {
        diffuse: c,
        ambient: c,
        specular: Vec4::splat(spec),
        power,
        ..Default::default()
    }
}

/// Builds level `number` (1: open sea under the moon; 2: a cove lit by spot lights).
pub fn build(number: u32, rng: &mut Rng, assets: &Path) -> Result<Level, String> {
    let mut scene = Scene::new();
    scene.states.specular_enable = true;
    crate::sea::sea_fog(&mut scene);
    scene.states.ambient = if number == 1 {
        Vec4::new(0.05, 0.06, 0.09, 1.0)
    } else {
        Vec4::new(0.035, 0.035, 0.05, 1.0)
    };
    scene.world.spawn((Camera::look_at_perspective(
        CAMERA_EYE,
        CAMERA_TARGET,
        Vec3::Y,
        48f32.to_radians(),
        0.5,
        200.0,
    ),));
    if number == 1 {
        scene.world.spawn((Light {
            kind: LightKind::Directional,
            diffuse: Vec4::new(0.12, 0.14, 0.2, 1.0),
            specular: Vec4::new(0.3, 0.3, 0.4, 1.0),
            direction: Vec3::new(0.4, -0.6, -0.7),
            ..Default::default()
        },));
    }
    let beam = scene.world.spawn((Light {
        kind: LightKind::Spot,
        diffuse: Vec4::new(1.0, 0.95, 0.75, 1.0),
        specular: Vec4::ONE,
        position: LAMP,
        direction: Vec3::new(0.3, -0.3, 1.0).normalize(),
        range: 45.0,
        attenuation0: 0.6,
        attenuation1: 0.01,
        theta: 0.25,
        phi: 0.55,
        falloff: 1.0,
        // boats and rocks cast shadows on the water (the engine's shadow maps)
        casts_shadows: true,
        ..Default::default()
    },));
    let mut lamps = Vec::new();
    if number == 2 {
        for (i, (x, colour)) in [
            (-12.0, [1.0, 0.4, 0.3]),
            (0.0, [0.4, 1.0, 0.5]),
            (12.0, [0.4, 0.6, 1.0]),
        ]
        .into_iter()
        .enumerate()
        {
            let position = Vec3::new(x, 9.0, 6.0 + i as f32 * 3.0);
            let e = scene.world.spawn((Light {
                kind: LightKind::Spot,
                diffuse: Vec4::new(colour[0], colour[1], colour[2], 1.0),
                specular: Vec4::splat(0.8),
                position,
                direction: Vec3::NEG_Y,
                range: 30.0,
                attenuation0: 0.6,
                theta: 0.6,
                phi: 1.2,
                falloff: 1.0,
                casts_shadows: true,
                ..Default::default()
            },));
            lamps.push((e, position, i as f32 * 2.1));
        }
    }
    let mut waves = WaterWaves::default();
    // a long swell from far away, always there
    waves.add(WaveSource {
        position: Vec2::new(-60.0, 80.0),
        amplitude: 0.18,
        wavenumber: 0.9,
        angular_frequency: 1.1,
        spatial_damping: 0.0,
        temporal_damping: 0.0,
        ..Default::default()
    });
    let textures = LevelTextures::load(assets)?;
    let ripples = crate::sea::ripple_map(assets)?;
    let water = scene.world.spawn((
        Mesh::new(primitives::water_grid(80, SEA * 2.0)),
        ShaderProgram::WATER,
        SinCos::RangeReduced,
        waves,
        material([0.08, 0.2, 0.32], 0.9, 60.0),
        Transform::default(),
        // the sea receives the boats' and rocks' shadows; its own swell casts none
        engine::ShadowFlags {
            casts_shadow: false,
            receives_shadow: true,
        },
    ));
    if number == 2 {
        // the cove's calm water shows a planar reflection: a camera mirrored below the sea
        // draws into a render target, sampled by projection of the water's camera-space
        // position (TCI_CAMERASPACEPOSITION, COUNT4 | PROJECTED)
        let (reflection, reflection_camera) = planar_reflection(&scene)?;
        scene.world.spawn(reflection_camera);
        let stages = crate::sea::sea_textures(&ripples, &reflection, Vec4::splat(0.8));
        scene
            .world
            .insert(water, (stages,))
            .map_err(|e| e.to_string())?;
    }
    if number == 1 {
        // the open sea mirrors the night sky (stars, the lighthouse glow) along the
        // reflection vector, moved by the ripple map, added to its lit colour
        let stages =
            crate::sea::sea_textures(&ripples, &textures.sky, Vec4::new(0.55, 0.6, 0.7, 1.0));
        scene
            .world
            .insert(water, (stages,))
            .map_err(|e| e.to_string())?;
    }
    // the beam is light 1 on the open sea (after the moonlight), light 0 in the cove
    let beam_light = if number == 1 { 1 } else { 0 };
    // the assembly sea's glow: moonlit on the open sea, warm under the cove's lamps
    let glow = if number == 1 {
        crate::sea_asm::MOONLIT_GLOW
    } else {
        [0.55, 0.38, 0.22, 0.0]
    };
    let asm_sea = crate::sea_asm::AsmSea::new(&mut scene, assets, &ripples, (beam_light, glow))?;
    // the lighthouse: an island, a tower and a lamp room
    let rock = Mesh::new(primitives::uv_sphere(1.0, 8, 14));
    let cube = Mesh::new(primitives::cube(1.0));
    scene.world.spawn((
        rock.clone(),
        textures.rock.clone(),
        material([0.5, 0.46, 0.44], 0.1, 8.0),
        Transform::from_scale_rotation_translation(
            Vec3::new(3.0, 1.2, 3.0),
            Quat::IDENTITY,
            LIGHTHOUSE,
        ),
    ));
    scene.world.spawn((
        cube.clone(),
        textures.tower.clone(),
        Material {
            emissive: Vec4::new(0.12, 0.12, 0.13, 1.0),
            ..material([0.95, 0.95, 0.9], 0.3, 20.0)
        },
        Transform::from_scale_rotation_translation(
            Vec3::new(1.2, 7.0, 1.2),
            Quat::IDENTITY,
            LIGHTHOUSE + Vec3::new(0.0, 3.5, 0.0),
        ),
    ));
    scene.world.spawn((
        cube.clone(),
        Material {
            emissive: Vec4::new(1.0, 0.9, 0.5, 1.0),
            ..material([0.8, 0.2, 0.15], 0.5, 20.0)
        },
        Transform::from_scale_rotation_translation(Vec3::new(1.5, 1.0, 1.5), Quat::IDENTITY, LAMP),
        // the beam shines out of the lamp room: its walls cast no shadow
        engine::ShadowFlags {
            casts_shadow: false,
            receives_shadow: true,
        },
    ));
    // harbour walls either side of the mouth
    for side in [-1.0f32, 1.0] {
        scene.world.spawn((
            cube.clone(),
            textures.stone.clone(),
            material([0.55, 0.5, 0.47], 0.1, 8.0),
            Transform::from_scale_rotation_translation(
                Vec3::new(6.0, 1.0, 1.0),
                Quat::IDENTITY,
                Vec3::new(
                    HARBOUR.x + side * (HARBOUR_HALF_WIDTH + 3.0),
                    0.3,
                    HARBOUR.y - 1.0,
                ),
            ),
        ));
    }
    let count = if number == 1 { 6 } else { 9 };
    let mut rocks = Vec::new();
    while rocks.len() < count {
        let position = Vec2::new(rng.range(-14.0, 14.0), rng.range(-6.0, 11.0));
        let radius = rng.range(0.7, 1.3);
        // keep the straight lane x ~ 0 clear in level 1 so a first boat can make it
        if number == 1 && position.x.abs() < 2.5 {
            continue;
        }
        if rocks
            .iter()
            .any(|r: &Rock| r.position.distance(position) < r.radius + radius + 2.0)
        {
            continue;
        }
        scene.world.spawn((
            rock.clone(),
            textures.rock.clone(),
            material([0.6, 0.56, 0.54], 0.2, 10.0),
            Transform::from_scale_rotation_translation(
                Vec3::new(radius, radius * 0.7, radius),
                Quat::from_rotation_y(rng.range(0.0, 6.0)),
                Vec3::new(position.x, 0.0, position.y),
            ),
        ));
        rocks.push(Rock { position, radius });
    }
    let boat = assets.join("meshes/boat.glb");
    let boat_mesh = Mesh::new(plank_coordinates(
        engine::load_gltf(&boat)
            .map_err(|e| e.to_string())?
            .merged(),
    ));
    let glows = crate::glow::Glows::load(assets, &mut scene, CAMERA_EYE, CAMERA_TARGET)?;
    // the lighthouse lamp's halo, and each harbour lamp's in its colour
    glows.spawn(&mut scene, LAMP, 7.0, Vec4::new(1.0, 0.85, 0.5, 1.0));
    for &(lamp, position, _) in &lamps {
        let colour = scene
            .world
            .get::<&Light>(lamp)
            .map(|l| l.diffuse)
            .unwrap_or(Vec4::ONE);
        glows.spawn(&mut scene, position, 5.0, colour * 0.8);
    }
    Ok(Level {
        glows: Some(glows),
        number,
        scene,
        water,
        asm_sea,
        beam,
        lamps,
        rocks,
        boat_mesh,
        boat_textures: textures.wood,
    })
}
