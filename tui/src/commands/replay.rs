//! `hoi-bt replay TRACE`: the terminal inspector over a recorded JSON-lines trace (`hoi-bt run
//! --trace FILE`): play/pause, speed, seek and step, every view rebuilt from the trace.
//! `--dump-at SECONDS` prints the views at that time as text instead (no terminal needed).
//! SIGINT, SIGTERM or Ctrl-C leave the inspector, restore the terminal and exit 130 or 143.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use bt_engine::Speed;

use crate::inspector::replay::{Player, Trace};
use crate::inspector::state::{InspectorState, Tab};

/// A side view, by name (for `--tab`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TabName {
    /// The blackboard.
    Blackboard,
    /// The events.
    Events,
    /// The robot.
    Robot,
    /// The HOI predictions.
    Hoi,
    /// The top-down scene.
    Scene,
}

impl From<TabName> for Tab {
    fn from(t: TabName) -> Tab {
        match t {
            TabName::Blackboard => Tab::Blackboard,
            TabName::Events => Tab::Events,
            TabName::Robot => Tab::Robot,
            TabName::Hoi => Tab::Hoi,
            TabName::Scene => Tab::Scene,
        }
    }
}

/// Arguments of `hoi-bt replay`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The trace (JSON lines, as `hoi-bt run --trace FILE` writes it).
    pub trace: PathBuf,
    /// Playback speed: simulated seconds per wall second, or `max` (×64).
    #[arg(long, default_value = "1.0")]
    pub speed: Speed,
    /// Start at this simulated time, in seconds.
    #[arg(long, default_value_t = 0.0)]
    pub start: f64,
    /// Start paused.
    #[arg(long)]
    pub paused: bool,
    /// Print the views at this simulated time (seconds) as text and exit; needs no terminal.
    #[arg(long, value_name = "SECONDS")]
    pub dump_at: Option<f64>,
    /// The size `--dump-at` draws at, `COLSxROWS` (at least 120×32 tiles every view).
    #[arg(long, default_value = "160x48", value_parser = parse_size)]
    pub size: (u16, u16),
    /// The side view `--dump-at` shows when the size is too small to tile them.
    #[arg(long, value_enum, default_value = "blackboard")]
    pub tab: TabName,
}

/// Parses `COLSxROWS` (`80x24`).
pub fn parse_size(s: &str) -> Result<(u16, u16), String> {
    let bad = || format!("`{s}` is not COLSxROWS (e.g. 80x24)");
    let (c, r) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let c: u16 = c.trim().parse().map_err(|_| bad())?;
    let r: u16 = r.trim().parse().map_err(|_| bad())?;
    if c < 20 || r < 5 {
        return Err(format!("`{s}` is too small (at least 20x5)"));
    }
    Ok((c, r))
}

fn seconds(flag: &str, s: f64) -> miette::Result<Duration> {
    if s.is_finite() && s >= 0.0 {
        Ok(Duration::from_secs_f64(s))
    } else {
        Err(miette::miette!(
            "{flag} must be a non-negative number of seconds"
        ))
    }
}

/// Replays the trace in the inspector, or prints it at `--dump-at`. Exit 2 on a bad trace.
pub fn run(args: Args) -> miette::Result<ExitCode> {
    let start = seconds("--start", args.start)?;
    let dump_at = args.dump_at.map(|s| seconds("--dump-at", s)).transpose()?;
    let text = std::fs::read_to_string(&args.trace)
        .map_err(|e| miette::miette!("cannot read the trace `{}`: {e}", args.trace.display()))?;
    let name = args.trace.display().to_string();
    let trace = match Trace::parse(&text) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("hoi-bt: {name}:{}: {}", e.line, e.message);
            return Ok(ExitCode::from(2));
        }
    };
    let mut player = Player::new(trace);
    player.set_speed(args.speed);
    if let Some(at) = dump_at {
        player.seek(at);
        let mut ui = InspectorState::new(name, false);
        ui.tab = args.tab.into();
        player.show(&mut ui);
        let (cols, rows) = args.size;
        print!("{}", crate::inspector::view::render_text(&ui, cols, rows));
        return Ok(ExitCode::SUCCESS);
    }
    player.seek(start);
    if !args.paused {
        player.toggle();
    }
    let signals = crate::signals::StopSignals::listen(crate::signals::SecondSignal::Hurry)
        .map_err(|e| miette::miette!("cannot listen for SIGINT/SIGTERM: {e}"))?;
    crate::inspector::replay::run_terminal(player, &name).map_err(|e| miette::miette!("{e}"))?;
    drop(signals);
    if let Some(signal) = crate::signals::received() {
        crate::signals::eprint_stopped(signal, "the replay was left");
        return Ok(ExitCode::from(signal.exit_code()));
    }
    Ok(ExitCode::SUCCESS)
}
