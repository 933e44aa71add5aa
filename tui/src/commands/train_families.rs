//! `hoi-bt train --generate DIR --families F1,F2,… --episodes N --seed S`: a data set of
//! **closed-loop** episodes drawn from the scene families (`hoi_sim::families`, docs/scenarios.md).
//!
//! Episode `i` is a scene of family `families[i % families.len()]` drawn from seed `S + i`
//! (so every family gets the same number of episodes, and an episode is a function of its
//! family and seed). The scene runs as `hoi-bt run TREE --headless --perception sim-oracle`
//! runs it (the tree over the simulated arm, `serve_forever` where the family has several
//! people, the liquid in the bottle), and the camera is recorded at 2 frames per second in
//! `hoi-bt sim --record`'s format. Closed loop because in a real run the arm moves: it carries
//! the bottle, holds it beside a person's cup and pours, and people wait on it — a record with
//! the arm idle at home never shows the model the bottle moving next to a held cup, nor the
//! timing of people who wait to be served. The oracle drives the tree (its decisions are the
//! ones the model must learn to make); the labels are the simulator's ground truth.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use bt_engine::{Registry, SimClock, Tree, TreeSet, Value};
use hoi_episode::run_loop::{End, Gate};
use hoi_episode::{
    EpisodeBuilder, EpisodeConfig, PerceptionSpec, RunConfig, SimEpisode, WorldStepper,
};
use hoi_sim::camera::PinholeCamera;
use hoi_sim::labels::FrameRecord;
use hoi_sim::scenario::{ObjectKind, Scenario};
use miette::miette;
use serde::Serialize;

use super::train::GENERATED_FPS;

/// The tree's tick (as `hoi-bt run`'s default); a whole number of ticks per recorded frame.
const TICK: Duration = Duration::from_millis(20);

/// One closed-loop episode as `episodes.json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FamilyEpisode {
    /// The record file, relative to the data folder.
    pub file: String,
    /// The scene family it was drawn from.
    pub family: String,
    /// The seed of the scene and of the simulator.
    pub seed: u64,
    /// `closed-loop`: the tree ran over the oracle while it was recorded.
    pub kind: String,
    /// Cups on the table.
    pub cups: usize,
    /// The first cup that must be served (the anticipation lead of `hoi-bt eval` is measured
    /// toward it), or `null` where nobody waits on a cup.
    pub target: Option<String>,
    /// Track id of that cup.
    pub target_track: Option<u32>,
    /// The cups that must be served.
    pub served: Vec<String>,
    /// Pours the robot made (closed-loop, over the oracle).
    pub pours: usize,
    /// Scene length (s).
    pub seconds: f64,
    /// Frames recorded.
    pub frames: u64,
}

/// What a closed-loop generation needs besides the families.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    /// The behaviour tree that runs the robot.
    pub tree: PathBuf,
    /// Where the skills are.
    pub skills: PathBuf,
    /// Parallel episodes.
    pub jobs: usize,
}

/// The world stepper that records: the simulator's episode, with a camera frame and its
/// labels written every `1 / GENERATED_FPS` s of simulated time.
struct FrameRecorder {
    episode: SimEpisode,
    camera: PinholeCamera,
    out: BufWriter<File>,
    ticks_per_frame: u64,
    frames: u64,
    error: Option<String>,
}

impl FrameRecorder {
    /// Writes the frame of the world's current tick when it falls on a frame.
    fn record(&mut self) {
        if self.error.is_some() {
            return;
        }
        let w = self.episode.world();
        if w.tick() % self.ticks_per_frame != 0 || w.tick() / self.ticks_per_frame < self.frames {
            return;
        }
        let record = FrameRecord {
            frame: self.frames,
            observation: w.observe(&self.camera),
            labels: w.labels(),
        };
        drop(w);
        match record.to_json_line() {
            Ok(line) => {
                if let Err(e) = writeln!(self.out, "{line}") {
                    self.error = Some(e.to_string());
                }
            }
            Err(e) => self.error = Some(format!("frame {}: {e}", self.frames)),
        }
        self.frames += 1;
    }
}

impl WorldStepper for FrameRecorder {
    fn before_tick(&mut self, tree: &mut Tree) -> Gate {
        if self.frames == 0 {
            self.record();
        }
        self.episode.before_tick(tree)
    }

    fn advance(&mut self, tree: &mut Tree, clock: &SimClock, dt: Duration) {
        self.episode.advance(tree, clock, dt);
        self.record();
    }

    fn on_end(&mut self, tree: &mut Tree, clock: &SimClock, end: &End) {
        self.episode.on_end(tree, clock, end);
    }

    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any> {
        self
    }
}

/// Runs scene `scenario` of `family` closed-loop and records it to `path`.
fn record_episode(
    registry: &Arc<Registry>,
    tree: &TreeSet,
    setup: &ClosedLoop,
    family: &hoi_sim::families::Family,
    scenario: Scenario,
    seed: u64,
    path: &Path,
) -> Result<(u64, usize), String> {
    let duration = Duration::from_secs_f64(scenario.duration_s);
    let mut config = EpisodeConfig::new(scenario);
    config.seed = seed;
    config.perception = PerceptionSpec::SimOracle;
    config.skills = setup.skills.clone();
    let episode = SimEpisode::new(&config).map_err(|e| e.to_string())?;
    let file =
        File::create(path).map_err(|e| format!("cannot create `{}`: {e}", path.display()))?;
    let ticks_per_frame = ((1.0 / GENERATED_FPS) / hoi_sim::SIM_DT).round() as u64;
    let mut builder = EpisodeBuilder::new(
        Arc::clone(registry),
        tree.clone(),
        RunConfig::headless(TICK, Some(duration)),
    )
    .sim(episode, setup.skills.clone());
    if family.serve_forever {
        builder = builder.entry("serve_forever", Value::Bool(true));
    }
    let mut run_loop = builder
        .build_wrapped(|episode, _| {
            Box::new(FrameRecorder {
                episode,
                camera: PinholeCamera::default_view(),
                out: BufWriter::new(file),
                ticks_per_frame,
                frames: 0,
                error: None,
            })
        })
        .map_err(|d| format!("the tree does not build: {d}"))?;
    run_loop.run(&mut |_, _| {});
    let mut recorder = run_loop
        .take_world()
        .and_then(|w| w.into_any().downcast::<FrameRecorder>().ok())
        .ok_or("the episode's world stepper went missing")?;
    if let Some(e) = recorder.error.take() {
        return Err(format!("cannot write `{}`: {e}", path.display()));
    }
    recorder
        .out
        .flush()
        .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    let pours = recorder.episode.report().pour_starts_s.len();
    Ok((recorder.frames, pours))
}

/// Writes `episodes` closed-loop episodes of `families` from seed `seed` to `dir`.
pub fn generate(
    dir: &Path,
    families: &[String],
    episodes: usize,
    seed: u64,
    setup: &ClosedLoop,
    registry: Arc<Registry>,
) -> miette::Result<Vec<FamilyEpisode>> {
    let known: Vec<&'static hoi_sim::families::Family> = families
        .iter()
        .map(|name| {
            hoi_sim::families::family(name).ok_or_else(|| {
                miette!(
                    help = "`hoi-bt scenario list` prints the families",
                    "--families: unknown scene family `{name}`"
                )
            })
        })
        .collect::<miette::Result<_>>()?;
    if known.is_empty() {
        return Err(miette!("--families needs at least one family"));
    }
    let tree = bt_engine::format::load_file(&setup.tree).map_err(|d| {
        crate::diagnostics::eprint_diagnostics(&d);
        miette!("{}: the tree does not load", setup.tree.display())
    })?;
    std::fs::create_dir_all(dir).map_err(|e| miette!("cannot create `{}`: {e}", dir.display()))?;
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Vec<Vec<(usize, Result<FamilyEpisode, String>)>> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..setup.jobs.max(1))
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= episodes {
                            break;
                        }
                        let family = known[i % known.len()];
                        let episode_seed = seed + i as u64;
                        let result = one(dir, &registry, &tree, setup, family, episode_seed);
                        let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                        match &result {
                            Ok(e) => eprintln!(
                                "[{n}/{episodes}] {} {} seed {} ({} frames, {} pours)",
                                e.file, e.family, e.seed, e.frames, e.pours
                            ),
                            Err(e) => eprintln!(
                                "[{n}/{episodes}] {} seed {episode_seed}: {e}",
                                family.name
                            ),
                        }
                        mine.push((i, result));
                    }
                    mine
                })
            })
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().unwrap_or_default())
            .collect()
    });
    let mut all: Vec<(usize, Result<FamilyEpisode, String>)> =
        results.into_iter().flatten().collect();
    all.sort_by_key(|(i, _)| *i);
    if all.len() != episodes {
        return Err(miette!("a generating thread failed"));
    }
    all.into_iter()
        .map(|(_, r)| r.map_err(|e| miette!("{e}")))
        .collect()
}

/// Draws, runs and records one episode.
fn one(
    dir: &Path,
    registry: &Arc<Registry>,
    tree: &TreeSet,
    setup: &ClosedLoop,
    family: &'static hoi_sim::families::Family,
    seed: u64,
) -> Result<FamilyEpisode, String> {
    let scenario =
        hoi_sim::families::generate(family.name, seed, None).map_err(|e| e.to_string())?;
    let expect = scenario.expectation();
    let cups = scenario
        .objects
        .iter()
        .filter(|o| o.kind == ObjectKind::Cup)
        .count();
    let target = expect.served.first().cloned();
    // Track ids are object indices + 1 (`SimWorld::observe`).
    let target_track = target.as_ref().and_then(|t| {
        scenario
            .objects
            .iter()
            .position(|o| &o.name == t)
            .map(|i| i as u32 + 1)
    });
    let seconds = scenario.duration_s;
    let file = format!("episode-{}-{seed:06}.jsonl", family.name);
    let (frames, pours) = record_episode(
        registry,
        tree,
        setup,
        family,
        scenario,
        seed,
        &dir.join(&file),
    )?;
    Ok(FamilyEpisode {
        file,
        family: family.name.to_owned(),
        seed,
        kind: "closed-loop".to_owned(),
        cups,
        target,
        target_track,
        served: expect.served,
        pours,
        seconds,
        frames,
    })
}
