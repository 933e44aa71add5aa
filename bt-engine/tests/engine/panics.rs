//! A panicking node becomes FAILURE with its path in the event log; the tree carries on.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use bt_engine::prelude::*;
use bt_engine::{NodeManifest, TickMode};

use crate::support::{build, counter, events};

struct PanicsOnce {
    calls: Arc<AtomicUsize>,
}

impl SyncAction for PanicsOnce {
    fn tick(&mut self, _: &mut Ctx<'_>) -> NodeResult {
        if self.calls.fetch_add(1, Ordering::SeqCst) == 0 {
            panic!("gripper driver crashed");
        }
        Ok(Status::Success)
    }
}

fn registry() -> Registry {
    let mut r = Registry::with_builtins();
    let calls = Arc::new(AtomicUsize::new(0));
    r.register(NodeManifest::sync_action("PanicsOnce", move |_| {
        Ok(PanicsOnce {
            calls: calls.clone(),
        })
    }))
    .unwrap();
    r
}

const TREE: &str = r#"
<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Fallback>
      <PanicsOnce name="flaky"/>
      <TestAction id="backup"/>
    </Fallback>
  </BehaviorTree>
</root>"#;

#[test]
fn a_panicking_node_fails_with_its_path_logged_and_the_next_tick_proceeds() {
    let (mut tree, _clock, log) = build(TREE, registry());
    // The panic becomes the node's FAILURE, so the Fallback moves on to its backup.
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Success);
    assert_eq!(counter(&tree, "backup_ticks"), 1);
    let logs = events(&log, "log");
    let entry = logs
        .iter()
        .find(|e| e["level"] == "error")
        .expect("an error log event");
    assert_eq!(entry["path"], "Main/Fallback[0]/flaky");
    assert!(
        entry["message"]
            .as_str()
            .unwrap()
            .contains("gripper driver crashed")
    );
    let failed = events(&log, "status")
        .into_iter()
        .any(|e| e["path"] == "Main/Fallback[0]/flaky" && e["status"] == "FAILURE");
    assert!(failed);
    // Next tick: the node works again and the tree is intact.
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Success);
    assert_eq!(counter(&tree, "backup_ticks"), 1);
}
