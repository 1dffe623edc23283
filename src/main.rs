//! The `slerpscope` binary: see `slerpscope --help`.

mod cli;

fn main() -> std::process::ExitCode {
    cli::run()
}
