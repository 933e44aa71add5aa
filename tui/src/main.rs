//! The `hoi-bt` command-line application.

fn main() -> std::process::ExitCode {
    hoi_bt::App::new().run()
}
