//! `hoi-bt bench reload`: how long a saved edit takes to be running — from the moment the
//! file is renamed into place (as editors save) to the engine's swap at a tick boundary —
//! over repeated edits of a small tree whose action keeps running across every swap.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::mpsc::{Sender, channel};
use std::time::{Duration, Instant};

use bt_engine::{Event, EventSink, SimClock, Speed, Tree};

use crate::app::App;
use crate::diagnostics::render;
use crate::run_loop::{Control, RunConfig, RunLoop};

/// Arguments of `hoi-bt bench reload`.
#[derive(Debug, clap::Args)]
pub struct ReloadArgs {
    /// How many edits to time.
    #[arg(long, default_value_t = 20)]
    pub edits: u32,
    /// Simulated milliseconds between ticks (paced at `--speed 1.0`, as `--watch` runs).
    #[arg(long, default_value_t = 20.0)]
    pub tick_ms: f64,
}

/// The benchmark's tree; `{N}` is what each edit changes.
fn tree_text(n: u32) -> String {
    format!(
        r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <ReactiveSequence name="root">
      <AlwaysSuccess name="edit_{n}"/>
      <Sequence name="job">
        <TestAction id="work" running="-1"/>
      </Sequence>
    </ReactiveSequence>
  </BehaviorTree>
</root>
"#
    )
}

/// Saves like an editor: write a temporary file beside `path`, then rename it over `path`.
fn save(path: &Path, text: &str) -> std::io::Result<()> {
    let tmp = path.with_extension("xml.tmp");
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)
}

/// Signals every successful reload.
struct SwapSignal(Sender<Instant>);

impl EventSink for SwapSignal {
    fn event(&mut self, event: &Event<'_>) {
        if let Event::Reload { ok: true, .. } = event {
            let _ = self.0.send(Instant::now());
        }
    }
}

fn median(sorted: &[f64]) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => sorted[n / 2],
        n => (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0,
    }
}

/// Runs the benchmark and prints one JSON line.
pub fn run(args: ReloadArgs, app: &App) -> miette::Result<ExitCode> {
    if args.edits == 0 {
        return Err(miette::miette!("--edits must be at least 1"));
    }
    if !(args.tick_ms.is_finite() && args.tick_ms > 0.0) {
        return Err(miette::miette!(
            "--tick-ms must be a positive number of milliseconds"
        ));
    }
    let dir: PathBuf =
        std::env::temp_dir().join(format!("hoi-bt-bench-reload-{}", std::process::id()));
    std::fs::create_dir_all(&dir)
        .map_err(|e| miette::miette!("cannot create `{}`: {e}", dir.display()))?;
    let file = dir.join("tree.xml");
    let result = measure(&args, app, &file);
    let _ = std::fs::remove_dir_all(&dir);
    let mut ms = result?;
    ms.sort_by(f64::total_cmp);
    let line = serde_json::json!({
        "edits": ms.len(),
        "median_ms": median(&ms),
        "max_ms": ms.last().copied().unwrap_or(f64::NAN),
        "min_ms": ms.first().copied().unwrap_or(f64::NAN),
        "debounce_ms": crate::reload::DEBOUNCE.as_secs_f64() * 1e3,
        "tick_ms": args.tick_ms,
    });
    println!("{line}");
    Ok(ExitCode::SUCCESS)
}

fn measure(args: &ReloadArgs, app: &App, file: &Path) -> miette::Result<Vec<f64>> {
    save(file, &tree_text(0)).map_err(|e| miette::miette!("cannot write the tree: {e}"))?;
    let registry = app.registry().map_err(|e| miette::miette!("{e}"))?;
    let clock = SimClock::new();
    let mut tree = bt_engine::format::load_file(file)
        .and_then(|set| {
            Tree::builder(registry)
                .clock(Arc::new(clock.clone()))
                .build(set)
        })
        .map_err(|d| miette::miette!("{}", render(&d)))?;
    let (swap_tx, swap_rx) = channel();
    tree.add_sink(Box::new(SwapSignal(swap_tx)));
    let config = RunConfig {
        tick: Duration::from_secs_f64(args.tick_ms / 1000.0),
        speed: Speed::Factor(1.0),
        max_ticks: None,
        max_time: None,
        start_paused: false,
        stay_after_finish: true,
        tick_mode: bt_engine::TickMode::Once,
    };
    let mut run_loop = RunLoop::new(tree, clock, config)
        .with_reload(file.to_path_buf(), true)
        .map_err(|e| miette::miette!("{e}"))?;
    let controls = run_loop.controls();
    let runner = std::thread::spawn(move || run_loop.run(&mut |_, _| {}));
    // Let the watcher settle before the first edit.
    std::thread::sleep(Duration::from_millis(200));
    let mut latencies = Vec::new();
    let mut failure = None;
    for i in 1..=args.edits {
        let saved = Instant::now();
        if let Err(e) = save(file, &tree_text(i)) {
            failure = Some(format!("cannot write the tree: {e}"));
            break;
        }
        match swap_rx.recv_timeout(Duration::from_secs(5)) {
            Ok(swapped) => {
                latencies.push(swapped.saturating_duration_since(saved).as_secs_f64() * 1e3)
            }
            Err(_) => {
                failure = Some(format!("edit {i} was not swapped in within 5 s"));
                break;
            }
        }
        // Separate the edits so each is its own debounced burst.
        std::thread::sleep(Duration::from_millis(120));
        while swap_rx.try_recv().is_ok() {}
    }
    let _ = controls.send(Control::Quit);
    let _ = runner.join();
    match failure {
        Some(f) => Err(miette::miette!("{f}")),
        None => Ok(latencies),
    }
}
