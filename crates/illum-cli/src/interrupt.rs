//! Ctrl-C during a render: the first SIGINT asks the render to stop after
//! the tiles in progress (the image of the samples taken is still written);
//! a second one ends the program at once.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Whether Ctrl-C was pressed.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

#[cfg(unix)]
extern "C" fn on_sigint(_: libc::c_int) {
    REQUESTED.store(true, Ordering::Relaxed);
    // SAFETY: signal() is async-signal-safe; the next Ctrl-C gets the
    // default action (terminate).
    unsafe {
        libc::signal(libc::SIGINT, libc::SIG_DFL);
    }
}

/// Installs the handler (Unix; elsewhere Ctrl-C ends the program).
pub fn install() {
    #[cfg(unix)]
    // SAFETY: installing a handler that only stores to an atomic and
    // resets the disposition.
    unsafe {
        libc::signal(libc::SIGINT, on_sigint as *const () as libc::sighandler_t);
    }
}
