//! `hoi-bt experiment` (issue 11's acceptance): a reduced sweep — τ ∈ {0, 3}, θ = 0.5, two
//! trials per cell (approach-grab and approach-then-leave), `sim-oracle`, liquid off — where
//! anticipation serves faster than detection; rerun into the same directory it runs nothing;
//! resumed from a partial `trials.csv` it reruns only the missing trials and writes the same
//! `summary.csv` byte for byte (the same seeds give the same results).

#![allow(clippy::unwrap_used)] // test helpers, outside `#[test]` functions

use std::path::{Path, PathBuf};

use clap::Parser;
use hoi_bt::commands::experiment::{Outcome, execute};
use hoi_bt::commands::{Cli, Command};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn sweep(out: &Path, jobs: &str) -> Outcome {
    let tree = root().join("trees/pour.xml").display().to_string();
    let skills = root().join("skills").display().to_string();
    let out = out.display().to_string();
    let argv = [
        "hoi-bt",
        "experiment",
        "--tree",
        &tree,
        "--skills",
        &skills,
        "--taus",
        "0,3",
        "--thresholds",
        "0.5",
        "--trials",
        "2",
        "--perception",
        "sim-oracle",
        "--liquid",
        "off",
        "--seed",
        "7",
        "--jobs",
        jobs,
        "--out",
        &out,
    ];
    let Command::Experiment(args) = Cli::try_parse_from(argv).unwrap().command else {
        panic!("not an experiment command");
    };
    execute(&args, &hoi_bt::App::new()).unwrap()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn reduced_sweep_anticipation_serves_faster_and_resumes_to_the_same_summary() {
    let a = tempfile::tempdir().unwrap();
    let first = sweep(a.path(), "2");
    assert_eq!((first.ran, first.skipped), (4, 0));
    assert_eq!(first.perception, "sim-oracle");
    let [detect, anticipate] = first.cells.as_slice() else {
        panic!("expected two cells, got {:?}", first.cells);
    };
    assert_eq!((detect.tau_s, anticipate.tau_s), (0.0, 3.0));
    let serving = |c: &hoi_bt::commands::experiment::CellSummary| {
        c.serving_time_s
            .unwrap_or_else(|| panic!("τ = {}: nobody was served: {c:?}", c.tau_s))
            .mean
    };
    assert!(
        serving(anticipate) < serving(detect),
        "serving time τ = 3: {} s, τ = 0: {} s",
        serving(anticipate),
        serving(detect)
    );
    for c in &first.cells {
        assert_eq!((c.trials, c.served), (2, 1), "{c:?}");
        assert!(c.h_idle.is_some() && c.f_del.is_some(), "{c:?}");
    }

    let trials = read(&a.path().join("trials.csv"));
    assert_eq!(trials.lines().count(), 1 + 4, "{trials}");
    let summary = read(&a.path().join("summary.csv"));
    assert_eq!(summary.lines().count(), 1 + 2, "{summary}");
    assert!(read(&a.path().join("summary.md")).contains("| 3 | 0.5 | 2 | 1 |"));
    for svg in [
        "serving_time.svg",
        "h_idle.svg",
        "r_idle.svg",
        "c_act.svg",
        "f_del.svg",
        "unneeded_grabs.svg",
    ] {
        assert!(read(&a.path().join(svg)).starts_with("<svg "), "{svg}");
    }

    // Everything is there: nothing runs, nothing changes.
    let again = sweep(a.path(), "2");
    assert_eq!((again.ran, again.skipped), (0, 4));
    assert_eq!(read(&a.path().join("summary.csv")), summary);

    // A copy that lost the τ = 3 rows (and has a line cut off mid-write) reruns just those,
    // on one thread this time, and ends with the same files.
    let b = tempfile::tempdir().unwrap();
    let mut partial: Vec<&str> = trials.lines().filter(|l| !l.starts_with("3,")).collect();
    let cut = trials.lines().find(|l| l.starts_with("3,")).unwrap();
    partial.push(&cut[..cut.len() / 2]);
    std::fs::write(b.path().join("trials.csv"), partial.join("\n")).unwrap();
    let resumed = sweep(b.path(), "1");
    assert_eq!((resumed.ran, resumed.skipped), (2, 2));
    assert_eq!(read(&b.path().join("trials.csv")), trials);
    assert_eq!(read(&b.path().join("summary.csv")), summary);
}

/// `--perception sim-model` loads the weights before any trial: here (the tests' working
/// directory, `tests/`, has no `models/`) that is an error naming the file, and nothing runs.
#[test]
fn a_sim_model_sweep_without_its_weights_is_an_error_before_any_trial() {
    let out = tempfile::tempdir().unwrap();
    let tree = root().join("trees/pour.xml").display().to_string();
    let dir = out.path().display().to_string();
    let argv = [
        "hoi-bt",
        "experiment",
        "--tree",
        &tree,
        "--perception",
        "sim-model",
        "--trials",
        "1",
        "--out",
        &dir,
    ];
    let Command::Experiment(args) = Cli::try_parse_from(argv).unwrap().command else {
        panic!("not an experiment command");
    };
    let err = execute(&args, &hoi_bt::App::new()).unwrap_err();
    let text = format!("{err:?}");
    assert!(
        text.contains("models/hoi4abot-sim.safetensors")
            && text.contains("cannot load the sim-model weights"),
        "{text}"
    );
    assert!(!out.path().join("trials.csv").exists());
}
