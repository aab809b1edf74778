//! The sea drawn by an assembly pair (key P): `assets/shaders/sea.vsh` (a vs_1_1 wave,
//! lit by the beam per vertex, range fog in oFog) and `assets/shaders/sea.psh` (a ps_1_1
//! texbem of the sky glow by the ripple map), in place of the engine's water program and
//! its fixed-function bump stages. The key swaps the water's program and textures; the
//! stone ripples (WaterWaves) show only with the engine's water. The glow's tint (pixel c0)
//! is the level's, set on the water entity as its `ShaderConstants` while the pair draws
//! (SetPixelShaderConstantF): one registered program serves both levels.

use std::path::Path;

use engine::vs_asm::wgsl::VsBindings;
use engine::{
    load_texture, PsSource, SamplerStates, Scene, ShaderConstants, ShaderProgram, StageOps,
    Texture, TextureAddress, TextureLoadOptions, Textures, VsSource,
};

/// The other way to draw the water: a program and its textures, swapped in and out.
pub struct AsmSea {
    program: ShaderProgram,
    textures: Textures,
    /// The level's glow tint (pixel c0), on the water while the pair draws.
    constants: ShaderConstants,
    /// The pair draws the water now.
    active: bool,
}

/// The glow tint (pixel c0, linear RGB scale of the sky texel; in [0, 1]) of the program's
/// host constants: the open sea's moonlit blue-grey.
pub const MOONLIT_GLOW: [f32; 4] = [0.35, 0.4, 0.5, 0.0];

/// The wave's wavelength (world units), speed (rad/s) and height.
const WAVE: (f32, f32, f32) = (9.0, 1.6, 0.25);

impl AsmSea {
    /// Registers the pair in `scene` (the beam is light `beam_light` in entity order) with
    /// the ripple map `ripples`; the level's glow tint is `glow` (pixel c0, each in [0, 1]).
    pub fn new(
        scene: &mut Scene,
        assets: &Path,
        ripples: &Texture,
        (beam_light, glow): (u8, [f32; 4]),
    ) -> Result<AsmSea, String> {
        let read = |name: &str| {
            let path = assets.join("shaders").join(name);
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))
        };
        let (vs, ps) = (read("sea.vsh")?, read("sea.psh")?);
        let k = std::f32::consts::TAU / WAVE.0;
        let tau = std::f32::consts::TAU;
        let (cos_outer, cos_inner) = ((0.55f32 / 2.0).cos(), (0.25f32 / 2.0).cos());
        let mut c = [[0.0f32; 4]; 96];
        c[16] = [0.8 * k, 0.6 * k, WAVE.1, WAVE.2];
        c[17] = [1.0 / tau, tau, std::f32::consts::PI, 0.5];
        c[18] = [1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0];
        c[19] = [14.0, 0.011, 0.007, 0.0];
        c[20] = [0.02, 0.05, 0.09, 1.0];
        c[21] = [cos_outer, 1.0 / (cos_inner - cos_outer), 0.0, 0.0];
        c[22] = [80.0, 1.0 / 52.0, 0.0, 0.0];
        c[23] = [0.0, 1.0, 0.0, 0.0];
        let bindings = VsBindings {
            world_view_projection: Some(0),
            world_view: Some(4),
            time: Some(8),
            light: Some((9, beam_light)),
            ..VsBindings::default()
        };
        let mut pc = [[0.0f32; 4]; 8];
        pc[0] = MOONLIT_GLOW;
        let program = scene
            .programs
            .register_assembly_named(
                "sea",
                ("assets/shaders/sea.vsh", "assets/shaders/sea.psh"),
                Some(VsSource {
                    text: &vs,
                    declaration: &[],
                    constants: &c,
                    bindings,
                }),
                Some(PsSource {
                    text: &ps,
                    constants: &pc,
                }),
            )
            .map_err(|e| e.to_string())?;
        let sky_path = assets.join("textures/sky_pz.png");
        let sky = load_texture(&sky_path, TextureLoadOptions::default())
            .map_err(|e| format!("{}: {e}", sky_path.display()))?;
        let mut textures = Textures::default();
        let clamped = SamplerStates::trilinear().with_address(TextureAddress::Clamp);
        textures
            .set(0, ripples.clone(), SamplerStates::trilinear())
            .set(1, Texture::new(sky), clamped);
        // texbem reads its destination stage's BUMPENVMAT
        let mut bump = StageOps::default_for(1);
        bump.bump_env.matrix = [0.05, 0.0, 0.0, 0.05];
        textures.set_ops(1, bump);
        let constants = ShaderConstants::new()
            .with_pixel(0, glow)
            .map_err(|e| e.to_string())?;
        Ok(AsmSea {
            program,
            textures,
            constants,
            active: false,
        })
    }

    /// Swaps `water`'s program and textures with the pair's (press again to swap back).
    pub fn toggle(&mut self, scene: &mut Scene, water: engine::hecs::Entity) {
        let Ok((program, textures)) = scene
            .world
            .query_one_mut::<(&mut ShaderProgram, &mut Textures)>(water)
        else {
            return;
        };
        std::mem::swap(program, &mut self.program);
        std::mem::swap(textures, &mut self.textures);
        self.active = !self.active;
        if self.active {
            let _ = scene.world.insert_one(water, self.constants.clone());
        } else {
            let _ = scene.world.remove_one::<ShaderConstants>(water);
        }
    }
}
