//! `hoi_bt::App`'s perception source and robot driver reach `hoi-bt run` (issue 12): a run
//! over the simulated world with an `App` whose perception sees nobody and whose robot driver
//! wraps the simulated arm, counting the arm commands the nodes send through it.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use clap::Parser;
use hoi_bt::commands::run::execute;
use hoi_bt::commands::{Cli, Command};
use hoi_bt::prelude::*;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A perception source that never sees anyone.
struct Nobody;

impl Perception for Nobody {
    fn name(&self) -> String {
        "nobody".into()
    }
    fn step(&mut self, now: Duration) -> PerceptionFrame {
        PerceptionFrame {
            time: now,
            ..PerceptionFrame::default()
        }
    }
    fn health(&self, _now: Duration) -> Health {
        Health::Fresh
    }
}

/// A robot driver over the simulated arm that counts arm commands and updates.
struct Counting {
    inner: SharedRobot,
    limits: SafetyLimits,
    arm_calls: Arc<AtomicUsize>,
}

impl Counting {
    fn arm(&self) -> std::sync::MutexGuard<'_, dyn Robot + Send + 'static> {
        self.inner
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

impl Robot for Counting {
    fn state(&self) -> RobotState {
        self.arm().state()
    }
    fn limits(&self) -> &SafetyLimits {
        &self.limits
    }
    fn command_arm(
        &mut self,
        owner: CommandOwner,
        target: ImpedanceTarget,
    ) -> Result<CommandHandle, CommandRefused> {
        self.arm_calls.fetch_add(1, Ordering::SeqCst);
        self.arm().command_arm(owner, target)
    }
    fn update_arm(
        &mut self,
        handle: CommandHandle,
        target: ImpedanceTarget,
    ) -> Result<bool, CommandRefused> {
        self.arm_calls.fetch_add(1, Ordering::SeqCst);
        self.arm().update_arm(handle, target)
    }
    fn command_gripper(
        &mut self,
        owner: CommandOwner,
        command: GripperCommand,
    ) -> Result<CommandHandle, CommandRefused> {
        self.arm().command_gripper(owner, command)
    }
    fn stop(&mut self, handle: CommandHandle) -> StopOutcome {
        self.arm().stop(handle)
    }
    fn stop_owner(&mut self, owner: CommandOwner) -> Vec<CommandHandle> {
        self.arm().stop_owner(owner)
    }
    fn command_status(&self, handle: CommandHandle) -> CommandStatus {
        self.arm().command_status(handle)
    }
    fn reachability(&self, pose: &Pose) -> Reachability {
        self.arm().reachability(pose)
    }
    fn drain_safety_events(&mut self) -> Vec<SafetyEvent> {
        self.arm().drain_safety_events()
    }
}

#[test]
fn run_uses_the_apps_perception_source_and_robot_driver() {
    let dir = tempfile::tempdir().unwrap();
    let tree = dir.path().join("move.xml");
    std::fs::write(
        &tree,
        r#"<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <ImpedanceMove name="move" goal="0.4;0.1;0.45;0;1;0;0" duration="0.5" tolerance="0.05" angle_tolerance="0.5"/>
  </BehaviorTree>
</root>"#,
    )
    .unwrap();
    let arm_calls = Arc::new(AtomicUsize::new(0));
    let calls = Arc::clone(&arm_calls);
    let app = App::new()
        .perception(|_| Ok(Box::new(Nobody) as Box<dyn Perception>))
        .robot(move |_, simulated| {
            let limits = simulated
                .lock()
                .map_err(|e| e.to_string())?
                .limits()
                .clone();
            let driver: SharedRobot = Arc::new(Mutex::new(Counting {
                inner: simulated,
                limits,
                arm_calls: Arc::clone(&calls),
            }));
            Ok(driver)
        });
    let scenario = root().join("scenarios/approach-grab.yaml");
    let argv = [
        "hoi-bt",
        "run",
        tree.to_str().unwrap(),
        "--headless",
        "--scenario",
        scenario.to_str().unwrap(),
        "--particles",
        "10",
        "--seconds",
        "2",
    ];
    let Command::Run(args) = Cli::try_parse_from(argv).unwrap().command else {
        panic!("not a run command");
    };
    let outcome = execute(args, &app).unwrap();
    assert_eq!(outcome.exit_code, 0, "{}", outcome.summary);
    assert_eq!(
        outcome.summary["end"], "returned SUCCESS",
        "{}",
        outcome.summary
    );
    let episode = outcome.episode.expect("a run over the simulated world");
    assert_eq!(episode.perception, "nobody");
    assert!(
        arm_calls.load(Ordering::SeqCst) > 5,
        "the move went through the App's driver"
    );
}

#[test]
fn a_failing_robot_factory_is_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let tree = dir.path().join("move.xml");
    std::fs::write(
        &tree,
        r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Gripper action="open"/></BehaviorTree></root>"#,
    )
    .unwrap();
    let app = App::new().robot(|_, _| Err("no robot on this machine".into()));
    let argv = [
        "hoi-bt",
        "run",
        tree.to_str().unwrap(),
        "--headless",
        "--particles",
        "10",
    ];
    let Command::Run(args) = Cli::try_parse_from(argv).unwrap().command else {
        panic!("not a run command");
    };
    let err = execute(args, &app).unwrap_err();
    assert!(
        err.to_string().contains("no robot on this machine"),
        "{err}"
    );
}
