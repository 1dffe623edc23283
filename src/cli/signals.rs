//! SIGINT, SIGTERM and SIGHUP: remove every temporary file and directory of the outputs being
//! written (the old outputs stay as they were), print one `error:` line and exit with
//! 128 + the signal's number (130 for SIGINT), without running anything else.

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use signal_hook::iterator::Signals;
use std::io::Write;

/// Starts the thread that handles the signals. Call before any output is started.
pub fn install() {
    let Ok(mut signals) = Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    let _ = std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            if let Some(sig) = signals.forever().next() {
                // holds the registry's lock until the process is gone: no new temporary file
                // can appear and no rename can happen after the clean-up
                let _lock = slerpscope::outfile::remove_all_temporaries();
                let name = match sig {
                    SIGINT => "SIGINT",
                    SIGTERM => "SIGTERM",
                    _ => "SIGHUP",
                };
                let _ = writeln!(
                    std::io::stderr(),
                    "error: interrupted by {name}; unfinished output removed, earlier output left as it was"
                );
                // SAFETY: _exit ends the process at once, without running atexit handlers
                // (the GPU driver's threads may be in the middle of anything)
                unsafe { libc::_exit(128 + sig) }
            }
        });
}
