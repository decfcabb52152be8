//! The `ridestudy` command: parses the command line, calls [`cli::run`], prints the error
//! chain and maps it to the exit code (0 done, 1 the run failed, 2 the study or the command
//! line is invalid).

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    // Like any Unix filter, end quietly when the reader of stdout goes away (`| head`).
    // SAFETY: restoring the default disposition of SIGPIPE before any thread exists.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
    // polars' own thread pool would compete with the workers; the writer is sequential.
    if std::env::var_os("POLARS_MAX_THREADS").is_none() {
        // SAFETY: no other thread exists yet.
        unsafe { std::env::set_var("POLARS_MAX_THREADS", "1") };
    }
    match cli::run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            for cause in e.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            cli::exit_code(&e)
        }
    }
}
