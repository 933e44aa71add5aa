//! `hoi-bt soak`: the bartender serving for hours. `--tree` (default `trees/pour.xml`) runs
//! with `serve_forever` over a scene of the `stream` family (`hoi-bt scenario generate stream
//! --seed S --duration SECONDS`: three people take turns, each takes a cup, waits 20 s, puts it
//! back and leaves) for `--seconds` simulated seconds (default 2 h), while
//!
//! - the tree is reloaded from its file every `--reload-every` s (default 30; the engine's
//!   hot reload, as a save would),
//! - perception drops out every `--dropout-every` s (default 60) for `--dropout-s` s (default
//!   5): the source is not stepped, so it goes stale and then lost, the run holds the robot,
//!   and the tree runs again once the source is back.
//!
//! Perception is `sim-oracle` (the soak is about the loop, not the model). The bottle holds
//! `--particles` balls (default 0: the stream never refills it, so pours are counted, not
//! balls). The trace (`--trace FILE`, default `soak-trace.jsonl` in the system's temporary
//! directory) is replayed to its end afterwards. Prints one JSON object: the resident memory
//! at the start, every simulated 10 minutes and at the end, the reloads and dropouts made, the
//! turns (people who held a cup, one per hold) and the pours that served them, whether the trace
//! replayed to its end (played piece by piece, cut at its `tree` events, so a trace of
//! gigabytes needs no more memory than a piece); exit 0 when every turn was served, nothing failed and the trace replayed, else 1.
//! SIGINT/SIGTERM stop it as they stop `run` (the robot held, the trace flushed, 130/143).

use std::io::{BufRead, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use bt_engine::{Event, EventSink, Speed, TickMode, TraceWriter, Value};
use hoi_episode::run_loop::{Control, End};
use hoi_episode::scenario::with_liquid;
use hoi_episode::{EpisodeBuilder, EpisodeConfig, PerceptionSpec, RunConfig, SimEpisode};
use hoi_perception::{Health, HealthThresholds, Perception, PerceptionFrame, SourceStats};
use miette::miette;
use serde_json::json;

use crate::app::App;
use crate::diagnostics::eprint_diagnostics;
use crate::flags;
use crate::signals::StopSignals;

/// How often the resident memory is sampled (simulated s).
const RSS_EVERY_S: f64 = 600.0;

/// The resident memory samples: `(simulated s, kB)`, shared with the after-tick hook.
type RssSamples = Arc<Mutex<Vec<(f64, Option<u64>)>>>;

/// Arguments of `hoi-bt soak`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The tree (run with `serve_forever = true`).
    #[arg(long, default_value = "trees/pour.xml")]
    pub tree: PathBuf,
    /// Simulated seconds to serve.
    #[arg(long, value_name = "S", default_value_t = 7200.0)]
    pub seconds: f64,
    /// Seed of the `stream` scene and of the run.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// Reload the tree from its file every this many simulated seconds.
    #[arg(long, value_name = "S", default_value_t = 30.0)]
    pub reload_every: f64,
    /// A perception dropout every this many simulated seconds.
    #[arg(long, value_name = "S", default_value_t = 60.0)]
    pub dropout_every: f64,
    /// How long each dropout lasts (simulated s; beyond 2 s the source is lost).
    #[arg(long, value_name = "S", default_value_t = 5.0)]
    pub dropout_s: f64,
    /// Liquid balls in the bottle.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub particles: usize,
    /// `scene` trace events per simulated second.
    #[arg(long, value_name = "HZ", default_value_t = 1.0)]
    pub scene_hz: f64,
    /// The trace; default `soak-trace.jsonl` in the system's temporary directory.
    #[arg(long, value_name = "FILE")]
    pub trace: Option<PathBuf>,
    /// Directory of the skills.
    #[arg(long, value_name = "DIR", default_value = "skills")]
    pub skills: PathBuf,
    /// Also write the result JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub summary_json: Option<PathBuf>,
}

/// Perception that drops out on a schedule: during a dropout the source is not stepped (no
/// message arrives), its last frame stands, and its health follows the age of the last step
/// (stale after 0.5 s, lost after 2 s, as a real source's would).
struct Dropouts {
    inner: Box<dyn Perception>,
    every: Duration,
    length: Duration,
    thresholds: HealthThresholds,
    last: PerceptionFrame,
    last_step: Option<Duration>,
    count: Arc<Mutex<u64>>,
    in_dropout: bool,
}

/// Whether `now` falls in a dropout: `[k·every, k·every + length)` for k ≥ 1.
fn in_dropout(now: Duration, every: Duration, length: Duration) -> bool {
    let (t, every) = (now.as_secs_f64(), every.as_secs_f64());
    t >= every && (t % every) < length.as_secs_f64()
}

impl Perception for Dropouts {
    fn name(&self) -> String {
        self.inner.name()
    }

    fn step(&mut self, now: Duration) -> PerceptionFrame {
        if in_dropout(now, self.every, self.length) {
            if !self.in_dropout {
                self.in_dropout = true;
                if let Ok(mut n) = self.count.lock() {
                    *n += 1;
                }
            }
            return self.last.clone();
        }
        self.in_dropout = false;
        self.last = self.inner.step(now);
        self.last_step = Some(now);
        self.last.clone()
    }

    fn health(&self, now: Duration) -> Health {
        if self.in_dropout {
            self.thresholds.classify(self.last_step, now)
        } else {
            self.inner.health(now)
        }
    }

    fn stats(&self) -> SourceStats {
        self.inner.stats()
    }
}

/// Counts the reloads, their outcomes and the `log` warnings of the run.
#[derive(Debug, Default)]
struct Counts {
    reloads_ok: u64,
    reloads_rejected: u64,
    safe_holds: u64,
}

struct CountingSink(Arc<Mutex<Counts>>);

impl EventSink for CountingSink {
    fn event(&mut self, event: &Event<'_>) {
        let Ok(mut c) = self.0.lock() else { return };
        match event {
            Event::Reload { ok: true, .. } => c.reloads_ok += 1,
            Event::Reload { ok: false, .. } => c.reloads_rejected += 1,
            Event::Log { message, .. } if message.starts_with("robot brought to a safe hold") => {
                c.safe_holds += 1;
            }
            _ => {}
        }
    }
}

/// The resident set size of this process (kB), from `/proc/self/status`; `None` elsewhere.
fn rss_kb() -> Option<u64> {
    let status = std::fs::File::open("/proc/self/status").ok()?;
    std::io::BufReader::new(status)
        .lines()
        .map_while(Result::ok)
        .find_map(|l| {
            l.strip_prefix("VmRSS:")
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        })
}

/// Runs `hoi-bt soak`.
pub fn run(args: Args, app: &App) -> miette::Result<ExitCode> {
    let seconds = flags::positive_seconds("--seconds", args.seconds, 1.0)?;
    let reload_every = flags::positive_seconds("--reload-every", args.reload_every, 1.0)?;
    let dropout_every = flags::positive_seconds("--dropout-every", args.dropout_every, 1.0)?;
    let dropout_s = flags::seconds("--dropout-s", args.dropout_s)?;
    if dropout_s >= dropout_every {
        return Err(miette!(
            help = "give a dropout shorter than the time between dropouts",
            "--dropout-s {} must be less than --dropout-every {}",
            args.dropout_s,
            args.dropout_every
        ));
    }
    flags::rate_hz("--scene-hz", args.scene_hz)?;
    let trace_path = args
        .trace
        .clone()
        .unwrap_or_else(|| std::env::temp_dir().join("soak-trace.jsonl"));
    let trace_file = std::fs::File::create(&trace_path).map_err(|e| {
        miette!(
            help = "give a path in an existing, writable directory",
            "cannot create the trace `{}`: {e}",
            trace_path.display()
        )
    })?;
    let summary_file = match &args.summary_json {
        Some(p) => Some(
            std::fs::File::create(p)
                .map_err(|e| miette!("cannot write the summary `{}`: {e}", p.display()))?,
        ),
        None => None,
    };

    // The scene: people keep arriving for the whole soak.
    let scenario = hoi_sim::families::generate("stream", args.seed, Some(args.seconds))
        .map_err(|e| miette!("cannot generate the `stream` scene: {e}"))?;
    let scenario = with_liquid(scenario, args.particles);
    let turns_expected = scenario.expectation().pours;
    let mut config = EpisodeConfig::new(scenario);
    config.seed = args.seed;
    config.perception = PerceptionSpec::SimOracle;
    config.scene_hz = args.scene_hz;
    config.skills = args.skills.clone();
    let dropouts = Arc::new(Mutex::new(0u64));
    let count = Arc::clone(&dropouts);
    let episode = SimEpisode::new(&config)
        .map_err(|e| miette!("cannot build the soak's episode: {e}"))?
        .wrap_perception(move |inner| {
            Box::new(Dropouts {
                inner,
                every: dropout_every,
                length: dropout_s,
                thresholds: HealthThresholds::default(),
                last: PerceptionFrame::default(),
                last_step: None,
                count,
                in_dropout: false,
            })
        });

    let registry = app.registry().map_err(|e| miette!("{e}"))?;
    let set = match bt_engine::format::load_file(&args.tree) {
        Ok(s) => s,
        Err(d) => {
            eprint_diagnostics(&d);
            return Ok(ExitCode::from(2));
        }
    };
    let run_config = RunConfig {
        tick: Duration::from_millis(20),
        speed: Speed::Max,
        max_ticks: None,
        max_time: Some(seconds),
        start_paused: false,
        stay_after_finish: false,
        tick_mode: TickMode::Once,
    };
    let mut run_loop = match EpisodeBuilder::new(registry, set, run_config)
        .sim(episode, args.skills.clone())
        .entry("serve_forever", Value::Bool(true))
        .build()
    {
        Ok(r) => r,
        Err(d) => {
            eprint_diagnostics(&d);
            return Ok(ExitCode::from(2));
        }
    };
    let controls = run_loop.controls();
    let lost = controls.clone();
    let writer = TraceWriter::new(Box::new(BufWriter::new(trace_file))).on_error(move |e| {
        let _ = lost.send(Control::OutputLost(format!(
            "writing the trace failed: {e}"
        )));
    });
    run_loop.tree_mut().add_sink(Box::new(writer));
    let counts = Arc::new(Mutex::new(Counts::default()));
    run_loop
        .tree_mut()
        .add_sink(Box::new(CountingSink(Arc::clone(&counts))));
    let run_loop = run_loop
        .with_reload(args.tree.clone(), false)
        .map_err(|e| miette!("{e}"))?;
    let rss_start = rss_kb();
    let rss_samples: RssSamples = Arc::new(Mutex::new(vec![(0.0, rss_start)]));
    let samples = Arc::clone(&rss_samples);
    let reload_at = Arc::new(Mutex::new(reload_every));
    let mut run_loop =
        run_loop.with_after_tick(after_tick(controls, reload_every, reload_at, samples));
    let signals = StopSignals::forward_to(run_loop.controls())
        .map_err(|e| miette!("cannot listen for SIGINT/SIGTERM: {e}"))?;
    let wall = Instant::now();
    eprintln!(
        "soak: {} s of the `stream` scene (seed {}), {turns_expected} turns; reload every {} s, \
         dropout every {} s for {} s; trace {}",
        args.seconds,
        args.seed,
        args.reload_every,
        args.dropout_every,
        args.dropout_s,
        trace_path.display()
    );
    let end = run_loop.run(&mut |_, _| {});
    let wall_s = wall.elapsed().as_secs_f64();
    drop(signals);
    let report = hoi_episode::builder::take_sim_report(&mut run_loop);
    let errors = run_loop.tree_mut().finish_sinks();
    let sim_s = run_loop.clock().now_duration().as_secs_f64();
    let rss_end = rss_kb();
    if let End::Signal(s) = &end {
        eprintln!("hoi-bt: robot brought to a safe hold: {}", s.name());
    }
    drop(run_loop);

    // Turns: every hold onset is one person holding a cup; each is served by the first pour
    // that starts after it and before the next hold.
    let (holds, pours): (Vec<f64>, Vec<f64>) = match &report {
        Some(r) => (
            r.hold_onsets.iter().map(|(_, _, t)| *t).collect(),
            r.pour_starts_s.clone(),
        ),
        None => (Vec::new(), Vec::new()),
    };
    let served = served_turns(&holds, &pours);
    let replay = replay_to_end(&trace_path);
    let counts = counts
        .lock()
        .map(|c| {
            json!({
                "reloads_ok": c.reloads_ok,
                "reloads_rejected": c.reloads_rejected,
                "safe_holds": c.safe_holds,
            })
        })
        .unwrap_or(serde_json::Value::Null);
    let dropouts = dropouts.lock().map_or(0, |n| *n);
    let samples: Vec<serde_json::Value> = rss_samples
        .lock()
        .map(|s| s.iter().map(|(t, kb)| json!([t, kb])).collect())
        .unwrap_or_default();
    let ok = matches!(end, End::TimeLimit)
        && errors.is_empty()
        && served == holds.len()
        && replay.is_ok();
    let summary = json!({
        "tree": args.tree.display().to_string(),
        "scene": "stream",
        "seed": args.seed,
        "end": end.describe(),
        "sim_s": sim_s,
        "wall_s": wall_s,
        "rss_kb_start": rss_start,
        "rss_kb_end": rss_end,
        "rss_kb_every_600_s": samples,
        "reload_every_s": args.reload_every,
        "reloads": counts,
        "dropout_every_s": args.dropout_every,
        "dropout_s": args.dropout_s,
        "dropouts": dropouts,
        "perception_losses": report.as_ref().map(|r| r.perception_losses),
        "turns_scripted": turns_expected,
        "people_who_held_a_cup": holds.len(),
        "pours": pours.len(),
        "served": served,
        "trace": trace_path.display().to_string(),
        "trace_errors": errors.iter().map(|e| e.to_string()).collect::<Vec<_>>(),
        "replay": match &replay {
            Ok(r) => json!({ "ok": true, "records": r.records, "pieces": r.pieces, "end_s": r.end_s }),
            Err(e) => json!({ "ok": false, "error": e }),
        },
        "ok": ok,
    });
    let text = serde_json::to_string_pretty(&summary).map_err(|e| miette!("{e}"))?;
    if let (Some(p), Some(mut f)) = (&args.summary_json, summary_file) {
        f.write_all((text.clone() + "\n").as_bytes())
            .map_err(|e| miette!("cannot write `{}`: {e}", p.display()))?;
    }
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}")
        .and_then(|_| out.flush())
        .map_err(|e| miette!("cannot print the soak's result: {e}"))?;
    Ok(ExitCode::from(match &end {
        End::Signal(s) => s.exit_code(),
        _ if ok => 0,
        _ => 1,
    }))
}

/// After every tick: a reload every `every` (through the loop's controls, applied at the next
/// tick), the resident memory every [`RSS_EVERY_S`].
fn after_tick(
    controls: Sender<Control>,
    every: Duration,
    reload_at: Arc<Mutex<Duration>>,
    samples: RssSamples,
) -> impl FnMut(&mut bt_engine::Tree) + Send + 'static {
    let mut next_sample = RSS_EVERY_S;
    move |tree| {
        let now = tree.clock().now();
        if let Ok(mut at) = reload_at.lock()
            && now >= *at
        {
            let _ = controls.send(Control::ReloadNow);
            *at += every;
        }
        let t = now.as_secs_f64();
        if t >= next_sample {
            if let Ok(mut s) = samples.lock() {
                s.push((t, rss_kb()));
            }
            next_sample += RSS_EVERY_S;
        }
    }
}

/// How many hold onsets (`holds`, s, in order) a pour served: the first pour that starts after
/// a hold and before the next one.
pub fn served_turns(holds: &[f64], pours: &[f64]) -> usize {
    holds
        .iter()
        .enumerate()
        .filter(|(i, t)| {
            let next = holds.get(i + 1).copied().unwrap_or(f64::INFINITY);
            pours.iter().any(|p| *p >= **t && *p < next)
        })
        .count()
}

/// The trace played to its end, piece by piece: it is read as it streams and cut at every
/// `tree` event (the first line, then one after each applied reload), and each piece is
/// checked and played to its end as `hoi-bt replay` plays a trace, so memory stays bounded by a
/// piece (a 2-hour trace is gigabytes). Pieces must not end before the one before them.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Replayed {
    records: usize,
    pieces: usize,
    end_s: f64,
}

fn replay_to_end(path: &std::path::Path) -> Result<Replayed, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read: {e}"))?;
    let mut done = Replayed {
        records: 0,
        pieces: 0,
        end_s: 0.0,
    };
    let mut piece = String::new();
    let mut first_line = 1;
    for (i, line) in std::io::BufReader::new(file).lines().enumerate() {
        let line = line.map_err(|e| format!("line {}: cannot read: {e}", i + 1))?;
        let starts_tree = line
            .get(..24)
            .is_some_and(|head| head.contains(r#""event":"tree""#));
        if starts_tree && !piece.is_empty() {
            play_piece(&piece, first_line, path, &mut done)?;
            piece.clear();
            first_line = i + 1;
        }
        piece.push_str(&line);
        piece.push('\n');
    }
    play_piece(&piece, first_line, path, &mut done)?;
    Ok(done)
}

fn play_piece(
    text: &str,
    first_line: usize,
    path: &std::path::Path,
    done: &mut Replayed,
) -> Result<(), String> {
    use crate::inspector::replay::{Player, Trace};
    let trace = Trace::parse(text)
        .map_err(|e| format!("line {}: {}", first_line + e.line - 1, e.message))?;
    let records = trace.records.len();
    let end = trace.positions.last().map_or(Duration::ZERO, |p| p.1);
    // (Each piece's first position is its start, at 0 s: compare where it ends.)
    if end.as_secs_f64() + 1e-9 < done.end_s {
        return Err(format!(
            "line {first_line}: the piece ends at {:.3} s, before the previous one ({:.3} s)",
            end.as_secs_f64(),
            done.end_s
        ));
    }
    let mut player = Player::new(trace);
    player.seek(end);
    let mut ui = crate::inspector::state::InspectorState::new(path.display().to_string(), false);
    player.show(&mut ui);
    done.records += records;
    done.pieces += 1;
    done.end_s = player.time().as_secs_f64();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turn_is_served_by_a_pour_before_the_next_hold() {
        assert_eq!(served_turns(&[1.0, 10.0, 20.0], &[2.0, 12.0, 25.0]), 3);
        // The second hold got no pour of its own (the pour at 9 s served the first).
        assert_eq!(served_turns(&[1.0, 10.0, 20.0], &[2.0, 9.0, 25.0]), 2);
        assert_eq!(served_turns(&[1.0], &[]), 0);
        assert_eq!(served_turns(&[], &[3.0]), 0);
    }

    #[test]
    fn dropouts_fall_every_period_after_the_first() {
        let (every, length) = (Duration::from_secs(60), Duration::from_secs(5));
        let dropped = |ms| in_dropout(Duration::from_millis(ms), every, length);
        assert!(!dropped(3_000));
        assert!(dropped(60_000));
        assert!(dropped(64_900));
        assert!(!dropped(65_000));
        assert!(dropped(121_000));
    }
}
