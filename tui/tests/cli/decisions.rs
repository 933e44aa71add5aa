//! The reduced decision score CI runs (issue 18): `hoi-bt eval --decisions` over one seeded scene
//! of three families with the oracle must score every episode correct. The full runs are the
//! commands in docs/scenarios.md, with their results committed there.

use std::path::PathBuf;
use std::process::Output;

use crate::util::{hoi_bt, root, scratch};

/// Runs `hoi-bt eval --decisions` with the oracle over one seeded scene of each of `families`
/// (100 balls) with the checkout's tree and skills; returns the output and the `--json` file.
/// The oracle is the subject of these tests: they check that the tree and the skills decide
/// right when perception is perfect (issue 18's feasibility); the model's score is a committed
/// run, not a CI gate.
fn oracle_decisions(case: &str, families: &str, seed: &str, extra: &[&str]) -> (Output, PathBuf) {
    let json = scratch("decisions", case).join("decisions.json");
    let tree = root().join("trees/pour.xml");
    let skills = root().join("skills");
    let mut args = vec![
        "eval",
        "--decisions",
        "--families",
        families,
        "--episodes",
        "1",
        "--seed",
        seed,
        "--perception",
        "sim-oracle",
        "--particles",
        "100",
        "--tree",
        tree.to_str().unwrap(),
        "--skills",
        skills.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    (hoi_bt(&args), json)
}

#[test]
fn the_oracle_serves_the_cup_taken_and_nothing_else_on_seeded_scenes() {
    let (output, json) = oracle_decisions(
        "reduced",
        "take-one,cups,pass-by",
        "0",
        &["--min-correct", "1"],
    );
    let table = String::from_utf8_lossy(&output.stdout).into_owned();
    let log = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(0), "{table}\n{log}");
    for family in ["take-one", "cups", "pass-by"] {
        assert!(
            log.contains(&format!("{family} seed 0: correct")),
            "{family}: {log}"
        );
        assert!(
            table.contains(&format!("| `{family}` | 1/1 (100 %) |")),
            "{table}"
        );
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["perception"], "sim-oracle");
    assert_eq!(report["overall"]["correct"], 3);
    assert_eq!(report["overall"]["wrong_cups"], 0);
    // take-one and cups each ask for one cup; pass-by for none.
    assert_eq!(report["overall"]["cups_to_serve"], 2);
    assert_eq!(report["overall"]["cups_served"], 2);
    let pass_by = report["episodes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["family"] == "pass-by")
        .unwrap();
    assert_eq!(pass_by["pours"], 0);
    assert_eq!(pass_by["unneeded_grab"], false);
}

/// Two scenes the shipped tree got wrong: `approach-leave` seed 2 (the bottle, put back where
/// it stood at (0.44, 0.245), was knocked over by `go_home`'s sideways start: the hand now
/// backs off along its approach axis first) and `stream` seed 2 (the second guest takes the
/// cup the first one was served in and put back: a served mark now lasts only while the cup
/// is held).
#[test]
fn a_put_back_bottle_stays_up_and_a_cup_put_back_is_served_again() {
    let (output, json) = oracle_decisions("regressions", "approach-leave,stream", "2", &[]);
    let log = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(0), "{log}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let episode = |family: &str| {
        report["episodes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["family"] == family)
            .unwrap()
            .clone()
    };
    let leave = episode("approach-leave");
    assert_eq!(leave["correct"], true, "{leave}");
    assert_eq!(leave["pours"], 0, "{leave}");
    let stream = episode("stream");
    assert_eq!(stream["correct"], true, "{stream}");
    assert_eq!(stream["pours"], 2, "{stream}");
}

#[test]
fn an_unknown_family_or_a_bad_fraction_is_invalid_input() {
    let output = hoi_bt(&["eval", "--decisions", "--families", "take-two"]);
    assert_eq!(output.status.code(), Some(2));
    let text = String::from_utf8_lossy(&output.stderr);
    assert!(text.contains("unknown scene family `take-two`"), "{text}");
    assert!(text.contains("take-one"), "the families are listed: {text}");
    let output = hoi_bt(&["eval", "--decisions", "--min-correct", "1.5"]);
    assert_eq!(output.status.code(), Some(2));
    let text = String::from_utf8_lossy(&output.stderr);
    assert!(
        text.contains("--min-correct 1.5 is not in [0, 1]"),
        "{text}"
    );
}
