//! PNG output: only PNGs are replaced, checked from their first 8 bytes; stdout.

use std::path::PathBuf;

use super::*;

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("engine-png-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn image() -> image::RgbaImage {
    image::RgbaImage::from_pixel(3, 2, image::Rgba([10, 20, 30, 255]))
}

#[test]
fn only_an_existing_png_is_replaced() {
    let dir = temp_dir("replace");
    let png = dir.join("a.png");
    save_png(&image(), &png).unwrap();
    save_png(&image(), &png).unwrap();
    assert_eq!(image::open(&png).unwrap().width(), 3);
    for (name, bytes) in [
        ("notes.txt", &b"my notes"[..]),
        ("short.png", &PNG_SIGNATURE[..7]),
        ("empty.png", &[][..]),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        let e = save_png(&image(), &path).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains("not a PNG"), "{e}");
        assert_eq!(std::fs::read(&path).unwrap(), bytes, "{name} unchanged");
    }
}

#[test]
fn a_huge_existing_file_is_checked_from_its_first_bytes() {
    let dir = temp_dir("huge");
    // Sparse 8 GiB files: reading them whole would take minutes and all the memory.
    let big = dir.join("big.bin");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(8 << 30)
        .unwrap();
    let e = check_png_destination(&big).unwrap_err().to_string();
    assert!(e.contains("not a PNG"), "{e}");
    std::fs::remove_file(&big).unwrap();
    let big_png = dir.join("big.png");
    let mut f = std::fs::File::create(&big_png).unwrap();
    f.write_all(&PNG_SIGNATURE).unwrap();
    f.set_len(8 << 30).unwrap();
    save_png(&image(), &big_png).unwrap();
    assert_eq!(image::open(&big_png).unwrap().height(), 2);
}

#[test]
fn folders_are_refused_before_encoding() {
    let dir = temp_dir("dir");
    let e = save_png(&image(), &dir).unwrap_err().to_string();
    assert!(e.contains("is an existing folder"), "{e}");
}

#[test]
fn png_bytes_go_to_any_writer_and_stdout_is_recognised() {
    let mut out = Vec::new();
    write_png(&image(), &mut out).unwrap();
    assert!(out.starts_with(&PNG_SIGNATURE));
    assert_eq!(image::load_from_memory(&out).unwrap().width(), 3);
    assert!(is_stdout(Path::new("-")) && is_stdout(Path::new("/dev/stdout")));
    assert!(!is_stdout(Path::new("./-")) && !is_stdout(Path::new("out.png")));
}
