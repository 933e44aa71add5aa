//! `plugin-wave`: the `hoi-bt` application with the wave plugin's nodes — every `hoi-bt`
//! command (`nodes`, `validate`, `test`, `run`, the inspector) sees `HumanLeftWithoutDrink`
//! and `Wave`.

use std::process::ExitCode;

fn main() -> ExitCode {
    hoi_bt::App::new().plugin(plugin_wave::WavePlugin).run()
}
