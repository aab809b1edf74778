//! Destination rules: what may be written, what is refused, and that nothing blocks.

use std::path::{Path, PathBuf};

use super::*;

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("engine-output-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn new_files_are_written_and_missing_parents_created() {
    let dir = temp_dir("new");
    let path = dir.join("a/b/c.txt");
    assert_eq!(check_destination(&path), Ok(Destination::New));
    write_atomic(&path, b"one").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"one");
    assert_eq!(check_destination(&path), Ok(Destination::RegularFile));
    write_atomic(&path, b"two").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"two");
    assert_eq!(
        entries(&dir.join("a/b")),
        vec!["c.txt"],
        "no temporary left"
    );
}

#[test]
fn folders_are_refused_with_a_clear_message() {
    let dir = temp_dir("folder");
    let with_slash = PathBuf::from(format!("{}/", dir.display()));
    let e = check_destination(&with_slash).unwrap_err();
    assert!(
        e.contains("names a folder") && e.contains("image.png"),
        "{e}"
    );
    let e = check_destination(&dir).unwrap_err();
    assert!(e.contains("is an existing folder"), "{e}");
    let e = check_destination(&dir.join("sub/.")).unwrap_err();
    assert!(e.contains("names a folder"), "{e}");
    assert!(check_destination(Path::new("")).is_err());
    // A parent that is a file: named, and not "Not a directory".
    let file = dir.join("notes.txt");
    std::fs::write(&file, "x").unwrap();
    let e = check_destination(&file.join("deeper/out.png")).unwrap_err();
    assert!(
        e.contains("notes.txt exists and is not a folder") && !e.contains("Not a directory"),
        "{e}"
    );
    let e = ensure_folder(&file).unwrap_err();
    assert!(e.contains("notes.txt exists and is not a folder"), "{e}");
    ensure_folder(&dir.join("x/y")).unwrap();
    assert!(dir.join("x/y").is_dir());
}

#[cfg(unix)]
#[test]
fn fifos_devices_and_links_are_never_replaced_or_opened() {
    let dir = temp_dir("special");
    let fifo = dir.join("pipe");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    for path in [
        fifo.as_path(),
        Path::new("/dev/full"),
        Path::new("/dev/null"),
    ] {
        let e = write_atomic(path, b"x").unwrap_err();
        assert!(e.contains("not a regular file"), "{path:?}: {e}");
    }
    assert!(fifo.exists(), "the FIFO is still there");
    let target = dir.join("target.txt");
    std::fs::write(&target, "keep").unwrap();
    let link = dir.join("link.txt");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let dangling = dir.join("dangling.txt");
    std::os::unix::fs::symlink(dir.join("nowhere"), &dangling).unwrap();
    for path in [&link, &dangling] {
        let e = write_atomic(path, b"new").unwrap_err();
        assert!(e.contains("symbolic link"), "{e}");
        assert!(std::fs::symlink_metadata(path).unwrap().is_symlink());
    }
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
    assert!(!dir.join("nowhere").exists());
}
