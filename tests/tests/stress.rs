//! The numerical stress suite, bounded for the test command: seeded random and degenerate
//! configurations through the GPU's float readback, each output within its enclosure (the
//! f64 reference widened by what f32 rounding can do, both sides of a discontinuity where
//! an input lies within rounding of one), and no NaN or inf anywhere.
//! `cargo bench -p scene-tests --bench stress` runs the full set and writes the table.

use scene_tests::renderer;
use scene_tests::stress::water::WaterStats;
use scene_tests::stress::{lighting, Stats};

/// Scenes here (each ENTITIES x VERTICES = 792 configurations: 104,544); the bench runs
/// ten times more.
const SCENES: u64 = 132;

#[test]
fn lighting_configurations_stay_within_their_enclosure() {
    let Some(mut r) = renderer() else { return };
    let (stats, rejected) = lighting::run_scenes(&mut r, 0..SCENES);
    println!("{}", Stats::header());
    println!("{}", stats.row("lighting (per vertex)"));
    println!("{}", stats.edge_line());
    assert!(
        rejected.is_empty(),
        "scenes the engine refused: {rejected:#?}"
    );
    assert!(stats.cases >= 100_000, "{} cases", stats.cases);
    stats.assert_clean("lighting");
}

/// Water scenes here; the bench runs more.
const WATER_SCENES: u64 = 24;

#[test]
fn water_surfaces_at_any_time_and_distance_stay_within_their_bound() {
    let Some(mut r) = renderer() else { return };
    let w = WaterStats::run_scenes(&mut r, 1000..1000 + WATER_SCENES, 2000..2000 + WATER_SCENES);
    println!("{}", Stats::header());
    for row in w.rows() {
        println!("{row}");
    }
    assert!(w.surface.cases >= 6000 && w.lit.cases >= 6000 && w.model.cases >= 10_000);
    w.assert_clean();
}

#[test]
#[ignore = "debugging aid: STRESS_SEEDS=a,b,c runs those lighting scenes"]
fn lighting_seeds() {
    let seeds = std::env::var("STRESS_SEEDS").unwrap();
    let mut r = renderer().unwrap();
    let mut stats = Stats::default();
    for seed in seeds.split(',') {
        lighting::run(
            &mut r,
            seed.trim().parse().unwrap(),
            &mut stats,
            &mut Vec::new(),
        );
    }
    println!("{}", stats.row("lighting (chosen seeds)"));
    stats.assert_clean("lighting");
}

#[test]
#[ignore = "debugging aid: STRESS_SEED, STRESS_ENTITY (index), STRESS_VERTEX"]
fn explain_one_case() {
    let var = |k: &str| std::env::var(k).unwrap().parse::<usize>().unwrap();
    let (seed, ei, vi) = (
        var("STRESS_SEED") as u64,
        var("STRESS_ENTITY"),
        var("STRESS_VERTEX"),
    );
    let (scene, entities) = lighting::scene(seed);
    let e = entities[ei];
    let mut r = renderer().unwrap();
    let gpu = r.probe_vertices(&scene, e).unwrap();
    let inputs = engine::reference::entity_inputs(&scene, e).unwrap();
    let enc = engine::reference::enclose_entity(&scene, e).unwrap();
    let cam = engine::Camera::active(&scene.world).unwrap();
    println!("camera {cam:?}");
    println!("states {:?}", scene.states);
    println!("material {:?}", inputs.material);
    println!(
        "transform {:?}",
        scene
            .world
            .get::<&engine::Transform>(e)
            .unwrap()
            .world_from_object
    );
    for l in &inputs.lights {
        println!("light {l:?}");
    }
    let mesh = scene.world.get::<&engine::Mesh>(e).unwrap();
    println!("object vertex {:?}", mesh.vertices[vi]);
    println!("ref vertex {:?}", inputs.vertices[vi]);
    println!("gpu {:?}", gpu[vi]);
    println!("ref {:?}", enc[vi]);
    // each light alone
    let lights: Vec<hecs::Entity> = scene
        .world
        .query::<(hecs::Entity, &engine::Light)>()
        .iter()
        .map(|(e, _)| e)
        .collect();
    for keep in &lights {
        let (mut alone, entities) = lighting::scene(seed);
        for l in &lights {
            if l != keep {
                alone.world.despawn(*l).unwrap();
            }
        }
        let e = entities[ei];
        let g = r.probe_vertices(&alone, e).unwrap()[vi];
        r.options.light_culling = false;
        let unculled = r.probe_vertices(&alone, e).unwrap()[vi];
        r.options.light_culling = true;
        println!("   without light culling: {unculled:?}");
        let enc = engine::reference::enclose_entity(&alone, e).unwrap();
        println!("light {keep:?} alone: gpu {g:?}\n   ref {:?}", enc[vi].0);
    }
}

/// Texture-sampling configurations here (each SIZE x SIZE = 256 pixels); the bench runs
/// more.
const SAMPLING_SEEDS: u64 = 160;

#[test]
fn texture_samples_at_any_coordinates_stay_within_their_bound() {
    let Some(mut r) = renderer() else { return };
    let mut stats = Stats::default();
    scene_tests::progress::each("stress: sampling", 0..SAMPLING_SEEDS, |seed| {
        scene_tests::stress::sampling::run(&mut r, seed, &mut stats);
    });
    println!("{}", Stats::header());
    println!("{}", stats.row("texture sampling"));
    println!("{}", stats.edge_line());
    assert!(stats.cases >= 40_000, "{} cases", stats.cases);
    stats.assert_clean("texture sampling");
}

/// Texture-coordinate configurations here (32 vertices x 2 stages, then a projective divide
/// of 64 pixels each); the bench runs more.
const TEXCOORD_SEEDS: u64 = 60;

#[test]
fn texture_coordinates_stay_finite_and_within_their_bound() {
    let Some(mut r) = renderer() else { return };
    let mut stats = Stats::default();
    scene_tests::progress::each("stress: texcoords", 0..TEXCOORD_SEEDS, |seed| {
        scene_tests::stress::texcoords::run(&mut r, seed, &mut stats);
    });
    println!("{}", Stats::header());
    println!("{}", stats.row("texture coordinates"));
    assert!(stats.cases >= 5_000, "{} cases", stats.cases);
    stats.assert_clean("texture coordinates");
}

/// Random stage chains here (16 chains of 1-8 stages per seed, 4,096 pixels each seed,
/// alternately specialised and run-time); the bench runs more.
const COMBINER_SEEDS: u64 = 10;

#[test]
fn random_stage_chains_stay_finite_and_within_their_bound() {
    let Some(mut r) = renderer() else { return };
    let mut stats = Stats::default();
    scene_tests::progress::each("stress: combiner", 0..COMBINER_SEEDS, |seed| {
        scene_tests::stress::combiner::run(&mut r, seed, &mut stats);
    });
    println!("{}", Stats::header());
    println!("{}", stats.row("texture stage chains"));
    assert!(stats.cases >= 40_000, "{} cases", stats.cases);
    stats.assert_clean("texture stage chains");
}

/// Random fog configurations here (4 quads over a 48x48 G-buffer per seed); the bench runs
/// more.
const FOG_SEEDS: u64 = 40;

#[test]
fn random_fog_stays_finite_in_range_and_within_its_bound() {
    let Some(mut r) = renderer() else { return };
    let mut stats = Stats::default();
    scene_tests::progress::each("stress: fog", 0..FOG_SEEDS, |seed| {
        scene_tests::stress::fog::run(&mut r, seed, &mut stats);
    });
    println!("{}", Stats::header());
    println!("{}", stats.row("fog"));
    assert!(stats.cases >= 20_000, "{} cases", stats.cases);
    stats.assert_clean("fog");
}

/// Random pixel shaders here (16 programs on a 64x64 G-buffer per seed); the bench runs
/// more.
const PIXEL_SHADER_SEEDS: u64 = 6;

#[test]
fn random_pixel_shaders_stay_finite_in_range_and_within_their_bound() {
    let Some(mut r) = renderer() else { return };
    let mut stats = Stats::default();
    scene_tests::progress::each("stress: pixel shader", 0..PIXEL_SHADER_SEEDS, |seed| {
        scene_tests::stress::pixel_shader::run(&mut r, seed, &mut stats);
    });
    println!("{}", Stats::header());
    println!("{}", stats.row("pixel shaders"));
    assert!(stats.cases >= 20_000, "{} cases", stats.cases);
    stats.assert_clean("pixel shaders");
}

/// Random shadow-casting lights, degenerate casters and camera extremes here (a 48x48
/// G-buffer with and without shadows per seed); the bench runs more.
const SHADOW_SEEDS: u64 = 24;

#[test]
fn random_shadows_stay_finite_in_range_and_only_take_light_away() {
    let Some(mut r) = renderer() else { return };
    let mut stats = Stats::default();
    let mut darkened = 0;
    scene_tests::progress::each("stress: shadows", 0..SHADOW_SEEDS, |seed| {
        darkened += scene_tests::stress::shadows::run(&mut r, seed, &mut stats);
    });
    println!("{}", Stats::header());
    println!("{}", stats.row("shadows"));
    println!("pixels a shadow darkened: {darkened}");
    assert!(darkened > 500, "{darkened}");
    assert!(stats.cases >= 10_000, "{} cases", stats.cases);
    stats.assert_clean("shadows");
}
