//! `hoi-bt bench …`: speed measurements that print one JSON line each.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use bt_engine::{TickMode, Tree};

use crate::app::App;
use crate::diagnostics::render;

/// Arguments of `hoi-bt bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to measure.
    #[command(subcommand)]
    pub what: Bench,
}

/// The benchmarks.
#[derive(Debug, clap::Subcommand)]
pub enum Bench {
    /// Tick cost of a tree: `{"ticks","nodes","visited","seconds","ns_per_tick","ns_per_node_tick"}`.
    Tree(TreeArgs),
    /// Hot-reload latency, save to swap, over repeated edits:
    /// `{"edits","median_ms","max_ms","min_ms","debounce_ms","tick_ms"}`.
    Reload(super::bench_reload::ReloadArgs),
    /// What the inspector costs a run: wall time per simulated second in a pseudo-terminal
    /// against headless, same tree and arguments: `{"headless_ms_per_sim_s","inspector_ms_per_sim_s","overhead_pct",…}`.
    Inspector(super::bench_inspector::InspectorArgs),
    /// Speed of the simulated world: `{"arm_rtf","scene_rtf","scene_rtf_idle_arm","pour_s",…}`.
    Sim(super::bench_sim::SimArgs),
    /// What a Groot2 monitor polling STATUS costs a run, and its round trips:
    /// `{"plain_median_s","polled_median_s","overhead_pct","status_rtt_p50_ms","status_rtt_p99_ms",…}`.
    #[cfg(feature = "groot2")]
    Groot(super::bench_groot::GrootArgs),
    /// HOI4ABOT forward-pass speed (candle, CPU), median ms per call for each pair count:
    /// `{"config","variant","frames","threads","results":[{"pairs","median_ms",…}]}`.
    Model(super::bench_model::ModelArgs),
}

/// Arguments of `hoi-bt bench tree`.
#[derive(Debug, clap::Args)]
pub struct TreeArgs {
    /// The tree file.
    pub file: PathBuf,
    /// How many timed ticks (after 1/10 as many warm-up ticks).
    #[arg(long, default_value_t = 100_000)]
    pub ticks: u64,
}

/// Runs a benchmark.
pub fn run(args: Args, app: &App) -> miette::Result<ExitCode> {
    match args.what {
        Bench::Tree(a) => bench_tree(a, app),
        Bench::Reload(a) => super::bench_reload::run(a, app),
        Bench::Sim(a) => super::bench_sim::run(a, app),
        Bench::Inspector(a) => super::bench_inspector::run(a),
        Bench::Model(a) => super::bench_model::run(a),
        #[cfg(feature = "groot2")]
        Bench::Groot(a) => super::bench_groot::run(a),
    }
}

fn bench_tree(args: TreeArgs, app: &App) -> miette::Result<ExitCode> {
    if args.ticks == 0 {
        return Err(miette::miette!("--ticks must be at least 1"));
    }
    let registry = app.registry().map_err(|e| miette::miette!("{e}"))?;
    let mut tree = bt_engine::format::load_file(&args.file)
        .and_then(|set| Tree::builder(registry).build(set))
        .map_err(|d| miette::miette!("{}", render(&d)))?;
    let warmup = (args.ticks / 10).max(1);
    for _ in 0..warmup {
        tree.tick(TickMode::ExactlyOnce)
            .map_err(|e| miette::miette!("the tree raised a node error: {e}"))?;
    }
    let visited_before: u64 = tree.stats().iter().map(|s| s.ticks).sum();
    let start = Instant::now();
    for _ in 0..args.ticks {
        // A node error aborts the measurement: it would not time the tree's normal path.
        if let Err(e) = tree.tick(TickMode::ExactlyOnce) {
            return Err(miette::miette!("the tree raised a node error: {e}"));
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let visited_total: u64 = tree.stats().iter().map(|s| s.ticks).sum::<u64>() - visited_before;
    let visited = visited_total as f64 / args.ticks as f64;
    let line = serde_json::json!({
        "ticks": args.ticks,
        "nodes": tree.nodes().len(),
        "visited": visited,
        "seconds": seconds,
        "ns_per_tick": seconds * 1e9 / args.ticks as f64,
        "ns_per_node_tick": seconds * 1e9 / visited_total.max(1) as f64,
    });
    println!("{line}");
    Ok(ExitCode::SUCCESS)
}
