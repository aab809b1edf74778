//! Wine's d3d9 `visual.c` tests of texture-coordinate processing, rebuilt with Wine's setups
//! and tolerances: `test_texture_transform_flags` (Wine 10.13+) and
//! `test_generated_texcoords` (Wine 11.1+). What Wine reads from a float render target or
//! through a `texcoord` pixel shader is read here through the G-buffer's texture probe:
//! stage 0's interpolated coordinate (Wine's `PS_MODE_TEXCOORDS`) and its sample (Wine's
//! `PS_MODE_FFP`, stage 0 SELECTARG1(TEXTURE)).
//!
//! Every vertex of Wine's quads has the same coordinate, so each pixel shows the same value:
//! the targets are smaller than Wine's 640x480 (the probed pixel keeps its NDC position).
//! Every flag value of the test runs, those outside D3D9's enumeration (0xfffffeff,
//! 0xffffffff, 0xffffff03) included, through `TextureTransform::from_d3d9_flags`. The
//! vertex-shader rows are in `wine_projected.rs`. Not covered: the pre-transformed (RHW)
//! mode, and ps_2_0 (which this engine does not take).

use engine::glam::{Vec2, Vec3, Vec4};
use engine::texture::Texture;
use engine::{
    load_scene_str, Mesh, MeshData, SamplerStates, Scene, StageCoords, TexCoordGen, TexcoordSet,
    TextureTransform, Textures, Vertex,
};
use scene_tests::renderer;
use scene_tests::wine_transform_flags::{coordinate_texture, swapped_identity, FLAGS, PROJECTED};

/// Wine's tolerance on the first two channels; the last two must match exactly.
const WINE_TOLERANCE: f32 = 0.006;

/// Wine's quad: a full-screen strip at z = 0.5, normal (0.1, 0.3, 0.6), texture coordinate
/// set 1 = the first `attrib_count` of (0.8, 0.2, 0.4, 0.5) on every vertex.
fn transform_quad(attrib_count: u8) -> Mesh {
    let full = Vec4::new(0.8, 0.2, 0.4, 0.5);
    let v = |x: f32, y: f32| Vertex {
        texcoord: Vec2::new(full.x, full.y),
        ..Vertex::new(Vec3::new(x, y, 0.5), Vec3::new(0.1, 0.3, 0.6))
    };
    let vertices = vec![v(-1.0, -1.0), v(-1.0, 1.0), v(1.0, -1.0), v(1.0, 1.0)];
    let mut stored = [0.0f32; 4];
    stored[..attrib_count as usize].copy_from_slice(&full.to_array()[..attrib_count as usize]);
    let set = TexcoordSet {
        components: attrib_count,
        values: vec![Vec4::from_array(stored); 4],
    };
    let data = MeshData::new(vertices, engine::mesh::strip_to_list(4), false, false)
        .with_texcoord_set(set)
        .unwrap();
    Mesh::new(data)
}

/// Wine's expected coordinate `t` and sampled colour for FFP vertex processing
/// (`normal`: TCI_CAMERASPACENORMAL), computed by Wine's own rules (visual.c builds its
/// expectations in code, not a table).
fn wine_expectation(attrib_count: usize, flags: (u32, bool), normal: bool) -> (Vec4, Vec4) {
    let (count, projected) = flags;
    let (a, n) = if normal {
        ([0.1f32, 0.3, 0.6, 1.0], 3)
    } else {
        ([0.8f32, 0.2, 0.4, 0.5], attrib_count)
    };
    let mut t = [0.0f32; 4];
    if (2..=4).contains(&count) {
        let mut padded = [0.0f32; 4];
        padded[..n.min(4)].copy_from_slice(&a[..n.min(4)]);
        if normal {
            padded[3] = 1.0;
        } else if n < 4 {
            padded[n] = 1.0;
        }
        for k in 0..count as usize {
            t[k] = padded[3 - k];
        }
        if projected && count < 4 {
            t[3] = t[count as usize - 1];
        }
    } else {
        t[..n].copy_from_slice(&a[..n]);
        if projected {
            t[3] = a[n - 1];
        }
    }
    let frac = |x: f32| x - x.floor();
    let sample = if projected {
        if t[3] != 0.0 {
            Vec4::new(frac(t[0] / t[3]), frac(t[1] / t[3]), 0.0, 0.0)
        } else {
            Vec4::ZERO
        }
    } else {
        Vec4::new(frac(t[0]), frac(t[1]), 0.0, 0.0)
    };
    (Vec4::from_array(t), sample)
}

/// Wine's reading of a flag value: the count its expectations apply (0 = no matrix for
/// the values outside the enumeration) and PROJECTED.
fn wine_flags(flags: u32) -> (u32, bool) {
    let count = flags & !PROJECTED;
    (if count <= 4 { count } else { 0 }, flags & PROJECTED != 0)
}

fn matches(got: Vec4, want: Vec4) -> bool {
    (got.x - want.x).abs() <= WINE_TOLERANCE
        && (got.y - want.y).abs() <= WINE_TOLERANCE
        && got.z == want.z
        && got.w == want.w
}

#[test]
fn wine_texture_transform_flags() {
    let Some(mut r) = renderer() else { return };
    let texture = coordinate_texture();
    let mut failures = Vec::new();
    let mut checked = 0;
    for attrib_count in 1..=4u8 {
        for normal in [false, true] {
            for flags in FLAGS {
                let mut scene: Scene =
                    load_scene_str("(states: (lighting: false))", "transform_flags.ron")
                        .unwrap()
                        .scene;
                let mut textures = Textures::single(texture.clone(), SamplerStates::default());
                let stage = textures.stages[0].as_mut().unwrap();
                stage.texcoord_index = 1;
                stage.coords = StageCoords {
                    generate: if normal {
                        TexCoordGen::CameraSpaceNormal
                    } else {
                        TexCoordGen::PassThru
                    },
                    transform: TextureTransform::from_d3d9_flags(swapped_identity(), flags),
                };
                scene.world.spawn((transform_quad(attrib_count), textures));
                let g = r.gbuffer(&scene, 8, 8).unwrap();
                let (want_t, want_sample) =
                    wine_expectation(attrib_count as usize, wine_flags(flags), normal);
                let (t, sample) = (g.texcoord[0][0], g.sample[0][0]);
                checked += 2;
                let case = format!(
                    "attrib_count {attrib_count}, {}, flags 0x{flags:x}",
                    if normal {
                        "CAMERASPACENORMAL"
                    } else {
                        "PASSTHRU"
                    }
                );
                if !matches(t, want_t) {
                    failures.push(format!("{case}: texcoord {t:?}, Wine expects {want_t:?}"));
                }
                if !matches(sample, want_sample) {
                    failures.push(format!(
                        "{case}: sample {sample:?}, Wine expects {want_sample:?}"
                    ));
                }
            }
        }
    }
    assert_eq!(checked, 4 * 2 * 13 * 2);
    assert!(
        failures.is_empty(),
        "{} of {checked} checks fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn wine_expectation_rules_reproduce_the_derived_table() {
    // spot checks against the table derived from visual.c (attrib_count 2 and 4, normal)
    let e = |a, f, n| wine_expectation(a, f, n);
    assert_eq!(e(2, (2, false), false).0, Vec4::new(0.0, 1.0, 0.0, 0.0));
    assert_eq!(e(2, (4, true), false).1.y, 0.25);
    assert_eq!(e(4, (2, true), false).0, Vec4::new(0.5, 0.4, 0.0, 0.4));
    assert!((e(4, (4, true), false).1.x - 0.625).abs() < 1e-6);
    assert_eq!(e(1, (0, true), true).0, Vec4::new(0.1, 0.3, 0.6, 0.6));
    assert_eq!(e(3, (3, false), true).0, Vec4::new(1.0, 0.6, 0.3, 0.0));
}

/// test_generated_texcoords: WORLD = VIEW = translation (0.2, 0.2, 0), identity projection,
/// a triangle with the unnormalised normal (0.8, 0, 0.7), LOCALVIEWER on (D3D9's default),
/// each TCI mode read at the screen centre as a `texcoord t0` pixel shader writes it
/// (clamped to [0, 1]), tolerance 1.
#[test]
fn wine_generated_texcoords() {
    let Some(mut r) = renderer() else { return };
    let texture = Texture::from_rgba8(1, 1, vec![255; 4]).unwrap();
    let cases = [
        (TexCoordGen::CameraSpacePosition, 0x0000001a),
        (TexCoordGen::CameraSpaceNormal, 0x00cc00b2),
        (TexCoordGen::CameraSpaceReflectionVector, 0x0000000f),
        (TexCoordGen::SphereMap, 0x00836900),
    ];
    let translation =
        "[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.2, 0.2, 0.0, 1.0]";
    let identity =
        "[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]";
    for (generate, want) in cases {
        let text = format!(
            "(states: (lighting: false, z_enable: false), \
             camera: Matrices(view: {translation}, projection: {identity}))"
        );
        let mut scene = load_scene_str(&text, "generated_texcoords.ron")
            .unwrap()
            .scene;
        let n = Vec3::new(0.8, 0.0, 0.7);
        let vertices = vec![
            Vertex::new(Vec3::new(2.0, -2.0, 0.1), n),
            Vertex::new(Vec3::new(-2.0, -2.0, 0.1), n),
            Vertex::new(Vec3::new(0.0, 2.0, 0.1), n),
        ];
        let mut textures = Textures::single(texture.clone(), SamplerStates::default());
        textures.set_coords(
            0,
            StageCoords {
                generate,
                ..StageCoords::default()
            },
        );
        scene.world.spawn((
            Mesh::new(MeshData::new(vertices, vec![0, 1, 2], false, false)),
            engine::Transform::from_translation(Vec3::new(0.2, 0.2, 0.0)),
            textures,
        ));
        // 64x48: pixel (32, 24) is NDC (0, 0), Wine's (320, 240) on 640x480
        let g = r.gbuffer(&scene, 64, 48).unwrap();
        let t = g.texcoord[0][24 * 64 + 32];
        let byte = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round() as u32;
        let got = byte(t.x) << 16 | byte(t.y) << 8 | byte(t.z);
        assert!(
            scene_tests::color_match(got, want, 1),
            "{generate:?}: 0x{got:06x} (texcoord {t:?}), Wine expects 0x{want:06x}"
        );
    }
}
