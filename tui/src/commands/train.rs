//! `hoi-bt train`: makes the simulated data set (`--generate DIR`) and trains the HOI4ABOT model
//! on it (`--data DIR --config small --out FILE`; `hoi_perception::model::trainer`: Hydra
//! two-stage training, class-balanced focal BCE, AdamW, ST-Gaze's schedule, clipping), printing
//! progress and loss to stderr and a JSON summary to stdout. The weights file's metadata holds
//! the command and seed that made it.
//!
//! # The data set
//!
//! `hoi-bt train --generate DIR --split train|held-out --episodes N --seed S` runs N variations of
//! the pouring scene in the simulator and records each (`hoi-bt sim --record`'s format, 2 frames
//! per second) as `DIR/episode-NNNN.jsonl`, with `DIR/episodes.json` listing every episode's
//! variation. A variation draws, from `S + episode`: the layout (one cup, or two cups side by
//! side), the kind (`approach-grab`: walk to a cup, take it, wait, take it away;
//! `approach-then-leave`: walk to a cup, hesitate, leave without it; `pass-by`: walk past the
//! table at 0.7–1.6 m, never next to anything), which cup, the start point and the walking
//! speed. The held-out split draws its walking speeds and start points from bands the training
//! split never uses ([`Band`]), and its seeds differ: unseen seeds, speeds and paths.
//!
//! `hoi-bt train --generate DIR --families F1,F2,… --episodes N --seed S` records closed-loop
//! episodes of the scene families instead ([`crate::commands::train_families`]).
//!
//! # Stop signals
//!
//! SIGINT or SIGTERM exits 130 or 143 with nothing half-written. Generating, the episode being
//! recorded is removed and `episodes.json` lists the episodes finished so far (the summary says
//! `"partial": true`). Training stops after the batch that runs, before any weights are written
//! (a second signal exits at once).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use hoi_sim::human::HumanAction;
use hoi_sim::scenario::{HumanScript, ObjectKind, ObjectPlacement, Scenario, SplitMix64};
use miette::{IntoDiagnostic, miette};
use serde::Serialize;

use crate::commands::sim::{RecordError, record_frames};

/// Frames per second of the generated records (two recorded frames per key frame).
pub const GENERATED_FPS: f64 = 2.0;

/// Arguments of `hoi-bt train`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Make a data set in this folder instead of training.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["data", "out"])]
    pub generate: Option<PathBuf>,
    /// Which bands of walking speed and start point to draw from (with `--generate`, without
    /// `--families`).
    #[arg(long, value_enum, default_value_t = Split::Train, conflicts_with = "families")]
    pub split: Split,
    /// Draw closed-loop episodes from these scene families instead (with `--generate`; comma
    /// separated, `hoi-bt scenario list`): episode i is of family i mod the count.
    #[arg(
        long,
        value_name = "F1,F2,…",
        value_delimiter = ',',
        requires = "generate"
    )]
    pub families: Vec<String>,
    /// The tree that runs the robot in closed-loop episodes (with `--families`).
    #[arg(long, value_name = "FILE", default_value = "trees/pour.xml")]
    pub tree: PathBuf,
    /// Where the skills are (with `--families`).
    #[arg(long, value_name = "DIR", default_value = "skills")]
    pub skills: PathBuf,
    /// Episodes generated in parallel (with `--families`).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub jobs: usize,
    /// Episodes to generate.
    #[arg(long, value_name = "N", default_value_t = 160)]
    pub episodes: usize,
    /// Seed: of the first generated episode (episode i uses seed + i), or of training.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// The training data: folders of `*.jsonl` records (comma separated: their episodes are
    /// pooled).
    #[arg(
        long,
        value_name = "DIR",
        value_delimiter = ',',
        required_unless_present = "generate"
    )]
    pub data: Vec<PathBuf>,
    /// Where to write the weights (safetensors).
    #[arg(long, value_name = "FILE", required_unless_present = "generate")]
    pub out: Option<PathBuf>,
    /// Training settings.
    #[command(flatten)]
    pub settings: TrainSettings,
}

/// The two splits of the generated data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Split {
    /// Training bands.
    Train,
    /// Held-out bands (unseen speeds and start points).
    HeldOut,
}

/// Unions of intervals a value is drawn from, uniformly by length.
#[derive(Debug, Clone, Copy)]
pub struct Band(&'static [(f64, f64)]);

impl Band {
    /// A uniform draw over the union.
    pub fn draw(&self, rng: &mut SplitMix64) -> f64 {
        let total: f64 = self.0.iter().map(|(a, b)| b - a).sum();
        let mut u = rng.uniform(0.0, total);
        for (a, b) in self.0 {
            if u < b - a {
                return a + u;
            }
            u -= b - a;
        }
        self.0.last().map_or(0.0, |(_, b)| *b)
    }
}

/// Approach speeds (m/s) of the training split.
pub const TRAIN_APPROACH_SPEEDS: Band = Band(&[(0.22, 0.28), (0.32, 0.38), (0.42, 0.48)]);
/// Approach speeds (m/s) of the held-out split: between the training bands.
pub const HELD_OUT_APPROACH_SPEEDS: Band = Band(&[(0.28, 0.32), (0.38, 0.42)]);
/// |y| of the start point (m), training split.
pub const TRAIN_START_Y: Band = Band(&[(1.0, 1.4), (1.8, 2.2)]);
/// |y| of the start point (m), held-out split.
pub const HELD_OUT_START_Y: Band = Band(&[(1.4, 1.8)]);

/// One generated episode's variation, as `episodes.json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Variation {
    /// The record file, relative to the data folder.
    pub file: String,
    /// The simulator seed (placements).
    pub seed: u64,
    /// The split it was drawn for.
    pub split: Split,
    /// `approach-grab`, `approach-then-leave` or `pass-by`.
    pub kind: String,
    /// Cups on the table.
    pub cups: usize,
    /// The cup the human walks to (approach kinds) or `null`.
    pub target: Option<String>,
    /// Track id of that cup.
    pub target_track: Option<u32>,
    /// Start point (m).
    pub start: [f64; 2],
    /// Walking speed toward the table (m/s).
    pub speed: f64,
    /// Episode length (s).
    pub seconds: f64,
}

/// The scenario of episode `seed` in `split`, and its description.
pub fn variation(seed: u64, split: Split) -> (Scenario, Variation) {
    let mut rng = SplitMix64::new(seed ^ 0x5eed_da7a);
    let two_cups = rng.uniform(0.0, 1.0) < 0.5;
    let mut objects = vec![ObjectPlacement {
        name: "bottle".into(),
        kind: ObjectKind::SolidBottle,
        at: [0.42, 0.0],
        jitter: [0.02, 0.02],
        liquid: 0,
    }];
    let cup = |name: &str, y: f64| ObjectPlacement {
        name: name.into(),
        kind: ObjectKind::Cup,
        at: [0.6, y],
        jitter: [0.03, 0.03],
        liquid: 0,
    };
    if two_cups {
        objects.push(cup("cup#1", -0.25));
        objects.push(cup("cup#2", 0.25));
    } else {
        objects.push(cup("cup#1", -0.15));
    }
    let kind_draw = rng.uniform(0.0, 1.0);
    let kind = if kind_draw < 0.45 {
        "approach-grab"
    } else if kind_draw < 0.7 {
        "approach-then-leave"
    } else {
        "pass-by"
    };
    let (speeds, ys) = match split {
        Split::Train => (TRAIN_APPROACH_SPEEDS, TRAIN_START_Y),
        Split::HeldOut => (HELD_OUT_APPROACH_SPEEDS, HELD_OUT_START_Y),
    };
    let side = if rng.uniform(0.0, 1.0) < 0.5 {
        -1.0
    } else {
        1.0
    };
    let start_x = rng.uniform(3.0, 4.2);
    let start_y = side * ys.draw(&mut rng);
    let exit = [rng.uniform(3.2, 4.2), -side * rng.uniform(1.2, 2.2)];
    let exit_speed = rng.uniform(0.4, 0.6);
    let (target, target_track) = if kind == "pass-by" {
        (None, None)
    } else if two_cups && rng.uniform(0.0, 1.0) < 0.5 {
        (Some("cup#2".to_owned()), Some(3))
    } else {
        (Some("cup#1".to_owned()), Some(2))
    };
    let (script, start, speed, seconds) = match target.clone() {
        Some(object) => {
            let speed = speeds.draw(&mut rng);
            let wait = rng.uniform(1.0, 4.0);
            let to_table = ((start_x - 1.1).powi(2) + start_y.powi(2)).sqrt() / speed;
            let mut script = vec![HumanAction::Approach {
                object: object.clone(),
                distance: 0.5,
                speed,
                side: hoi_sim::human::ApproachSide::Front,
            }];
            if kind == "approach-grab" {
                script.push(HumanAction::Reach {
                    object: object.clone(),
                });
                script.push(HumanAction::Grab { object });
                script.push(HumanAction::Wait { seconds: wait });
                script.push(HumanAction::Retract);
            } else {
                script.push(HumanAction::Wait { seconds: wait });
            }
            script.push(HumanAction::WalkTo {
                x: exit[0],
                y: exit[1],
                speed: exit_speed,
            });
            let seconds = (to_table + wait + 12.0).min(40.0).ceil();
            (script, [start_x, start_y], speed, seconds)
        }
        None => {
            let x = rng.uniform(1.3, 2.2);
            let speed = speeds.draw(&mut rng) + 0.2;
            let script = vec![HumanAction::WalkTo {
                x,
                y: -side * 3.0,
                speed,
            }];
            let seconds = (6.0 / speed).ceil();
            (script, [x, side * 3.0], speed, seconds)
        }
    };
    let scenario = Scenario {
        name: format!("{kind}-{seed}"),
        family: None,
        duration_s: seconds,
        table_top_z: 0.2,
        objects,
        humans: vec![HumanScript {
            id: 1,
            start,
            script,
        }],
        expect: None,
    };
    let description = Variation {
        file: format!("episode-{seed:06}.jsonl"),
        seed,
        split,
        kind: kind.to_owned(),
        cups: if two_cups { 2 } else { 1 },
        target,
        target_track,
        start,
        speed,
        seconds,
    };
    (scenario, description)
}

/// Writes the data set of `args` (`--generate`).
fn generate(dir: &Path, args: &Args) -> miette::Result<ExitCode> {
    std::fs::create_dir_all(dir).map_err(|e| miette!("cannot create `{}`: {e}", dir.display()))?;
    let signals = crate::signals::StopSignals::listen(crate::signals::SecondSignal::Hurry)
        .map_err(|e| miette!("cannot listen for SIGINT/SIGTERM: {e}"))?;
    let mut listed = Vec::with_capacity(args.episodes);
    let mut stopped = None;
    for i in 0..args.episodes {
        let seed = args.seed + i as u64;
        let (scenario, description) = variation(seed, args.split);
        let mut world = hoi_episode::sim::build_world(&scenario, seed)
            .map_err(|e| miette!("episode {seed}: cannot build the scene: {e}"))?;
        let path = dir.join(&description.file);
        let file =
            File::create(&path).map_err(|e| miette!("cannot create `{}`: {e}", path.display()))?;
        let mut out = BufWriter::new(file);
        let recorded = record_frames(&mut world, scenario.duration_s, GENERATED_FPS, &mut out)
            .map_err(|e| match e {
                RecordError::Encode(frame, e) => miette!("episode {seed} frame {frame}: {e}"),
                RecordError::Write(e) => miette!("cannot write `{}`: {e}", path.display()),
            })?;
        out.flush().into_diagnostic()?;
        drop(out);
        if let Some(signal) = recorded.stopped {
            // A cut-off episode is not data: remove it.
            std::fs::remove_file(&path)
                .map_err(|e| miette!("cannot remove the partial `{}`: {e}", path.display()))?;
            stopped = Some(signal);
            break;
        }
        eprintln!(
            "[{}/{}] {} {} ({} frames, {} labels)",
            i + 1,
            args.episodes,
            description.file,
            description.kind,
            recorded.frames,
            recorded.labels
        );
        listed.push(description);
    }
    drop(signals);
    let manifest = serde_json::to_string_pretty(&listed).into_diagnostic()?;
    std::fs::write(dir.join("episodes.json"), manifest).into_diagnostic()?;
    println!(
        "{}",
        serde_json::json!({
            "generated": listed.len(),
            "dir": dir.display().to_string(),
            "split": args.split,
            "partial": stopped.is_some(),
            "stopped_by": stopped.map(hoi_episode::run_loop::StopSignal::name),
        })
    );
    if let Some(signal) = stopped {
        crate::signals::eprint_stopped(
            signal,
            &format!(
                "{} of {} episodes generated (episodes.json lists them)",
                listed.len(),
                args.episodes
            ),
        );
        return Ok(ExitCode::from(signal.exit_code()));
    }
    Ok(ExitCode::SUCCESS)
}

/// Writes the closed-loop data set of `args` (`--generate DIR --families …`).
fn generate_families(dir: &Path, args: &Args, app: &crate::App) -> miette::Result<ExitCode> {
    let registry = app.registry().map_err(|e| miette!("{e}"))?;
    let setup = crate::commands::train_families::ClosedLoop {
        tree: args.tree.clone(),
        skills: args.skills.clone(),
        jobs: args.jobs,
    };
    let listed = crate::commands::train_families::generate(
        dir,
        &args.families,
        args.episodes,
        args.seed,
        &setup,
        registry,
    )?;
    let manifest = serde_json::to_string_pretty(&listed).into_diagnostic()?;
    std::fs::write(dir.join("episodes.json"), manifest).into_diagnostic()?;
    println!(
        "{}",
        serde_json::json!({
            "generated": listed.len(),
            "dir": dir.display().to_string(),
            "families": args.families,
            "seed": args.seed,
            "pours": listed.iter().map(|e| e.pours).sum::<usize>(),
        })
    );
    Ok(ExitCode::SUCCESS)
}

/// Runs `hoi-bt train`.
pub fn run(args: Args, app: &crate::App) -> miette::Result<ExitCode> {
    if let Some(dir) = args.generate.clone() {
        if !args.families.is_empty() {
            return generate_families(&dir, &args, app);
        }
        return generate(&dir, &args);
    }
    match (args.data.as_slice(), &args.out) {
        ([_, ..], Some(out)) => train_model(&args.data, out, &args),
        _ => Err(miette!("give --generate DIR, or --data DIR and --out FILE")),
    }
}

/// Training settings (with `--data`).
#[derive(Debug, Clone, clap::Args)]
pub struct TrainSettings {
    /// The model preset: `small` (trained here), `tiny` (tests) or `paper`.
    #[arg(long, default_value = "small")]
    pub config: String,
    /// Epochs of stage 1 (backbone + τ = 0 head).
    #[arg(long, value_name = "N", default_value_t = 24)]
    pub detection_epochs: usize,
    /// Epochs of stage 2 (τ > 0 heads, backbone frozen).
    #[arg(long, value_name = "N", default_value_t = 12)]
    pub anticipation_epochs: usize,
    /// Epochs of stage 3: everything (backbone and all heads) fine-tuned on every horizon at a
    /// tenth of the schedule's decaying part (0: the paper's two stages only).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub fine_tune_epochs: usize,
    /// Windows per epoch (drawn by the change-focused sampler).
    #[arg(long, value_name = "N", default_value_t = 1024)]
    pub epoch_size: usize,
    /// Windows per batch.
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub batch_size: usize,
    /// Peak learning rate of ST-Gaze's schedule (ST-Gaze: 1e-4).
    #[arg(long, value_name = "LR", default_value_t = 1e-4)]
    pub peak_lr: f64,
    /// Global gradient-norm clipping threshold (ST-Gaze: 0.01).
    #[arg(long, value_name = "NORM", default_value_t = 0.01)]
    pub clip_norm: f64,
    /// Start from these weights (same config; their synthetic encoder and class table are
    /// kept) instead of a seeded draw: a warm start that fine-tunes them on `--data`.
    #[arg(long, value_name = "WEIGHTS")]
    pub init: Option<PathBuf>,
}

/// One line per data folder for the weights' metadata: its episodes, by family (closed-loop
/// sets) or kind, and their seeds, from the folder's `episodes.json` when it has one.
fn data_recipe(dirs: &[PathBuf]) -> String {
    let mut lines = Vec::new();
    for dir in dirs {
        let listed: Vec<serde_json::Value> = std::fs::read_to_string(dir.join("episodes.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
        let mut counts: Vec<(String, usize)> = Vec::new();
        let mut seeds = (u64::MAX, 0u64);
        for e in &listed {
            let name = e["family"]
                .as_str()
                .or_else(|| e["kind"].as_str())
                .unwrap_or("?")
                .to_owned();
            match counts.iter_mut().find(|(n, _)| *n == name) {
                Some((_, c)) => *c += 1,
                None => counts.push((name, 1)),
            }
            if let Some(seed) = e["seed"].as_u64() {
                seeds = (seeds.0.min(seed), seeds.1.max(seed));
            }
        }
        let what = counts
            .iter()
            .map(|(n, c)| format!("{n} x{c}"))
            .collect::<Vec<_>>()
            .join(", ");
        let split = listed
            .first()
            .and_then(|e| e["split"].as_str())
            .map(|s| format!(" split {s}"))
            .unwrap_or_default();
        lines.push(format!(
            "{}: {} episodes ({what}; seeds {}-{}{split})",
            dir.display(),
            listed.len(),
            seeds.0.min(seeds.1),
            seeds.1
        ));
    }
    lines.join("; ")
}

/// Trains on `--data` and writes `--out`.
fn train_model(data: &[PathBuf], out: &Path, args: &Args) -> miette::Result<ExitCode> {
    use hoi_perception::model::dataset::{all_windows, read_episodes};
    use hoi_perception::model::trainer::{TrainOptions, train};
    use hoi_perception::model::weights::{ModelSetup, load_cpu, save};

    let s = &args.settings;
    let started = std::time::Instant::now();
    // The trainer runs to its end once started: a stop signal ends the process between two
    // batches (the weights are written only at the end, so nothing is half-written).
    let signals = crate::signals::StopSignals::listen(crate::signals::SecondSignal::Exit)
        .map_err(|e| miette!("cannot listen for SIGINT/SIGTERM: {e}"))?;
    let mut episodes = Vec::new();
    for dir in data {
        episodes.extend(read_episodes(dir).map_err(|e| miette!("{e}"))?);
    }
    let data_list = data
        .iter()
        .map(|d| d.display().to_string())
        .collect::<Vec<_>>()
        .join(",");
    let windows = all_windows(&episodes, 1);
    if windows.is_empty() {
        return Err(miette!(
            "{data_list}: no window with 5 s of history and a pair in view"
        ));
    }
    let setup = match &s.init {
        Some(init) => {
            let loaded = load_cpu(init).map_err(|e| miette!("{}: {e}", init.display()))?;
            if loaded.setup.config_name != s.config {
                return Err(miette!(
                    help = "give --config of the --init weights",
                    "--init {} holds the `{}` config, not `{}`",
                    init.display(),
                    loaded.setup.config_name,
                    s.config
                ));
            }
            loaded.setup
        }
        None => ModelSetup::seeded(&s.config, args.seed).map_err(|e| miette!("{e}"))?,
    };
    let options = TrainOptions {
        detection_epochs: s.detection_epochs,
        anticipation_epochs: s.anticipation_epochs,
        fine_tune_epochs: s.fine_tune_epochs,
        epoch_size: s.epoch_size,
        batch_size: s.batch_size,
        peak_learning_rate: s.peak_lr,
        weight_decay: 1e-2,
        clip_norm: s.clip_norm,
        seed: args.seed,
        init: s.init.clone(),
    };
    eprintln!(
        "training `{}` ({} parameters) on {} episodes, {} windows ({} changing)",
        s.config,
        setup.config.parameter_count(),
        episodes.len(),
        windows.len(),
        windows.iter().filter(|w| w.changes).count()
    );
    let mut running = None::<f32>;
    let progress = crate::progress::Progress::stepping("train");
    let trained = train(&setup, &episodes, &windows, &options, |p| {
        if let Some(signal) = crate::signals::received() {
            progress.clear();
            crate::signals::eprint_stopped(
                signal,
                &format!(
                    "training at stage {} epoch {} batch {}/{}; no weights written to `{}`",
                    p.stage,
                    p.epoch,
                    p.batch + 1,
                    p.batches,
                    out.display()
                ),
            );
            std::process::exit(i32::from(signal.exit_code()));
        }
        let avg = running.map_or(p.loss, |r| 0.95 * r + 0.05 * p.loss);
        running = Some(avg);
        let numbers = format!(
            "lr {:.2e} loss {:.5} (avg {:.5}) |g| {:.3} {:>5.0} s",
            p.learning_rate,
            p.loss,
            avg,
            p.grad_norm,
            started.elapsed().as_secs_f64()
        );
        let at = format!("stage {} epoch {:>2}", p.stage, p.epoch);
        progress.set(
            (p.batch + 1) as u64,
            p.batches as u64,
            at.clone(),
            numbers.clone(),
        );
        if p.batch + 1 == p.batches {
            progress.println(&format!("{at} batch {}/{} {numbers}", p.batches, p.batches));
        }
    })
    .map_err(|e| miette!("training failed: {e}"))?;
    progress.clear();
    let command = format!(
        "hoi-bt train --data {} --config {} --out {} --seed {} --detection-epochs {} --anticipation-epochs {} --fine-tune-epochs {} --epoch-size {} --batch-size {} --peak-lr {} --clip-norm {}{}",
        data_list,
        s.config,
        out.display(),
        args.seed,
        s.detection_epochs,
        s.anticipation_epochs,
        s.fine_tune_epochs,
        s.epoch_size,
        s.batch_size,
        s.peak_lr,
        s.clip_norm,
        s.init
            .as_ref()
            .map(|p| format!(" --init {}", p.display()))
            .unwrap_or_default()
    );
    let seconds = started.elapsed().as_secs_f64();
    let losses: Vec<String> = trained
        .epoch_losses
        .iter()
        .map(|(stage, l)| format!("{stage}:{l:.5}"))
        .collect();
    save(
        out,
        &trained.varmap,
        &setup,
        &[
            ("command", command.clone()),
            ("seed", args.seed.to_string()),
            ("episodes", episodes.len().to_string()),
            ("windows", windows.len().to_string()),
            ("train_seconds", format!("{seconds:.0}")),
            ("epoch_losses", losses.join(",")),
            ("data", data_recipe(data)),
            (
                "init",
                s.init
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .unwrap_or_default(),
            ),
        ],
    )
    .map_err(|e| miette!("cannot write `{}`: {e}", out.display()))?;
    println!(
        "{}",
        serde_json::json!({
            "out": out.display().to_string(),
            "command": command,
            "config": s.config,
            "parameters": setup.config.parameter_count(),
            "episodes": episodes.len(),
            "windows": windows.len(),
            "seconds": seconds,
            "epoch_losses": trained.epoch_losses.iter().map(|(s, l)| serde_json::json!([s, l])).collect::<Vec<_>>(),
        })
    );
    // A signal while the weights were written: they are complete; the status still says it.
    drop(signals);
    if let Some(signal) = crate::signals::received() {
        crate::signals::eprint_stopped(signal, "after the weights were written");
        return Ok(ExitCode::from(signal.exit_code()));
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_out_speeds_and_starts_never_fall_in_the_training_bands() {
        let inside = |band: Band, x: f64| band.0.iter().any(|(a, b)| x >= *a && x <= *b);
        for seed in 0..200 {
            let (_, train) = variation(seed, Split::Train);
            let (_, held) = variation(100_000 + seed, Split::HeldOut);
            if train.kind != "pass-by" {
                assert!(inside(TRAIN_APPROACH_SPEEDS, train.speed), "{train:?}");
                assert!(inside(TRAIN_START_Y, train.start[1].abs()), "{train:?}");
            }
            if held.kind != "pass-by" {
                assert!(!inside(TRAIN_APPROACH_SPEEDS, held.speed), "{held:?}");
                assert!(!inside(TRAIN_START_Y, held.start[1].abs()), "{held:?}");
                assert!(held.target_track.is_some());
            }
        }
    }

    #[test]
    fn a_variation_is_a_function_of_its_seed_and_names_its_target_cup() {
        let (a, da) = variation(7, Split::Train);
        let (b, db) = variation(7, Split::Train);
        assert_eq!(a, b);
        assert_eq!(da, db);
        let (_, other) = variation(8, Split::Train);
        assert_ne!(da, other);
        for seed in 0..50 {
            let (scenario, d) = variation(seed, Split::Train);
            if let Some(target) = &d.target {
                let index = scenario.objects.iter().position(|o| &o.name == target);
                // Track ids are object indices + 1.
                assert_eq!(index.map(|i| i as u32 + 1), d.target_track);
            }
        }
    }
}
