//! The `toolkit` command: parse, dispatch to the library, print, and choose the exit code.
//!
//! Exit codes: 0 success, 1 a check failed (`compare --fail-above`), 2 an error (bad input, bad
//! arguments, I/O). Errors print as one line, `toolkit: <what went wrong>`.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::run() {
        Ok(code) => code,
        Err(err) => {
            eprintln!("toolkit: {err:#}");
            ExitCode::from(2)
        }
    }
}
