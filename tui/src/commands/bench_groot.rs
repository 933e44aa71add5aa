//! `hoi-bt bench groot [TREE] [-- RUN_ARGS…]`: what a Groot2 monitor costs a run, and how fast
//! it answers. Runs `hoi-bt run TREE --headless RUN_ARGS…` (the README's main job by default)
//! alternately plain and with `--groot 127.0.0.1:0` while this process polls STATUS at
//! `--poll-hz` (50 by default, as Groot2 and btview do) with [`hoi_groot2::Groot2Client`], and
//! prints one JSON line: each side's run wall time (`wall_s` of the run's `--summary-json`,
//! the tree's ticking and the world's steps, not process start), the median of each, the
//! overhead in percent of the plain median, and the STATUS round trips' p50 / p99 / max over
//! every poll of every polled run.
//!
//! Each run's CPU seconds (user + system, every thread, the whole process: Linux's `/proc`
//! accounting of a waited-for child) are reported too: on a loaded machine the wall clock also
//! measures the other processes, CPU time only the run, so `cpu_overhead_pct` is the figure
//! to quote there. The two sides run the same seeded episode, so they do the same work; only
//! the monitor differs.

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, ExitCode, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use hoi_groot2::Groot2Client;
use serde_json::json;

use super::bench_inspector::median;

/// Arguments of `hoi-bt bench groot`.
#[derive(Debug, clap::Args)]
pub struct GrootArgs {
    /// The tree file.
    #[arg(default_value = "trees/pour.xml")]
    pub file: PathBuf,
    /// Runs per side (alternated; the median is reported).
    #[arg(long, default_value_t = 3)]
    pub runs: u32,
    /// STATUS polls per second of the monitored side.
    #[arg(long, default_value_t = 50.0)]
    pub poll_hz: f64,
    /// More arguments for `hoi-bt run` (after `--`), the same on both sides.
    #[arg(last = true)]
    pub run_args: Vec<String>,
}

/// The `q`-quantile of sorted `v` (nearest rank).
fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

/// What one run measured.
struct RunFigures {
    wall_s: f64,
    cpu_s: Option<f64>,
    /// The round trips (ms) of the STATUS polls made during it.
    round_trips: Vec<f64>,
}

/// One run, polled or not.
fn one_run(args: &GrootArgs, poll: bool, dir: &std::path::Path) -> miette::Result<RunFigures> {
    let exe = std::env::current_exe().map_err(|e| miette::miette!("cannot find hoi-bt: {e}"))?;
    let summary = dir.join(if poll { "polled.json" } else { "plain.json" });
    let mut cmd = Command::new(exe);
    cmd.arg("run")
        .arg(&args.file)
        .arg("--headless")
        .arg("--summary-stderr")
        .arg("--summary-json")
        .arg(&summary)
        .args(&args.run_args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    if poll {
        cmd.args(["--groot", "127.0.0.1:0"]);
    }
    let cpu_before = super::bench_inspector::children_cpu_s();
    let mut child = cmd
        .spawn()
        .map_err(|e| miette::miette!("cannot start hoi-bt run: {e}"))?;
    let stderr = child.stderr.take();
    let mut lines = stderr
        .map(BufReader::new)
        .into_iter()
        .flat_map(|r| r.lines());
    let mut round_trips = Vec::new();
    let mut tail = Vec::new();
    if poll {
        let port = lines
            .by_ref()
            .map_while(Result::ok)
            .find_map(|l| {
                let p = l
                    .split("Groot2 monitor on 127.0.0.1:")
                    .nth(1)?
                    .split(|c: char| !c.is_ascii_digit())
                    .next()?
                    .parse::<u16>()
                    .ok();
                if p.is_none() {
                    tail.push(l);
                }
                p
            })
            .ok_or_else(|| miette::miette!("the run did not say where it serves Groot2"))?;
        let done = Arc::new(AtomicBool::new(false));
        let stop = Arc::clone(&done);
        let period = Duration::from_secs_f64(1.0 / args.poll_hz);
        let poller = std::thread::spawn(move || -> Vec<f64> {
            let mut rtts = Vec::new();
            let Ok(mut client) = Groot2Client::new(&port.to_string(), Duration::from_secs(2))
            else {
                return rtts;
            };
            let mut next = Instant::now();
            while !stop.load(Ordering::Acquire) {
                let t = Instant::now();
                if client.statuses().is_ok() {
                    rtts.push(t.elapsed().as_secs_f64() * 1e3);
                }
                next += period;
                if let Some(wait) = next.checked_duration_since(Instant::now()) {
                    std::thread::sleep(wait);
                }
            }
            rtts
        });
        tail.extend(lines.map_while(Result::ok));
        done.store(true, Ordering::Release);
        round_trips = poller.join().unwrap_or_default();
    } else {
        tail.extend(lines.map_while(Result::ok));
    }
    let status = child
        .wait()
        .map_err(|e| miette::miette!("hoi-bt run did not finish: {e}"))?;
    let cpu_s = cpu_before
        .zip(super::bench_inspector::children_cpu_s())
        .map(|(a, b)| b - a);
    let text = std::fs::read_to_string(&summary).map_err(|e| {
        miette::miette!(
            "the run ({status}) wrote no summary ({e}):\n{}",
            tail.join("\n")
        )
    })?;
    let wall = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v["wall_s"].as_f64())
        .ok_or_else(|| miette::miette!("the run's summary has no wall_s"))?;
    Ok(RunFigures {
        wall_s: wall,
        cpu_s,
        round_trips,
    })
}

/// Measures and prints the JSON line.
pub fn run(args: GrootArgs) -> miette::Result<ExitCode> {
    if args.runs == 0 {
        return Err(miette::miette!("--runs must be at least 1"));
    }
    if !(args.poll_hz.is_finite() && args.poll_hz > 0.0 && args.poll_hz <= 1000.0) {
        return Err(miette::miette!(
            "--poll-hz must be in (0, 1000], not {}",
            args.poll_hz
        ));
    }
    let dir = std::env::temp_dir().join(format!("hoi-bt-bench-groot-{}", std::process::id()));
    std::fs::create_dir_all(&dir)
        .map_err(|e| miette::miette!("cannot make {}: {e}", dir.display()))?;
    let result = measure(&args, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

fn measure(args: &GrootArgs, dir: &std::path::Path) -> miette::Result<ExitCode> {
    let mut plain = Vec::new();
    let mut polled = Vec::new();
    let mut plain_cpu = Vec::new();
    let mut polled_cpu = Vec::new();
    let mut rtts = Vec::new();
    for i in 0..args.runs {
        eprintln!(
            "bench groot: run {} of {} (plain, then polled)",
            i + 1,
            args.runs
        );
        let a = one_run(args, false, dir)?;
        plain.push(a.wall_s);
        plain_cpu.push(a.cpu_s);
        let b = one_run(args, true, dir)?;
        polled.push(b.wall_s);
        polled_cpu.push(b.cpu_s);
        rtts.extend(b.round_trips);
    }
    rtts.sort_by(f64::total_cmp);
    let (p, q) = (median(plain.clone()), median(polled.clone()));
    let cpu = |v: &[Option<f64>]| v.iter().copied().collect::<Option<Vec<f64>>>().map(median);
    let (pc, qc) = (cpu(&plain_cpu), cpu(&polled_cpu));
    println!(
        "{}",
        json!({
            "tree": args.file.display().to_string(),
            "runs": args.runs,
            "poll_hz": args.poll_hz,
            "plain_wall_s": plain,
            "polled_wall_s": polled,
            "plain_median_s": p,
            "polled_median_s": q,
            "overhead_pct": (q - p) / p * 100.0,
            "plain_cpu_s": plain_cpu,
            "polled_cpu_s": polled_cpu,
            "cpu_overhead_pct": pc.zip(qc).map(|(a, b)| (b - a) / a * 100.0),
            "polls": rtts.len(),
            "status_rtt_p50_ms": quantile(&rtts, 0.5),
            "status_rtt_p99_ms": quantile(&rtts, 0.99),
            "status_rtt_max_ms": rtts.last().copied().unwrap_or(f64::NAN),
        })
    );
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_are_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(quantile(&v, 0.5), 50.0);
        assert_eq!(quantile(&v, 0.99), 99.0);
        assert_eq!(quantile(&v, 1.0), 100.0);
        assert_eq!(quantile(&[3.0], 0.99), 3.0);
        assert!(quantile(&[], 0.5).is_nan());
    }
}
