//! Writing results without losing anything: a file is written to a temporary file in the same
//! directory and renamed over the target only when complete; standard output is spooled and
//! copied only when the whole result is ready. On error nothing is created or changed.

use std::fs::File;
use std::io::{self, BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

/// Where a result goes.
#[derive(Clone, Debug)]
pub enum Destination {
    Stdout,
    File(PathBuf),
}

impl Destination {
    pub fn from_option(p: Option<&Path>) -> Self {
        match p {
            Some(p) if p != Path::new("-") => Destination::File(p.to_path_buf()),
            _ => Destination::Stdout,
        }
    }
}

/// Runs `write` against a buffered writer and commits its output to `dest` only if it
/// returns `Ok`.
pub fn write_atomically(
    dest: &Destination,
    write: impl FnOnce(&mut dyn Write) -> Result<(), String>,
) -> Result<(), String> {
    match dest {
        Destination::Stdout => {
            let spool =
                tempfile::tempfile().map_err(|e| format!("cannot create a spool file: {e}"))?;
            let mut w = BufWriter::with_capacity(1 << 20, spool);
            write(&mut w)?;
            let mut spool = w
                .into_inner()
                .map_err(|e| format!("cannot write the spool file: {}", e.error()))?;
            spool
                .rewind()
                .map_err(|e| format!("cannot read the spool file: {e}"))?;
            let stdout = io::stdout();
            let mut lock = stdout.lock();
            match io::copy(&mut spool, &mut lock).and_then(|_| lock.flush()) {
                Ok(()) => Ok(()),
                Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
                Err(e) => Err(format!("cannot write to standard output: {e}")),
            }
        }
        Destination::File(path) => {
            let tmp = temp_beside(path)?;
            let mut w = BufWriter::with_capacity(1 << 20, tmp);
            write(&mut w)?;
            let tmp = w
                .into_inner()
                .map_err(|e| format!("cannot write '{}': {}", path.display(), e.error()))?;
            persist(tmp, path)
        }
    }
}

/// A temporary file in the directory of `path`.
pub fn temp_beside(path: &Path) -> Result<tempfile::NamedTempFile, String> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if path.is_dir() {
        return Err(format!(
            "the output '{}' is a directory; give a file name",
            path.display()
        ));
    }
    tempfile::Builder::new()
        .prefix(".slerpscope-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(|e| format!("cannot create the output file in '{}': {e}", dir.display()))
}

/// Moves a finished temporary file onto `path`.
pub fn persist(tmp: tempfile::NamedTempFile, path: &Path) -> Result<(), String> {
    tmp.as_file()
        .sync_data()
        .map_err(|e| format!("cannot write '{}': {e}", path.display()))?;
    // A temporary file is private (0600); give the result the permissions of the file it
    // replaces, or the usual 0644.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(path)
            .map(|m| m.permissions().mode())
            .unwrap_or(0o644);
        let _ = tmp
            .as_file()
            .set_permissions(std::fs::Permissions::from_mode(mode));
    }
    tmp.persist(path)
        .map(|_: File| ())
        .map_err(|e| format!("cannot write '{}': {}", path.display(), e.error))
}
