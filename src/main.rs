//! The `gearscope` command-line tool: a thin shell over the library.
//!
//! `main` only parses, calls [`cli::run`] and maps the outcome to an exit status:
//! 0 success, 2 bad input or usage (one-line cause on stderr), 1 internal error.
mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
