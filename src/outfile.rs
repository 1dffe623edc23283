//! Output files that are all or nothing, and that never destroy what they write to.
//!
//! * A regular file (or a path that does not exist yet) is written to a temporary file
//!   `.slerpscope-…` in the directory of the file and renamed over it only when complete.
//! * A symbolic link is followed to the file it names: that file is replaced (atomically, in
//!   its own directory) and the link stays a link.
//! * Anything that is not a regular file — a character or block device (`/dev/null`), a
//!   FIFO, a socket, or a path through `/proc` such as `/dev/stdout` → `/proc/self/fd/1` — is
//!   opened and written directly once the whole result is ready (spooled in an unnamed
//!   temporary file first); it is never replaced or removed.
//! * Every temporary file and directory is recorded in a process-wide registry while it
//!   exists, so that a signal handler can remove them ([`remove_all_temporaries`]) before the
//!   process exits: an interrupted run leaves no debris and the old output intact.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

/// Why an output could not be written. Every variant names the path; the texts are the lines
/// the command line prints after `error: `.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The output names a directory where a file was expected.
    #[error("the output '{}' is a directory; give a file name", .path.display())]
    IsDirectory { path: PathBuf },
    /// More than 40 symbolic links in a row.
    #[error("the output '{}' is a chain of too many symbolic links", .path.display())]
    TooManyLinks { path: PathBuf },
    /// A frame directory that already exists is never replaced.
    #[error("the frame directory '{}' already exists; remove it or choose another --output", .path.display())]
    DirectoryExists { path: PathBuf },
    /// An operation of the file system failed on `path`.
    #[error("{} '{}': {source}", .action.words(), .path.display())]
    Io {
        action: Action,
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// No temporary name could be created in `dir` (`source` is `None` when all tried names
    /// were taken).
    #[error("cannot create the {} in '{}': {}", .what, .dir.display(), .source.as_ref().map_or_else(|| "no name is free".to_string(), |e| e.to_string()))]
    Temporary {
        what: &'static str,
        dir: PathBuf,
        source: Option<io::Error>,
    },
    /// The unnamed spool file failed.
    #[error("cannot {action}: {source}")]
    Spool {
        action: &'static str,
        #[source]
        source: io::Error,
    },
}

/// The file-system operation an [`OutputError::Io`] failed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Reading a symbolic link.
    ReadLink,
    /// Reading the output's metadata.
    Use,
    /// Opening a device, FIFO or `/proc` path for writing.
    Open,
    /// Writing, syncing or renaming.
    Write,
    /// Renaming a frame directory into place.
    Create,
}

impl Action {
    fn words(self) -> &'static str {
        match self {
            Action::ReadLink => "cannot read the link",
            Action::Use => "cannot use the output",
            Action::Open => "cannot open the output",
            Action::Write => "cannot write",
            Action::Create => "cannot create",
        }
    }
}

fn io_err(action: Action, path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        action,
        path: path.to_path_buf(),
        source,
    }
}

/// The command line and the viewer report errors as one line.
impl From<OutputError> for String {
    fn from(e: OutputError) -> String {
        e.to_string()
    }
}

/// The prefix of every temporary file and directory.
pub const TEMP_PREFIX: &str = ".slerpscope-";

static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static COUNTER: AtomicU64 = AtomicU64::new(0);

fn registry() -> MutexGuard<'static, Vec<PathBuf>> {
    TEMPS.lock().unwrap_or_else(|e| e.into_inner())
}

fn unregister(reg: &mut Vec<PathBuf>, p: &Path) {
    if let Some(i) = reg.iter().position(|q| q == p) {
        reg.swap_remove(i);
    }
}

/// Removes every registered temporary file and directory, and returns holding the registry's
/// lock, so that no other thread can create, rename or register one until the process exits.
/// For signal handlers: call it, then exit at once.
pub fn remove_all_temporaries() -> MutexGuard<'static, Vec<PathBuf>> {
    let mut reg = registry();
    for p in reg.drain(..) {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.is_dir() => {
                for _ in 0..3 {
                    if std::fs::remove_dir_all(&p).is_ok() {
                        break;
                    }
                }
            }
            Ok(_) => {
                let _ = std::fs::remove_file(&p);
            }
            Err(_) => {}
        }
    }
    reg
}

/// A fresh temporary name in `dir`.
fn temp_name(dir: &Path, suffix: &str) -> PathBuf {
    use std::hash::{BuildHasher, Hasher};
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(n);
    h.write_u128(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos()),
    );
    dir.join(format!(
        "{TEMP_PREFIX}{}-{n}-{:08x}{suffix}",
        std::process::id(),
        h.finish() as u32
    ))
}

/// Where an output path really goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// A regular file, or a new one: replaced through a temporary file beside it. The path is
    /// the end of any chain of symbolic links.
    Replace(PathBuf),
    /// Not a regular file (a device, a FIFO, a socket, a `/proc` link): written directly.
    Direct(PathBuf),
}

/// Resolves `path`: follows symbolic links to the file they name (a dangling link names the
/// file to create), and tells whether that is a file to replace or something to write
/// directly.
///
/// # Errors
/// A directory, a chain of more than 40 links, or a path whose metadata cannot be read.
pub fn target(path: &Path) -> Result<Target, OutputError> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&p).map_err(io_err(Action::ReadLink, &p))?;
                let next = if to.is_absolute() {
                    to
                } else {
                    parent_of(&p).join(to)
                };
                // magic links (/proc/self/fd/1 → pipe:[…]) cannot be resolved by name:
                // write through the original path
                if next.starts_with("/proc") || next.starts_with("/dev/fd") {
                    return direct_or_dir(path);
                }
                p = next;
            }
            Ok(m) if m.is_dir() => {
                return Err(OutputError::IsDirectory {
                    path: path.to_path_buf(),
                })
            }
            Ok(m) if m.is_file() && !p.starts_with("/proc") => return Ok(Target::Replace(p)),
            Ok(_) => return Ok(Target::Direct(p)),
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Target::Replace(p)),
            Err(e) => return Err(io_err(Action::Use, path)(e)),
        }
    }
    Err(OutputError::TooManyLinks {
        path: path.to_path_buf(),
    })
}

fn direct_or_dir(path: &Path) -> Result<Target, OutputError> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(OutputError::IsDirectory {
            path: path.to_path_buf(),
        }),
        Ok(_) => Ok(Target::Direct(path.to_path_buf())),
        Err(e) => Err(io_err(Action::Use, path)(e)),
    }
}

/// The directory a path is in (`.` for a bare name).
pub fn parent_of(p: &Path) -> &Path {
    match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// A registered temporary file beside the file it will replace. Dropping it without
/// [`TempFile::commit`] removes it.
#[derive(Debug)]
pub struct TempFile {
    file: Option<File>,
    path: PathBuf,
    dest: PathBuf,
}

impl TempFile {
    /// A temporary file (name ending `suffix`) in the directory of `dest`, which must be the
    /// end of its link chain ([`Target::Replace`]).
    ///
    /// # Errors
    /// The directory cannot be written.
    pub fn beside(dest: &Path, suffix: &str) -> Result<TempFile, OutputError> {
        let dir = parent_of(dest);
        let mut reg = registry();
        let mut last = None;
        for _ in 0..8 {
            let path = temp_name(dir, suffix);
            let mut o = OpenOptions::new();
            o.write(true).read(true).create_new(true);
            #[cfg(unix)]
            {
                use std::os::unix::fs::OpenOptionsExt;
                o.mode(0o600);
            }
            match o.open(&path) {
                Ok(file) => {
                    reg.push(path.clone());
                    return Ok(TempFile {
                        file: Some(file),
                        path,
                        dest: dest.to_path_buf(),
                    });
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last = Some(e),
                Err(e) => {
                    last = Some(e);
                    break;
                }
            }
        }
        Err(OutputError::Temporary {
            what: "output file",
            dir: dir.to_path_buf(),
            source: last,
        })
    }

    /// The open temporary file.
    pub fn as_file(&self) -> &File {
        self.file.as_ref().expect("open until committed")
    }

    /// Where it is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Syncs the file, gives it the permissions of the file it replaces (else 0644) and
    /// renames it over its destination.
    ///
    /// # Errors
    /// The sync or the rename fails; the temporary file is removed.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let dest = self.dest.clone();
        let file = self.file.take().expect("open until committed");
        file.sync_data().map_err(io_err(Action::Write, &dest))?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&dest)
                .map(|m| m.permissions().mode())
                .unwrap_or(0o644);
            let _ = file.set_permissions(std::fs::Permissions::from_mode(mode));
        }
        drop(file);
        let mut reg = registry();
        let res = std::fs::rename(&self.path, &dest);
        unregister(&mut reg, &self.path);
        match res {
            Ok(()) => Ok(()),
            Err(e) => {
                let _ = std::fs::remove_file(&self.path);
                Err(io_err(Action::Write, &dest)(e))
            }
        }
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let mut reg = registry();
            let _ = std::fs::remove_file(&self.path);
            unregister(&mut reg, &self.path);
        }
    }
}

/// A registered temporary directory that becomes `dest` when committed (frame directories).
/// Dropping it without [`TempDir::commit`] removes it with its contents.
#[derive(Debug)]
pub struct TempDir {
    path: PathBuf,
    dest: PathBuf,
    done: bool,
}

impl TempDir {
    /// A temporary directory beside `dest` (which must not exist).
    ///
    /// # Errors
    /// The parent directory cannot be written.
    pub fn beside(dest: &Path) -> Result<TempDir, OutputError> {
        let dir = parent_of(dest);
        let mut reg = registry();
        let mut last = None;
        for _ in 0..8 {
            let path = temp_name(dir, "");
            match std::fs::create_dir(&path) {
                Ok(()) => {
                    reg.push(path.clone());
                    return Ok(TempDir {
                        path,
                        dest: dest.to_path_buf(),
                        done: false,
                    });
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last = Some(e),
                Err(e) => {
                    last = Some(e);
                    break;
                }
            }
        }
        Err(OutputError::Temporary {
            what: "frame directory",
            dir: dir.to_path_buf(),
            source: last,
        })
    }

    /// Writes the file `name` inside the directory (under the registry's lock, so that a
    /// signal handler removes it too).
    ///
    /// # Errors
    /// The file cannot be written.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let p = self.path.join(name);
        let _reg = registry();
        std::fs::write(&p, bytes).map_err(io_err(Action::Write, &p))
    }

    /// Renames the directory onto its destination, which must not exist.
    ///
    /// # Errors
    /// The rename fails (the destination appeared meanwhile); the directory is removed.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let mut reg = registry();
        if std::fs::symlink_metadata(&self.dest).is_ok() {
            return Err(OutputError::DirectoryExists {
                path: self.dest.clone(),
            });
        }
        let res = std::fs::rename(&self.path, &self.dest);
        match res {
            Ok(()) => {
                unregister(&mut reg, &self.path);
                self.done = true;
                Ok(())
            }
            Err(e) => Err(io_err(Action::Create, &self.dest)(e)),
        }
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if !self.done {
            let mut reg = registry();
            let _ = std::fs::remove_dir_all(&self.path);
            unregister(&mut reg, &self.path);
        }
    }
}

/// The directories [`create_dir_all`] made, deepest last: a run that fails removes those it
/// left empty ([`NewDirs::remove_empty`]), so that a failure leaves no new empty directory.
#[derive(Debug, Default)]
#[must_use = "a failing run removes the directories it made"]
pub struct NewDirs(Vec<PathBuf>);

impl NewDirs {
    /// Removes the directories that were made and are still empty, deepest first (one that
    /// holds something stays, and so do those above it).
    pub fn remove_empty(self) {
        for d in self.0.iter().rev() {
            if std::fs::remove_dir(d).is_err() {
                break;
            }
        }
    }
}

/// Creates `dir` and the directories above it that are missing, and tells which were made.
///
/// # Errors
/// A directory cannot be created (those made before it are removed).
pub fn create_dir_all(dir: &Path) -> Result<NewDirs, OutputError> {
    let mut missing = Vec::new();
    let mut d = dir;
    while std::fs::symlink_metadata(d).is_err() {
        missing.push(d.to_path_buf());
        match d.parent() {
            Some(p) if !p.as_os_str().is_empty() => d = p,
            _ => break,
        }
    }
    missing.reverse();
    let mut made = NewDirs::default();
    for m in missing {
        match std::fs::create_dir(&m) {
            Ok(()) => made.0.push(m),
            // made meanwhile by somebody else: theirs, not ours
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && m.is_dir() => {}
            Err(e) => {
                made.remove_empty();
                return Err(io_err(Action::Create, &m)(e));
            }
        }
    }
    if !dir.is_dir() {
        made.remove_empty();
        return Err(io_err(Action::Create, dir)(io::Error::new(
            io::ErrorKind::NotADirectory,
            "it exists and is not a directory",
        )));
    }
    Ok(made)
}

/// Writes a whole output to `path` through `write`, all or nothing (see the module
/// documentation): nothing is created or changed unless `write` returns `Ok`.
///
/// # Errors
/// The error of `write`, or an [`OutputError`] naming the output and what failed.
pub fn write_file<E: From<OutputError>>(
    path: &Path,
    suffix: &str,
    write: impl FnOnce(&mut dyn Write) -> Result<(), E>,
) -> Result<(), E> {
    match target(path)? {
        Target::Replace(dest) => {
            let tmp = TempFile::beside(&dest, suffix)?;
            let mut w = BufWriter::with_capacity(1 << 20, tmp.as_file());
            write(&mut w)?;
            w.flush().map_err(io_err(Action::Write, path))?;
            drop(w);
            Ok(tmp.commit()?)
        }
        Target::Direct(dest) => {
            let spool = spooled(write)?;
            // a regular file reached through /proc (`/dev/stdout` redirected to a file) is
            // appended to, as the shell's redirection (`>` or `>>`) asked
            let regular = std::fs::metadata(&dest).is_ok_and(|m| m.is_file());
            let mut out = OpenOptions::new()
                .write(true)
                .append(regular)
                .open(&dest)
                .map_err(io_err(Action::Open, path))?;
            Ok(copy_out(spool, &mut out).map_err(io_err(Action::Write, path))?)
        }
    }
}

/// Runs `write` into an unnamed temporary file and returns it rewound.
///
/// # Errors
/// The error of `write`, or the spool cannot be written.
pub fn spooled<E: From<OutputError>>(
    write: impl FnOnce(&mut dyn Write) -> Result<(), E>,
) -> Result<File, E> {
    let spool = tempfile::tempfile().map_err(|source| OutputError::Spool {
        action: "create a spool file",
        source,
    })?;
    let mut w = BufWriter::with_capacity(1 << 20, spool);
    write(&mut w)?;
    let mut spool = w.into_inner().map_err(|e| OutputError::Spool {
        action: "write the spool file",
        source: e.into_error(),
    })?;
    spool.rewind().map_err(|source| OutputError::Spool {
        action: "read the spool file",
        source,
    })?;
    Ok(spool)
}

/// Copies a spool to `out` and flushes it.
///
/// # Errors
/// Any write error (a broken pipe included).
pub fn copy_out(mut spool: File, out: &mut dyn Write) -> io::Result<()> {
    io::copy(&mut spool, out)?;
    out.flush()
}
