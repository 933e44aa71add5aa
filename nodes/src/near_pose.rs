//! `NearPose`: SUCCESS when a pose is within a distance of a reference pose. Trees use it to
//! check that an object is still where a motion was aimed (e.g. the held cup is where the
//! bottle was brought before the tilt starts): a cup that moved since is not poured into.

use bt_engine::{Condition, Ctx, NodeError, NodeManifest, NodeResult, PortSpec, Status};

use crate::pose::PoseValue;

/// The `NearPose` node.
#[derive(Debug, Default)]
pub struct NearPose;

impl Condition for NearPose {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let pose = ctx.input::<PoseValue>("pose")?.0;
        let reference = ctx.input::<PoseValue>("reference")?.0;
        let tolerance = ctx.input::<f64>("tolerance")?;
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(NodeError::new(format!(
                "port `tolerance`: {tolerance} m must be finite and ≥ 0"
            )));
        }
        let distance = (pose.position - reference.position).norm();
        Ok(if distance <= tolerance {
            Status::Success
        } else {
            Status::Failure
        })
    }
}

/// The registry entry of `NearPose`.
pub fn manifest() -> NodeManifest {
    NodeManifest::condition("NearPose", |_| Ok(NearPose))
        .describe(
            "SUCCESS when `pose` is within `tolerance` of `reference` (positions; orientation \
             ignored), FAILURE otherwise",
        )
        .port(PortSpec::input::<PoseValue>("pose").description("the pose to check"))
        .port(PortSpec::input::<PoseValue>("reference").description("the pose to compare with"))
        .port(
            PortSpec::input::<f64>("tolerance")
                .default("0.03")
                .unit("m")
                .description("largest distance between the two positions, in m"),
        )
}
