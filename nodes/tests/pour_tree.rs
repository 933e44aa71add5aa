//! `trees/pour.test.yaml` (the bartender's tree tests, no simulator) run with this crate's
//! nodes and step fields, as `hoi-bt test` runs them.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::sync::Arc;

use bt_engine::Registry;

#[test]
fn the_pour_tree_tests_pass() {
    let mut registry = Registry::with_builtins();
    registry.add_plugin(hoi_nodes::plugin).unwrap();
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../trees/pour.test.yaml");
    let report = bt_engine::tree_test::run_file_with(
        &file,
        &Arc::new(registry),
        &hoi_nodes::tree_test_steps::tree_test_steps(),
    );
    assert!(report.cases.len() >= 9, "{}", report.render_failures());
    assert_eq!(report.failed(), 0, "{}", report.render_failures());
}
