//! Printing results to stdout when the reader may have gone away.
//!
//! Rust ignores SIGPIPE, so `println!` panics (exit 101, with a backtrace) when stdout is a pipe
//! whose reader has closed: `cleft materials sf420 … | head -1`. Restoring the default signal
//! instead would also kill a run whose progress on stderr goes to a closed pipe, mid-step and
//! with its files unfinalised. So results go through [`line`]: a closed pipe ends the process
//! quietly with status 141 (128 + SIGPIPE, what a shell reports for a tool the signal killed),
//! any other write error with a message and status 1. Every command prints its results only
//! after its files are finalised, so ending here loses nothing on disk.

use std::io::Write;

/// The exit status after the reader of stdout went away (128 + SIGPIPE).
pub const CLOSED_PIPE_STATUS: i32 = 141;

/// Writes one line to stdout (see the module docs for what happens when it cannot).
pub fn line(args: std::fmt::Arguments<'_>) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.write_all(b"\n")) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(CLOSED_PIPE_STATUS);
        }
        eprintln!("error: cannot write the results to stdout: {e}");
        std::process::exit(1);
    }
}

/// `println!` through [`line`].
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::stdout::line(format_args!($($arg)*))
    };
}
pub(crate) use outln;
