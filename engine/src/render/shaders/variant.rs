//! Shader variants: which code a program's module is composed with (shade mode, lighting
//! mode and the specialisation [`Features`]). Every `#if NAME` the preprocessor knows is a
//! row of [`FEATURE_TABLE`]; the variant's name and the preprocessor both read that table.

use crate::render::frame::texture_sets::Texturing;
use crate::render_states::{LightingMode, ShadeMode};
use crate::stage_ops::{resolve_chain, StageStates, TextureArg, TextureOp};

/// Stage 0's default MODULATE, then stage 1 MODULATE(TEXTURE, CURRENT): both stages sample.
fn two_stages() -> StageStates {
    let mut s = StageStates::default();
    s.0[1] = s.0[1].color(
        TextureOp::Modulate,
        TextureArg::new(crate::stage_ops::ArgSource::Texture),
        TextureArg::new(crate::stage_ops::ArgSource::Current),
    );
    s.0[1].alpha_op = TextureOp::Modulate;
    s
}

/// Every shade mode a program is built for.
pub const SHADE_MODES: [ShadeMode; 2] = [ShadeMode::Gouraud, ShadeMode::Flat];
/// Every lighting mode a program is built for.
pub const LIGHTING_MODES: [LightingMode; 2] = [LightingMode::PerVertex, LightingMode::PerPixel];

/// Which code a pipeline's shader contains (specialisation). [`Features::ALL`] is the
/// unspecialised shader: every code path, with colours and sources read at run time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Features {
    /// `LIT`: the lighting code (else colours pass through, as LIGHTING off).
    pub lit: bool,
    /// `SPECULAR`: the specular term.
    pub specular: bool,
    /// `ATTENUATION`: point/spot light vectors, distance and attenuation.
    pub attenuation: bool,
    /// `SPOT`: the spot factor.
    pub spot: bool,
    /// `DYNAMIC`: vertex colour presence and material sources read per instance at run time.
    pub dynamic: bool,
    /// `COLOR1` (when not dynamic): the mesh has colour1.
    pub color1: bool,
    /// `COLOR2` (when not dynamic): the mesh has colour2.
    pub color2: bool,
    /// Packed material sources (when not dynamic), 2 bits each as `Instance.sources`.
    pub sources: u32,
}

impl Features {
    /// Every feature, resolved at run time.
    pub const ALL: Features = Features {
        lit: true,
        specular: true,
        attenuation: true,
        spot: true,
        dynamic: true,
        color1: false,
        color2: false,
        sources: 0,
    };

    /// The canonical form: fields that cannot change the code are zeroed, so equal code
    /// has equal keys.
    pub fn normalized(mut self) -> Self {
        if self.dynamic {
            self.color1 = false;
            self.color2 = false;
            self.sources = 0;
        }
        if !self.lit {
            self.specular = false;
            self.attenuation = false;
            self.spot = false;
            self.sources = 0;
        }
        if !self.attenuation {
            self.spot = false; // a spot light implies attenuation code
        }
        self
    }
}

impl Default for Features {
    fn default() -> Self {
        Self::ALL
    }
}

/// One compiled form of a program: everything that changes its WGSL text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Variant {
    /// Interpolation of the vertex outputs.
    pub shade: ShadeMode,
    /// Per-vertex or per-pixel lighting (`#if PER_PIXEL` in program bodies).
    pub lighting: LightingMode,
    /// Specialisation features.
    pub features: Features,
    /// The texture stages the layout binds and how each samples (always part of the key:
    /// it fixes the bind group layout; untextured draws bind and sample nothing).
    pub texturing: Texturing,
    /// The fog the pixel stage applies (Off: no fog code).
    pub fog: crate::fog::FogSource,
    /// `PRETRANSFORMED`: the mesh's vertices are `D3DFVF_XYZRHW` (screen position and rhw;
    /// no transform, no lighting). Always part of the key: the vertex stage differs.
    pub pretransformed: bool,
    /// `ALPHA_TEST`: D3D9's alpha test (function, 8-bit reference); `None`: no discard.
    pub alpha_test: Option<(crate::render_states::CompareFunc, u8)>,
    /// `DEPTH_BIAS`: DEPTHBIAS and SLOPESCALEDEPTHBIAS as f32 bits; `None`: no depth output.
    pub depth_bias: Option<(u32, u32)>,
    /// `ENTITY_CONSTANTS`: a vertex shader reads its constants from each instance's block
    /// (`ShaderConstants`) instead of its compiled-in literals.
    pub entity_constants: bool,
    /// `POINTS`: the mesh is a point list (`MeshData::points`): its squares spread in the
    /// vertex stage.
    pub points: bool,
    /// `SHADOWS`: a receiver in a frame with shadow maps: its shadowed lights are lit per
    /// pixel (in per-vertex mode the others per vertex, `VERTEX_SUMS`; `crate::shadow`).
    pub shadows: bool,
}

impl Variant {
    /// Whether the pixel stage lights (`PER_PIXEL`): per-pixel mode, or a shadow receiver.
    pub fn per_pixel(&self) -> bool {
        self.lighting == LightingMode::PerPixel || self.shadows
    }

    /// Every shade x lighting mode with all features: the variants any program is built in.
    pub fn all() -> impl Iterator<Item = Variant> {
        SHADE_MODES.into_iter().flat_map(|shade| {
            LIGHTING_MODES.into_iter().map(move |lighting| Variant {
                shade,
                lighting,
                features: Features::ALL,
                texturing: Texturing::default(),
                fog: crate::fog::FogSource::Off,
                pretransformed: false,
                alpha_test: None,
                depth_bias: None,
                entity_constants: false,
                points: false,
                shadows: false,
            })
        })
    }

    /// Every variant the fixed-function program can be specialised to: [`Variant::all`]
    /// plus each reachable feature set (spot implies attenuation; sources only name
    /// colours the mesh has; nothing else matters when unlit).
    pub fn reachable_fixed_function() -> Vec<Variant> {
        let mut out: Vec<Variant> = Self::all().collect();
        let mut feature_sets = std::collections::HashSet::new();
        for lit in [false, true] {
            for specular in [false, true] {
                for (attenuation, spot) in [(false, false), (true, false), (true, true)] {
                    for (color1, color2) in
                        [(false, false), (true, false), (false, true), (true, true)]
                    {
                        let choices: Vec<u32> = [(0, true), (1, color1), (2, color2)]
                            .iter()
                            .filter(|(_, ok)| *ok)
                            .map(|(v, _)| *v)
                            .collect();
                        for code in 0..choices.len().pow(4) {
                            let mut sources = 0;
                            let mut c = code;
                            for slot in 0..4 {
                                sources |= choices[c % choices.len()] << (2 * slot);
                                c /= choices.len();
                            }
                            feature_sets.insert(
                                Features {
                                    lit,
                                    specular,
                                    attenuation,
                                    spot,
                                    dynamic: false,
                                    color1,
                                    color2,
                                    sources,
                                }
                                .normalized(),
                            );
                        }
                    }
                }
            }
        }
        for features in feature_sets {
            for base in Self::all() {
                out.push(Variant { features, ..base });
            }
        }
        out
    }

    /// Textured forms of every [`Variant::all`] variant that cover each stage's code paths:
    /// 1..=8 stages, all bound or every other one, sampled by wgpu's sampler, manually, or
    /// alternating.
    pub fn textured_samples() -> Vec<Variant> {
        let mut out = Vec::new();
        for stages in 1..=8u8 {
            let all = ((1u16 << stages) - 1) as u8;
            for bound in [all, all & 0b0101_0101] {
                for manual in [0, all, all & 0b1010_1010] {
                    // manual stages with MIRRORONCE / BORDER and every filter code
                    let mut manual_codes = [0u32; 8];
                    for (s, c) in manual_codes.iter_mut().enumerate() {
                        if manual & (1 << s) != 0 {
                            let address = if s % 2 == 0 { 0x444 } else { 0x303 };
                            let filters = [0x011, 0x122, 0x233, 0x121][s % 4];
                            *c = address | filters << 12;
                        }
                    }
                    for base in Self::all() {
                        out.push(Variant {
                            texturing: Texturing {
                                stages,
                                bound,
                                manual,
                                manual_codes,
                                coords: [0; 8],
                                cube: 0,
                                chain: resolve_chain(&StageStates::default(), bound),
                                dynamic_ops: false,
                                pixel_instance: false,
                            },
                            ..base
                        });
                    }
                }
            }
        }
        // every coordinate code (generation x count x projected) on two stages, the second
        // sampled manually, the first a 2D or a cube texture, per-vertex and per-pixel
        let base: Vec<Variant> = Self::all()
            .filter(|v| v.shade == ShadeMode::Gouraud)
            .collect();
        for code in all_coord_codes() {
            for b in &base {
                for cube in [0, 0b01] {
                    let mut t = Texturing {
                        stages: 2,
                        bound: 0b11,
                        manual: 0b10,
                        coords: [code; 8],
                        cube,
                        chain: resolve_chain(&two_stages(), 0b11),
                        ..Texturing::default()
                    };
                    t.manual_codes[1] = 0x444 | 0x122 << 12;
                    out.push(Variant { texturing: t, ..*b });
                }
            }
        }
        out
    }

    /// Whether feature `name` (an `#if` name of [`FEATURE_TABLE`]) is on in this variant;
    /// `None` for an unknown name.
    pub fn feature(&self, name: &str) -> Option<bool> {
        FEATURE_TABLE
            .iter()
            .find(|f| f.name == name)
            .map(|f| (f.on)(self))
    }

    /// Short name for labels and errors, e.g. `gouraud/per-pixel`, or with the specialised
    /// features `gouraud/per-vertex+lit+spec/src00`.
    pub fn name(&self) -> String {
        let mut name = format!(
            "{}/{}",
            variant_name(self.shade),
            match self.lighting {
                LightingMode::PerVertex => "per-vertex",
                LightingMode::PerPixel => "per-pixel",
            }
        );
        if self.features != Features::ALL {
            for f in FEATURE_TABLE.iter().filter(|f| !f.tag.is_empty()) {
                if (f.on)(self) {
                    name.push('+');
                    name.push_str(f.tag);
                }
            }
            name.push_str(&format!("/src{:02x}", self.features.sources));
        }
        let t = self.texturing;
        if t.stages > 0 {
            name.push_str(&format!(
                "/tex{}b{:02x}m{:02x}",
                t.stages, t.bound, t.manual
            ));
            for (s, c) in t.manual_codes.iter().enumerate().filter(|(_, c)| **c != 0) {
                name.push_str(&format!("/s{s}:{c:06x}"));
            }
        }
        if self.pretransformed {
            name.push_str("/xyzrhw");
        }
        if self.entity_constants {
            name.push_str("/entity-constants");
        }
        if self.points {
            name.push_str("/points");
        }
        if self.shadows {
            name.push_str("/shadows");
        }
        if let Some((func, reference)) = self.alpha_test {
            name.push_str(&format!("/atest:{func:?}{reference}"));
        }
        if let Some((bias, slope)) = self.depth_bias {
            let (b, s) = (f32::from_bits(bias), f32::from_bits(slope));
            name.push_str(&format!("/bias:{b:e},{s:e}"));
        }
        if self.fog != crate::fog::FogSource::Off {
            name.push_str(&format!("/fog:{:?}", self.fog).replace(' ', ""));
        }
        if t.dynamic_ops {
            name.push_str("/ops:run-time");
        } else if !t.chain.is_empty() {
            use std::hash::{Hash, Hasher};
            let mut h = rustc_hash::FxHasher::default();
            t.chain.hash(&mut h);
            name.push_str(&format!("/ops{}:{:08x}", t.chain.len(), h.finish() as u32));
        }
        name
    }
}

/// One `#if` name of the WGSL preprocessor.
pub struct FeatureFlag {
    /// The name after `#if` (`#if !NAME` negates).
    pub name: &'static str,
    /// Its tag in [`Variant::name`] when features are specialised ("" for the names that
    /// are part of the shade/lighting prefix or of the all-features form).
    pub tag: &'static str,
    /// Whether it is on in a variant.
    pub on: fn(&Variant) -> bool,
}

const fn flag(name: &'static str, tag: &'static str, on: fn(&Variant) -> bool) -> FeatureFlag {
    FeatureFlag { name, tag, on }
}

/// Every preprocessor feature name, in the order variant names list them.
pub const FEATURE_TABLE: &[FeatureFlag] = &[
    flag("PER_PIXEL", "", |v| v.per_pixel()),
    flag("FLAT", "", |v| v.shade == ShadeMode::Flat),
    flag("LIT", "lit", |v| v.features.lit),
    flag("SPECULAR", "spec", |v| v.features.specular),
    flag("ATTENUATION", "atten", |v| v.features.attenuation),
    flag("SPOT", "spot", |v| v.features.spot),
    flag("DYNAMIC", "", |v| v.features.dynamic),
    flag("COLOR1", "c1", |v| v.features.color1),
    flag("COLOR2", "c2", |v| v.features.color2),
    flag("TEXTURED", "", |v| v.texturing.stages > 0),
    flag("PRETRANSFORMED", "", |v| v.pretransformed),
    flag("ALPHA_TEST", "", |v| v.alpha_test.is_some()),
    flag("DEPTH_BIAS", "", |v| v.depth_bias.is_some()),
    flag("ENTITY_CONSTANTS", "", |v| v.entity_constants),
    flag("POINTS", "", |v| v.points),
    flag("SHADOWS", "", |v| v.shadows),
    flag("VERTEX_SUMS", "", |v| {
        v.shadows && v.lighting == LightingMode::PerVertex
    }),
];

/// The known `#if` names, comma separated (for error messages).
pub fn feature_names() -> String {
    FEATURE_TABLE
        .iter()
        .map(|f| f.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Short name of a shade mode.
pub fn variant_name(mode: ShadeMode) -> &'static str {
    match mode {
        ShadeMode::Gouraud => "gouraud",
        ShadeMode::Flat => "flat",
    }
}

/// Every stage coordinate code: each generation mode with each count and with and without
/// PROJECTED ([`crate::texcoord::StageCoords::code`]).
pub fn all_coord_codes() -> Vec<u8> {
    use crate::texcoord::{StageCoords, TexCoordGen, TextureTransform, TransformCount};
    let counts = [
        TransformCount::Disable,
        TransformCount::Count1,
        TransformCount::Count2,
        TransformCount::Count3,
        TransformCount::Count4,
    ];
    let mut out = Vec::new();
    for generate in TexCoordGen::ALL {
        for count in counts {
            for projected in [false, true] {
                let transform = TextureTransform {
                    count,
                    projected,
                    ..TextureTransform::default()
                };
                out.push(
                    StageCoords {
                        generate,
                        transform,
                    }
                    .code(),
                );
            }
        }
    }
    out
}
