//! The `arkad` binary: everything is in the library target (`src/lib.rs`).

fn main() -> std::process::ExitCode {
    arkad_cli::run()
}
