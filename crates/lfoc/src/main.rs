//! The `lfoc` binary: all of it lives in `lfoc::cli`.

fn main() -> std::process::ExitCode {
    lfoc::cli::main()
}
