//! End-to-end tests of `hoi-bt validate`, `run`, `test` and `bench tree` with the real binary.

use std::process::Output;

use super::util;

fn run(args: &[&str]) -> Output {
    util::hoi_bt(args)
}

fn data(name: &str) -> String {
    util::data(name).display().to_string()
}

fn repo(name: &str) -> String {
    util::root().join(name).display().to_string()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn validate_reports_every_problem_with_file_line_column_and_exits_2() {
    let o = run(&["validate", &data("bad.xml")]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    let headers: Vec<&str> = err.lines().filter(|l| l.contains("bad.xml:")).collect();
    assert!(
        headers
            .iter()
            .any(|l| l.ends_with("bad.xml:5:7: unknown node `Sequenc`")),
        "{err}"
    );
    assert!(err.contains("did you mean `Sequence`?"), "{err}");
    assert!(
        headers
            .iter()
            .any(|l| l.contains("bad.xml:6:27: the value `three` of port `num_cycles`")),
        "{err}"
    );
}

#[test]
fn validate_accepts_the_shipped_trees() {
    for t in [
        "trees/demo.xml",
        "trees/bench/sequence-100.xml",
        "trees/bench/mixed-1000.xml",
    ] {
        let o = run(&["validate", &repo(t)]);
        assert_eq!(o.status.code(), Some(0), "{t}: {}", stderr(&o));
        assert!(stdout(&o).contains(": ok ("));
    }
}

#[test]
fn run_exit_status_follows_the_tree() {
    // SUCCESS → 0, with --bb parsed as JSON.
    let o = run(&["run", &data("fails.xml"), "--headless", "--bb", "gate=true"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("returned SUCCESS after 3 ticks"),
        "{}",
        stdout(&o)
    );
    // FAILURE → 1 (the entry is missing).
    let o = run(&["run", &data("fails.xml"), "--headless"]);
    assert_eq!(o.status.code(), Some(1));
    // A string is not true: --bb falls back to a string when the value is not JSON.
    let o = run(&["run", &data("fails.xml"), "--headless", "--bb", "gate=open"]);
    assert_eq!(o.status.code(), Some(1));
    // A limit → 0.
    let o = run(&[
        "run",
        &repo("trees/demo.xml"),
        "--headless",
        "--ticks",
        "2",
        "--bb",
        "human_present=true",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains("reached the tick limit after 2 ticks"));
    // Invalid input → 2.
    let o = run(&["run", &data("bad.xml"), "--headless"]);
    assert_eq!(o.status.code(), Some(2));
    let o = run(&["run", &data("fails.xml"), "--headless", "--bb", "novalue"]);
    assert_eq!(o.status.code(), Some(2));
    // A node error → 1, with the node's path.
    let o = run(&[
        "run",
        &data("node_error.xml"),
        "--headless",
        "--bb",
        "n=\"lots\"",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stdout(&o).contains("Main/Repeat[0]: port `num_cycles`"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn run_writes_a_trace_to_stdout_with_the_summary_on_stderr() {
    let o = run(&[
        "run",
        &data("fails.xml"),
        "--headless",
        "--bb",
        "gate=true",
        "--trace",
        "-",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines[0]["event"], "tree");
    let ticks: Vec<u64> = lines
        .iter()
        .filter(|e| e["event"] == "tick_end")
        .map(|e| e["tick"].as_u64().unwrap())
        .collect();
    assert_eq!(ticks, vec![1, 2, 3]);
    assert!(stderr(&o).contains("returned SUCCESS"));
}

#[test]
fn test_counts_cases_and_fails_with_a_nonzero_exit() {
    let o = run(&["test", &data("passing_tests.yaml")]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        stdout(&o).trim_end().lines().last(),
        Some("1 passed, 0 failed")
    );
    let o = run(&[
        "test",
        &data("passing_tests.yaml"),
        &data("failing_tests.yaml"),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        stdout(&o).trim_end().lines().last(),
        Some("2 passed, 1 failed")
    );
    assert!(stderr(&o).contains("step 1: expect_status: expected SUCCESS, got RUNNING"));
}

#[test]
fn bench_tree_prints_one_json_line() {
    let o = run(&[
        "bench",
        "tree",
        &repo("trees/bench/sequence-100.xml"),
        "--ticks",
        "200",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(v["ticks"], 200);
    assert_eq!(v["nodes"], 101);
    assert_eq!(v["visited"], 101.0);
    for k in ["seconds", "ns_per_tick", "ns_per_node_tick"] {
        assert!(v[k].as_f64().unwrap() > 0.0, "{k}");
    }
}
