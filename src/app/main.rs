//! `shlab`: the command line. Each subcommand is a thin shell over the
//! library; errors go to stderr with a non-zero exit, never a panic.

mod cli;

fn main() -> std::process::ExitCode {
    cli::run()
}
