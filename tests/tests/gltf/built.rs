//! glTF files built in code (one data-URI buffer), for the malformed-file tests.

use engine::load_gltf;

/// A glTF file built in code: one data-URI buffer, one buffer view per accessor, one mesh
/// with one primitive, the nodes given, one scene with node 0 as its root.
#[derive(Default)]
pub struct Built {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

impl Built {
    /// A triangle: accessor 0 is its POSITION (float VEC3, 3 elements).
    pub fn triangle() -> Built {
        let mut b = Built::default();
        b.accessor(
            &f32_bytes(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
            r#""componentType": 5126, "type": "VEC3", "count": 3,
               "min": [0, 0, 0], "max": [1, 1, 0]"#,
        );
        b
    }

    /// Adds `bytes` as a buffer view and an accessor over it with the JSON `fields`
    /// (componentType, type, count, ...); returns the accessor's index.
    pub fn accessor(&mut self, bytes: &[u8], fields: &str) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views.push(format!(
            r#"{{"buffer": 0, "byteOffset": {}, "byteLength": {}}}"#,
            self.bin.len(),
            bytes.len()
        ));
        self.bin.extend_from_slice(bytes);
        let view = self.views.len() - 1;
        self.accessors
            .push(format!(r#"{{"bufferView": {view}, {fields}}}"#));
        self.accessors.len() - 1
    }

    /// The file's JSON with `primitive` (the mesh's one primitive) and `nodes` (the node
    /// objects, comma-separated).
    pub fn json(&self, primitive: &str, nodes: &str) -> String {
        format!(
            r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
 "nodes": [{nodes}], "meshes": [{{"primitives": [{primitive}]}}],
 "accessors": [{}], "bufferViews": [{}],
 "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}]}}"#,
            self.accessors.join(", "),
            self.views.join(", "),
            self.bin.len(),
            base64(&self.bin)
        )
    }

    /// Writes the file with `primitive` and one node showing mesh 0.
    pub fn write(&self, name: &str, primitive: &str) -> std::path::PathBuf {
        write_temp(name, &self.json(primitive, r#"{"mesh": 0}"#))
    }
}

/// A primitive with only accessor 0 as its POSITION.
pub const POSITION_ONLY: &str = r#"{"attributes": {"POSITION": 0}}"#;

/// Writes `text` to `name` in this test run's temporary folder.
pub fn write_temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("engine-gltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Little-endian bytes of `values`.
pub fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// Standard base64 with padding.
fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &b)| n | ((b as u32) << (16 - 8 * i)));
        for i in 0..=chunk.len() {
            out.push(ABC[((n >> (18 - 6 * i)) & 63) as usize] as char);
        }
    }
    while !out.len().is_multiple_of(4) {
        out.push('=');
    }
    out
}

/// The file fails to load with an error naming the file and containing every `want`.
pub fn assert_error(path: &std::path::Path, want: &[&str]) -> String {
    let e = match load_gltf(path) {
        Ok(model) => panic!("{} loaded ({} parts)", path.display(), model.parts.len()),
        Err(e) => e.to_string(),
    };
    println!("{e}");
    let name = path.file_name().unwrap().to_str().unwrap();
    assert!(e.starts_with(&path.display().to_string()), "{e}");
    for w in want {
        assert!(e.contains(w), "{name}: {e:?} lacks {w:?}");
    }
    e
}
