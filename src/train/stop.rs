//! A clean stop on a signal: SIGINT (Ctrl-C), SIGTERM (a scheduler's time limit) and SIGUSR1
//! (Slurm's `--signal=USR1@<seconds>` warning) ask training to stop. The running iteration
//! finishes, the run checkpoints, and the call returns saying which signal stopped it, so
//! `--resume` loses nothing. A second SIGINT ends the process at once, as usual.

use std::sync::atomic::{AtomicI32, Ordering};

use super::runner::Trainer;
use crate::error::Error;
use crate::run::checkpoint::latest_name;

/// The signal that asked for a stop (0: none).
static REQUESTED: AtomicI32 = AtomicI32::new(0);

/// Installs the handlers (once per process; later calls do nothing).
pub fn install() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        #[cfg(unix)]
        for signal in [libc::SIGINT, libc::SIGTERM, libc::SIGUSR1] {
            // SAFETY: the handler only stores to an atomic and resets SIGINT's disposition,
            // both async-signal-safe.
            unsafe {
                libc::signal(signal, on_signal as *const () as libc::sighandler_t);
            }
        }
    });
}

#[cfg(unix)]
extern "C" fn on_signal(signal: libc::c_int) {
    REQUESTED.store(signal, Ordering::SeqCst);
    if signal == libc::SIGINT {
        // SAFETY: restoring the default disposition is async-signal-safe.
        unsafe {
            libc::signal(libc::SIGINT, libc::SIG_DFL);
        }
    }
}

/// The signal that asked for a stop, by name, if one did.
pub fn requested() -> Option<&'static str> {
    match REQUESTED.load(Ordering::SeqCst) {
        0 => None,
        #[cfg(unix)]
        s if s == libc::SIGINT => Some("SIGINT"),
        #[cfg(unix)]
        s if s == libc::SIGTERM => Some("SIGTERM"),
        #[cfg(unix)]
        s if s == libc::SIGUSR1 => Some("SIGUSR1"),
        _ => Some("a signal"),
    }
}

/// The exit status of a process a signal stopped: 128 + the signal's number, the shell's
/// convention.
pub fn exit_status() -> i32 {
    128 + REQUESTED.load(Ordering::SeqCst)
}

/// The error of a run that `signal` stopped: what it kept, and how to continue.
pub fn stopped(t: &Trainer, signal: &'static str) -> Error {
    let kept = latest_name(&t.run_dir).unwrap_or_else(|| "no checkpoint yet".into());
    let message = format!(
        "{}: stopped by {signal} at iteration {} of {} (checkpoint {kept}); continue with: reachrl train --resume {}",
        t.policy.cfg.name,
        t.policy.trained.iteration,
        t.total_iterations(),
        t.run_dir.display()
    );
    Error::Stopped { message }
}
