//! Reactive nodes tick the newly chosen child before halting the old one ("new first").

use bt_engine::{Status, TickMode};

use crate::support::{builtin, counter, position};

#[test]
fn reactive_fallback_starts_the_new_child_before_halting_the_old() {
    let (mut tree, _clock, log) = builtin(
        r#"
<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <ReactiveFallback>
      <Sequence>
        <TestCondition id="human" value="{human}"/>
        <TestAction id="serve" running="3" name="serve"/>
      </Sequence>
      <TestAction id="idle" running="-1" name="idle"/>
    </ReactiveFallback>
  </BehaviorTree>
</root>"#,
    );
    tree.set_entry("human", false.into()).unwrap();
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    assert_eq!(counter(&tree, "idle_starts"), 1);
    tree.set_entry("human", true.into()).unwrap();
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    assert_eq!(counter(&tree, "idle_halts"), 1);
    assert_eq!(counter(&tree, "serve_starts"), 1);
    let started = position(&log, |e| {
        e["event"] == "status" && e["name"] == "serve" && e["status"] == "RUNNING"
    })
    .unwrap();
    let halted = position(&log, |e| {
        e["event"] == "status"
            && e["name"] == "idle"
            && e["prev"] == "RUNNING"
            && e["status"] == "IDLE"
    })
    .unwrap();
    assert!(
        started < halted,
        "new child must start before the old one is halted"
    );
}

#[test]
fn reactive_sequence_halts_the_running_action_when_its_condition_flips() {
    let (mut tree, _clock, _log) = builtin(
        r#"
<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <ReactiveSequence>
      <TestCondition id="safe" value="{safe}"/>
      <TestAction id="move" running="-1"/>
    </ReactiveSequence>
  </BehaviorTree>
</root>"#,
    );
    tree.set_entry("safe", true.into()).unwrap();
    for _ in 0..3 {
        assert_eq!(tree.tick(TickMode::ExactlyOnce).unwrap(), Status::Running);
    }
    assert_eq!(counter(&tree, "safe_ticks"), 3);
    tree.set_entry("safe", false.into()).unwrap();
    assert_eq!(tree.tick(TickMode::ExactlyOnce).unwrap(), Status::Failure);
    assert_eq!(counter(&tree, "move_halts"), 1);
    assert_eq!(counter(&tree, "move_ticks"), 3);
}
