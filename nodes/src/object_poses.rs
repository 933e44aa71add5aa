//! Publishing object poses on the blackboard as `{<class>#<n>_pose}` entries (e.g.
//! `{cup#1_pose}`), the keys skills read their goals from. The poses come from any source —
//! the simulated detector and depth camera (`hoi_sim::object_poses`), or perception's tracks.

use bt_engine::{BlackboardError, PortValue, Tree};
use hoi_robot::Pose;

use crate::pose::PoseValue;

/// Writes `{<instance>_pose}` for each `(instance, pose)` (instance like `cup#1`) into the
/// tree's root blackboard.
pub fn write_object_poses<'a>(
    tree: &mut Tree,
    poses: impl IntoIterator<Item = (&'a str, Pose)>,
) -> Result<(), BlackboardError> {
    for (instance, pose) in poses {
        tree.set_entry(
            &format!("{instance}_pose"),
            PortValue::into_value(PoseValue(pose)),
        )?;
    }
    Ok(())
}
