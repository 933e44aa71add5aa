//! Tree tests: drive a tree tick by tick without a robot and check what it did.
//!
//! The file format is `reference/tree-tests.md`: a YAML file of `cases`, each a tree (`xml:` or `yaml:`
//! inline or `file:`), optional `setup` entries, and `ticks` — steps that may `set` entries,
//! let simulated time pass (`advance_ms`), tick in a `mode` (or `halt`, or `reload`: the
//! case's tree loaded again and handed over as a save would), and expect a root status,
//! blackboard values, absent keys and test-node counters. `hoi-bt test` and `cargo test` both
//! run files through [`run_file`].

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use serde::Deserialize;

use crate::actions::TestCounters;
use crate::blackboard::ScopeId;
use crate::clock::SimClock;
use crate::def::NodeDef;
use crate::format;
use crate::registry::Registry;
use crate::status::Status;
use crate::substitute::{Substitution, substitute};
use crate::tree::{TickMode, Tree};
use crate::value::Value;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TestFile {
    cases: Vec<Case>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    #[serde(default)]
    xml: Option<String>,
    #[serde(default)]
    yaml: Option<String>,
    #[serde(default)]
    file: Option<String>,
    #[serde(default)]
    main_tree: Option<String>,
    #[serde(default)]
    setup: BTreeMap<String, serde_yaml::Value>,
    #[serde(default)]
    ticks: Vec<Step>,
    #[serde(default)]
    expect_load_error: bool,
    #[serde(default)]
    substitute: Option<serde_yaml::Value>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
enum StepMode {
    #[default]
    Once,
    ExactlyOnce,
    WhileRunning,
    Halt,
    /// Load the case's tree again (its file as it is now, with the case's substitutions) and
    /// hand it to the running tree as a save would (`Tree::replace`): the swap happens at the
    /// next tick, under the reload rule; the status reported is the root's now.
    Reload,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Step {
    #[serde(default)]
    mode: StepMode,
    #[serde(default)]
    set: BTreeMap<String, serde_yaml::Value>,
    #[serde(default)]
    advance_ms: Option<f64>,
    #[serde(default)]
    expect_status: Option<String>,
    #[serde(default)]
    expect_blackboard: BTreeMap<String, serde_yaml::Value>,
    #[serde(default)]
    expect_absent: Vec<String>,
    #[serde(default)]
    expect_counters: BTreeMap<String, i64>,
    #[serde(default)]
    predictions: Option<serde_yaml::Value>,
}

/// Handles step fields the engine does not know (e.g. `predictions:`, which needs a
/// perception resource from another crate). The application registers its extensions with
/// [`run_file_with`].
pub trait StepExtension: Send + Sync {
    /// The step field this extension handles (e.g. `predictions`).
    fn field(&self) -> &str;
    /// Adds the resources the field needs, before the tree is built.
    fn prepare(&self, resources: &mut crate::Resources);
    /// Applies the field's value (as JSON) before the step is ticked.
    fn apply(&self, value: &serde_json::Value, tree: &mut Tree) -> Result<(), String>;
}

/// The outcome of one case.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseResult {
    /// The case's name.
    pub name: String,
    /// What did not hold, one line each (empty: passed).
    pub failures: Vec<String>,
}

impl CaseResult {
    /// Whether every expectation held.
    pub fn passed(&self) -> bool {
        self.failures.is_empty()
    }
}

/// The outcome of one test file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TreeTestReport {
    /// The file's name.
    pub file: String,
    /// A problem with the file itself (unreadable, not valid YAML, unknown fields).
    pub error: Option<String>,
    /// Every case, in order.
    pub cases: Vec<CaseResult>,
}

impl TreeTestReport {
    /// Cases that passed.
    pub fn passed(&self) -> usize {
        self.cases.iter().filter(|c| c.passed()).count()
    }

    /// Cases that failed (a broken file counts as one failure).
    pub fn failed(&self) -> usize {
        self.cases.iter().filter(|c| !c.passed()).count() + usize::from(self.error.is_some())
    }

    /// Every failure, as the lines `hoi-bt test` prints.
    pub fn render_failures(&self) -> String {
        let mut out = String::new();
        if let Some(e) = &self.error {
            let _ = writeln!(out, "{}: {e}", self.file);
        }
        for c in self.cases.iter().filter(|c| !c.passed()) {
            let _ = writeln!(out, "FAILED {} :: {}", self.file, c.name);
            for f in &c.failures {
                let _ = writeln!(out, "    {f}");
            }
        }
        out
    }
}

/// Runs every case of the tree-test file at `path`.
pub fn run_file(path: &Path, registry: &Arc<Registry>) -> TreeTestReport {
    run_file_with(path, registry, &[])
}

/// [`run_file`] with step extensions (see [`StepExtension`]).
pub fn run_file_with(
    path: &Path,
    registry: &Arc<Registry>,
    extensions: &[&dyn StepExtension],
) -> TreeTestReport {
    let name = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => run_str_with(&name, path.parent(), &text, registry, extensions),
        Err(e) => TreeTestReport {
            file: name,
            error: Some(format!("cannot read the file: {e}")),
            cases: Vec::new(),
        },
    }
}

/// Runs every case of tree-test text (`dir` resolves `file:` entries and includes).
pub fn run_str(
    name: &str,
    dir: Option<&Path>,
    text: &str,
    registry: &Arc<Registry>,
) -> TreeTestReport {
    run_str_with(name, dir, text, registry, &[])
}

/// [`run_str`] with step extensions.
pub fn run_str_with(
    name: &str,
    dir: Option<&Path>,
    text: &str,
    registry: &Arc<Registry>,
    extensions: &[&dyn StepExtension],
) -> TreeTestReport {
    let parsed: TestFile = match serde_yaml::from_str(text) {
        Ok(f) => f,
        Err(e) => {
            let at = e
                .location()
                .map(|l| format!("{}:{}: ", l.line(), l.column()))
                .unwrap_or_default();
            return TreeTestReport {
                file: name.to_string(),
                error: Some(format!("{at}not a valid tree-test file: {e}")),
                cases: Vec::new(),
            };
        }
    };
    let mut seen = std::collections::HashSet::new();
    let mut error = None;
    for c in &parsed.cases {
        if !seen.insert(c.name.as_str()) {
            error = Some(format!("the case name `{}` is used twice", c.name));
        }
    }
    let cases = parsed
        .cases
        .iter()
        .map(|c| CaseResult {
            name: c.name.clone(),
            failures: run_case(name, dir, c, registry, extensions),
        })
        .collect();
    TreeTestReport {
        file: name.to_string(),
        error,
        cases,
    }
}

/// A YAML scalar as a blackboard value.
pub fn yaml_to_value(v: &serde_yaml::Value) -> Value {
    match v {
        serde_yaml::Value::Bool(b) => Value::Bool(*b),
        serde_yaml::Value::Number(n) => match n.as_i64() {
            Some(i) => Value::Int(i),
            None => Value::Double(n.as_f64().unwrap_or(f64::NAN)),
        },
        serde_yaml::Value::String(s) => Value::str(s),
        other => match serde_json::to_value(other) {
            Ok(j) => Value::from_json(&j),
            Err(_) => Value::str(format!("{other:?}")),
        },
    }
}

fn yaml_display(v: &serde_yaml::Value) -> String {
    yaml_to_value(v).to_literal()
}

/// Numbers compare numerically (booleans are 1 and 0); everything else by its literal.
fn matches_expected(expected: &serde_yaml::Value, actual: &Value) -> bool {
    let e = yaml_to_value(expected);
    match (e.as_f64(), actual.as_f64()) {
        (Some(a), Some(b)) => (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0),
        _ => e.to_literal() == actual.to_literal(),
    }
}

fn load(file_name: &str, dir: Option<&Path>, case: &Case) -> Result<crate::def::TreeSet, String> {
    match (&case.xml, &case.yaml, &case.file) {
        (Some(x), None, None) => {
            let label = format!("{file_name}#{}", case.name);
            format::load_text(&label, dir, x).map_err(|d| d.to_plain())
        }
        (None, None, Some(f)) => {
            let p = dir.map(|d| d.join(f)).unwrap_or_else(|| f.into());
            format::load_file(&p).map_err(|d| d.to_plain())
        }
        (None, Some(y), None) => {
            let label = format!("{file_name}#{}", case.name);
            format::load_text_as(format::Format::Yaml, &label, dir, y).map_err(|d| d.to_plain())
        }
        _ => Err("a case needs exactly one of `xml:`, `yaml:` or `file:`".to_string()),
    }
}

/// `substitute: { Type: Stand-in, "Main/**/Pattern*": { TestAction: { running: 3 } } }`.
fn substitution_rules(v: &serde_yaml::Value) -> Result<Vec<Substitution>, String> {
    let map = v
        .as_mapping()
        .ok_or("`substitute:` maps node types or path patterns to stand-ins")?;
    let mut rules = Vec::new();
    for (k, r) in map {
        let pattern = k
            .as_str()
            .ok_or("a `substitute:` key must be a node type or a path pattern")?
            .to_string();
        let replacement = match r {
            serde_yaml::Value::String(t) => NodeDef::new(t.clone()),
            serde_yaml::Value::Mapping(m) if m.len() == 1 => {
                let (t, attrs) = m.iter().next().ok_or("empty stand-in")?;
                let t = t.as_str().ok_or("a stand-in's type must be a string")?;
                let mut def = NodeDef::new(t);
                if let Some(attrs) = attrs.as_mapping() {
                    for (an, av) in attrs {
                        let an = an.as_str().ok_or("stand-in attribute names are strings")?;
                        def = def.with_attr(an, yaml_to_value(av).to_literal());
                    }
                } else if !attrs.is_null() {
                    return Err(format!("the stand-in `{t}` takes a map of attributes"));
                }
                def
            }
            _ => {
                return Err(format!(
                    "the stand-in for `{pattern}` must be a node type or `{{ Type: {{ attrs }} }}`"
                ));
            }
        };
        rules.push(Substitution {
            pattern,
            replacement,
        });
    }
    Ok(rules)
}

fn run_case(
    file_name: &str,
    dir: Option<&Path>,
    case: &Case,
    registry: &Arc<Registry>,
    extensions: &[&dyn StepExtension],
) -> Vec<String> {
    let mut failures = Vec::new();
    let rules = match case.substitute.as_ref().map(substitution_rules).transpose() {
        Ok(r) => r.unwrap_or_default(),
        Err(e) => {
            failures.push(e);
            return failures;
        }
    };
    let clock = SimClock::new();
    let built = load(file_name, dir, case).and_then(|mut set| {
        substitute(&mut set, &rules);
        let mut resources = crate::Resources::new();
        for e in extensions {
            e.prepare(&mut resources);
        }
        let mut b = Tree::builder(registry.clone())
            .clock(Arc::new(clock.clone()))
            .resources(resources);
        if let Some(m) = &case.main_tree {
            b = b.main_tree(m);
        }
        for (k, v) in &case.setup {
            b = b.entry(k, yaml_to_value(v));
        }
        b.build(set).map_err(|d| d.to_plain())
    });
    let mut tree = match (built, case.expect_load_error) {
        (Err(_), true) => return failures,
        (Ok(_), true) => {
            failures.push("expected a load error, but the tree loaded".to_string());
            return failures;
        }
        (Err(e), false) => {
            failures.push(format!("the tree did not load:\n{}", e.trim_end()));
            return failures;
        }
        (Ok(t), false) => t,
    };
    if case.ticks.is_empty() {
        failures.push("the case has no `ticks`".to_string());
    }
    for (i, step) in case.ticks.iter().enumerate() {
        let n = i + 1;
        if let Some(p) = &step.predictions {
            let Some(ext) = extensions.iter().find(|e| e.field() == "predictions") else {
                failures.push(format!(
                    "step {n}: `predictions:` need a perception source, which is not registered"
                ));
                break;
            };
            // Fed before the step's `advance_ms`, which ages them (for `max_age`).
            let json = serde_json::to_value(p).unwrap_or(serde_json::Value::Null);
            if let Err(e) = ext.apply(&json, &mut tree) {
                failures.push(format!("step {n}: predictions: {e}"));
            }
        }
        let has_expectation = step.expect_status.is_some()
            || !step.expect_blackboard.is_empty()
            || !step.expect_absent.is_empty()
            || !step.expect_counters.is_empty();
        if !has_expectation {
            failures.push(format!("step {n} has no expectation"));
        }
        for (k, v) in &step.set {
            if let Err(e) = tree.set_entry(k, yaml_to_value(v)) {
                failures.push(format!("step {n}: set `{k}`: {e}"));
            }
        }
        if let Some(ms) = step.advance_ms {
            if ms.is_finite() && ms >= 0.0 {
                clock.advance(Duration::from_secs_f64(ms / 1000.0));
            } else {
                failures.push(format!(
                    "step {n}: advance_ms must be a non-negative number"
                ));
            }
        }
        let (status, error) = match step.mode {
            StepMode::Halt => {
                tree.halt();
                (tree.root_status().as_str().to_string(), None)
            }
            StepMode::Reload => {
                let replaced = load(file_name, dir, case).and_then(|mut set| {
                    substitute(&mut set, &rules);
                    tree.replace(set).map_err(|d| d.to_plain())
                });
                if let Err(e) = replaced {
                    failures.push(format!(
                        "step {n}: the reload was rejected:\n{}",
                        e.trim_end()
                    ));
                }
                (tree.root_status().as_str().to_string(), None)
            }
            mode => {
                let m = match mode {
                    StepMode::ExactlyOnce => TickMode::ExactlyOnce,
                    StepMode::WhileRunning => TickMode::WhileRunning,
                    _ => TickMode::Once,
                };
                match tree.tick(m) {
                    Ok(s) => (s.as_str().to_string(), None),
                    Err(e) => ("ERROR".to_string(), Some(e.to_string())),
                }
            }
        };
        if let Some(exp) = &step.expect_status {
            let valid = exp == "ERROR" || exp.parse::<Status>().is_ok();
            if !valid {
                failures.push(format!("step {n}: `{exp}` is not a status"));
            } else if !exp.eq_ignore_ascii_case(&status) {
                let why = error.map(|e| format!(" ({e})")).unwrap_or_default();
                failures.push(format!(
                    "step {n}: expect_status: expected {exp}, got {status}{why}"
                ));
            }
        } else if let Some(e) = error {
            failures.push(format!("step {n}: unexpected node error: {e}"));
        }
        for (k, exp) in &step.expect_blackboard {
            match tree.blackboard().get(ScopeId::ROOT, k) {
                Some(actual) if matches_expected(exp, actual) => {}
                Some(actual) => failures.push(format!(
                    "step {n}: expect_blackboard `{k}`: expected {}, got {}",
                    yaml_display(exp),
                    actual.to_literal()
                )),
                None => failures.push(format!(
                    "step {n}: expect_blackboard `{k}`: expected {}, but the key is not set",
                    yaml_display(exp)
                )),
            }
        }
        for k in &step.expect_absent {
            if let Some(v) = tree.blackboard().get(ScopeId::ROOT, k) {
                failures.push(format!(
                    "step {n}: expect_absent `{k}`: the key holds {}",
                    v.to_literal()
                ));
            }
        }
        let counters = tree
            .resources()
            .get::<TestCounters>()
            .cloned()
            .unwrap_or_default();
        for (k, exp) in &step.expect_counters {
            let got = counters.get(k);
            if got != *exp {
                failures.push(format!(
                    "step {n}: expect_counters `{k}`: expected {exp}, got {got}"
                ));
            }
        }
    }
    failures
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(text: &str) -> TreeTestReport {
        run_str("t.yaml", None, text, &Arc::new(Registry::with_builtins()))
    }

    #[test]
    fn a_failing_expectation_is_reported_with_step_and_values() {
        let r = run(r#"
cases:
  - name: wrong
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main"><AlwaysFailure/></BehaviorTree></root>
    ticks:
      - expect_status: SUCCESS
"#);
        assert_eq!((r.passed(), r.failed()), (0, 1));
        assert!(
            r.cases[0].failures[0].contains("step 1: expect_status: expected SUCCESS, got FAILURE"),
            "{:?}",
            r.cases[0].failures
        );
    }

    #[test]
    fn the_reference_example_passes() {
        // tree-tests.md's example (RetryUntilSuccessful replaced by Repeat until issue 3's
        // node library lands): counters, set and both statuses.
        let r = run(r#"
cases:
  - name: repeat_counts
    xml: |
      <root BTCPP_format="4">
        <BehaviorTree ID="Main">
          <Repeat num_cycles="3">
            <TestAction id="a" result="{res}"/>
          </Repeat>
        </BehaviorTree>
      </root>
    setup: { res: SUCCESS }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 3, a_starts: 3 }
      - set: { res: FAILURE }
        expect_status: FAILURE
        expect_counters: { a_ticks: 4 }
"#);
        assert_eq!(r.failed(), 0, "{}", r.render_failures());
    }

    #[test]
    fn broken_files_and_unknown_fields_fail() {
        assert!(run("cases: [").error.is_some());
        assert!(
            run("cases:\n  - name: x\n    xml: a\n    tickz: []\n")
                .error
                .is_some()
        );
    }

    #[test]
    fn yaml_cases_run() {
        let r = run(r#"
cases:
  - name: yaml_repeat
    yaml: |
      trees:
        Main:
          Repeat:
            num_cycles: 2
            children:
              - TestAction: { id: a }
    ticks:
      - expect_status: SUCCESS
        expect_counters: { a_ticks: 2 }
"#);
        assert_eq!(r.failed(), 0, "{}", r.render_failures());
    }

    #[test]
    fn expected_load_errors_pass_only_when_loading_fails() {
        let r = run(r#"
cases:
  - name: bad
    xml: "<root><BehaviorTree ID='M'><Sequenc/></BehaviorTree></root>"
    expect_load_error: true
  - name: good
    xml: "<root><BehaviorTree ID='M'><AlwaysSuccess/></BehaviorTree></root>"
    expect_load_error: true
"#);
        assert!(r.cases[0].passed());
        assert!(!r.cases[1].passed());
    }
}

#[cfg(test)]
mod substitution_tests {
    use super::*;

    #[test]
    fn substitute_replaces_nodes_with_counting_stand_ins() {
        let r = run_str(
            "t.yaml",
            None,
            r#"
cases:
  - name: stand_in
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence><Inverter name="arm"><AlwaysSuccess/></Inverter><AlwaysFailure/></Sequence>
      </BehaviorTree></root>
    substitute:
      Inverter: { TestAction: { running: 1, result: SUCCESS } }
      "Main/**/AlwaysFailure[1]": AlwaysSuccess
    ticks:
      - expect_status: RUNNING
        expect_counters: { arm_starts: 1 }
      - expect_status: SUCCESS
        expect_counters: { arm_ticks: 2 }
"#,
            &Arc::new(Registry::with_builtins()),
        );
        assert_eq!(r.failed(), 0, "{}", r.render_failures());
    }

    /// `mode: reload` hands the case's tree over again: a halted tree gets new instances (a
    /// `RunOnce` runs its child again), the blackboard is kept.
    #[test]
    fn reload_mode_builds_new_instances_and_keeps_the_blackboard() {
        let r = run_str(
            "t.yaml",
            None,
            r#"
cases:
  - name: reload
    xml: |
      <root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence>
          <RunOnce><Script code="runs := runs + 1"/></RunOnce>
          <TestAction id="work" running="-1"/>
        </Sequence>
      </BehaviorTree></root>
    setup: { runs: 0 }
    ticks:
      - expect_status: RUNNING
        expect_blackboard: { runs: 1 }
      - mode: halt
        expect_status: IDLE
      - expect_status: RUNNING
        expect_blackboard: { runs: 1 }
      - mode: halt
        expect_status: IDLE
      - mode: reload
        expect_status: IDLE
        expect_blackboard: { runs: 1 }
      - expect_status: RUNNING
        expect_blackboard: { runs: 2 }
"#,
            &Arc::new(Registry::with_builtins()),
        );
        assert_eq!(r.failed(), 0, "{}", r.render_failures());
    }
}
