//! Hot reload over the simulated world (issue 23, defect 2): with the bottle grasped, a
//! cosmetic edit of the bartender tree (renaming `idle` to `idle_0`) must not restart the
//! root Sequence — `init_flags` does not run again, `grabbed` stays true, the gripper is
//! not opened. The tree is a fixture copy of `trees/pour.xml` and its include, reloaded
//! through the application's own reloader (`Control::ReloadNow`).
#![allow(clippy::unwrap_used)] // test helpers, outside `#[test]` functions

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use bt_engine::event::EventLog;
use bt_engine::{ScopeId, SimClock, Tree, Value, format};
use hoi_bt::App;
use hoi_bt::episode::scenario::with_liquid;
use hoi_bt::episode::{EpisodeConfig, SimEpisode};
use hoi_bt::run_loop::{Control, RunConfig, RunLoop};
use serde_json::Value as Json;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The value of `grabbed` as a script wrote it (`true` is stored as 1.0).
fn grabbed(tree: &Tree) -> bool {
    matches!(
        tree.blackboard().get(ScopeId::ROOT, "grabbed"),
        Some(Value::Double(d)) if *d == 1.0
    )
}

#[test]
fn renaming_idle_with_the_bottle_grasped_keeps_the_bottle() {
    let dir = tempfile::tempdir().unwrap();
    let data = root().join("tests/data/reload");
    for f in ["pour.xml", "pour-skills.xml"] {
        std::fs::copy(data.join(f), dir.path().join(f)).unwrap();
    }
    let tree_file = dir.path().join("pour.xml");

    let scenario = hoi_sim::scenario::Scenario::approach_grab().unwrap();
    let mut config = EpisodeConfig::new(with_liquid(scenario, 30));
    config.skills = root().join("skills");
    let episode = SimEpisode::new(&config).unwrap();
    let registry = App::new().registry().unwrap();
    let clock = SimClock::new();
    let mut tree = Tree::builder(registry)
        .clock(Arc::new(clock.clone()))
        .resources(episode.resources(&config.skills))
        .build(format::load_file(&tree_file).unwrap())
        .unwrap();
    let log = EventLog::default();
    tree.add_sink(Box::new(log.clone()));
    let run_config = RunConfig::headless(Duration::from_millis(20), Some(Duration::from_secs(60)));
    let mut run_loop = RunLoop::new(tree, clock, run_config)
        .with_reload(tree_file.clone(), false)
        .unwrap()
        .with_world(Box::new(episode));
    let controls = run_loop.controls();
    let edited = std::fs::read_to_string(&tree_file).unwrap().replace(
        r#"<AlwaysSuccess name="idle"/>"#,
        r#"<AlwaysSuccess name="idle_0"/>"#,
    );
    assert!(edited.contains("idle_0"), "the fixture still names `idle`");
    let mut reload_tick = None;
    run_loop.run(&mut |tree, _| match reload_tick {
        None if grabbed(tree) => {
            std::fs::write(&tree_file, &edited).unwrap();
            controls.send(Control::ReloadNow).unwrap();
            reload_tick = Some(tree.tick_number());
        }
        // Half a simulated second after the reload is enough to see a restart.
        Some(t) if tree.tick_number() > t + 25 => {
            let _ = controls.send(Control::Quit);
        }
        _ => {}
    });
    let reload_tick = reload_tick.expect("the bottle was grabbed");
    let events = log.snapshot();
    let after = |e: &&Json| e["tick"].as_u64().is_some_and(|t| t > reload_tick);

    let reloads: Vec<&Json> = events.iter().filter(|e| e["event"] == "reload").collect();
    assert_eq!(reloads.len(), 1, "{reloads:?}");
    assert_eq!(reloads[0]["ok"], true, "{reloads:?}");
    let nodes = events
        .iter()
        .find(|e| e["event"] == "reload_nodes")
        .unwrap();
    assert_eq!(nodes["kept"][0], "Pour/bartender", "{nodes}");
    assert_eq!(nodes["halted"], serde_json::json!([]), "{nodes}");

    let init_writes = events
        .iter()
        .filter(|e| e["event"] == "blackboard" && e["writer"] == "Pour/bartender/init_flags")
        .count();
    assert_eq!(
        init_writes, 2,
        "init_flags wrote `poured` and `grabbed` once, before the reload"
    );
    assert!(grabbed(run_loop.tree()), "`grabbed` stays true");
    let opened: Vec<&Json> = events
        .iter()
        .filter(after)
        .filter(|e| e["event"] == "status" && e["type"] == "Gripper")
        .collect();
    assert!(
        opened.is_empty(),
        "no gripper node ran after the reload: {opened:?}"
    );
    let robot_after: Vec<&Json> = events
        .iter()
        .filter(after)
        .filter(|e| e["event"] == "robot")
        .collect();
    assert!(!robot_after.is_empty());
    assert!(
        robot_after.iter().all(|e| !e["grasped"].is_null()),
        "the bottle stays in the gripper"
    );
}
