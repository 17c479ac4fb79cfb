//! The `vbi` command line: parses arguments, calls the library, prints. No physics here
//! (the subcommands are in `cli/`).

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
