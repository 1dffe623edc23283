//! What the renderer accepts, checked before any memory is committed: picture sizes, sample
//! counts, scene sizes and input files. Each limit is far beyond what a picture of the thesis
//! needs and well within the memory of an ordinary machine; a request beyond one is refused
//! with the number asked for, what it would cost and the limit.

use std::io::Read;
use std::path::Path;

/// The most pixels in one picture or plot: 8192 × 8192.
pub const MAX_PIXELS: u64 = 1 << 26;
/// Bytes a rendered pixel costs: 4× MSAA colour and depth, the resolve target, the read-back
/// buffer, the pixels and the PNG encoder's rows.
pub const RENDER_BYTES_PER_PIXEL: u64 = 4 * (4 + 4) + 4 + 4 + 4 + 4;
/// The most samples of all curves and polylines of one scene or plot, together.
pub const MAX_SAMPLES: u64 = 1 << 22;
/// Bytes a sample costs on the way to the GPU (the point, its parameter, its position, the
/// tube frame and the GPU's copy).
pub const BYTES_PER_SAMPLE: u64 = 32 + 8 + 24 + 24 + 48 + 48;
/// The most curves in a scene.
pub const MAX_CURVES: usize = 1000;
/// The most keys of one curve.
pub const MAX_KEYS: usize = 10_000;
/// The most polylines in a scene.
pub const MAX_POLYLINES: usize = 1000;
/// The most small objects drawn one by one: key and sample balls, points and arrows.
pub const MAX_OBJECTS: u64 = 20_000;
/// The largest scene file read.
pub const MAX_SCENE_BYTES: u64 = 64 << 20;
/// The largest model (OBJ) file read.
pub const MAX_MODEL_BYTES: u64 = 64 << 20;

/// A byte count for messages: `6.9 GB`, `512 MB`, `40 kB`.
pub fn bytes(n: u64) -> String {
    let n = n as f64;
    let (v, unit) = if n >= 1e9 {
        (n / 1e9, "GB")
    } else if n >= 1e6 {
        (n / 1e6, "MB")
    } else if n >= 1e3 {
        (n / 1e3, "kB")
    } else {
        return format!("{n} bytes");
    };
    format!("{v:.1} {unit}")
}

/// The memory the system says is available (Linux: `MemAvailable` of `/proc/meminfo`).
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb.saturating_mul(1024))
}

/// Refuses an estimate beyond the memory available now (where the system tells).
fn check_available(what: &str, need: u64) -> Result<(), String> {
    match available_memory() {
        Some(avail) if need > avail => Err(format!(
            "{what} would need about {} of memory; {} are available",
            bytes(need),
            bytes(avail)
        )),
        _ => Ok(()),
    }
}

/// Checks a picture of `w × h` pixels (`what` names it in the message, e.g. `size 12000x12000`).
///
/// # Errors
/// Over [`MAX_PIXELS`], or more memory than is available: the message gives the pixels, the
/// memory they would need and the limit.
pub fn check_picture(what: &str, w: u32, h: u32) -> Result<(), String> {
    let px = w as u64 * h as u64;
    let need = px.saturating_mul(RENDER_BYTES_PER_PIXEL);
    if px > MAX_PIXELS {
        return Err(format!(
            "{what} has {px} pixels and would need about {} of memory; at most {MAX_PIXELS} pixels (8192x8192) are possible",
            bytes(need)
        ));
    }
    check_available(what, need)
}

/// Checks a number of samples (`what` names it in the message, e.g. `--samples 999999999`).
///
/// # Errors
/// Over [`MAX_SAMPLES`], or more memory than is available: the message gives the count, the
/// memory it would need and the limit.
pub fn check_samples(what: &str, n: u64) -> Result<(), String> {
    if n > MAX_SAMPLES {
        return Err(format!(
            "{what}: {n} samples would need about {} of memory; at most {MAX_SAMPLES} samples are possible",
            bytes(n.saturating_mul(BYTES_PER_SAMPLE))
        ));
    }
    check_available(&format!("{what}: {n} samples"), n * BYTES_PER_SAMPLE)
}

/// Reads a whole input file (a scene or a model) of at most `limit` bytes; only regular files
/// are read, and FIFOs (`/dev/stdin` from a pipe) where `pipes` (`what` names the kind of
/// file in messages).
///
/// # Errors
/// The file cannot be opened or read, is not a regular file (a directory, a device such as
/// `/dev/zero`, a socket, a FIFO unless `pipes`), or is larger than `limit`.
pub fn read_input(what: &str, path: &Path, limit: u64, pipes: bool) -> Result<Vec<u8>, String> {
    let f = std::fs::File::open(path)
        .map_err(|e| format!("cannot read the {what} '{}': {e}", path.display()))?;
    let m = f
        .metadata()
        .map_err(|e| format!("cannot read the {what} '{}': {e}", path.display()))?;
    if m.is_dir() {
        return Err(format!(
            "the {what} '{}' is a directory; expected a file",
            path.display()
        ));
    }
    #[cfg(unix)]
    let pipe = pipes && std::os::unix::fs::FileTypeExt::is_fifo(&m.file_type());
    #[cfg(not(unix))]
    let pipe = {
        let _ = pipes;
        false
    };
    if !m.is_file() && !pipe {
        return Err(format!(
            "the {what} '{}' is not a regular file (a device, FIFO or socket); expected a file",
            path.display()
        ));
    }
    let too_big = |n: u64| {
        format!(
            "the {what} '{}' has {} ({n} bytes); at most {} ({limit} bytes) are read",
            path.display(),
            bytes(n),
            bytes(limit)
        )
    };
    if m.is_file() && m.len() > limit {
        return Err(too_big(m.len()));
    }
    let mut out = Vec::new();
    f.take(limit + 1)
        .read_to_end(&mut out)
        .map_err(|e| format!("cannot read the {what} '{}': {e}", path.display()))?;
    if out.len() as u64 > limit {
        return Err(too_big(out.len() as u64));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_refuse_with_the_numbers() {
        assert_eq!(bytes(6_912_000_000), "6.9 GB");
        assert_eq!(bytes(512), "512 bytes");
        assert!(check_picture("--size 64x64", 64, 64).is_ok());
        let e = check_picture("--size 12000x12000", 12000, 12000).unwrap_err();
        assert!(
            e.contains("144000000 pixels") && e.contains("6.9 GB"),
            "{e}"
        );
        assert!(check_picture("big", u32::MAX, u32::MAX).is_err());
        assert!(check_samples("n", MAX_SAMPLES + 1).is_err());
        assert!(check_samples("n", u64::MAX).is_err());
        assert!(check_samples("n", 1000).is_ok());
    }
}
