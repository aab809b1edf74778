//! A hostile-user smoke test, run in every CI: thousands of deterministic mutations of the
//! example scenes, the glTF meshes and the game's scripts go through the loaders, which
//! must return `Ok` or an error naming the file, never panic. (Coverage-guided fuzzing with
//! far more executions is `fuzz/`'s job; this keeps the cases fixed and fast.)
//!
//! Mutations: a byte replaced by a printable one, a byte deleted, a span duplicated, and a
//! numeric literal replaced by a nasty value (-1, 0, NaN, inf, 1e39, 1e-45, 2^32, -0.0).
//! Numbers never grow past what the text had, so no mutant asks for a mesh of gigabytes
//! (those budgets have their own tests in `scene_errors.rs`).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

/// xorshift64*: deterministic, no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const NASTY: [&str; 8] = [
    "-1",
    "0",
    "NaN",
    "inf",
    "1e39",
    "1e-45",
    "4294967296",
    "-0.0",
];

fn mutate(text: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut t = text.to_vec();
    if t.is_empty() {
        return t;
    }
    let i = rng.below(t.len());
    match rng.below(4) {
        0 => t[i] = b' ' + rng.below(95) as u8,
        1 => {
            t.remove(i);
        }
        2 => {
            let end = (i + 1 + rng.below(16)).min(t.len());
            let span = t[i..end].to_vec();
            t.splice(i..i, span);
        }
        _ => {
            // the numeric literal at or after i
            let Some(start) = (i..t.len()).find(|&k| t[k].is_ascii_digit()) else {
                return t;
            };
            let end = (start..t.len())
                .find(|&k| !(t[k].is_ascii_digit() || t[k] == b'.'))
                .unwrap_or(t.len());
            let nasty = NASTY[rng.below(NASTY.len())].as_bytes();
            t.splice(start..end, nasty.iter().copied());
        }
    }
    t
}

fn inputs(dir: &Path, ext: &str) -> Vec<(std::path::PathBuf, Vec<u8>)> {
    let mut out: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    out.sort();
    out
}

/// Mutants per input are multiplied by `ENGINE_MUTATIONS` (default 1; e.g. 20 for a long
/// hostile run: `ENGINE_MUTATIONS=20 cargo test --release -p scene-tests --test mutations`).
fn scale() -> usize {
    std::env::var("ENGINE_MUTATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1)
}

/// Runs `load` on `per_input` mutants of every input; panics name the mutant.
fn survive(
    inputs: &[(std::path::PathBuf, Vec<u8>)],
    per_input: usize,
    seed: u64,
    load: impl Fn(&Path, &[u8]) -> Result<(), String>,
) -> (usize, usize) {
    let mut rng = Rng(seed);
    let (mut ok, mut errors) = (0, 0);
    for (path, bytes) in inputs {
        for n in 0..per_input * scale() {
            let mut m = mutate(bytes, &mut rng);
            if rng.below(3) == 0 {
                m = mutate(&m, &mut rng); // sometimes two edits
            }
            match catch_unwind(AssertUnwindSafe(|| load(path, &m))) {
                Ok(Ok(())) => ok += 1,
                Ok(Err(e)) => {
                    let name = path.file_name().unwrap().to_string_lossy().to_string();
                    assert!(e.contains(&name), "error without the file name: {e}");
                    errors += 1;
                }
                Err(_) => panic!(
                    "mutant {n} of {} panicked:\n{}",
                    path.display(),
                    String::from_utf8_lossy(&m)
                ),
            }
        }
    }
    (ok, errors)
}

#[test]
fn mutated_scenes_load_or_fail_cleanly() {
    let scenes = inputs(&scene_tests::root().join("assets/scenes"), "ron");
    assert!(scenes.len() >= 10);
    let (ok, errors) = survive(&scenes, 300, 0x5eed_0001, |path, bytes| {
        let text = String::from_utf8_lossy(bytes);
        engine::load_scene_str(&text, path)
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    println!("scenes: {ok} loaded, {errors} clean errors");
    assert!(errors > ok / 4, "the mutations reach the checks");
}

#[test]
fn mutated_gltf_files_load_or_fail_cleanly() {
    let root = scene_tests::root().join("assets/meshes");
    let mut meshes = inputs(&root, "gltf");
    meshes.extend(inputs(&root, "glb"));
    let dir = std::env::temp_dir().join(format!("engine-mutations-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (ok, errors) = survive(&meshes, 500, 0x5eed_0002, |path, bytes| {
        let file = dir.join(path.file_name().unwrap());
        std::fs::write(&file, bytes).unwrap();
        engine::load_gltf(&file)
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    println!("glTF: {ok} loaded, {errors} clean errors");
    assert!(errors > 0);
}

#[test]
fn mutated_scripts_parse_or_fail_cleanly() {
    let scripts = inputs(&scene_tests::root().join("game/tests/scripts"), "txt");
    assert!(!scripts.is_empty());
    let (ok, errors) = survive(&scripts, 1000, 0x5eed_0003, |path, bytes| {
        let text = String::from_utf8_lossy(bytes);
        engine::app::Script::parse(&text, path)
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    println!("scripts: {ok} parsed, {errors} clean errors");
    assert!(errors > 0);
}
