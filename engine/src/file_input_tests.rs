//! The bounded reader: regular files only, caps, NotFound apart from other errors, BOM.

use std::path::{Path, PathBuf};

use super::*;

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("engine-input-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn mkfifo(path: &Path) {
    let status = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .unwrap();
    assert!(status.success(), "mkfifo {}", path.display());
}

#[test]
fn regular_files_read_whole() {
    let dir = temp_dir("ok");
    let f = dir.join("a.txt");
    std::fs::write(&f, "hello").unwrap();
    assert_eq!(read_input(&f, 5, "test file").unwrap(), b"hello");
    assert_eq!(read_text(&f, 100, "test file").unwrap(), "hello");
}

#[test]
fn folders_fifos_and_devices_are_refused_without_blocking() {
    let dir = temp_dir("special");
    let fifo = dir.join("pipe");
    mkfifo(&fifo);
    for (path, kind) in [
        (dir.as_path(), "folder"),
        (fifo.as_path(), "FIFO"),
        (Path::new("/dev/zero"), "character device"),
        (Path::new("/dev/null"), "character device"),
    ] {
        let e = read_input(path, SCENE_LIMIT, "scene file").unwrap_err();
        assert!(matches!(e, InputError::NotRegular(_)), "{path:?}: {e}");
        let shown = e.to_string();
        assert!(
            shown.contains("not a regular file") && shown.contains(kind),
            "{shown}"
        );
    }
    // A link is followed: to a FIFO it is refused, to a regular file it reads that file.
    #[cfg(unix)]
    {
        let link = dir.join("link");
        std::os::unix::fs::symlink(&fifo, &link).unwrap();
        assert!(matches!(
            read_input(&link, 10, "x"),
            Err(InputError::NotRegular(_))
        ));
        let file = dir.join("file");
        std::fs::write(&file, "abc").unwrap();
        let link2 = dir.join("link2");
        std::os::unix::fs::symlink(&file, &link2).unwrap();
        assert_eq!(read_input(&link2, 10, "x").unwrap(), b"abc");
    }
}

#[test]
fn files_over_the_cap_are_refused() {
    let dir = temp_dir("cap");
    let f = dir.join("big");
    std::fs::write(&f, [7u8; 11]).unwrap();
    assert_eq!(read_input(&f, 11, "x").unwrap().len(), 11);
    let e = read_input(&f, 10, "scene file").unwrap_err();
    assert!(matches!(e, InputError::TooLarge { limit: 10, .. }), "{e}");
    assert_eq!(
        e.to_string(),
        "larger than the 10 bytes limit for a scene file"
    );
    // An endless stream stops one byte past the cap.
    let e = read_reader(std::io::repeat(0), SCRIPT_LIMIT, "script").unwrap_err();
    assert_eq!(e.to_string(), "larger than the 16 MiB limit for a script");
    assert_eq!(read_reader(&b"abc"[..], 3, "x").unwrap(), b"abc");
    assert_eq!(human(GLTF_LIMIT), "1 GiB");
    assert_eq!(human(WGSL_LIMIT), "1 MiB");
    assert_eq!(human(IMAGE_LIMIT), "64 MiB");
    assert_eq!(human(1536), "1536 bytes");
}

#[test]
fn not_found_is_told_apart_from_other_errors() {
    let dir = temp_dir("errors");
    let e = read_input(&dir.join("missing.ron"), 10, "x").unwrap_err();
    assert!(e.is_not_found(), "{e}");
    let file = dir.join("file");
    std::fs::write(&file, "abc").unwrap();
    // A path through a regular file: "not a directory", not "not found".
    let e = read_input(&file.join("x.ron"), 10, "x").unwrap_err();
    assert!(!e.is_not_found(), "{e}");
    assert!(matches!(e, InputError::Io(_)), "{e}");
}

#[test]
fn text_drops_a_byte_order_mark_and_locates_bad_utf8() {
    assert_eq!(
        text(b"\xef\xbb\xbf(size: (1, 1))".to_vec()).unwrap(),
        "(size: (1, 1))"
    );
    assert_eq!(text(b"no mark".to_vec()).unwrap(), "no mark");
    // Only one leading mark is dropped; one later in the text stays (and RON rejects it).
    assert_eq!(text(b"a\xef\xbb\xbf".to_vec()).unwrap(), "a\u{feff}");
    let e = text(b"ok\nab\xffc".to_vec()).unwrap_err();
    assert!(
        matches!(e, InputError::NotUtf8 { line: 2, column: 3 }),
        "{e}"
    );
    assert!(e.to_string().contains("line 2, column 3"), "{e}");
}

#[test]
fn gltf_files_and_their_buffers_are_read_bounded() {
    let dir = temp_dir("gltf");
    mkfifo(&dir.join("pipe.bin"));
    let gltf = dir.join("m.gltf");
    let json = r#"{"asset":{"version":"2.0"},"buffers":[{"uri":"pipe.bin","byteLength":4}]}"#;
    std::fs::write(&gltf, json).unwrap();
    let e = crate::gltf_import::load_gltf(&gltf)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("buffer 0: cannot read") && e.contains("pipe.bin: not a regular file"),
        "{e}"
    );
    let e = crate::gltf_import::load_gltf("/dev/zero")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("/dev/zero: cannot read: not a regular file"),
        "{e}"
    );
}
