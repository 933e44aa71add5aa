//! `Pose`: the one port type of poses for every node (`{cup_pose}` means the same to
//! `HoiCondition`, `DmpSkill` and `ImpedanceMove`), built on [`hoi_robot::Pose`] and written
//! `x;y;z;qw;qx;qy;qz` (BT.CPP's vector convention; commas are accepted too, and `x;y;z`
//! means the world's orientation).

use std::any::Any;
use std::sync::Arc;

use bt_engine::port::parse_double;
use bt_engine::value::CustomValue;
use bt_engine::{PortValue, Value};
use hoi_perception::ObjectPose;
use hoi_robot::Pose;

/// A pose on the blackboard: metres and a unit quaternion, in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseValue(pub Pose);

impl From<ObjectPose> for PoseValue {
    fn from(p: ObjectPose) -> Self {
        PoseValue(Pose::new(p.position, p.orientation))
    }
}

impl From<Pose> for PoseValue {
    fn from(p: Pose) -> Self {
        PoseValue(p)
    }
}

impl CustomValue for PoseValue {
    fn type_name(&self) -> &str {
        "Pose"
    }
    fn to_json(&self) -> serde_json::Value {
        serde_json::json!(self.0.to_array())
    }
    fn to_literal(&self) -> String {
        self.0
            .to_array()
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(";")
    }
    fn eq_dyn(&self, other: &dyn CustomValue) -> bool {
        other
            .as_any()
            .downcast_ref::<PoseValue>()
            .is_some_and(|o| o == self)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

impl PortValue for PoseValue {
    const TYPE_NAME: &'static str = "Pose";

    fn parse(s: &str) -> Result<Self, String> {
        let parts = s
            .split([';', ','])
            .map(parse_double)
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("pose `{s}`: {e}"))?;
        let a = match parts.as_slice() {
            [x, y, z] => [*x, *y, *z, 1.0, 0.0, 0.0, 0.0],
            [x, y, z, qw, qx, qy, qz] => [*x, *y, *z, *qw, *qx, *qy, *qz],
            _ => {
                return Err(format!(
                    "`{s}` is not a pose (expected x;y;z;qw;qx;qy;qz in metres, or x;y;z)"
                ));
            }
        };
        ObjectPose::from_array(a)
            .map(PoseValue::from)
            .ok_or_else(|| format!("pose `{s}`: not finite, or a zero quaternion"))
    }

    fn from_value(v: &Value) -> Result<Self, String> {
        match v {
            Value::Custom(_) => v
                .downcast_ref::<PoseValue>()
                .copied()
                .ok_or_else(|| format!("expected Pose, found {}", v.type_name())),
            Value::Str(s) => Self::parse(s),
            other => Err(format!(
                "expected Pose, found {} `{}`",
                other.type_name(),
                other.to_literal()
            )),
        }
    }

    fn into_value(self) -> Value {
        Value::Custom(Arc::new(self))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poses_parse_and_print() {
        let p = PoseValue::parse("0.5;0.1;0.8;1;0;0;0").unwrap();
        assert_eq!(p.0.to_array(), [0.5, 0.1, 0.8, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(PoseValue::parse(&p.to_literal()).unwrap(), p);
        assert_eq!(PoseValue::parse("0.5,0.1,0.8").unwrap(), p);
        assert!(PoseValue::parse("1;2").is_err());
        assert!(PoseValue::parse("1;2;3;0;0;0;0").is_err());
        assert_eq!(PoseValue::from_value(&p.into_value()).unwrap(), p);
    }
}
