//! Saving a file so that a reader never sees half of it, and a crash never leaves a torn one.
//!
//! [`write_atomic`] writes the bytes to a temporary file of a name no other save uses, in the
//! target's own directory (a rename is atomic only within one file system), flushes it to the
//! disk, renames it over the target and flushes the directory, so that after a crash the target
//! holds either its old content or the new one, whole. Every error says which file, which step
//! and why.
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("somrl-save-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! let path = dir.join("table.json");
//! somrl_traits::save::write_atomic(&path, b"{\"values\":[0.5]}")?;
//! assert_eq!(std::fs::read(&path)?, b"{\"values\":[0.5]}");
//!
//! // A failed save names the file and the step, and leaves nothing behind.
//! let err = somrl_traits::save::write_atomic(&path.join("inside-a-file"), b"x").unwrap_err();
//! assert!(err.to_string().contains("inside-a-file"), "{err}");
//! assert_eq!(std::fs::read_dir(&dir)?.count(), 1);
//! std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The step of a save that failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SaveStep {
    /// The target has no file name (`/`, `..`, an empty path).
    Name,
    /// Creating the temporary file in the target's directory.
    CreateTemporary,
    /// Writing the bytes to the temporary file.
    Write,
    /// Flushing the temporary file to the disk (`fsync`).
    SyncFile,
    /// Renaming the temporary file over the target.
    Rename,
    /// Flushing the directory, so that the rename itself survives a crash.
    SyncDirectory,
}

impl SaveStep {
    fn describe(self) -> &'static str {
        match self {
            SaveStep::Name => "the path has no file name",
            SaveStep::CreateTemporary => "cannot create the temporary file",
            SaveStep::Write => "cannot write the temporary file",
            SaveStep::SyncFile => "cannot flush the temporary file to the disk",
            SaveStep::Rename => "cannot rename the temporary file over the target",
            SaveStep::SyncDirectory => {
                "cannot flush the directory after the rename (the new content is in place, but a crash could still undo the rename)"
            }
        }
    }
}

/// A save that failed: the file it was saving, the step that failed and the system's reason.
#[derive(Debug, thiserror::Error)]
#[error("cannot save {}: {}{}: {source}", path.display(), step.describe(), temporary_note(temporary.as_deref()))]
pub struct SaveError {
    path: PathBuf,
    step: SaveStep,
    temporary: Option<PathBuf>,
    #[source]
    source: io::Error,
}

fn temporary_note(temporary: Option<&Path>) -> String {
    temporary.map_or_else(String::new, |t| {
        format!(" (temporary file {})", t.display())
    })
}

impl SaveError {
    /// The file that was being saved.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The step that failed.
    pub fn step(&self) -> SaveStep {
        self.step
    }

    /// The temporary file involved, if the step had one (it has been removed).
    pub fn temporary(&self) -> Option<&Path> {
        self.temporary.as_deref()
    }

    /// The system's error.
    pub fn io_error(&self) -> &io::Error {
        &self.source
    }
}

impl From<SaveError> for io::Error {
    /// An `io::Error` of the same kind whose message is the whole [`SaveError`] (file, step,
    /// reason), for callers that return `io::Result`.
    fn from(e: SaveError) -> Self {
        io::Error::new(e.source.kind(), e)
    }
}

/// Distinguishes the saves of one process; the process id distinguishes processes.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// How many names to try when a temporary name is taken (by a file left by a process that
/// crashed with the same id): enough for any stale leftovers, bounded so a save cannot spin.
const NAME_ATTEMPTS: u32 = 64;

/// Writes `bytes` to `path` atomically and durably: through a temporary file
/// `.NAME.PID.N.tmp` in `path`'s directory (created with `create_new`, so never shared with
/// another save, of this process or another, nor with an existing file), flushed to the disk,
/// then renamed over `path`, then the directory flushed (on Unix; other systems offer no
/// directory flush through `std`).
///
/// A reader sees the old content or the new one, never a mix; concurrent saves to one target end
/// with one of them whole. On a failure before the rename the temporary file is removed and
/// `path` is untouched; a failure to flush the directory after the rename
/// ([`SaveStep::SyncDirectory`]) leaves the new content in place, though a crash before the
/// system writes the directory could still lose the rename.
/// The directory must exist (as with [`std::fs::write`]). A symbolic link at `path` is replaced
/// by the file, not followed. The new file has the default permissions of a new file, not those
/// of the file it replaces.
///
/// # Errors
///
/// A [`SaveError`] naming `path`, the [`SaveStep`] that failed and the system's reason: `path`
/// has no file name; the directory is missing, read-only or full; `path` is a directory; the
/// flush fails.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SaveError> {
    let fail = |step, temporary: Option<&Path>, source| SaveError {
        path: path.to_path_buf(),
        step,
        temporary: temporary.map(Path::to_path_buf),
        source,
    };
    let Some(name) = path.file_name() else {
        return Err(fail(
            SaveStep::Name,
            None,
            io::Error::new(io::ErrorKind::InvalidInput, "expected a path to a file"),
        ));
    };
    // `parent` is "" for a bare file name: the current directory.
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let (tmp, file) = create_temporary(dir, name)
        .map_err(|(t, e)| fail(SaveStep::CreateTemporary, t.as_deref(), e))?;
    let finish = || -> Result<(), (SaveStep, io::Error)> {
        let mut file = file;
        file.write_all(bytes).map_err(|e| (SaveStep::Write, e))?;
        file.sync_all().map_err(|e| (SaveStep::SyncFile, e))?;
        drop(file);
        std::fs::rename(&tmp, path).map_err(|e| (SaveStep::Rename, e))
    };
    if let Err((step, e)) = finish() {
        // Best effort: the error that matters is the one that stopped the save.
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(step, Some(&tmp), e));
    }
    sync_directory(dir).map_err(|e| fail(SaveStep::SyncDirectory, None, e))
}

/// The part of the target's name that the temporary's name shows (for whoever lists the
/// directory; the process id and the counter make it unique): at most [`SHOWN_NAME_BYTES`] bytes,
/// so that the temporary's name stays within the 255 bytes file systems allow for any target
/// they accept.
fn shown_name(name: &std::ffi::OsStr) -> String {
    let mut shown = String::new();
    for c in name.to_string_lossy().chars() {
        if shown.len() + c.len_utf8() > SHOWN_NAME_BYTES {
            break;
        }
        shown.push(c);
    }
    shown
}

/// See [`shown_name`]: ".", the name, ".PID.N.tmp" (at most 1 + 100 + 1 + 10 + 1 + 20 + 4 bytes).
const SHOWN_NAME_BYTES: usize = 100;

/// A new temporary file beside the target, of a name no one else has.
fn create_temporary(
    dir: &Path,
    name: &std::ffi::OsStr,
) -> Result<(PathBuf, File), (Option<PathBuf>, io::Error)> {
    let pid = std::process::id();
    let mut attempt = 1;
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp_name = format!(".{}.{pid}.{n}.tmp", shown_name(name));
        let tmp = dir.join(tmp_name);
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempt < NAME_ATTEMPTS => {
                attempt += 1;
            }
            Err(e) => return Err((Some(tmp), e)),
        }
    }
}

#[cfg(unix)]
fn sync_directory(dir: &Path) -> io::Result<()> {
    File::open(dir)?.sync_all()
}

#[cfg(not(unix))]
fn sync_directory(_dir: &Path) -> io::Result<()> {
    Ok(())
}
