//! Ending on a signal without leaving a temporary file behind.
//!
//! `SIGINT`, `SIGTERM` and `SIGHUP` are blocked in every thread (the mask is set first in
//! `main`, so rayon's and tokio's threads inherit it) and taken by one thread waiting in
//! `sigwait`: an ordinary thread, so it may lock and delete. It removes the temporary
//! files being written ([`illum::output::remove_temp_files`]), then ends the program by
//! the same signal with its default action, so the parent sees the usual status.
//! `SIGXFSZ` (a file-size limit, `ulimit -f`) is ignored instead, so the write that
//! exceeds the limit fails with an error (`File too large`) and the writer removes its
//! temporary file and exits with code 1.

/// Starts the thread that takes the ending signals. Call first in `main`, before any
/// other thread exists.
pub fn watch() {
    #[cfg(unix)]
    unix::watch();
}

#[cfg(unix)]
#[allow(unsafe_code)]
mod unix {
    /// The signals that end the program and are handled here.
    const ENDING: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

    /// The set of [`ENDING`] signals.
    fn ending_set() -> libc::sigset_t {
        // SAFETY: sigemptyset initialises the set it is given; sigaddset adds valid
        // signal numbers to an initialised set.
        unsafe {
            let mut set: libc::sigset_t = std::mem::zeroed();
            libc::sigemptyset(&mut set);
            for sig in ENDING {
                libc::sigaddset(&mut set, sig);
            }
            set
        }
    }

    pub fn watch() {
        let set = ending_set();
        // SAFETY: plain FFI calls with a valid, initialised set and a null old set;
        // SIG_IGN for SIGXFSZ installs no handler of ours. Called before any other thread
        // exists, so the mask is inherited by all of them.
        let blocked = unsafe {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) == 0
        };
        if blocked {
            std::thread::spawn(move || wait(set));
        }
    }

    /// Waits for an ending signal, removes the temporary files, and ends by that signal.
    fn wait(set: libc::sigset_t) {
        let mut sig: libc::c_int = 0;
        // SAFETY: sigwait reads a valid set and writes the signal number into `sig`.
        if unsafe { libc::sigwait(&set, &mut sig) } != 0 {
            return;
        }
        illum::output::remove_temp_files();
        // SAFETY: the default action is restored (no handler of ours runs), the signal
        // unblocked in this thread and raised in it: the process ends as the signal says.
        unsafe {
            libc::signal(sig, libc::SIG_DFL);
            libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
            libc::raise(sig);
        }
        std::process::exit(128 + sig);
    }
}
