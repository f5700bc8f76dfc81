//! Saving: unique temporaries, no clobbering of neighbours, no leftovers after a failure, errors
//! that name the file, concurrent saves to one target.

use somrl_traits::save::{SaveStep, write_atomic};
use std::path::{Path, PathBuf};

/// A fresh empty directory for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("somrl-save-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

#[test]
fn targets_sharing_a_stem_do_not_share_a_temporary() {
    // The old `path.with_extension("tmp")` gave a.json and a.bak the same a.tmp, and clobbered
    // a user's own a.tmp.
    let dir = scratch("stem");
    std::fs::write(dir.join("a.tmp"), b"the user's own file").unwrap();
    write_atomic(&dir.join("a.json"), b"json").unwrap();
    write_atomic(&dir.join("a.bak"), b"bak").unwrap();
    assert_eq!(std::fs::read(dir.join("a.json")).unwrap(), b"json");
    assert_eq!(std::fs::read(dir.join("a.bak")).unwrap(), b"bak");
    assert_eq!(
        std::fs::read(dir.join("a.tmp")).unwrap(),
        b"the user's own file"
    );
    assert_eq!(names(&dir), ["a.bak", "a.json", "a.tmp"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_target_ending_in_tmp_is_still_written_through_a_temporary() {
    // The old code's temporary of `x.tmp` was `x.tmp` itself: it wrote the target in place,
    // so a reader (or a crash) saw a half-written file. A reader holding the old file open
    // must keep seeing the old content whole.
    let dir = scratch("dot-tmp");
    let target = dir.join("x.tmp");
    write_atomic(&target, b"old content").unwrap();
    let mut reader = std::fs::File::open(&target).unwrap();
    write_atomic(&target, b"new").unwrap();
    let mut seen = Vec::new();
    std::io::Read::read_to_end(&mut reader, &mut seen).unwrap();
    assert_eq!(seen, b"old content");
    assert_eq!(std::fs::read(&target).unwrap(), b"new");
    assert_eq!(names(&dir), ["x.tmp"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_path_without_a_file_name_is_refused() {
    let err = write_atomic(Path::new(""), b"x").unwrap_err();
    assert_eq!(err.step(), SaveStep::Name);
    let err = write_atomic(Path::new("/"), b"x").unwrap_err();
    assert_eq!(err.step(), SaveStep::Name);
    assert!(err.to_string().contains("no file name"), "{err}");
}

#[test]
fn a_save_into_a_missing_directory_fails_naming_the_file_and_leaves_nothing() {
    let dir = scratch("missing");
    let target = dir.join("no-such-dir").join("model.json");
    let err = write_atomic(&target, b"x").unwrap_err();
    assert_eq!(err.step(), SaveStep::CreateTemporary);
    assert_eq!(err.path(), target);
    let msg = err.to_string();
    assert!(msg.contains(&*target.to_string_lossy()), "{msg}");
    assert!(msg.contains("temporary"), "{msg}");
    assert_eq!(err.io_error().kind(), std::io::ErrorKind::NotFound);
    // The io::Error conversion keeps the kind and the whole message.
    let io: std::io::Error = err.into();
    assert_eq!(io.kind(), std::io::ErrorKind::NotFound);
    assert!(io.to_string().contains("model.json"), "{io}");
    assert!(names(&dir).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_rename_removes_the_temporary_and_names_the_file() {
    // The old code left `x.tmp` behind when the rename failed. A target that is a non-empty
    // directory cannot be replaced by a file (this fails for root too).
    let dir = scratch("rename");
    let target = dir.join("model.json");
    std::fs::create_dir(&target).unwrap();
    std::fs::write(target.join("inside"), b"keep").unwrap();
    let err = write_atomic(&target, b"x").unwrap_err();
    assert_eq!(err.step(), SaveStep::Rename);
    let msg = err.to_string();
    assert!(
        msg.contains("model.json") && msg.contains("rename"),
        "{msg}"
    );
    let tmp = err.temporary().expect("the rename step has a temporary");
    assert!(!tmp.exists(), "{} left behind", tmp.display());
    assert_eq!(names(&dir), ["model.json"]);
    assert_eq!(std::fs::read(target.join("inside")).unwrap(), b"keep");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_save_into_a_read_only_directory_fails_naming_the_file() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("read-only");
    let ro = dir.join("ro");
    std::fs::create_dir(&ro).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    let target = ro.join("model.json");
    // Root ignores directory permissions: then there is nothing to test here (the missing
    // directory and the failed rename above still test the failure paths).
    let probe = ro.join("probe");
    if std::fs::write(&probe, b"").is_ok() {
        std::fs::remove_file(&probe).unwrap();
        eprintln!("skipped: permissions are not enforced for this user");
    } else {
        let err = write_atomic(&target, b"x").unwrap_err();
        assert_eq!(err.io_error().kind(), std::io::ErrorKind::PermissionDenied);
        assert!(err.to_string().contains("model.json"), "{err}");
        assert!(names(&ro).is_empty());
    }
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn concurrent_saves_to_one_target_end_with_one_complete_file() {
    // Each writer's content is long and distinct, so a mix of two would be seen.
    let dir = scratch("concurrent");
    let target = dir.join("model.json");
    let contents: Vec<Vec<u8>> = (0..8u8).map(|i| vec![b'a' + i; 1 << 16]).collect();
    std::thread::scope(|scope| {
        for c in &contents {
            let target = &target;
            scope.spawn(move || {
                for _ in 0..20 {
                    write_atomic(target, c).unwrap();
                    let now = std::fs::read(target).unwrap();
                    assert!(contents_ok(&now), "a torn file of {} bytes", now.len());
                }
            });
        }
    });
    let end = std::fs::read(&target).unwrap();
    assert!(contents.contains(&end));
    assert_eq!(names(&dir), ["model.json"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Whether `bytes` is one writer's whole content.
fn contents_ok(bytes: &[u8]) -> bool {
    bytes.len() == 1 << 16 && bytes.iter().all(|b| *b == bytes[0])
}

#[test]
fn a_long_legal_name_is_saved() {
    // The temporary's name once held the whole target name plus ".PID.N.tmp": a legal 250-byte
    // name made it longer than the 255 bytes file systems allow, and the save failed.
    let dir = scratch("long");
    for name in ["n".repeat(250), "é".repeat(127)] {
        let path = dir.join(&name);
        write_atomic(&path, b"x").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"x");
    }
    assert_eq!(names(&dir).len(), 2, "no temporary left: {:?}", names(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}
