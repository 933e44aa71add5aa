//! `trees/pour.xml` serving a drink end to end (issue 7's acceptance): `hoi-bt run` over the
//! simulated world, seeded, every assertion made on the run's JSON-lines trace (plus the
//! exit status). The liquid is cut to 30 balls (`--particles`) for CI time; whether the pour
//! itself lands in the cup is the skills' concern — here the behaviour is checked and the pour
//! result only reported.
#![allow(clippy::unwrap_used)] // test helpers, outside `#[test]` functions

use std::io::Write;
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use bt_engine::registry::Registry;
use clap::Parser;
use hoi_bt::commands::run::{RunOutcome, execute};
use hoi_bt::commands::{Cli, Command};
use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn path(rel: &str) -> String {
    root().join(rel).display().to_string()
}

/// One episode's trace and outcome.
struct Episode {
    events: Vec<Value>,
    outcome: RunOutcome,
}

/// Runs `hoi-bt run TREE --headless …` in-process with a trace into a temporary file; with
/// `--perception sim-oracle` unless `extra` names a source (these tests rely on the oracle's
/// behaviour, whatever the default source is).
fn episode(tree: &str, extra: &[&str]) -> Episode {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("trace.jsonl");
    let skills = path("skills");
    let tree = path(tree);
    let mut argv = vec![
        "hoi-bt",
        "run",
        tree.as_str(),
        "--headless",
        "--particles",
        "30",
        "--skills",
        skills.as_str(),
        "--trace",
        trace.to_str().unwrap(),
    ];
    if !extra.contains(&"--perception") {
        argv.extend_from_slice(&["--perception", "sim-oracle"]);
    }
    argv.extend_from_slice(extra);
    let outcome = execute(run_args(&argv), &hoi_bt::App::new()).unwrap();
    let events = std::fs::read_to_string(&trace)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    Episode { events, outcome }
}

fn run_args(argv: &[&str]) -> hoi_bt::commands::run::Args {
    let Command::Run(args) = Cli::try_parse_from(argv).unwrap().command else {
        panic!("not a run command");
    };
    args
}

impl Episode {
    fn time(e: &Value) -> f64 {
        e["time_s"].as_f64().unwrap()
    }

    /// Times the node named `name` went to `status`.
    fn status_times(&self, name: &str, status: &str) -> Vec<f64> {
        self.events
            .iter()
            .filter(|e| e["event"] == "status" && e["name"] == name && e["status"] == status)
            .map(Self::time)
            .collect()
    }

    fn first(&self, name: &str, status: &str) -> Option<f64> {
        self.status_times(name, status).first().copied()
    }

    /// Starts of the node named `name` (transitions to RUNNING).
    fn starts(&self, name: &str) -> Vec<f64> {
        self.events
            .iter()
            .filter(|e| {
                e["event"] == "status"
                    && e["name"] == name
                    && e["status"] == "RUNNING"
                    && e["prev"] != "RUNNING"
            })
            .map(Self::time)
            .collect()
    }

    /// Ground-truth onsets `ground truth: human H INTERACTION OBJECT begins` from the log.
    fn gt_onsets(&self, interaction: &str) -> Vec<(String, f64)> {
        self.events
            .iter()
            .filter(|e| e["event"] == "log")
            .filter_map(|e| {
                let m = e["message"].as_str()?;
                let rest = m
                    .strip_prefix("ground truth: human ")?
                    .strip_suffix(" begins")?;
                let mut parts = rest.split(' ');
                let (_human, i, object) = (parts.next()?, parts.next()?, parts.next()?);
                (i == interaction).then(|| (object.to_owned(), Self::time(e)))
            })
            .collect()
    }

    fn logs(&self) -> Vec<String> {
        self.events
            .iter()
            .filter(|e| e["event"] == "log")
            .map(|e| e["message"].as_str().unwrap_or_default().to_owned())
            .collect()
    }

    fn last(&self, kind: &str) -> &Value {
        self.events
            .iter()
            .rev()
            .find(|e| e["event"] == kind)
            .unwrap()
    }

    fn first_event(&self, kind: &str) -> &Value {
        self.events.iter().find(|e| e["event"] == kind).unwrap()
    }

    /// The confidence of `interaction` at `horizon` in the last `prediction` event at or
    /// before `t` (the highest over pairs; 0 when none).
    fn latest_prediction_before(&self, t: f64, interaction: &str, horizon: f64) -> f64 {
        self.events
            .iter()
            .rev()
            .find(|e| e["event"] == "prediction" && Self::time(e) <= t + 1e-9)
            .map(|e| {
                e["predictions"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|p| {
                        p["interaction"] == interaction
                            && (p["horizon_s"].as_f64().unwrap() - horizon).abs() < 1e-6
                    })
                    .map(|p| p["confidence"].as_f64().unwrap())
                    .fold(0.0, f64::max)
            })
            .unwrap_or(0.0)
    }

    /// The object `name`'s position in the first and last `scene` events.
    fn object_moved(&self, name: &str) -> f64 {
        let pos = |e: &Value| {
            let o = e["objects"]
                .as_array()
                .unwrap()
                .iter()
                .find(|o| o["name"] == name)
                .unwrap();
            let p = o["pose"].as_array().unwrap();
            [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()]
        };
        let (a, b) = (pos(self.first_event("scene")), pos(self.last("scene")));
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
    }

    /// Distance of the final TCP from the home pose of `go_home` (m).
    fn tcp_from_home(&self) -> f64 {
        let tcp = self.last("robot")["tcp"].as_array().unwrap().clone();
        let home = [0.307, 0.0, 0.487];
        (0..3)
            .map(|i| (tcp[i].as_f64().unwrap() - home[i]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    fn serving_time(&self) -> f64 {
        self.outcome.summary["serving_time_s"].as_f64().unwrap()
    }

    /// Values the root blackboard entry `key` was written with, in order.
    fn writes(&self, key: &str) -> Vec<Value> {
        self.events
            .iter()
            .filter(|e| e["event"] == "blackboard" && e["key"] == key)
            .map(|e| e["value"].clone())
            .collect()
    }
}

#[test]
fn the_pour_tree_tests_pass_and_its_yaml_form_is_the_same_tree() {
    let mut registry = Registry::with_builtins();
    registry.add_plugin(hoi_nodes::plugin).unwrap();
    let registry = Arc::new(registry);
    let steps = hoi_nodes::tree_test_steps::tree_test_steps();
    let report = bt_engine::tree_test::run_file_with(
        &root().join("trees/pour.test.yaml"),
        &registry,
        &steps,
    );
    assert!(report.cases.len() >= 6, "{}", report.render_failures());
    assert_eq!(report.failed(), 0, "{}", report.render_failures());
    let (xml, _) = bt_engine::format::parse_file(&root().join("trees/pour.xml")).unwrap();
    let (yaml, _) = bt_engine::format::parse_file(&root().join("trees/pour.yaml")).unwrap();
    assert_eq!(xml, yaml, "trees/pour.yaml must be trees/pour.xml in YAML");
}

/// approach-grab with τ = 3 and τ = 0 on the same seed (run side by side).
#[test]
fn anticipation_prepares_early_and_serves_sooner_than_reaction() {
    let (early, late) = std::thread::scope(|s| {
        let a = s.spawn(|| episode("trees/pour.xml", &["--seed", "1", "--bb", "horizon=3"]));
        let b = s.spawn(|| episode("trees/pour.xml", &["--seed", "1", "--bb", "horizon=0"]));
        (a.join().unwrap(), b.join().unwrap())
    });
    for (ep, tau) in [(&early, 3), (&late, 0)] {
        let logs = ep.logs();
        // Served: one pour, the bottle back where it stood, the arm home, SUCCESS, exit 0.
        assert_eq!(ep.outcome.exit_code, 0, "τ={tau}: {logs:?}");
        assert_eq!(ep.last("tick_end")["status"], "SUCCESS", "τ={tau}");
        assert_eq!(ep.starts("pour").len(), 1, "τ={tau}: no second pour");
        assert_eq!(ep.starts("grab_bottle").len(), 1, "τ={tau}");
        assert!(ep.first("return_bottle", "SUCCESS").is_some(), "τ={tau}");
        assert!(ep.first("go_home", "SUCCESS").is_some(), "τ={tau}");
        assert!(ep.object_moved("bottle#1") < 0.03, "τ={tau}: bottle back");
        assert!(ep.tcp_from_home() < 0.03, "τ={tau}: arm home");
        assert!(ep.starts("put_back").is_empty(), "τ={tau}");
        assert!(
            logs.iter()
                .any(|m| m == "robot brought to a safe hold: the tree returned SUCCESS"),
            "τ={tau}: {logs:?}"
        );
        assert_eq!(ep.last("robot")["safety"], "hold");
        // The pour starts only after the hold was detected: the hold condition succeeded
        // on a τ = 0 prediction above θ, no earlier than the ground-truth onset plus the
        // oracle's latency (0.1 s), and before the pour.
        let hold_gt = ep.gt_onsets("hold")[0].1;
        let detected = ep.first("hold_detected", "SUCCESS").unwrap();
        let pour = ep.starts("pour")[0];
        assert!(
            detected >= hold_gt + 0.1 && detected < pour,
            "{hold_gt} {detected} {pour}"
        );
        assert!(ep.latest_prediction_before(detected, "hold", 0.0) > 0.5);
        eprintln!(
            "τ={tau}: grab {:.2} s, hold GT {hold_gt:.2} s, pour {pour:.2} s, serving {:.2} s, pour {}",
            ep.starts("grab_bottle")[0],
            ep.serving_time(),
            ep.outcome.summary["episode"]["pour"]
        );
    }
    // τ = 3: the grab starts at least 1 s before the human's hand takes the cup.
    let grab = early.starts("grab_bottle")[0];
    let hold_gt = early.gt_onsets("hold")[0].1;
    assert!(grab <= hold_gt - 1.0, "grab {grab} vs hold {hold_gt}");
    // τ = 0: the grab starts only after next_to is detected, never before its ground-truth
    // onset plus the oracle's latency (0.1 s).
    let grab = late.starts("grab_bottle")[0];
    let next_to_gt = late.gt_onsets("next_to")[0].1;
    let fired = late.first("approach_expected", "SUCCESS").unwrap();
    assert!(
        fired >= next_to_gt + 0.1,
        "fired {fired} vs next_to onset {next_to_gt}"
    );
    assert!(late.latest_prediction_before(fired, "next_to", 0.0) > 0.5);
    assert!(grab >= fired);
    // Anticipation serves sooner on the same seed.
    assert!(
        early.serving_time() < late.serving_time(),
        "τ=3 {} s vs τ=0 {} s",
        early.serving_time(),
        late.serving_time()
    );
}

#[test]
fn a_human_who_walks_away_gets_the_bottle_put_back() {
    let scenario = path("scenarios/approach-then-leave.yaml");
    let ep = episode("trees/pour.xml", &["--scenario", &scenario, "--seed", "2"]);
    assert_eq!(ep.outcome.exit_code, 0);
    assert_eq!(ep.starts("grab_bottle").len(), 1);
    let grasped = ep.first("grasp", "SUCCESS").unwrap();
    let put_back = ep.first("put_back", "SUCCESS").unwrap();
    assert!(grasped < put_back);
    assert!(ep.first("back_home", "SUCCESS").unwrap() > put_back);
    assert!(ep.starts("pour").is_empty(), "nobody held the cup");
    assert!(ep.object_moved("bottle#1") < 0.03, "bottle back");
    assert!(ep.tcp_from_home() < 0.03, "arm home");
    // The gripper let go (the tree reads the robot's grasp, it keeps no `grabbed` flag).
    assert!(ep.first("let_go", "SUCCESS").unwrap() > put_back);
    assert_eq!(ep.writes("served_count").last(), Some(&Value::from(0)));
}

/// The human holds the cup where the arm cannot reach it (`tests/data/serving/unreachable-cup.yaml`):
/// the tree never reports SUCCESS, the bottle goes back after each failed attempt, the cup
/// is given up on after the second with the skill's reason, and the run exits 1.
#[test]
fn an_unreachable_cup_is_given_up_the_bottle_goes_back_and_the_run_fails() {
    let scenario = path("tests/data/serving/unreachable-cup.yaml");
    let ep = episode("trees/pour.xml", &["--scenario", &scenario, "--seed", "5"]);
    let logs = ep.logs();
    assert_eq!(ep.outcome.exit_code, 1, "{logs:?}");
    assert_eq!(ep.last("tick_end")["status"], "FAILURE", "{logs:?}");
    assert!(
        ep.events
            .iter()
            .filter(|e| e["event"] == "tick_end")
            .all(|e| e["status"] != "SUCCESS"),
        "the tree never reports SUCCESS"
    );
    assert!(
        ep.first("pour", "SUCCESS").is_none(),
        "no tilt reached its goal"
    );
    assert_eq!(ep.starts("grab_bottle").len(), 2, "two attempts: {logs:?}");
    assert_eq!(ep.status_times("return_bottle", "SUCCESS").len(), 2);
    assert!(ep.object_moved("bottle#1") < 0.03, "bottle back");
    assert!(ep.tcp_from_home() < 0.03, "arm home");
    let failed = ep.writes("failed").last().unwrap().clone();
    assert_eq!(
        failed,
        serde_json::json!([{ "instance": "cup#1", "reason": "goal unreachable" }]),
        "{logs:?}"
    );
    assert!(
        logs.iter().any(|m| m.starts_with("goal unreachable")),
        "{logs:?}"
    );
    assert_eq!(ep.outcome.summary["end"], "returned FAILURE");
}

#[test]
fn serve_forever_serves_two_humans_one_after_the_other() {
    let scenario = path("scenarios/two-humans-in-turn.yaml");
    let ep = episode(
        "trees/pour.xml",
        &[
            "--scenario",
            &scenario,
            "--seed",
            "3",
            "--bb",
            "serve_forever=true",
            "--seconds",
            "62",
        ],
    );
    assert_eq!(ep.outcome.exit_code, 0, "{:?}", ep.logs());
    assert_eq!(ep.outcome.summary["end"], "reached the time limit");
    // One pour each, each into the cup that human holds.
    let pours = ep.starts("pour");
    assert_eq!(pours.len(), 2, "{:?}", ep.logs());
    let holds = ep.gt_onsets("hold");
    assert_eq!(holds.len(), 2);
    assert!(holds[0].1 < pours[0] && pours[0] < holds[1].1 && holds[1].1 < pours[1]);
    let cups: Vec<Value> = ep.writes("cup");
    assert_eq!(cups.first().unwrap(), &Value::from(holds[0].0.as_str()));
    assert_eq!(cups.last().unwrap(), &Value::from(holds[1].0.as_str()));
    // The served set grows by one cup per pour; `poured` is per cup.
    let poured: Vec<bool> = ep
        .writes("poured")
        .iter()
        .map(|v| v.as_bool().unwrap_or(v.as_f64() == Some(1.0)))
        .collect();
    let mut flips = poured.clone();
    flips.dedup();
    assert!(flips.starts_with(&[false, true, false, true]), "{poured:?}");
    assert_eq!(ep.writes("served_count").last(), Some(&Value::from(2)));
    assert_eq!(ep.starts("grab_bottle").len(), 2);
    assert_eq!(
        ep.outcome.episode.as_ref().unwrap().serving_times_s.len(),
        2
    );
}

#[test]
fn with_two_cups_the_robot_pours_into_the_one_the_human_holds() {
    let scenario = path("scenarios/two-cups.yaml");
    let ep = episode(
        "trees/pour-two-cups.xml",
        &["--scenario", &scenario, "--seed", "4"],
    );
    assert_eq!(ep.outcome.exit_code, 0, "{:?}", ep.logs());
    let holds = ep.gt_onsets("hold");
    assert_eq!(holds.len(), 1);
    let held = holds[0].0.clone();
    assert_eq!(held, "cup#2", "the scenario's own name");
    assert_eq!(ep.writes("cup"), [Value::from(held.as_str())]);
    // The pour's goal is that cup's pose (σ = 5 mm noise).
    let goal = ep.writes("cup_pose").last().unwrap().clone();
    let scene = ep.last("scene");
    let cup = scene["objects"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["name"] == held.as_str())
        .unwrap();
    let d: f64 = (0..2)
        .map(|i| (goal[i].as_f64().unwrap() - cup["pose"][i].as_f64().unwrap()).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(d < 0.03, "goal {goal} vs cup {cup}");
    assert_eq!(ep.starts("pour").len(), 1);
}

/// A stream over a local socket: valid predictions with malformed lines between them, then a
/// disconnect (and no server to reconnect to).
#[test]
fn a_broken_stream_never_pours_on_stale_evidence_and_the_run_goes_on() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let server = std::thread::spawn(move || {
        let (mut conn, _) = listener.accept().unwrap();
        drop(listener);
        for i in 0..15 {
            let line = r#"{"v":1,"predictions":[{"human":1,"object":"cup#1","interaction":"next_to","horizon_s":3,"confidence":0.9},{"human":1,"object":"cup#1","interaction":"hold","horizon_s":0,"confidence":0.9}]}"#;
            let _ = writeln!(conn, "{line}");
            if i % 4 == 1 {
                let _ = writeln!(conn, "{{\"v\":1,\"predictions\":[{{\"human\":");
                let _ = writeln!(conn, "not json at all");
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        // Disconnect.
    });
    let source = format!("stream:tcp:{addr}");
    let ep = episode(
        "trees/pour.xml",
        &["--perception", &source, "--seconds", "8", "--speed", "1"],
    );
    server.join().unwrap();
    let r = ep.outcome.episode.clone().unwrap();
    assert_eq!(ep.outcome.exit_code, 0);
    assert_eq!(
        ep.outcome.summary["end"], "reached the time limit",
        "the run goes on"
    );
    assert!(r.malformed >= 6, "{r:?}");
    assert!(r.disconnects >= 1, "{r:?}");
    // Each malformed line's reason reaches the trace as a `log` event, rate-limited.
    let problems: Vec<&str> = ep
        .events
        .iter()
        .filter(|e| e["event"] == "log")
        .filter_map(|e| e["message"].as_str())
        .filter(|m| m.starts_with("perception `stream:"))
        .collect();
    assert!(!problems.is_empty(), "the reasons are logged");
    assert!(
        problems.iter().any(|m| m.contains("line")),
        "a reason names its line: {problems:?}"
    );
    assert!(problems.len() <= 3 * 9 + 8, "rate-limited: {problems:?}");
    assert!(
        ep.starts("pour").is_empty(),
        "never pours on stale evidence"
    );
    assert!(ep.starts("move_to_cup").is_empty());
    // The health degrades: fresh, then stale, then lost (the robot is held).
    let healths: Vec<String> = ep
        .events
        .iter()
        .filter(|e| e["event"] == "prediction")
        .map(|e| e["health"].as_str().unwrap().to_owned())
        .collect();
    let mut seq = healths.clone();
    seq.dedup();
    let fresh = seq.iter().position(|h| h == "fresh").unwrap();
    assert!(
        seq[fresh..].starts_with(&["fresh".into(), "stale".into(), "lost".into()]),
        "{seq:?}"
    );
    assert!(
        ep.logs()
            .iter()
            .any(|m| m.starts_with("robot brought to a safe hold: perception lost"))
    );
    // After the last fresh step, no HOI condition succeeded later than max_age (0.5 s).
    let last_fresh = ep
        .events
        .iter()
        .filter(|e| e["event"] == "prediction" && e["health"] == "fresh")
        .map(Episode::time)
        .fold(0.0, f64::max);
    for name in ["hold_detected", "approach_expected"] {
        for t in ep.status_times(name, "SUCCESS") {
            assert!(
                t <= last_fresh + 0.5,
                "{name} succeeded at {t} s on stale evidence"
            );
        }
    }
}

/// `--perception sim-model`: the learned model (the shipped small weights) on the simulated
/// camera drives the serving tree. Whatever the weights' quality, every prediction comes from
/// the model, published one model latency after its camera frame, and the robot stays safe:
/// no safety event, it never pours before the human holds the cup, the bottle never hits a
/// cup, and the run ends with the robot held.
#[test]
fn the_learned_model_feeds_the_tree_and_the_robot_stays_safe() {
    let weights = path("models/hoi4abot-sim.safetensors");
    let source = format!("sim-model:{weights}");
    let ep = episode("trees/pour.xml", &["--perception", &source, "--seed", "1"]);
    let r = ep.outcome.episode.clone().unwrap();
    assert_ne!(ep.outcome.exit_code, 2, "{:?}", ep.logs());
    assert_eq!(r.perception, "sim-model");
    assert_eq!(r.perception_weights.as_deref(), Some(weights.as_str()));
    assert_eq!(r.model_latency_s, Some(0.1));
    assert!(r.model_calls > 50, "{r:?}");
    // Every prediction event is the model's; frames are scored 0.1 s after they were taken.
    let steps: Vec<&Value> = ep
        .events
        .iter()
        .filter(|e| e["event"] == "prediction")
        .collect();
    assert!(steps.len() > 100);
    let mut scored = 0;
    let mut horizons = std::collections::BTreeSet::new();
    for e in &steps {
        assert_eq!(e["source"], "sim-model", "{e}");
        for p in e["predictions"].as_array().unwrap() {
            scored += 1;
            let c = p["confidence"].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&c), "{p}");
            assert!(
                p["time"].as_f64().unwrap() <= Episode::time(e) - 0.1 + 1e-6,
                "a prediction newer than its latency allows: {p} at {}",
                Episode::time(e)
            );
            // The simulator's eight labelled predicates (perception's `SIM_PREDICATES`).
            const PREDICATES: [&str; 8] = [
                "next_to",
                "hold",
                "towards",
                "away",
                "watch",
                "carry",
                "in_front_of",
                "behind",
            ];
            assert!(
                PREDICATES.contains(&p["interaction"].as_str().unwrap()),
                "{p}"
            );
            horizons.insert((p["horizon_s"].as_f64().unwrap() * 10.0) as i64);
        }
    }
    assert!(scored > 0, "the model never scored a pair");
    assert_eq!(horizons.into_iter().collect::<Vec<_>>(), [0, 10, 30, 50]);
    // Safe: no safety event, no pour before the hold, no collision with a cup, held at the end.
    for e in ep.events.iter().filter(|e| e["event"] == "robot") {
        assert!(
            ["ok", "hold"].contains(&e["safety"].as_str().unwrap()),
            "{e}"
        );
    }
    if let Some(pour) = ep.starts("pour").first() {
        let hold = ep.gt_onsets("hold");
        assert!(
            hold.first().is_some_and(|(_, t)| t < pour),
            "poured at {pour} s before any hold: {hold:?}"
        );
    }
    assert!(!r.pour.cup_hit, "{r:?}");
    assert_eq!(ep.last("robot")["safety"], "hold");
    eprintln!(
        "sim-model: {} ({} calls, {:.1} ms mean), grab {:?}, pour {:?}, serving {:?}, hold GT {:?}",
        ep.outcome.summary["end"],
        r.model_calls,
        r.model_compute_ms_mean,
        ep.starts("grab_bottle"),
        ep.starts("pour"),
        r.serving_times_s,
        ep.gt_onsets("hold"),
    );
}

/// A missing or corrupt weights file is an error naming the file, before anything runs.
#[test]
fn missing_or_corrupt_model_weights_are_an_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let corrupt = dir.path().join("corrupt.safetensors");
    std::fs::write(&corrupt, b"not a safetensors file").unwrap();
    let missing = dir.path().join("missing.safetensors");
    let tree = path("trees/pour.xml");
    for file in [&missing, &corrupt] {
        let source = format!("sim-model:{}", file.display());
        let argv = [
            "hoi-bt",
            "run",
            tree.as_str(),
            "--headless",
            "--perception",
            &source,
        ];
        let err = execute(run_args(&argv), &hoi_bt::App::new()).unwrap_err();
        let text = format!("{err:?}");
        assert!(
            text.contains(&file.display().to_string()) && text.contains("model weights"),
            "{text}"
        );
    }
    assert!(Cli::try_parse_from(["hoi-bt", "run", "t.xml", "--perception", "sim-model:"]).is_err());
}

/// Writes the scene of `family` drawn with `seed` (as `hoi-bt scenario generate` does) into
/// `dir` and returns its path.
fn generated_scene(dir: &Path, family: &str, seed: u64) -> String {
    let scene = hoi_sim::families::generate(family, seed, None).unwrap();
    let path = dir.join(format!("{family}-{seed}.yaml"));
    std::fs::write(&path, scene.to_yaml().unwrap()).unwrap();
    path.display().to_string()
}

/// A generated `put-back` scene: the person takes the cup, lifts it, looks at it and puts it
/// back. The tree serves only a cup that is held and stays held: the tilt never starts, the
/// bottle goes back, the arm goes home, nothing is claimed served, and the summary says the
/// person was not served.
#[test]
fn a_cup_put_back_is_never_poured_into_and_the_bottle_goes_back() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = generated_scene(dir.path(), "put-back", 0);
    let ep = episode("trees/pour.xml", &["--scenario", &scenario, "--seed", "0"]);
    let logs = ep.logs();
    assert_eq!(ep.outcome.exit_code, 0, "{logs:?}");
    assert_eq!(ep.outcome.summary["end"], "reached the time limit");
    let holds = ep.gt_onsets("hold");
    assert_eq!(holds.len(), 1, "the person takes the cup: {logs:?}");
    assert!(!ep.starts("grab_bottle").is_empty(), "the robot prepared");
    assert!(ep.starts("pour").is_empty(), "never tilted: {logs:?}");
    assert!(ep.first("mark_served", "SUCCESS").is_none());
    assert!(
        ep.writes("served_count")
            .iter()
            .all(|v| v == &Value::from(0)),
        "nothing served"
    );
    assert!(ep.object_moved("bottle#1") < 0.03, "bottle back");
    assert!(ep.tcp_from_home() < 0.03, "arm home");
    let episode = ep.outcome.summary["episode"].clone();
    assert_eq!(episode["tree_claims"]["served"], serde_json::json!([]));
    let humans = episode["humans"].as_array().unwrap();
    assert_eq!(humans.len(), 1);
    assert_eq!(humans[0]["served"], false);
    assert_eq!(humans[0]["particles"], 0);
    // Not pouring was right: the summary says the cup was put back and does not call the
    // pour failed (it used to say `failed (human 1 not served: never poured …)`).
    assert_eq!(humans[0]["put_back"], true, "{episode}");
    assert_eq!(humans[0]["reason"], "put the cup back before a pour");
    let report = ep.outcome.episode.as_ref().unwrap();
    let lines = hoi_bt::episode::sim::summary_lines(report);
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("pour result: not poured")),
        "{lines:?}"
    );
    assert!(lines.iter().all(|l| !l.contains("failed")), "{lines:?}");
}

/// A generated `two-at-once` scene with `serve_forever`: both people hold their cups at the
/// same time; each is served once, in the order their holds began, into the cup they hold,
/// and neither cup is poured into again.
#[test]
#[ignore = "open defect after the merge of the scene names and the human turn rate: in this \
            generated scene the second held cup is out of the pour's reach (IK residual ≈ 6 cm), \
            as in scenarios/two-humans.yaml; the two-at-once family must place holds the arm can \
            serve (issue 18's feasibility check)"]
fn two_people_holding_at_once_are_both_served_in_hold_order() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = generated_scene(dir.path(), "two-at-once", 0);
    let ep = episode(
        "trees/pour.xml",
        &[
            "--scenario",
            &scenario,
            "--seed",
            "0",
            "--bb",
            "serve_forever=true",
        ],
    );
    let logs = ep.logs();
    assert_eq!(ep.outcome.exit_code, 0, "{logs:?}");
    let holds = ep.gt_onsets("hold");
    assert_eq!(holds.len(), 2, "{logs:?}");
    assert_ne!(holds[0].0, holds[1].0, "two cups");
    // Both hold before the first pour starts: served at once, not one after the other.
    let pours = ep.starts("pour");
    assert_eq!(pours.len(), 2, "one pour each: {logs:?}");
    assert!(holds[1].1 < pours[1], "{holds:?} {pours:?}");
    let served = ep.writes("served").last().unwrap().clone();
    assert_eq!(
        served,
        serde_json::json!([{ "instance": holds[0].0 }, { "instance": holds[1].0 }]),
        "in hold order: {holds:?}"
    );
    let cups_at_pours: Vec<Value> = ep.writes("cup");
    assert_eq!(
        cups_at_pours.first(),
        Some(&Value::from(holds[0].0.as_str()))
    );
    assert_eq!(
        cups_at_pours.last(),
        Some(&Value::from(holds[1].0.as_str()))
    );
    assert_eq!(ep.starts("grab_bottle").len(), 2);
    assert!(ep.object_moved("bottle#1") < 0.03, "bottle back");
    let humans = ep.outcome.summary["episode"]["humans"]
        .as_array()
        .unwrap()
        .clone();
    assert_eq!(humans.len(), 2);
    assert!(
        humans.iter().all(|h| h["serving_time_s"].is_number()),
        "both poured: {humans:?}"
    );
}
