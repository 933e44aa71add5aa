//! Breakpoints pause before a node's tick; forced results replace the tick and are logged.

use std::sync::mpsc;

use bt_engine::event::NodeInfo;
use bt_engine::hooks::{BreakHandler, HookAction, NodeSelector, Resume};
use bt_engine::{Status, TickMode};

use crate::support::{builtin, counter, events};

const TREE: &str = r#"
<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <TestAction id="first"/>
      <TestAction id="a" running="2" name="arm"/>
    </Sequence>
  </BehaviorTree>
</root>"#;

struct ChannelBreak {
    hit: mpsc::Sender<String>,
    resume: mpsc::Receiver<Resume>,
}

impl BreakHandler for ChannelBreak {
    fn on_break(&mut self, node: &NodeInfo, _tick: u64) -> Resume {
        self.hit.send(node.path.clone()).unwrap();
        self.resume.recv().unwrap_or(Resume::Continue)
    }
}

#[test]
fn a_breakpoint_pauses_before_the_node_is_ticked() {
    let (mut tree, _clock, log) = builtin(TREE);
    let (hit_tx, hit_rx) = mpsc::channel();
    let (resume_tx, resume_rx) = mpsc::channel();
    tree.set_break_handler(Box::new(ChannelBreak {
        hit: hit_tx,
        resume: resume_rx,
    }));
    tree.add_hook(
        NodeSelector::Path("Main/**/arm".into()),
        HookAction::Breakpoint,
    );
    let worker = std::thread::spawn(move || {
        let s = tree.tick(TickMode::Once).unwrap();
        (tree, s)
    });
    let path = hit_rx.recv().unwrap();
    assert_eq!(path, "Main/Sequence[0]/arm");
    // Paused: the node before it ran, the node itself has not been ticked.
    let statuses = events(&log, "status");
    assert!(
        statuses
            .iter()
            .any(|e| e["path"] == "Main/Sequence[0]/TestAction[0]")
    );
    assert!(!statuses.iter().any(|e| e["path"] == "Main/Sequence[0]/arm"));
    resume_tx.send(Resume::Continue).unwrap();
    let (tree, status) = worker.join().unwrap();
    assert_eq!(status, Status::Running);
    assert_eq!(counter(&tree, "a_starts"), 1);
    assert!(
        events(&log, "log")
            .iter()
            .any(|e| e["message"] == "breakpoint hit" && e["path"] == "Main/Sequence[0]/arm")
    );
}

#[test]
fn a_forced_result_skips_the_tick_and_is_logged() {
    let (mut tree, _clock, log) = builtin(TREE);
    tree.add_hook(
        NodeSelector::Path("Main/Sequence[0]/arm".into()),
        HookAction::Force {
            status: Status::Failure,
            once: true,
        },
    );
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Failure);
    assert_eq!(counter(&tree, "a_ticks"), 0);
    let logs = events(&log, "log");
    assert!(logs.iter().any(|e| {
        e["level"] == "warn"
            && e["path"] == "Main/Sequence[0]/arm"
            && e["message"]
                .as_str()
                .unwrap()
                .contains("forced result FAILURE")
    }));
    // `once`: the next tick runs the node for real.
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    assert_eq!(counter(&tree, "a_ticks"), 1);
}

#[test]
fn a_breakpoint_handler_can_force_a_result() {
    struct ForceSuccess;
    impl BreakHandler for ForceSuccess {
        fn on_break(&mut self, _: &NodeInfo, _: u64) -> Resume {
            Resume::Force(Status::Success)
        }
    }
    let (mut tree, _clock, _log) = builtin(TREE);
    tree.set_break_handler(Box::new(ForceSuccess));
    let id = tree.add_hook(NodeSelector::Uid(2), HookAction::Breakpoint);
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Success);
    assert_eq!(counter(&tree, "a_ticks"), 0);
    assert!(tree.remove_hook(id));
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
}

#[test]
fn forcing_a_result_onto_a_running_node_halts_what_it_was_doing() {
    let (mut tree, _clock, _log) = builtin(
        r#"<root BTCPP_format="4"><BehaviorTree ID="Main">
             <Sequence name="work"><TestAction id="a" running="-1"/></Sequence>
           </BehaviorTree></root>"#,
    );
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Running);
    tree.add_hook(
        NodeSelector::Path("Main/work".into()),
        HookAction::Force {
            status: Status::Success,
            once: true,
        },
    );
    assert_eq!(tree.tick(TickMode::Once).unwrap(), Status::Success);
    assert_eq!(counter(&tree, "a_halts"), 1);
}
