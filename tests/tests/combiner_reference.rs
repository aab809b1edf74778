//! The texture stages' combiner against its f64 mirror (`engine::reference::combiner`),
//! through float readback: the G-buffer's sixth pass holds the combined colour as f32 before
//! the 8-bit target, and its other passes hold what the combiner read (the lit colours, the
//! stages' texels and coordinates). One frame draws a grid of quads, each with its own
//! chain: every op as COLOROP and ALPHAOP in stages 0 and 1, every argument form (7
//! selectors x COMPLEMENT x ALPHAREPLICATE) in every argument slot, TEMP results, stages
//! past the layout, unbound stages and PREMODULATE / BUMPENVMAP(LUMINANCE) reading the next
//! stage. Both the specialised shaders and the run-time ("uber") shader are checked.
//!
//! Bound: 1e-4 per channel. The f32 combiner evaluates at most 8 stages of a few
//! multiply-adds on values in [0, 4], each saturated, so its rounding error is below
//! 8 x 4 x 2^-24 x 4 ~ 8e-6; 1e-4 leaves room for the driver's fused multiply-adds.

use engine::glam::{DVec2, DVec4, Vec2, Vec3, Vec4};
use engine::reference::combiner::{combine, CombinerInput};
use engine::{
    hecs, load_scene_str, ArgSource, Mesh, MeshData, ResultArg, SamplerStates, Scene, StageOps,
    StageStates, TextureAddress, TextureArg, TextureOp, Textures, Vertex,
};
use scene_tests::{random_rgba8, renderer};

use ArgSource as A;

const W: u32 = 320;
const H: u32 = 256;
const COLUMNS: u32 = 8;
const ROWS: u32 = 8;
/// Per-channel bound (see the module doc).
const BOUND: f64 = 1e-4;
/// Stage 1's texture: 4x4 texels, POINT, CLAMP.
const SIDE: u32 = 4;
/// Pixels whose perturbed stage-1 coordinate lies within this fraction of a texel of a
/// texel edge may read either texel: excluded (counted).
const EDGE: f64 = 1e-3;

fn arg(a: ArgSource) -> TextureArg {
    TextureArg::new(a)
}

/// Every argument form: each selector plain, complemented, replicated and both.
fn every_arg() -> Vec<TextureArg> {
    let mut out = Vec::new();
    for source in ArgSource::ALL {
        for (c, r) in [(false, false), (true, false), (false, true), (true, true)] {
            out.push(TextureArg {
                source,
                complement: c,
                alpha_replicate: r,
            });
        }
    }
    out
}

/// Numeric states every case shares: constants, bump matrix and luminance.
fn numbers(st: &mut StageStates) {
    for (s, o) in st.0.iter_mut().enumerate() {
        o.constant = Vec4::new(0.2 + 0.1 * s as f32, 0.7, 0.35, 0.6 - 0.05 * s as f32);
        // per stage, so a stage reading another's bump states shows
        let k = s as f32;
        o.bump_env.matrix = [0.3, -0.2 + 0.05 * k, 0.1, 0.25 - 0.03 * k];
        // L = saturate(0.2 - 0.8 blue): the linear part and the lower clamp
        o.bump_env.lscale = -0.8 + 0.1 * k;
        o.bump_env.loffset = 0.2 + 0.02 * k;
    }
}

/// One chain per cell: (states, stage 0 bound, stage 1 bound).
fn cases() -> Vec<(StageStates, bool, bool)> {
    let mut out = Vec::new();
    // every op, as COLOROP and ALPHAOP, in stages 0 and 1
    for op in engine::stage_ops::OP_TABLE[1..].iter().map(|r| r.op) {
        let mut st = StageStates::default();
        st.0[0] = StageOps::default_for(0);
        st.0[0].color_op = op;
        st.0[0].color_args = [arg(A::Constant), arg(A::Texture), arg(A::Diffuse)];
        st.0[0].alpha_op = op;
        st.0[0].alpha_args = [
            arg(A::Texture).complement(),
            arg(A::Diffuse),
            arg(A::Specular),
        ];
        st.0[1].color_op = op;
        st.0[1].color_args = [
            arg(A::Texture),
            arg(A::Current),
            arg(A::TFactor).alpha_replicate(),
        ];
        st.0[1].alpha_op = op;
        st.0[1].alpha_args = [arg(A::Current), arg(A::Texture), arg(A::Constant)];
        numbers(&mut st);
        out.push((st, true, true));
    }
    // every argument form in every slot, through TEMP and a stage past the layout
    for f in every_arg() {
        let mut st = StageStates::default();
        st.0[0] = st.0[0].color(TextureOp::MultiplyAdd, arg(A::Texture), arg(A::Diffuse));
        st.0[0].color_args[0] = f;
        st.0[0] = st.0[0].alpha(TextureOp::Lerp, f, arg(A::Specular));
        st.0[0].alpha_args[0] = arg(A::Texture);
        st.0[0].result = ResultArg::Temp;
        st.0[1] = st.0[1].color(TextureOp::Lerp, arg(A::Temp), f);
        st.0[1].color_args[0] = arg(A::Texture);
        st.0[1] = st.0[1].alpha(TextureOp::MultiplyAdd, arg(A::Current), arg(A::Temp));
        st.0[1].alpha_args[0] = f;
        st.0[2] = st.0[2]
            .color(
                TextureOp::AddSigned,
                arg(A::Current),
                arg(A::Temp).complement(),
            )
            .alpha(TextureOp::BlendCurrentAlpha, arg(A::Temp), f);
        numbers(&mut st);
        out.push((st, true, true));
    }
    // a bump stage and the stage it perturbs, read (in the op loop the perturbed stage is
    // itself a bump stage, which writes nothing)
    for op in [TextureOp::BumpEnvMap, TextureOp::BumpEnvMapLuminance] {
        let mut st = StageStates::default();
        st.0[0] = st.0[0].color(op, arg(A::Texture), arg(A::Current));
        st.0[1] = st.0[1]
            .color(TextureOp::Modulate, arg(A::Texture), arg(A::Current))
            .alpha(TextureOp::SelectArg1, arg(A::Texture), arg(A::Current));
        numbers(&mut st);
        out.push((st, true, true));
    }
    // no texture at all; stage 0 unbound below a bound stage 1 (its dummy reads white)
    let mut st = StageStates::default();
    st.0[0] = st.0[0]
        .color(TextureOp::AddSmooth, arg(A::TFactor), arg(A::Constant))
        .alpha(TextureOp::Subtract, arg(A::Diffuse), arg(A::Constant));
    st.0[1] = st.0[1].color(TextureOp::Modulate2x, arg(A::Current), arg(A::Specular));
    numbers(&mut st);
    out.push((st, false, false));
    let mut st = StageStates::default();
    st.0[0] = st.0[0].color(
        TextureOp::BlendTextureAlpha,
        arg(A::Diffuse),
        arg(A::Constant),
    );
    st.0[1] = st.0[1].color(TextureOp::Modulate, arg(A::Texture), arg(A::Current));
    numbers(&mut st);
    out.push((st, false, true));
    // stages past a layout of one that still read their (dummy, white) texel: an op that
    // reads it implicitly (BLENDTEXTUREALPHA; an argument that reads TEXTURE there is
    // rewritten to SELECTARG1(CURRENT)) and CURRENT after a PREMODULATE
    let mut st = StageStates::default();
    st.0[0] = st.0[0]
        .color(TextureOp::Modulate, arg(A::Texture), arg(A::Diffuse))
        .alpha(TextureOp::Modulate, arg(A::Texture), arg(A::Diffuse));
    st.0[1] = st.0[1]
        .color(
            TextureOp::BlendTextureAlpha,
            arg(A::TFactor),
            arg(A::Current),
        )
        .alpha(TextureOp::SelectArg1, arg(A::Current), arg(A::Diffuse));
    st.0[2] = st.0[2]
        .color(TextureOp::PreModulate, arg(A::Current), arg(A::Diffuse))
        .alpha(TextureOp::SelectArg1, arg(A::Current), arg(A::Diffuse));
    st.0[3] = st.0[3].color(TextureOp::AddSigned, arg(A::Current), arg(A::Specular));
    numbers(&mut st);
    out.push((st, true, false));
    out
}

/// The quad of grid cell `i` with per-vertex colours from `seed` and (u, v) 0..1.
fn cell(i: u32, seed: u32) -> MeshData {
    let (cx, cy) = (i % COLUMNS, i / COLUMNS);
    let x = |c: u32| -1.0 + 2.0 * c as f32 / COLUMNS as f32;
    let y = |r: u32| 1.0 - 2.0 * r as f32 / ROWS as f32;
    let colours = random_rgba8(8, seed);
    let c = |k: usize| Vec4::from_array(std::array::from_fn(|j| colours[4 * k + j] as f32 / 255.0));
    let v = |k: usize, px: f32, py: f32, u: f32, tv: f32| Vertex {
        texcoord: Vec2::new(u, tv),
        color1: c(k),
        color2: c(k + 4),
        ..Vertex::new(Vec3::new(px, py, 0.5), Vec3::ZERO)
    };
    let vertices = vec![
        v(0, x(cx), y(cy + 1), 0.0, 1.0),
        v(1, x(cx), y(cy), 0.0, 0.0),
        v(2, x(cx + 1), y(cy + 1), 1.0, 1.0),
        v(3, x(cx + 1), y(cy), 1.0, 0.0),
    ];
    MeshData::new(vertices, engine::mesh::strip_to_list(4), true, true)
}

/// Stage 1's texel at (u, v) (POINT, CLAMP), `None` within [`EDGE`] of a texel edge.
fn stage1_texel(texels: &[u8], uv: DVec2) -> Option<DVec4> {
    let f = uv * f64::from(SIDE);
    let near = |x: f64| x > 0.0 && x < f64::from(SIDE) && (x - x.round()).abs() < EDGE;
    if near(f.x) || near(f.y) {
        return None;
    }
    let t = |x: f64| (x.floor().max(0.0) as usize).min(SIDE as usize - 1);
    let i = 4 * (t(f.y) * SIDE as usize + t(f.x));
    Some(DVec4::from_array(std::array::from_fn(|c| {
        f64::from(texels[i + c]) / 255.0
    })))
}

/// The grid scene: one cell per case; returns it, each cell's entity and stage 1's texels.
fn grid_scene(cases: &[(StageStates, bool, bool)]) -> (Scene, Vec<hecs::Entity>, Vec<u8>) {
    let mut scene = load_scene_str(
        "(size: (320, 256), states: (lighting: false, z_enable: false, cull_mode: None, \
         specular_enable: true, texture_factor: (0.3, 0.8, 0.55, 0.45)))",
        "combiner_reference.ron",
    )
    .unwrap()
    .scene;
    let tex0 = engine::Texture::from_rgba8(8, 8, random_rgba8(64, 7)).unwrap();
    let texels1 = random_rgba8(SIDE * SIDE, 11);
    let tex1 = engine::Texture::from_rgba8(SIDE, SIDE, texels1.clone()).unwrap();
    assert!(cases.len() as u32 <= COLUMNS * ROWS);
    let mut entities = Vec::new();
    for (i, (ops, bound0, bound1)) in cases.iter().enumerate() {
        let mut t = Textures {
            ops: *ops,
            ..Textures::default()
        };
        if *bound0 {
            t.set(0, tex0.clone(), SamplerStates::default());
        }
        if *bound1 {
            let clamp = SamplerStates::default().with_address(TextureAddress::Clamp);
            t.set(1, tex1.clone(), clamp);
            t.stages[1].as_mut().unwrap().texcoord_index = 0;
        }
        entities.push(
            scene
                .world
                .spawn((Mesh::new(cell(i as u32, 100 + i as u32)), t)),
        );
    }
    (scene, entities, texels1)
}

fn check(specialised: bool) {
    let Some(mut r) = renderer() else { return };
    r.options.specialisation = specialised;
    let cases = cases();
    let (scene, entities, texels1) = grid_scene(&cases);
    let g = r.gbuffer(&scene, W, H).unwrap();
    let states = scene.states;
    let (mut checked, mut excluded, mut worst) = (vec![0u32; cases.len()], 0, 0.0f64);
    let mut perturbed = 0u32;
    for p in 0..(W * H) as usize {
        let Some(e) = g.entity[p] else { continue };
        let case = entities.iter().position(|x| *x == e).unwrap();
        let t = scene.world.get::<&Textures>(e).unwrap();
        let (bound, chain) = (t.bound(), t.chain());
        let input = CombinerInput::new(g.lit0[p].as_dvec4(), g.lit1[p].as_dvec4(), &states);
        let mut edge = false;
        let mut texel = |s: usize, offset: DVec2| -> DVec4 {
            if bound & (1 << s) == 0 {
                return DVec4::ONE; // the dummy texture
            }
            if offset == DVec2::ZERO {
                return g.sample[s][p].as_dvec4();
            }
            perturbed += 1;
            let uv = g.texcoord[1][p].truncate().truncate().as_dvec2() + offset;
            stage1_texel(&texels1, uv).unwrap_or_else(|| {
                edge = true;
                DVec4::ZERO
            })
        };
        let want = combine(&chain, t.stage_count(), &t.ops, &input, &mut texel);
        if edge {
            excluded += 1;
            continue;
        }
        let got = g.output[p].as_dvec4();
        let err = (got - want).abs().max_element();
        worst = worst.max(err);
        assert!(
            err <= BOUND,
            "case {case} pixel {p}: GPU {got:?}, f64 {want:?} (|d| {err:.2e} > {BOUND:.0e}); \
             chain {chain:?}"
        );
        checked[case] += 1;
    }
    println!(
        "specialised {specialised}: {} pixels in {} chains, worst {worst:.2e}, {perturbed} \
         bump-perturbed samples, {excluded} at texel edges",
        checked.iter().sum::<u32>(),
        cases.len()
    );
    assert!(
        perturbed > 2000,
        "the bump cases perturb stage 1: {perturbed}"
    );
    for (i, n) in checked.iter().enumerate() {
        assert!(*n > 500, "case {i} checked only {n} pixels");
    }
}

#[test]
fn specialised_combiner_matches_f64_per_op_and_argument() {
    check(true);
}

#[test]
fn run_time_combiner_matches_f64_per_op_and_argument() {
    check(false);
}

/// The f64 combiner reads white for a stage at or past the layout (no texture binding),
/// whatever the texel source says, and asks it only for stages below the layout: stage 0
/// selects its texel (0.5), stage 1 (past a layout of 1) modulates CURRENT by its texture,
/// so the result is 0.5, not 0.25.
#[test]
fn the_reference_reads_white_past_the_layout() {
    let mut st = StageStates::default();
    st.0[0] = st.0[0]
        .color(TextureOp::SelectArg1, arg(A::Texture), arg(A::Current))
        .alpha(TextureOp::SelectArg1, arg(A::Texture), arg(A::Current));
    st.0[1] = st.0[1]
        .color(TextureOp::Modulate, arg(A::Texture), arg(A::Current))
        .alpha(TextureOp::Modulate, arg(A::Texture), arg(A::Current));
    let mut t = Textures {
        ops: st,
        ..Textures::default()
    };
    let grey = engine::Texture::from_rgba8(1, 1, vec![128; 4]).unwrap();
    t.set(0, grey.clone(), SamplerStates::default());
    t.set(1, grey, SamplerStates::default());
    let input = CombinerInput {
        diffuse: DVec4::ONE,
        specular: DVec4::ZERO,
        tfactor: DVec4::ONE,
        specular_enable: false,
    };
    let mut asked = Vec::new();
    let mut texel = |s: usize, _: DVec2| {
        asked.push(s);
        DVec4::splat(0.5)
    };
    let got = combine(&t.chain(), 1, &t.ops, &input, &mut texel);
    assert_eq!(got, DVec4::splat(0.5));
    assert_eq!(asked, [0]);
}
