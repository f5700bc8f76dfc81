//! The options every example binary takes, and progress bars.

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

/// `--seed`, `--out`, `--quick`, `--json`.
#[derive(Debug, Clone, Args)]
pub struct Common {
    /// Seed of every random draw: the same seed gives the same numbers and figures.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Directory for the figures and data (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// A smaller run that finishes in seconds, for CI and a first look.
    #[arg(long)]
    pub quick: bool,
    /// Also write the numbers as JSON to this file.
    #[arg(long, value_name = "PATH")]
    pub json: Option<PathBuf>,
    /// No progress bars (they also hide themselves when the output is not a terminal).
    #[arg(long)]
    pub no_progress: bool,
}

impl Common {
    /// The output directory: `--out`, else `target/somrl-out/<name>`; created.
    pub fn out_dir(&self, name: &str) -> std::io::Result<PathBuf> {
        let dir = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("target").join("somrl-out").join(name));
        std::fs::create_dir_all(&dir)?;
        Ok(dir)
    }

    /// A progress bar of `len` steps with a message, hidden with `--no-progress`.
    pub fn progress(&self, len: u64, message: &str) -> ProgressBar {
        if self.no_progress {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new(len);
        bar.set_style(
            ProgressStyle::with_template("{msg:>24} [{bar:40}] {pos}/{len} {elapsed}")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        bar.set_message(message.to_string());
        bar
    }
}

/// Writes `value` as pretty JSON to `path`, through a temporary file and a rename, so that a
/// reader never sees half a file.
pub fn write_json<T: serde::Serialize>(path: &std::path::Path, value: &T) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(value).map_err(std::io::Error::other)?;
    write_atomic(path, text.as_bytes())
}

/// Writes `bytes` to `path` atomically and durably with [`somrl_traits::save::write_atomic`],
/// creating `path`'s directory first if it is missing. Errors name the file and the step.
pub fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| {
            std::io::Error::new(
                e.kind(),
                format!(
                    "cannot save {}: cannot create its directory {}: {e}",
                    path.display(),
                    dir.display()
                ),
            )
        })?;
    }
    Ok(somrl_traits::save::write_atomic(path, bytes)?)
}

/// Saves a model as JSON at `path`, atomically and durably (see [`write_atomic`]).
pub fn save_model<T: serde::Serialize>(path: &std::path::Path, model: &T) -> std::io::Result<()> {
    let text = serde_json::to_string(model).map_err(std::io::Error::other)?;
    write_atomic(path, text.as_bytes())
}

/// Loads a model saved by [`save_model`]; the error names the file and what is wrong with it
/// (unreadable, truncated, not JSON, or a model that fails its checks).
pub fn load_model<T: serde::de::DeserializeOwned>(path: &std::path::Path) -> Result<T, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    serde_json::from_slice(&bytes)
        .map_err(|e| format!("{}: not a valid model: {e}", path.display()))
}

/// The exit code of a binary named `name` whose work returned `result`: success, or the error
/// printed after the binary's name on standard error and failure.
pub fn exit_code(
    name: &str,
    result: Result<(), Box<dyn std::error::Error>>,
) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{name}: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saving_creates_the_directory_and_failures_name_the_file() {
        let dir = std::env::temp_dir().join(format!("somrl-cli-save-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let path = dir.join("deep").join("model.json");
        save_model(&path, &vec![0.5f64, -1.0]).unwrap();
        let back: Vec<f64> = load_model(&path).unwrap();
        assert_eq!(back, [0.5, -1.0]);
        assert_eq!(std::fs::read_dir(dir.join("deep")).unwrap().count(), 1);
        // A directory that cannot be created (its parent is a file): the error names the file.
        let blocked = path.join("under-a-file").join("m.json");
        let e = save_model(&blocked, &1.0f64).unwrap_err().to_string();
        assert!(e.contains("m.json") && e.contains("directory"), "{e}");
        // A rename over a directory fails: the error names the file and the step.
        let e = write_atomic(&dir.join("deep"), b"x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("deep") && e.contains("rename"), "{e}");
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            1,
            "no temporary left"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
