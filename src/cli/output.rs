//! Writing results without losing anything (see [`slerpscope::outfile`]): a file is written to
//! a temporary file beside it and renamed over it only when complete (through symbolic links,
//! which stay links); a device, FIFO or `/dev/stdout` is written directly, never replaced;
//! standard output is spooled and copied only when the whole result is ready. On error
//! nothing is created or changed.
//!
//! Standard output: when it is closed (`>&-`) a command that writes to it fails (exit 2);
//! when its reader goes away (`| head -1`) the command stops silently with status 141
//! (128 + SIGPIPE), as Unix filters killed by SIGPIPE do.

use super::CliResult;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// Exit status when the reader of standard output has gone (128 + SIGPIPE).
pub const EXIT_BROKEN_PIPE: i32 = 141;

static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Checks once, before anything opens a file, whether standard output was closed when the
/// process started (`>&-`), and remembers it: writing to standard output is then an error.
///
/// Rust's runtime fills a closed descriptor 0, 1 or 2 with `/dev/null` opened read-write
/// before `main`; a shell's `>/dev/null` opens it write-only. So descriptor 1 on `/dev/null`
/// (character device 1:3) in read-write mode is taken as "closed".
pub fn check_stdout() {
    #[cfg(target_os = "linux")]
    // SAFETY: fcntl(F_GETFL) and fstat only query descriptor 1 into a zeroed stat buffer.
    unsafe {
        let mut st: libc::stat = std::mem::zeroed();
        let flags = libc::fcntl(1, libc::F_GETFL);
        let closed = if flags == -1 {
            true
        } else {
            libc::fstat(1, &mut st) == 0
                && (st.st_mode & libc::S_IFMT) == libc::S_IFCHR
                && st.st_rdev == libc::makedev(1, 3)
                && (flags & libc::O_ACCMODE) == libc::O_RDWR
        };
        if closed {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
        }
    }
}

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
    write: impl FnOnce(&mut dyn Write) -> CliResult,
) -> CliResult {
    match dest {
        Destination::Stdout => {
            if STDOUT_CLOSED.load(Ordering::Relaxed) {
                return Err("standard output is closed; give --output FILE or redirect it".into());
            }
            let spool = slerpscope::outfile::spooled(write)?;
            let stdout = io::stdout();
            let mut lock = stdout.lock();
            match slerpscope::outfile::copy_out(spool, &mut lock) {
                Ok(()) => Ok(()),
                Err(e) if e.kind() == io::ErrorKind::BrokenPipe => {
                    std::process::exit(EXIT_BROKEN_PIPE)
                }
                Err(e) => Err(format!("cannot write to standard output: {e}").into()),
            }
        }
        Destination::File(path) => slerpscope::outfile::write_file(path, ".tmp", write),
    }
}
