//! Interrupted runs leave nothing behind: SIGINT and SIGTERM remove every partial output of
//! the process (see [`super::staging`]), print one line saying that nothing was written, and end
//! the process with the conventional status 128 + the signal (130, 143).
//!
//! The two signals are blocked in every thread and taken by one thread of their own with
//! `sigwait`, so the removal runs as ordinary code, not in a signal handler. The registry of
//! partials is locked while an output is moved into place, so an interrupt either finds the
//! partial and removes it, or comes after the output is whole.

/// Catches SIGINT and SIGTERM for the rest of the process. Call it first in `main`, before any
/// thread is started: threads started earlier would not block the signals. Without it (the
/// library used from elsewhere), the signals keep their default action.
#[cfg(unix)]
pub fn remove_partials_on_interrupt() {
    // SAFETY: the signal set is initialised by sigemptyset before use; pthread_sigmask and
    // sigwait only read it; no handler is installed.
    unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        libc::sigaddset(&mut set, libc::SIGINT);
        libc::sigaddset(&mut set, libc::SIGTERM);
        if libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) != 0 {
            return;
        }
        let spawned = std::thread::Builder::new().name("interrupt".to_owned()).spawn(move || loop {
            let mut signal: libc::c_int = 0;
            if libc::sigwait(&set, &mut signal) == 0 {
                interrupted(signal);
            }
        });
        if spawned.is_err() {
            // No thread to take them: the signals get their default action back.
            libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
        }
    }
}

/// Without Unix signals there is nothing to catch.
#[cfg(not(unix))]
pub fn remove_partials_on_interrupt() {}

#[cfg(unix)]
fn interrupted(signal: libc::c_int) -> ! {
    use std::io::Write;
    // Held until the process ends: no output is moved into place after this.
    let registry = super::staging::partials();
    for partial in registry.iter() {
        super::staging::remove_entirely(partial);
    }
    let name = if signal == libc::SIGINT { "SIGINT" } else { "SIGTERM" };
    if super::staging::LANDED.load(std::sync::atomic::Ordering::SeqCst) {
        let _ = writeln!(std::io::stderr(), "gangway: interrupted by {name} after the output was written whole");
    } else {
        let _ = writeln!(std::io::stderr(), "gangway: interrupted by {name}: nothing was written");
    }
    std::process::exit(128 + signal)
}
