//! The simulated world as the inspector sees it: the latest `robot`, `scene` and `prediction`
//! trace events, in the harness's typed schema ([`hoi_episode::trace`], docs/trace.md), parsed
//! leniently — extra fields are ignored, and an event that does not parse is counted and
//! skipped, never a panic.

use serde_json::{Map, Value as Json};

pub use hoi_episode::trace::{
    Liquid, Pose7, Prediction, PredictionEvent as PredictionState, RobotCommand,
    RobotEvent as RobotState, SceneEvent as SceneState, SceneHuman, SceneObject, Table,
};
use hoi_episode::trace::{TraceEvent, parse};

/// A parsed value with the tick and simulated time of its event.
#[derive(Debug, Clone, PartialEq)]
pub struct Stamped<T> {
    /// The event's tick.
    pub tick: u64,
    /// The event's simulated time, s.
    pub time: f64,
    /// The value.
    pub value: T,
}

/// The latest world events.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WorldState {
    /// The last `robot` event.
    pub robot: Option<Stamped<RobotState>>,
    /// The last `scene` event.
    pub scene: Option<Stamped<SceneState>>,
    /// The last `prediction` event.
    pub prediction: Option<Stamped<PredictionState>>,
    /// World events that did not parse (the last error is kept).
    pub rejected: u64,
    /// Why the last rejected one did not parse.
    pub last_error: Option<String>,
}

/// The custom event kinds the world view reads.
pub const WORLD_KINDS: [&str; 3] = [RobotState::KIND, SceneState::KIND, PredictionState::KIND];

impl WorldState {
    /// Takes one custom event (`robot`, `scene` or `prediction`); other kinds are ignored.
    /// Returns `false` when the event was one of these kinds but did not parse.
    pub fn record(&mut self, kind: &str, tick: u64, time: f64, fields: &Map<String, Json>) -> bool {
        let result = match kind {
            RobotState::KIND => parse::<RobotState>(fields).map(|value| {
                self.robot = Some(Stamped { tick, time, value });
            }),
            SceneState::KIND => parse::<SceneState>(fields).map(|value| {
                self.scene = Some(Stamped { tick, time, value });
            }),
            PredictionState::KIND => parse::<PredictionState>(fields).map(|value| {
                self.prediction = Some(Stamped { tick, time, value });
            }),
            _ => return true,
        };
        match result {
            Ok(()) => true,
            Err(e) => {
                self.rejected += 1;
                self.last_error = Some(format!("a `{kind}` event at tick {tick}: {e}"));
                false
            }
        }
    }

    /// Whether any world event arrived.
    pub fn is_empty(&self) -> bool {
        self.robot.is_none() && self.scene.is_none() && self.prediction.is_none()
    }
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;

    fn fields(v: Json) -> Map<String, Json> {
        match v {
            Json::Object(m) => m,
            _ => Map::new(),
        }
    }

    #[test]
    fn parses_the_schema_and_ignores_extra_fields() {
        let mut w = WorldState::default();
        let ok = w.record(
            "robot",
            3,
            0.06,
            &fields(json!({
                "tcp": [0.4, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0], "tcp_speed": 0.1,
                "gripper_width": 0.08, "grasped": null, "command": null, "safety": "ok",
                "q": [0.0, -0.7, 0.0, -2.3, 0.0, 1.6, 0.8], "extra": 1
            })),
        );
        assert!(ok);
        let r = w.robot.as_ref().map(|r| &r.value);
        assert_eq!(r.map(|r| r.gripper_width), Some(0.08));
        assert!(!w.is_empty());
    }

    #[test]
    fn a_malformed_event_is_counted_not_fatal() {
        let mut w = WorldState::default();
        assert!(!w.record("robot", 1, 0.0, &fields(json!({"tcp": "here"}))));
        assert_eq!(w.rejected, 1);
        assert!(w.last_error.as_deref().unwrap_or("").contains("robot"));
        assert!(w.robot.is_none());
        assert!(w.record("other", 1, 0.0, &Map::new()));
    }
}
