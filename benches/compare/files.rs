//! The files the comparison's sides share: raw little-endian f32 arrays and a `meta.json` beside
//! them that gives their shape, so that every side reads the same numbers the same way.

use std::io::{Read, Write};
use std::path::Path;

/// The shape of a workload's files (`meta.json`): `samples` x `dim` data in `data.f32`, and a
/// `rows` x `cols` map whose neighbourhood starts at `sigma` (its weights in `weights.f32`
/// and, for the nearest-unit search, `trained.f32`).
#[derive(Clone, Copy, Debug)]
pub struct Meta {
    pub samples: usize,
    pub dim: usize,
    pub rows: usize,
    pub cols: usize,
    pub sigma: f64,
}

impl Meta {
    /// The number of units of the map.
    pub fn units(&self) -> usize {
        self.rows * self.cols
    }

    /// Writes `dir/meta.json`.
    pub fn write(&self, dir: &Path, extra: &str) {
        let json = format!(
            "{{\"samples\": {}, \"dim\": {}, \"rows\": {}, \"cols\": {}, \"sigma\": {}{extra}}}\n",
            self.samples, self.dim, self.rows, self.cols, self.sigma
        );
        std::fs::write(dir.join("meta.json"), &json)
            .unwrap_or_else(|e| panic!("writing {}: {e}", dir.display()));
        print!("{json}");
    }

    /// Reads `dir/meta.json` (as [`write`](Self::write) wrote it: flat, numbers only).
    pub fn read(dir: &Path) -> Self {
        let path = dir.join("meta.json");
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
        let field = |key: &str| -> f64 {
            let at = text
                .find(&format!("\"{key}\":"))
                .unwrap_or_else(|| panic!("{}: no {key}", path.display()));
            let rest = text[at + key.len() + 3..].trim_start();
            let end = rest.find([',', '}']).unwrap_or(rest.len());
            rest[..end]
                .trim()
                .parse()
                .unwrap_or_else(|e| panic!("{}: {key}: {e}", path.display()))
        };
        Self {
            samples: field("samples") as usize,
            dim: field("dim") as usize,
            rows: field("rows") as usize,
            cols: field("cols") as usize,
            sigma: field("sigma"),
        }
    }
}

/// Reads a little-endian f32 file straight into its vector (a 64 KiB buffer in between, not a
/// second copy of the file: the large workload's peak memory is measured).
pub fn read_f32(path: &Path) -> Vec<f32> {
    let fail = |e: std::io::Error| -> ! { panic!("reading {}: {e}", path.display()) };
    let mut f = std::fs::File::open(path).unwrap_or_else(|e| fail(e));
    let len = f.metadata().unwrap_or_else(|e| fail(e)).len() as usize;
    assert!(
        len.is_multiple_of(4),
        "{}: not a whole number of f32",
        path.display()
    );
    let mut out = Vec::with_capacity(len / 4);
    let mut buf = vec![0u8; 1 << 16];
    let mut left = len;
    while left > 0 {
        let part = &mut buf[..left.min(1 << 16)];
        f.read_exact(part).unwrap_or_else(|e| fail(e));
        out.extend(
            part.chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        );
        left -= part.len();
    }
    out
}

/// Writes `values` as a little-endian f32 file.
pub fn write_f32(path: &Path, values: &[f32]) {
    write_words(path, values, |v| v.to_le_bytes());
}

/// Writes `values` as a little-endian u32 file.
pub fn write_u32(path: &Path, values: &[u32]) {
    write_words(path, values, |v| v.to_le_bytes());
}

fn write_words<T: Copy>(path: &Path, values: &[T], bytes: impl Fn(T) -> [u8; 4]) {
    let fail = |e: std::io::Error| -> ! { panic!("writing {}: {e}", path.display()) };
    let mut f = std::fs::File::create(path).unwrap_or_else(|e| fail(e));
    let mut buf = Vec::with_capacity(1 << 16);
    for chunk in values.chunks(1 << 14) {
        buf.clear();
        buf.extend(chunk.iter().flat_map(|&v| bytes(v)));
        f.write_all(&buf).unwrap_or_else(|e| fail(e));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_round_trip_and_meta_reads_what_it_wrote() {
        let dir = std::env::temp_dir().join(format!("somrl-compare-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // More than one read buffer's worth, with values whose bytes differ in every position.
        let values: Vec<f32> = (0..40_000).map(|i| i as f32 * 1.25e-3 - 7.0).collect();
        let path = dir.join("v.f32");
        write_f32(&path, &values);
        assert_eq!(std::fs::metadata(&path).unwrap().len(), 160_000);
        assert_eq!(read_f32(&path), values);
        let meta = Meta {
            samples: 60_000,
            dim: 784,
            rows: 30,
            cols: 20,
            sigma: 4.5,
        };
        meta.write(&dir, ", \"extra\": 3");
        let back = Meta::read(&dir);
        assert_eq!(
            (back.samples, back.dim, back.rows, back.cols, back.sigma),
            (60_000, 784, 30, 20, 4.5)
        );
        assert_eq!(back.units(), 600);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
