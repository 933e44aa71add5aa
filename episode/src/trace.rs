//! The trace events of an episode, typed: the one schema the writer ([`crate::sim`]), the
//! inspector and `hoi-bt replay` share (docs/trace.md documents it).
//!
//! The simulated world writes `robot` (after each tick's world steps), `scene` (at
//! `--scene-hz`) and `prediction` (at each perception step) through
//! [`bt_engine::Tree::emit_custom`]; `log` lines come from the engine's own log. In the trace
//! file each is one JSON object with `event` (the kind), `tick` and `time_s` in front of the
//! fields below. Readers are lenient: fields they do not know are ignored and missing optional
//! fields take their defaults, so other producers (a real robot's driver) may write less.

use std::collections::BTreeMap;

use bt_engine::Tree;
use serde::{Deserialize, Serialize, Serializer};
use serde_json::{Map, Value};

/// A pose: position (m) and orientation quaternion `w, x, y, z`.
pub type Pose7 = [f64; 7];

/// A trace event written through [`emit`].
pub trait TraceEvent: Serialize {
    /// The event's kind, its `event` field (`robot`, `scene`, `prediction`).
    const KIND: &'static str;
}

/// Writes `event` into the tree's trace (every sink) as a custom event of its kind.
pub fn emit<E: TraceEvent>(tree: &mut Tree, event: &E) {
    match serde_json::to_value(event) {
        Ok(Value::Object(fields)) => tree.emit_custom(E::KIND, &fields),
        Ok(_) => tree.emit_custom(E::KIND, &Map::new()),
        Err(e) => tree.log(
            bt_engine::event::LogLevel::Error,
            &format!("cannot write a `{}` event: {e}", E::KIND),
        ),
    }
}

/// Reads one event's fields (without `event`, `tick`, `time_s`).
pub fn parse<E: for<'de> Deserialize<'de>>(
    fields: &Map<String, Value>,
) -> Result<E, serde_json::Error> {
    E::deserialize(Value::Object(fields.clone()))
}

/// The pose as the trace writes it.
pub fn pose7(p: &hoi_robot::Pose) -> Pose7 {
    [
        p.position.x,
        p.position.y,
        p.position.z,
        p.orientation.w,
        p.orientation.i,
        p.orientation.j,
        p.orientation.k,
    ]
}

/// The command the arm or gripper is executing, and who owns it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotCommand {
    /// The owning node's uid, numbered as the trace's `tree` event numbers it (from 1).
    #[serde(default)]
    pub owner: Option<u32>,
    /// The owning node's path.
    #[serde(default)]
    pub node: String,
    /// `dmp`, `impedance`, `gripper` or `hold`: by the owner's node type
    /// ([`crate::sim::EpisodeConfig::command_kinds`]).
    #[serde(default)]
    pub kind: String,
    /// Progress through the command, 0…1, when it has one.
    #[serde(default)]
    pub progress: Option<f64>,
}

/// `robot`: the arm's state after the world was stepped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotEvent {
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
    /// The active arm command.
    #[serde(default)]
    pub command: Option<RobotCommand>,
    /// `ok`, `hold` or the text of the last clamp or refusal.
    #[serde(default)]
    pub safety: String,
    /// Joint angles, rad.
    #[serde(default)]
    pub q: Vec<f64>,
}

impl TraceEvent for RobotEvent {
    const KIND: &'static str = "robot";
}

/// One object of the scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneHuman {
    /// The scenario's id of the human.
    pub id: u32,
    /// Body position, m.
    pub position: [f64; 3],
    /// Heading about +Z, rad.
    #[serde(default)]
    pub heading: f64,
    /// The hand's position, m.
    #[serde(default)]
    pub hand: Option<[f64; 3]>,
    /// The instance held, if any.
    #[serde(default)]
    pub holding: Option<String>,
}

/// Where the liquid is: counts of balls (whole numbers are written without a fraction;
/// other producers may write units of volume).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Liquid {
    /// Still in the bottle.
    #[serde(default, serialize_with = "count")]
    pub in_bottle: f64,
    /// Per cup instance.
    #[serde(default, serialize_with = "counts")]
    pub in_cup: BTreeMap<String, f64>,
    /// Neither in the bottle nor in a cup.
    #[serde(default, serialize_with = "count")]
    pub spilled: f64,
}

/// The table: an axis-aligned box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// Its centre, m.
    pub center: [f64; 3],
    /// Half its size along x, y, z, m.
    pub half_extents: [f64; 3],
}

/// `scene`: the objects, the humans, the liquid and the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneEvent {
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

impl TraceEvent for SceneEvent {
    const KIND: &'static str = "scene";
}

/// One HOI prediction (the wire form of [`hoi_perception::HoiPrediction`], with its class and
/// time).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    /// The human's track id.
    pub human: u32,
    /// The object instance (`cup#1`).
    pub object: String,
    /// The interaction (`next_to`, `hold`, …).
    pub interaction: String,
    /// How far ahead it predicts, s.
    #[serde(default)]
    pub horizon_s: f64,
    /// Confidence, 0…1.
    pub confidence: f64,
    /// The object's class.
    #[serde(default)]
    pub object_class: String,
    /// The prediction's own timestamp, simulated s.
    #[serde(default)]
    pub time: f64,
}

impl From<&hoi_perception::HoiPrediction> for Prediction {
    fn from(p: &hoi_perception::HoiPrediction) -> Self {
        Prediction {
            human: p.human.0,
            object: p.instance().to_string(),
            interaction: p.interaction.name().to_string(),
            horizon_s: p.horizon_s,
            confidence: p.confidence,
            object_class: p.object_class.clone(),
            time: p.time.as_secs_f64(),
        }
    }
}

/// `prediction`: everything perception predicted in one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PredictionEvent {
    /// `sim-oracle`, `sim-model`, `stream` or `replay`.
    #[serde(default)]
    pub source: String,
    /// `fresh`, `stale` or `lost`.
    #[serde(default)]
    pub health: String,
    /// The predictions.
    #[serde(default)]
    pub predictions: Vec<Prediction>,
}

impl TraceEvent for PredictionEvent {
    const KIND: &'static str = "prediction";
}

/// `log`: a line the engine, a node or the harness logged (the engine writes it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogEvent {
    /// `info`, `warn` or `error`.
    #[serde(default)]
    pub level: String,
    /// The text.
    pub message: String,
    /// The node that logged it, when one did.
    #[serde(default)]
    pub path: Option<String>,
}

fn count<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    // Ball counts stay integers in the file (`400`, not `400.0`).
    if v.fract() == 0.0 && (0.0..9.0e15).contains(v) {
        s.serialize_u64(*v as u64)
    } else {
        s.serialize_f64(*v)
    }
}

fn counts<S: Serializer>(m: &BTreeMap<String, f64>, s: S) -> Result<S::Ok, S::Error> {
    struct Count(f64);
    impl Serialize for Count {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            count(&self.0, s)
        }
    }
    s.collect_map(m.iter().map(|(k, v)| (k, Count(*v))))
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;

    #[test]
    fn events_round_trip_and_counts_stay_integers() {
        let scene = SceneEvent {
            objects: vec![SceneObject {
                name: "cup#2".into(),
                class: "cup".into(),
                pose: [0.5, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0],
            }],
            humans: vec![],
            liquid: Some(Liquid {
                in_bottle: 390.0,
                in_cup: BTreeMap::from([("cup#2".to_string(), 10.0)]),
                spilled: 0.5,
            }),
            table: None,
        };
        let v = serde_json::to_value(&scene).unwrap();
        assert_eq!(
            v["liquid"],
            json!({"in_bottle": 390, "in_cup": {"cup#2": 10}, "spilled": 0.5})
        );
        let Value::Object(fields) = v else {
            panic!("an object")
        };
        assert_eq!(parse::<SceneEvent>(&fields).unwrap(), scene);
    }

    #[test]
    fn readers_ignore_extra_fields_and_default_missing_ones() {
        let Value::Object(fields) = json!({"tcp": [0.4, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0], "extra": 1})
        else {
            panic!("an object")
        };
        let r = parse::<RobotEvent>(&fields).unwrap();
        assert_eq!(r.safety, "");
        assert!(r.command.is_none());
        assert!(parse::<RobotEvent>(&Map::new()).is_err());
    }
}
