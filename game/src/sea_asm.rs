//! The sea drawn by an assembly pair (key P): `assets/shaders/sea.vsh` (a vs_1_1 wave,
//! lit by the beam per vertex, range fog in oFog) and `assets/shaders/sea.psh` (a ps_1_1
//! texbem of the sky glow by the ripple map), in place of the engine's water program and
//! its fixed-function bump stages. The key swaps the water's program and textures; the
//! stone ripples (WaterWaves) show only with the engine's water.

use std::path::Path;

use engine::vs_asm::wgsl::VsBindings;
use engine::{
    load_texture, PsSource, SamplerStates, Scene, ShaderProgram, StageOps, Texture, TextureAddress,
    TextureLoadOptions, Textures, VsSource,
};

/// The other way to draw the water: a program and its textures, swapped in and out.
pub struct AsmSea {
    program: ShaderProgram,
    textures: Textures,
}

/// The wave's wavelength (world units), speed (rad/s) and height.
const WAVE: (f32, f32, f32) = (9.0, 1.6, 0.25);

impl AsmSea {
    /// Registers the pair in `scene` (the beam is light `beam_light` in entity order) with
    /// the ripple map `ripples`.
    pub fn new(
        scene: &mut Scene,
        assets: &Path,
        ripples: &Texture,
        beam_light: u8,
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
        pc[0] = [0.35, 0.4, 0.5, 0.0];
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
        let glow = SamplerStates::trilinear().with_address(TextureAddress::Clamp);
        textures
            .set(0, ripples.clone(), SamplerStates::trilinear())
            .set(1, Texture::new(sky), glow);
        // texbem reads its destination stage's BUMPENVMAT
        let mut bump = StageOps::default_for(1);
        bump.bump_env.matrix = [0.05, 0.0, 0.0, 0.05];
        textures.set_ops(1, bump);
        Ok(AsmSea { program, textures })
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
    }
}
