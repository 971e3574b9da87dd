//! `beamsep`: the terminal explorer and the headless command line. All logic lives in the library.

fn main() -> std::process::ExitCode {
    beamsep::cli::main()
}
