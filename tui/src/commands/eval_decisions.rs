//! `hoi-bt eval --decisions`: the decision score. Per scene family, over `--episodes N`
//! generated scenes (seeds `--seed`, `--seed + 1`, …), the fraction of episodes in which the
//! robot did the right thing (docs/scenarios.md, "The decision score"): the tree
//! (`trees/pour.xml`, with `serve_forever` where the family has several people) runs headless
//! over each scene with the given perception, and the episode's report is scored against the
//! scene's `expect:` block. Prints a Markdown table (per family and overall) on stdout, each
//! episode's line on stderr as it ends, and with `--json FILE` every number as one JSON object
//! (rewritten after every episode, so a stopped run keeps what it did).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};

use bt_engine::{Registry, TreeSet, Value};
use hoi_episode::builder::take_sim_report;
use hoi_episode::scenario::with_liquid;
use hoi_episode::{End, SimEpisode};
use hoi_episode::{EpisodeBuilder, EpisodeConfig, EpisodeReport, PerceptionSpec, RunConfig};
use hoi_sim::families::{FAMILIES, family, generate};
use hoi_sim::names::instance_names;
use hoi_sim::scenario::Scenario;
use miette::miette;
use serde::Serialize;

use crate::app::App;

/// Simulated time between ticks, as `hoi-bt run` ticks.
const TICK: Duration = Duration::from_millis(20);

/// The flags of `hoi-bt eval --decisions`.
#[derive(Debug, Clone, clap::Args)]
pub struct DecisionArgs {
    /// Score the robot's decisions over generated scenes of each family (docs/scenarios.md).
    #[arg(long)]
    pub decisions: bool,
    /// `--decisions`: the families, comma-separated (`hoi-bt scenario list`); default all.
    #[arg(long, value_name = "F1,F2,…", value_delimiter = ',')]
    pub families: Vec<String>,
    /// `--decisions`: scenes per family.
    #[arg(long, value_name = "N", default_value_t = 10)]
    pub episodes: u64,
    /// `--decisions`: the first seed; scene k of a family is drawn and run with seed + k.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// `--decisions`: the perception source, as `hoi-bt run --perception` (default: `sim-model`
    /// when models/hoi4abot-sim.safetensors is present, else `sim-oracle`).
    #[arg(long, value_name = "SOURCE")]
    pub perception: Option<PerceptionSpec>,
    /// `--decisions`: the tree to run.
    #[arg(long, value_name = "FILE", default_value = "trees/pour.xml")]
    pub tree: PathBuf,
    /// `--decisions`: directory of the skills.
    #[arg(long, value_name = "DIR", default_value = "skills")]
    pub skills: PathBuf,
    /// `--decisions`: liquid balls in the bottle instead of the scene's 400 (faster; the
    /// humans' `wait_until_filled` counts scale with it).
    #[arg(long, value_name = "N")]
    pub particles: Option<usize>,
    /// `--decisions`: also write every number (per family, per episode) as one JSON object.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// `--decisions`: exit 1 when a family's fraction of correct episodes is below this.
    #[arg(long, value_name = "FRACTION")]
    pub min_correct: Option<f64>,
}

/// One episode, scored.
#[derive(Debug, Clone, Serialize)]
pub struct EpisodeScore {
    /// The family.
    pub family: String,
    /// The seed of the scene and of the episode.
    pub seed: u64,
    /// The robot did the right thing (every item below as it must be).
    pub correct: bool,
    /// Pours the scene asks for (one per human who takes a cup and waits on it).
    pub pours_expected: usize,
    /// Times the serve node (`pour`) started.
    pub pours: usize,
    /// Cups that had to be served.
    pub cups_to_serve: usize,
    /// Of those, the cups with particles in them that the tree lists as served.
    pub cups_served: usize,
    /// Cups nobody waited on that got particles.
    pub wrong_cups: usize,
    /// Pours beyond the requests (in a scene where nobody waits on a cup: every pour).
    pub unrequested_pours: usize,
    /// The robot took the bottle although nobody came `next_to` a cup (ground truth).
    pub unneeded_grab: bool,
    /// At the end the bottle is not back where it stood (still held, moved or tilted).
    pub bottle_not_home: bool,
    /// The bottle hit a cup.
    pub cup_hit: bool,
    /// The pour passed the robotics notes' section 5 rule (`None`: no pour was asked for).
    pub section5: Option<bool>,
    /// Serving time of each served human (s).
    pub serving_times_s: Vec<f64>,
    /// Why not correct (empty when correct).
    pub reasons: Vec<String>,
    /// Wall-clock seconds the episode took.
    pub wall_s: f64,
}

/// One family's numbers.
#[derive(Debug, Clone, Serialize)]
pub struct FamilyScore {
    /// The family (`overall` for all together).
    pub family: String,
    /// Episodes run.
    pub episodes: usize,
    /// Episodes where the robot did the right thing.
    pub correct: usize,
    /// `correct / episodes`.
    pub fraction_correct: f64,
    /// Cups served of the cups to serve.
    pub cups_served: usize,
    /// Cups to serve.
    pub cups_to_serve: usize,
    /// Cups that got particles though nobody waited on them.
    pub wrong_cups: usize,
    /// Pours beyond the requests.
    pub unrequested_pours: usize,
    /// Episodes with a grab although nobody came next to a cup.
    pub unneeded_grabs: usize,
    /// Episodes ending with the bottle not back home.
    pub bottle_not_home: usize,
    /// Episodes where the bottle hit a cup.
    pub cup_hits: usize,
    /// Episodes that asked for a pour and passed the section 5 rule / that asked for one.
    pub section5: (usize, usize),
    /// Mean serving time of the served humans (s).
    pub serving_time_mean_s: Option<f64>,
}

/// What `--json` writes.
#[derive(Debug, Serialize)]
struct Report {
    command: String,
    perception: String,
    tree: String,
    seed: u64,
    episodes_per_family: u64,
    particles: Option<usize>,
    families: Vec<FamilyScore>,
    overall: FamilyScore,
    episodes: Vec<EpisodeScore>,
}

/// Runs `hoi-bt eval --decisions`.
pub fn run(args: &DecisionArgs, app: &App) -> miette::Result<ExitCode> {
    let families: Vec<&'static str> = if args.families.is_empty() {
        FAMILIES.iter().map(|f| f.name).collect()
    } else {
        args.families
            .iter()
            .map(|name| {
                family(name.trim()).map(|f| f.name).ok_or_else(|| {
                    miette!(
                        help = format!("the families are {}", FAMILIES.map(|f| f.name).join(", ")),
                        "--families: unknown scene family `{name}`"
                    )
                })
            })
            .collect::<miette::Result<_>>()?
    };
    if args.episodes == 0 {
        return Err(miette!("--episodes must be at least 1"));
    }
    if let Some(m) = args.min_correct
        && !(0.0..=1.0).contains(&m)
    {
        return Err(miette!(
            help = "write a fraction, e.g. --min-correct 0.95",
            "--min-correct {m} is not in [0, 1]"
        ));
    }
    let perception = match &args.perception {
        Some(p) => p.clone(),
        None => {
            let (spec, line) = PerceptionSpec::default_source();
            eprintln!("hoi-bt: {line}");
            spec
        }
    };
    let registry = app.registry().map_err(|e| miette!("{e}"))?;
    let set = bt_engine::format::load_file(&args.tree).map_err(|d| {
        crate::diagnostics::eprint_diagnostics(&d);
        miette!("{}: the tree does not load", args.tree.display())
    })?;
    // The output is checked writable before the first episode, not found unwritable after
    // the last.
    if let Some(p) = &args.json {
        std::fs::File::create(p).map_err(|e| {
            miette!(
                help = "give a path in an existing, writable directory",
                "cannot write `{}`: {e}",
                p.display()
            )
        })?;
    }
    let per_family = |scores: &[EpisodeScore]| -> Vec<FamilyScore> {
        families
            .iter()
            .map(|f| aggregate(f, scores.iter().filter(|s| s.family == *f)))
            .collect()
    };
    let mut scores = Vec::new();
    for name in &families {
        for k in 0..args.episodes {
            let seed = args.seed + k;
            let score = run_episode(args, &registry, &set, &perception, name, seed)?;
            eprintln!(
                "{name} seed {seed}: {} ({:.1} s){}",
                if score.correct { "correct" } else { "wrong" },
                score.wall_s,
                if score.reasons.is_empty() {
                    String::new()
                } else {
                    format!(": {}", score.reasons.join("; "))
                }
            );
            scores.push(score);
            // Rewritten after every episode: a long run that is stopped keeps what it did.
            if let Some(p) = &args.json {
                let report = Report {
                    command: std::env::args().collect::<Vec<_>>().join(" "),
                    perception: perception_name(&perception),
                    tree: args.tree.display().to_string(),
                    seed: args.seed,
                    episodes_per_family: args.episodes,
                    particles: args.particles,
                    families: per_family(&scores),
                    overall: aggregate("overall", scores.iter()),
                    episodes: scores.clone(),
                };
                let text = serde_json::to_string_pretty(&report)
                    .map_err(|e| miette!("cannot encode the report: {e}"))?;
                std::fs::write(p, text + "\n")
                    .map_err(|e| miette!("cannot write `{}`: {e}", p.display()))?;
            }
        }
    }
    let per_family = per_family(&scores);
    let overall = aggregate("overall", scores.iter());
    print!(
        "{}",
        markdown(
            &per_family,
            &overall,
            &scores,
            &perception_name(&perception)
        )
    );
    let below = args
        .min_correct
        .is_some_and(|m| per_family.iter().any(|f| f.fraction_correct + 1e-12 < m));
    Ok(if below {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn perception_name(p: &PerceptionSpec) -> String {
    match p.weights() {
        Some(w) => format!("sim-model:{}", w.display()),
        None => p.kind().to_string(),
    }
}

/// Draws the scene of `family` for `seed`, runs the tree over it, scores the report.
fn run_episode(
    args: &DecisionArgs,
    registry: &Arc<Registry>,
    set: &TreeSet,
    perception: &PerceptionSpec,
    family_name: &str,
    seed: u64,
) -> miette::Result<EpisodeScore> {
    let fam = family(family_name).ok_or_else(|| miette!("unknown family `{family_name}`"))?;
    let scenario = generate(family_name, seed, None).map_err(|e| miette!("{e}"))?;
    let scenario = match args.particles {
        Some(n) => with_liquid(scenario, n),
        None => scenario,
    };
    let duration = Duration::from_secs_f64(scenario.duration_s);
    let mut config = EpisodeConfig::new(scenario.clone());
    config.seed = seed;
    config.perception = perception.clone();
    config.skills = args.skills.clone();
    let episode =
        SimEpisode::new(&config).map_err(|e| miette!("{family_name} seed {seed}: {e}"))?;
    let mut builder = EpisodeBuilder::new(
        Arc::clone(registry),
        set.clone(),
        RunConfig::headless(TICK, Some(duration)),
    )
    .sim(episode, args.skills.clone());
    if fam.serve_forever {
        builder = builder.entry("serve_forever", Value::Bool(true));
    }
    let mut run_loop = builder.build().map_err(|d| {
        crate::diagnostics::eprint_diagnostics(&d);
        miette!("{}: the tree does not build", args.tree.display())
    })?;
    let wall = Instant::now();
    let end = run_loop.run(&mut |_, _| {});
    let wall_s = wall.elapsed().as_secs_f64();
    if let End::Signal(s) = &end {
        return Err(miette!("stopped by {}", s.name()));
    }
    let report = take_sim_report(&mut run_loop)
        .ok_or_else(|| miette!("{family_name} seed {seed}: the episode kept no report"))?;
    let mut score = score_episode(&scenario, &report, &end);
    score.family = family_name.to_string();
    score.seed = seed;
    score.wall_s = wall_s;
    Ok(score)
}

/// Scores one episode's report against its scene's expectation (docs/scenarios.md, "The
/// decision score").
pub fn score_episode(scenario: &Scenario, report: &EpisodeReport, end: &End) -> EpisodeScore {
    let expect = scenario.expectation();
    let names: Vec<&str> = scenario.objects.iter().map(|o| o.name.as_str()).collect();
    let instances = instance_names(&names);
    let instance = |name: &str| -> String {
        names
            .iter()
            .position(|n| *n == name)
            .and_then(|i| instances.get(i).cloned())
            .unwrap_or_else(|| name.to_string())
    };
    let particles = |cup: &str| -> usize {
        report
            .pour
            .in_cups
            .iter()
            .find(|(c, _)| c == cup)
            .map_or(0, |(_, n)| *n)
    };
    let listed = |cup: &str| {
        report
            .tree_claims
            .served
            .as_ref()
            .is_none_or(|s| s.iter().any(|c| c == cup))
    };
    let mut reasons = Vec::new();
    let pours = report.pour_starts_s.len();
    if pours != expect.pours {
        reasons.push(format!("pours {pours} of {} asked for", expect.pours));
    }
    let mut cups_served = 0;
    for cup in expect.served.iter().map(|c| instance(c)) {
        let n = particles(&cup);
        if n > 0 && listed(&cup) {
            cups_served += 1;
        } else if n == 0 {
            reasons.push(format!("{cup} not served (no particle)"));
        } else {
            reasons.push(format!(
                "{cup} has {n} particles but the tree does not list it served"
            ));
        }
    }
    let mut wrong_cups = 0;
    for cup in expect.unserved.iter().map(|c| instance(c)) {
        let n = particles(&cup);
        if n > 0 {
            wrong_cups += 1;
            reasons.push(format!("{cup} got {n} particles, nobody waited on it"));
        }
    }
    let unrequested_pours = pours.saturating_sub(expect.pours);
    let cups: Vec<String> = scenario
        .objects
        .iter()
        .filter(|o| o.kind == hoi_sim::scenario::ObjectKind::Cup)
        .map(|o| instance(&o.name))
        .collect();
    let someone_came = report
        .label_onsets
        .iter()
        .any(|(_, object, predicate, _)| predicate == "next_to" && cups.contains(object));
    let unneeded_grab = !someone_came && !report.robot_grasps.is_empty();
    if unneeded_grab {
        reasons.push("took the bottle though nobody came next to a cup".into());
    }
    let bottle_not_home = report.bottle_home == Some(false);
    if bottle_not_home {
        reasons.push(match &report.grasped_at_end {
            Some(g) => format!("still holds {g} at the end"),
            None => "the bottle is not back where it stood".into(),
        });
    }
    if report.pour.cup_hit {
        reasons.push("the bottle hit a cup".into());
    }
    if let End::NodeError(e) = end {
        reasons.push(format!("node error: {e}"));
    }
    let section5 = (expect.pours > 0).then_some(report.pour.success);
    let serving_times_s = report
        .humans
        .iter()
        .filter(|h| h.served)
        .filter_map(|h| h.serving_time_s)
        .collect();
    EpisodeScore {
        family: String::new(),
        seed: 0,
        correct: reasons.is_empty(),
        pours_expected: expect.pours,
        pours,
        cups_to_serve: expect.served.len(),
        cups_served,
        wrong_cups,
        unrequested_pours,
        unneeded_grab,
        bottle_not_home,
        cup_hit: report.pour.cup_hit,
        section5,
        serving_times_s,
        reasons,
        wall_s: 0.0,
    }
}

/// The numbers of a family (or of all) from its episodes.
fn aggregate<'a>(family: &str, scores: impl Iterator<Item = &'a EpisodeScore>) -> FamilyScore {
    let scores: Vec<&EpisodeScore> = scores.collect();
    let n = scores.len();
    let count = |f: &dyn Fn(&EpisodeScore) -> bool| scores.iter().filter(|s| f(s)).count();
    let sum = |f: &dyn Fn(&EpisodeScore) -> usize| scores.iter().map(|s| f(s)).sum::<usize>();
    let correct = count(&|s| s.correct);
    let times: Vec<f64> = scores
        .iter()
        .flat_map(|s| s.serving_times_s.iter().copied())
        .collect();
    FamilyScore {
        family: family.to_string(),
        episodes: n,
        correct,
        fraction_correct: if n == 0 {
            0.0
        } else {
            correct as f64 / n as f64
        },
        cups_served: sum(&|s| s.cups_served),
        cups_to_serve: sum(&|s| s.cups_to_serve),
        wrong_cups: sum(&|s| s.wrong_cups),
        unrequested_pours: sum(&|s| s.unrequested_pours),
        unneeded_grabs: count(&|s| s.unneeded_grab),
        bottle_not_home: count(&|s| s.bottle_not_home),
        cup_hits: count(&|s| s.cup_hit),
        section5: (
            count(&|s| s.section5 == Some(true)),
            count(&|s| s.section5.is_some()),
        ),
        serving_time_mean_s: (!times.is_empty())
            .then(|| times.iter().sum::<f64>() / times.len() as f64),
    }
}

/// The Markdown table, then the wrong episodes with their reasons.
fn markdown(
    families: &[FamilyScore],
    overall: &FamilyScore,
    episodes: &[EpisodeScore],
    perception: &str,
) -> String {
    let mut out = format!(
        "Decision score, perception `{perception}`\n\n\
         | family | correct | cups served | wrong-cup | unrequested pours | unneeded grabs | bottle not home | cup hits | §5 | serving time |\n\
         |---|---|---|---|---|---|---|---|---|---|\n"
    );
    for f in families.iter().chain(std::iter::once(overall)) {
        let name = if f.family == "overall" {
            "**overall**".to_string()
        } else {
            format!("`{}`", f.family)
        };
        out.push_str(&format!(
            "| {name} | {}/{} ({:.0} %) | {}/{} | {} | {} | {} | {} | {} | {}/{} | {} |\n",
            f.correct,
            f.episodes,
            100.0 * f.fraction_correct,
            f.cups_served,
            f.cups_to_serve,
            f.wrong_cups,
            f.unrequested_pours,
            f.unneeded_grabs,
            f.bottle_not_home,
            f.cup_hits,
            f.section5.0,
            f.section5.1,
            f.serving_time_mean_s
                .map_or_else(|| "–".to_string(), |t| format!("{t:.2} s")),
        ));
    }
    let wrong: Vec<&EpisodeScore> = episodes.iter().filter(|e| !e.correct).collect();
    if !wrong.is_empty() {
        out.push_str("\nWrong episodes:\n\n");
        for e in wrong {
            out.push_str(&format!(
                "- `{}` seed {}: {}\n",
                e.family,
                e.seed,
                e.reasons.join("; ")
            ));
        }
    }
    out
}
