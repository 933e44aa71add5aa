//! `hoi-bt fluency`: the human–robot fluency metrics of an activity log
//! (`hoi_metrics::fluency`, the same code the experiment runner uses).

use std::path::PathBuf;
use std::process::ExitCode;

use hoi_metrics::{ActivityLog, fluency};
use miette::miette;

/// Fluency metrics of one task: H-IDLE, R-IDLE, C-ACT and signed F-DEL, in percent.
///
/// Reads `{"task":[t0,t1],"human":[[s,e],…],"robot":[[s,e],…]}` (seconds) and prints
/// `{"h_idle":…,"r_idle":…,"c_act":…,"f_del":…}`. Each agent's intervals are merged; a negative
/// F-DEL means the agents' actions overlap at hand-offs.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The activity log (JSON).
    #[arg(value_name = "LOG.json")]
    pub log: PathBuf,
}

/// Runs `hoi-bt fluency`; `Err` is invalid input.
pub fn run(args: Args) -> miette::Result<ExitCode> {
    let path = args.log.display();
    let text = std::fs::read_to_string(&args.log)
        .map_err(|err| miette!("cannot read the activity log {path}: {err}"))?;
    let log = ActivityLog::from_json(&text).map_err(|err| miette!("{path}: {err}"))?;
    let metrics = fluency(&log).map_err(|err| miette!("{path}: {err}"))?;
    let json = serde_json::to_string(&metrics).map_err(|err| miette!("cannot print: {err}"))?;
    println!("{json}");
    Ok(ExitCode::SUCCESS)
}
