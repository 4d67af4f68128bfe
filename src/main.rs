//! The `dwa-studio` binary: the app and the headless commands (see `dwa_studio::cli`).

fn main() -> std::process::ExitCode {
    dwa_studio::cli::main()
}
