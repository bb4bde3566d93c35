//! The `tiltpad` command. Its adapter code (`cli`: argument parsing, plots, FMU packaging,
//! progress bars) is part of this binary crate, not of the library, so that nothing that links
//! the library (the FMU above all) can carry clap or plotters, whatever features a workspace
//! build unifies.

mod cli;

fn main() {
    restore_sigpipe();
    std::process::exit(cli::run(std::env::args_os()));
}

/// End quietly when the reader of our output goes away (`tiltpad ... | head`), as Unix tools do,
/// instead of panicking on the failed write (Rust ignores SIGPIPE by default).
fn restore_sigpipe() {
    #[cfg(unix)]
    {
        unsafe extern "C" {
            fn signal(signum: i32, handler: usize) -> usize;
        }
        const SIGPIPE: i32 = 13;
        const SIG_DFL: usize = 0;
        // SAFETY: POSIX signal(2) with the default disposition, before any thread starts.
        unsafe {
            signal(SIGPIPE, SIG_DFL);
        }
    }
}
