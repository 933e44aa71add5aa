//! The simulated world as the inspector sees it: the latest `robot`, `scene` and `prediction`
//! trace events (schema in the run loop's contract, `notes/events.md`: emitted through
//! [`bt_engine::Tree::emit_custom`]), parsed leniently — extra fields are ignored, and an event
//! that does not parse is counted and skipped, never a panic.

use std::collections::BTreeMap;

use serde::Deserialize;
use serde_json::{Map, Value as Json};

/// A pose: position (m) and orientation quaternion `w, x, y, z`.
pub type Pose7 = [f64; 7];

/// The command the arm or gripper is executing, and who owns it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RobotCommand {
    /// The owning node's uid.
    #[serde(default)]
    pub owner: Option<u32>,
    /// The owning node's path or name.
    #[serde(default)]
    pub node: String,
    /// `dmp`, `impedance`, `gripper` or `hold`.
    #[serde(default)]
    pub kind: String,
    /// Progress through the command, 0…1, when it has one.
    #[serde(default)]
    pub progress: Option<f64>,
}

/// One `robot` event: the arm's state after the world was stepped.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RobotState {
    /// The tool-centre point.
    pub tcp: Pose7,
    /// Cartesian speed of the TCP, m/s.
    #[serde(default)]
    pub tcp_speed: f64,
    /// Finger opening, m.
    #[serde(default)]
    pub gripper_width: f64,
    /// The grasped object's instance name.
    #[serde(default)]
    pub grasped: Option<String>,
    /// The active command.
    #[serde(default)]
    pub command: Option<RobotCommand>,
    /// `ok`, `hold` or the text of the last clamp or refusal.
    #[serde(default)]
    pub safety: String,
    /// Joint angles, rad.
    #[serde(default)]
    pub q: Vec<f64>,
}

/// One object of the scene.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SceneObject {
    /// Instance name (`cup#1`).
    pub name: String,
    /// Class (`cup`, `bottle`).
    #[serde(default)]
    pub class: String,
    /// Its pose.
    pub pose: Pose7,
}

/// One human of the scene.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SceneHuman {
    /// Track id.
    pub id: u32,
    /// Body position, m.
    pub position: [f64; 3],
    /// Heading about +Z, rad.
    #[serde(default)]
    pub heading: f64,
    /// The hand's position, m.
    #[serde(default)]
    pub hand: Option<[f64; 3]>,
    /// The object held, if any.
    #[serde(default)]
    pub holding: Option<String>,
}

/// Where the liquid is.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Liquid {
    /// Particles (or units) still in the bottle.
    #[serde(default)]
    pub in_bottle: f64,
    /// Per cup.
    #[serde(default)]
    pub in_cup: BTreeMap<String, f64>,
    /// Spilled.
    #[serde(default)]
    pub spilled: f64,
}

/// The table: an axis-aligned box.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Table {
    /// Its centre, m.
    pub center: [f64; 3],
    /// Half its size along x, y, z, m.
    pub half_extents: [f64; 3],
}

/// One `scene` event.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SceneState {
    /// Objects on or above the table.
    #[serde(default)]
    pub objects: Vec<SceneObject>,
    /// Humans.
    #[serde(default)]
    pub humans: Vec<SceneHuman>,
    /// The liquid, when the scene has any.
    #[serde(default)]
    pub liquid: Option<Liquid>,
    /// The table, when there is one.
    #[serde(default)]
    pub table: Option<Table>,
}

/// One HOI prediction (the wire form of `hoi_perception::HoiPrediction`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Prediction {
    /// The human's track id.
    pub human: u32,
    /// The object instance.
    pub object: String,
    /// The object's class.
    #[serde(default)]
    pub object_class: String,
    /// The interaction (`next_to`, `hold`, …).
    pub interaction: String,
    /// How far ahead it predicts, s.
    #[serde(default)]
    pub horizon_s: f64,
    /// Confidence, 0…1.
    pub confidence: f64,
    /// The prediction's own timestamp, simulated seconds.
    #[serde(default)]
    pub time: f64,
}

/// One `prediction` event: everything perception predicted in one step.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct PredictionState {
    /// `sim-oracle`, `stream`, `replay` or `sim-model`.
    #[serde(default)]
    pub source: String,
    /// `fresh`, `stale` or `lost`.
    #[serde(default)]
    pub health: String,
    /// The predictions.
    #[serde(default)]
    pub predictions: Vec<Prediction>,
}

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
pub const WORLD_KINDS: [&str; 3] = ["robot", "scene", "prediction"];

impl WorldState {
    /// Takes one custom event (`robot`, `scene` or `prediction`); other kinds are ignored.
    /// Returns `false` when the event was one of these kinds but did not parse.
    pub fn record(&mut self, kind: &str, tick: u64, time: f64, fields: &Map<String, Json>) -> bool {
        fn parse<T: for<'de> Deserialize<'de>>(
            fields: &Map<String, Json>,
        ) -> Result<T, serde_json::Error> {
            T::deserialize(Json::Object(fields.clone()))
        }
        let result = match kind {
            "robot" => parse::<RobotState>(fields).map(|value| {
                self.robot = Some(Stamped { tick, time, value });
            }),
            "scene" => parse::<SceneState>(fields).map(|value| {
                self.scene = Some(Stamped { tick, time, value });
            }),
            "prediction" => parse::<PredictionState>(fields).map(|value| {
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
