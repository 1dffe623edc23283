//! What the renderer accepts, checked before any memory is committed: picture sizes, sample
//! counts, scene sizes and input files. Each limit is far beyond what a picture of the thesis
//! needs and well within the memory of an ordinary machine; a request beyond one is refused
//! with the number asked for, what it would cost and the limit.

use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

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
/// The most characters of one text of a scene (a title, a label, a plot's title): a caption
/// of this length already fills a large picture, and laying text out costs about 10 µs a
/// character (a megabyte of caption took 10 s per PNG).
pub const MAX_TEXT_CHARS: usize = 10_000;

/// A byte count for messages: `6.9 GB`, `512 MB`, `40 kB`.
#[must_use]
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
#[must_use]
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb.saturating_mul(1024))
}

/// What a limit is on: the pixels of a picture or a number of samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// A picture of `width × height` pixels (limit [`MAX_PIXELS`]).
    Pixels { width: u32, height: u32 },
    /// Samples of curves and polylines together (limit [`MAX_SAMPLES`]).
    Samples(u64),
}

impl Quantity {
    /// The number that is limited: pixels or samples.
    #[must_use]
    pub fn count(self) -> u64 {
        match self {
            Quantity::Pixels { width, height } => width as u64 * height as u64,
            Quantity::Samples(n) => n,
        }
    }

    /// The memory it would need, in bytes (an estimate).
    #[must_use]
    pub fn bytes(self) -> u64 {
        match self {
            Quantity::Pixels { .. } => self.count().saturating_mul(RENDER_BYTES_PER_PIXEL),
            Quantity::Samples(n) => n.saturating_mul(BYTES_PER_SAMPLE),
        }
    }
}

/// A request refused before any memory is committed: the quantity asked for, the memory it
/// would need, and the limit it is beyond. The message names the request by the words of the
/// caller ([`LimitError::message`]: a flag, a scene key); [`fmt::Display`] names it by
/// itself (`a picture of 12000x12000`, `999999999 samples`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitError {
    /// Over the renderer's limit for the quantity ([`MAX_PIXELS`], [`MAX_SAMPLES`]).
    Exceeds { quantity: Quantity, need: u64 },
    /// Within the limit, but beyond the memory the system says is `available`.
    Memory {
        quantity: Quantity,
        need: u64,
        available: u64,
    },
}

impl LimitError {
    /// What was asked for.
    #[must_use]
    pub fn quantity(&self) -> Quantity {
        match *self {
            LimitError::Exceeds { quantity, .. } | LimitError::Memory { quantity, .. } => quantity,
        }
    }

    /// The message, naming the request as `subject` (`--size 12000x12000`,
    /// `size = [12000, 12000]`, `--samples 5000000 with 2 keys`).
    #[must_use]
    pub fn message(&self, subject: &str) -> String {
        self.phrase(Some(subject))
    }

    fn phrase(&self, subject: Option<&str>) -> String {
        let q = self.quantity();
        // the request named: "--size 9x9" / "a picture of 9x9"; "--samples 9: 9 samples"
        let named = match (q, subject) {
            (Quantity::Pixels { .. }, Some(s)) => s.to_string(),
            (Quantity::Pixels { width, height }, None) => format!("a picture of {width}x{height}"),
            (Quantity::Samples(n), Some(s)) => format!("{s}: {n} samples"),
            (Quantity::Samples(n), None) => format!("{n} samples"),
        };
        match *self {
            LimitError::Exceeds {
                quantity: Quantity::Pixels { .. },
                need,
            } => format!(
                "{named} has {} pixels and would need about {} of memory; at most {MAX_PIXELS} pixels (8192x8192) are possible",
                q.count(),
                bytes(need)
            ),
            LimitError::Exceeds {
                quantity: Quantity::Samples(_),
                need,
            } => format!(
                "{named} would need about {} of memory; at most {MAX_SAMPLES} samples are possible",
                bytes(need)
            ),
            LimitError::Memory {
                need, available, ..
            } => format!(
                "{named} would need about {} of memory; {} are available",
                bytes(need),
                bytes(available)
            ),
        }
    }
}

impl fmt::Display for LimitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.phrase(None))
    }
}

impl std::error::Error for LimitError {}

/// Refuses `quantity` beyond `limit`, or beyond the memory available now (where the system
/// tells).
fn check(quantity: Quantity, limit: u64) -> Result<(), LimitError> {
    let need = quantity.bytes();
    if quantity.count() > limit {
        return Err(LimitError::Exceeds { quantity, need });
    }
    match available_memory() {
        Some(available) if need > available => Err(LimitError::Memory {
            quantity,
            need,
            available,
        }),
        _ => Ok(()),
    }
}

/// Checks a picture of `w × h` pixels.
///
/// # Errors
/// Over [`MAX_PIXELS`], or more memory than is available: the pixels, the memory they would
/// need and the limit.
pub fn picture(w: u32, h: u32) -> Result<(), LimitError> {
    check(
        Quantity::Pixels {
            width: w,
            height: h,
        },
        MAX_PIXELS,
    )
}

/// Checks a number of samples.
///
/// # Errors
/// Over [`MAX_SAMPLES`], or more memory than is available: the count, the memory it would
/// need and the limit.
pub fn samples(n: u64) -> Result<(), LimitError> {
    check(Quantity::Samples(n), MAX_SAMPLES)
}

/// Why an input file was not read; `what` names the kind of file (`scene`, `OBJ file`).
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// It cannot be opened or read.
    #[error("cannot read the {what} '{}': {source}", path.display())]
    Io {
        what: &'static str,
        path: PathBuf,
        source: std::io::Error,
    },
    /// It is a directory.
    #[error("the {what} '{}' is a directory; expected a file", path.display())]
    Directory { what: &'static str, path: PathBuf },
    /// It is a device, a socket, or a FIFO where pipes are not read.
    #[error(
        "the {what} '{}' is not a regular file (a device, FIFO or socket); expected a file",
        path.display()
    )]
    NotRegular { what: &'static str, path: PathBuf },
    /// It has `size` bytes, more than `limit`.
    #[error(
        "the {what} '{}' has {} ({size} bytes); at most {} ({limit} bytes) are read",
        path.display(),
        bytes(*size),
        bytes(*limit)
    )]
    TooBig {
        what: &'static str,
        path: PathBuf,
        size: u64,
        limit: u64,
    },
}

impl From<InputError> for String {
    fn from(e: InputError) -> String {
        e.to_string()
    }
}

/// Reads a whole input file (a scene or a model) of at most `limit` bytes; only regular files
/// are read, and FIFOs (`/dev/stdin` from a pipe) where `pipes` (`what` names the kind of
/// file in messages). Where not `pipes`, the file is opened without blocking, so that a FIFO
/// with no writer is refused at once instead of waiting for one.
///
/// # Errors
/// The file cannot be opened or read, is not a regular file (a directory, a device such as
/// `/dev/zero`, a socket, a FIFO unless `pipes`), or is larger than `limit`.
pub fn read_input(
    what: &'static str,
    path: &Path,
    limit: u64,
    pipes: bool,
) -> Result<Vec<u8>, InputError> {
    let io = |source| InputError::Io {
        what,
        path: path.to_path_buf(),
        source,
    };
    // where pipes are not read, a FIFO is opened without waiting for a writer (a blocking
    // open of a FIFO nobody writes would never return), then refused by its type below
    let mut open = std::fs::OpenOptions::new();
    open.read(true);
    #[cfg(unix)]
    if !pipes {
        std::os::unix::fs::OpenOptionsExt::custom_flags(&mut open, libc::O_NONBLOCK);
    }
    let f = open.open(path).map_err(io)?;
    let m = f.metadata().map_err(io)?;
    if m.is_dir() {
        return Err(InputError::Directory {
            what,
            path: path.to_path_buf(),
        });
    }
    #[cfg(unix)]
    let pipe = pipes && std::os::unix::fs::FileTypeExt::is_fifo(&m.file_type());
    #[cfg(not(unix))]
    let pipe = {
        let _ = pipes;
        false
    };
    if !m.is_file() && !pipe {
        return Err(InputError::NotRegular {
            what,
            path: path.to_path_buf(),
        });
    }
    let too_big = |size: u64| InputError::TooBig {
        what,
        path: path.to_path_buf(),
        size,
        limit,
    };
    if m.is_file() && m.len() > limit {
        return Err(too_big(m.len()));
    }
    let mut out = Vec::new();
    f.take(limit + 1).read_to_end(&mut out).map_err(io)?;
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
        assert!(picture(64, 64).is_ok());
        let e = picture(12000, 12000)
            .unwrap_err()
            .message("--size 12000x12000");
        assert!(
            e.contains("144000000 pixels") && e.contains("6.9 GB"),
            "{e}"
        );
        assert!(picture(u32::MAX, u32::MAX).is_err());
        assert!(samples(MAX_SAMPLES + 1).is_err());
        assert!(samples(u64::MAX).is_err());
        assert!(samples(1000).is_ok());
        let e = samples(MAX_SAMPLES + 1).unwrap_err();
        assert_eq!(e.quantity(), Quantity::Samples(MAX_SAMPLES + 1));
        assert_eq!(
            e.message("--samples 4194305 with 2 keys"),
            "--samples 4194305 with 2 keys: 4194305 samples would need about 771.8 MB of memory; at most 4194304 samples are possible"
        );
        assert_eq!(
            picture(9000, 9000).unwrap_err().to_string(),
            "a picture of 9000x9000 has 81000000 pixels and would need about 3.9 GB of memory; at most 67108864 pixels (8192x8192) are possible"
        );
    }
}
