//! `Holding`: SUCCESS while the gripper holds an object (DESIGN.md §4: the tree reads the
//! robot, not only its own flags). It asks the robot's state — the grasped object the robot
//! reports — so a tree restarted or reloaded with a bottle in the hand knows it is held and
//! never opens the gripper on it.

use bt_engine::{Condition, Ctx, NodeError, NodeManifest, NodeResult, PortSpec, Status};

use crate::robot_resource::RobotResource;

/// Whether the grasped object's name `grasped` (`bottle`, `bottle#1`) is `wanted`: the same
/// name, the same class (the part before `#`), or `*` (anything).
pub fn holds(grasped: &str, wanted: &str) -> bool {
    let wanted = wanted.trim();
    let class = |s: &str| s.split('#').next().unwrap_or(s).to_owned();
    wanted == "*" || grasped == wanted || (!wanted.contains('#') && class(grasped) == wanted)
}

/// The `Holding` node.
#[derive(Debug, Default)]
pub struct Holding;

impl Condition for Holding {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let wanted = ctx.input::<String>("object")?;
        let grasped = {
            let robot = ctx
                .resource::<RobotResource>()
                .ok_or_else(|| NodeError::new("no RobotResource in the tree's resources"))?;
            robot.lock()?.state().grasped
        };
        let held = grasped.as_deref().is_some_and(|g| holds(g, &wanted));
        if held && ctx.port_key("grasped").is_some() {
            ctx.set_output("grasped", grasped.unwrap_or_default())?;
        }
        Ok(if held {
            Status::Success
        } else {
            Status::Failure
        })
    }
}

/// The registry entry of `Holding`.
pub fn manifest() -> NodeManifest {
    NodeManifest::condition("Holding", |_| Ok(Holding))
        .describe(
            "SUCCESS while the gripper holds the object (as the robot reports it), FAILURE \
             otherwise",
        )
        .needs::<RobotResource>()
        .port(
            PortSpec::input::<String>("object")
                .default("*")
                .description(
                    "the object: a name (`bottle#1`), a class (`bottle`: any object of it), or \
                     `*` (anything)",
                ),
        )
        .port(
            PortSpec::output::<String>("grasped")
                .description("on SUCCESS: the name of the held object as the robot reports it"),
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_classes_and_any_match() {
        assert!(holds("bottle", "bottle"));
        assert!(holds("bottle#1", "bottle"));
        assert!(holds("bottle#1", "bottle#1"));
        assert!(!holds("bottle#2", "bottle#1"));
        assert!(!holds("cup#1", "bottle"));
        assert!(holds("cup#1", "*"));
    }
}
