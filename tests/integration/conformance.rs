//! The engine's conformance suite: every tree-test file under `tests/data/conformance/` runs
//! through `bt_engine::tree_test::run_file` with the built-in registry. The expectations in
//! those files come from BehaviorTree.CPP 4.x's sources and tests (each file names them);
//! `engine_fixes.yaml` holds the cases that first failed against the engine.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use bt_engine::registry::Registry;
use bt_engine::tree_test::{TreeTestReport, run_file};

/// The least number of cases each file holds, so a file that silently loses cases (a YAML
/// slip that swallows entries, an accidental deletion) fails the suite. Raise a number when
/// adding cases; a new file must be listed here.
const MIN_CASES: &[(&str, usize)] = &[
    ("async.yaml", 18),
    ("blackboard_nodes.yaml", 26),
    ("decorators.yaml", 28),
    ("engine_fixes.yaml", 9),
    ("fallback.yaml", 10),
    ("force_keep_running_run_once.yaml", 40),
    ("if_then_else.yaml", 34),
    ("load_checks.yaml", 72),
    ("load_errors.yaml", 32),
    ("loops.yaml", 32),
    ("parallel.yaml", 44),
    ("pre_post_conditions.yaml", 51),
    ("reactive.yaml", 20),
    ("retry_repeat.yaml", 22),
    ("script_fixes.yaml", 9),
    ("script_load_errors.yaml", 32),
    ("scripting.yaml", 51),
    ("sequence.yaml", 13),
    ("sequence_with_memory.yaml", 12),
    ("subtree.yaml", 31),
    ("switch.yaml", 50),
    ("test_nodes.yaml", 14),
    ("timing.yaml", 36),
    ("try_catch.yaml", 30),
    ("updates.yaml", 40),
];

fn conformance_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/conformance")
}

fn conformance_files() -> Vec<PathBuf> {
    let dir = conformance_dir();
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
        .collect();
    files.sort();
    files
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn run_all() -> Vec<(String, TreeTestReport)> {
    let registry = Arc::new(Registry::with_builtins());
    conformance_files()
        .into_iter()
        .map(|p| (file_name(&p), run_file(&p, &registry)))
        .collect()
}

#[test]
fn every_conformance_case_passes() {
    let reports = run_all();
    assert!(
        !reports.is_empty(),
        "no files under {}",
        conformance_dir().display()
    );
    let mut failures = String::new();
    let mut failed = 0;
    let mut total = 0;
    for (_, r) in &reports {
        total += r.cases.len();
        failed += r.failed();
        failures.push_str(&r.render_failures());
    }
    assert!(
        failed == 0,
        "{failed} of {total} conformance cases failed:\n{failures}"
    );
}

#[test]
fn no_conformance_file_lost_cases() {
    let reports = run_all();
    let mut problems = Vec::new();
    for (name, r) in &reports {
        match MIN_CASES.iter().find(|(f, _)| f == name) {
            Some((_, min)) if r.cases.len() < *min => problems.push(format!(
                "{name}: {} cases, expected at least {min}",
                r.cases.len()
            )),
            Some(_) => {}
            None => problems.push(format!("{name}: not listed in MIN_CASES")),
        }
    }
    for (f, _) in MIN_CASES {
        if !reports.iter().any(|(name, _)| name == f) {
            problems.push(format!("{f}: listed in MIN_CASES but missing"));
        }
    }
    let total: usize = reports.iter().map(|(_, r)| r.cases.len()).sum();
    let min_total: usize = MIN_CASES.iter().map(|(_, n)| n).sum();
    if total < min_total {
        problems.push(format!(
            "{total} cases in all, expected at least {min_total}"
        ));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
