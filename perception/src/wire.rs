//! The JSON forms: the stream schema (version 1, `docs/perception-stream.md`) and the
//! trace's `prediction` event.
//!
//! One prediction is written the same way everywhere (stream, trace, tree tests):
//! `{"human":1,"object":"cup#2","interaction":"next_to","horizon_s":3,"confidence":0.71}`;
//! `"object":2,"object_class":"cup"` is accepted in place of `"object":"cup#2"`.

use std::time::Duration;

use serde_json::{Map, Value, json};

use crate::ids::{ObjectInstance, TrackId, is_valid_class};
use crate::interaction::Interaction;
use crate::prediction::{HoiPrediction, ObjectPose, TrackedObject};

/// The stream schema version this crate reads and writes.
pub const SCHEMA_VERSION: u64 = 1;

/// A JSON document that is not a valid message, prediction or object.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WireError {
    /// Not JSON at all.
    #[error("not JSON: {0}")]
    Json(String),
    /// JSON, but not an object.
    #[error("expected a JSON object")]
    NotAnObject,
    /// `v` missing.
    #[error("missing schema version `v` (this reader expects \"v\":1)")]
    MissingVersion,
    /// `v` names a version this reader does not know.
    #[error("unsupported schema version {0} (this reader knows version 1)")]
    UnsupportedVersion(String),
    /// A required field is absent.
    #[error("missing field `{0}`")]
    Missing(&'static str),
    /// A field has the wrong type or an out-of-range value.
    #[error("field `{field}`: {reason}")]
    Invalid {
        /// The field.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// An element of `predictions` or `objects` is invalid.
    #[error("{list}[{index}]: {error}")]
    Element {
        /// `predictions` or `objects`.
        list: &'static str,
        /// The element's index.
        index: usize,
        /// What is wrong with it.
        error: Box<WireError>,
    },
}

fn invalid(field: &'static str, reason: impl Into<String>) -> WireError {
    WireError::Invalid {
        field,
        reason: reason.into(),
    }
}

/// One message of the stream: a time stamp, predictions and object poses.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StreamMessage {
    /// The sender's time stamp in seconds (`t`), if given. Kept for logs and replays; ages
    /// are measured from arrival on the local clock, as the two clocks are not synchronised.
    pub sender_time_s: Option<f64>,
    /// The predictions, stamped with time 0 until the receiver stamps them.
    pub predictions: Vec<HoiPrediction>,
    /// The objects, stamped with time 0 until the receiver stamps them.
    pub objects: Vec<TrackedObject>,
}

impl StreamMessage {
    /// Parses one line of the stream.
    pub fn parse_line(line: &str) -> Result<Self, WireError> {
        let v: Value = serde_json::from_str(line).map_err(|e| WireError::Json(e.to_string()))?;
        Self::from_json(&v)
    }

    /// Reads a message from its JSON object.
    pub fn from_json(v: &Value) -> Result<Self, WireError> {
        let o = v.as_object().ok_or(WireError::NotAnObject)?;
        match o.get("v") {
            None => return Err(WireError::MissingVersion),
            Some(Value::Number(n)) if n.as_u64() == Some(SCHEMA_VERSION) => {}
            Some(other) => return Err(WireError::UnsupportedVersion(other.to_string())),
        }
        let sender_time_s = match o.get("t") {
            None | Some(Value::Null) => None,
            Some(t) => Some(finite(t, "t")?),
        };
        let list = |name: &'static str| -> Result<&[Value], WireError> {
            match o.get(name) {
                None | Some(Value::Null) => Ok(&[]),
                Some(Value::Array(a)) => Ok(a),
                Some(_) => Err(invalid(name, "expected an array")),
            }
        };
        let element = |list: &'static str, index: usize| {
            move |e: WireError| WireError::Element {
                list,
                index,
                error: Box::new(e),
            }
        };
        let predictions = list("predictions")?
            .iter()
            .enumerate()
            .map(|(i, p)| {
                prediction_from_json(p, Duration::ZERO).map_err(element("predictions", i))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let objects = list("objects")?
            .iter()
            .enumerate()
            .map(|(i, p)| object_from_json(p, Duration::ZERO).map_err(element("objects", i)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(StreamMessage {
            sender_time_s,
            predictions,
            objects,
        })
    }

    /// The message as one line of JSON (no trailing newline).
    pub fn to_line(&self) -> String {
        let mut o = Map::new();
        o.insert("v".into(), json!(SCHEMA_VERSION));
        if let Some(t) = self.sender_time_s {
            o.insert("t".into(), json!(t));
        }
        o.insert(
            "predictions".into(),
            Value::Array(
                self.predictions
                    .iter()
                    .map(|p| Value::Object(prediction_to_json(p)))
                    .collect(),
            ),
        );
        o.insert(
            "objects".into(),
            Value::Array(self.objects.iter().map(object_to_json).collect()),
        );
        Value::Object(o).to_string()
    }
}

fn finite(v: &Value, field: &'static str) -> Result<f64, WireError> {
    let x = v
        .as_f64()
        .ok_or_else(|| invalid(field, format!("expected a number, found {v}")))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(invalid(field, "not finite"))
    }
}

fn track_id(v: &Value, field: &'static str) -> Result<TrackId, WireError> {
    match v {
        Value::Number(n) => n
            .as_u64()
            .and_then(|n| u32::try_from(n).ok())
            .map(TrackId)
            .ok_or_else(|| invalid(field, format!("`{n}` is not a track id"))),
        Value::String(s) => s
            .parse()
            .map_err(|e: crate::ids::IdError| invalid(field, e.to_string())),
        other => Err(invalid(
            field,
            format!("expected a track id, found {other}"),
        )),
    }
}

/// Reads one prediction object (the form in the module docs), stamping it with `time`.
pub fn prediction_from_json(v: &Value, time: Duration) -> Result<HoiPrediction, WireError> {
    let o = v.as_object().ok_or(WireError::NotAnObject)?;
    let human = track_id(o.get("human").ok_or(WireError::Missing("human"))?, "human")?;
    let instance = match o.get("object").ok_or(WireError::Missing("object"))? {
        Value::String(s) => s
            .parse::<ObjectInstance>()
            .map_err(|e| invalid("object", e.to_string()))?,
        id @ Value::Number(_) => {
            let track = track_id(id, "object")?;
            let class = o
                .get("object_class")
                .ok_or(WireError::Missing("object_class"))?
                .as_str()
                .ok_or_else(|| invalid("object_class", "expected a string"))?;
            if !is_valid_class(class) {
                return Err(invalid(
                    "object_class",
                    format!("`{class}` is not a class name"),
                ));
            }
            ObjectInstance {
                class: class.to_string(),
                track,
            }
        }
        other => {
            return Err(invalid(
                "object",
                format!("expected `class#id`, found {other}"),
            ));
        }
    };
    let interaction = o
        .get("interaction")
        .ok_or(WireError::Missing("interaction"))?
        .as_str()
        .ok_or_else(|| invalid("interaction", "expected a string"))?;
    if interaction.trim().is_empty() {
        return Err(invalid("interaction", "empty"));
    }
    let horizon_s = match o.get("horizon_s") {
        None | Some(Value::Null) => 0.0,
        Some(h) => finite(h, "horizon_s")?,
    };
    if horizon_s < 0.0 {
        return Err(invalid("horizon_s", "negative"));
    }
    let confidence = finite(
        o.get("confidence")
            .ok_or(WireError::Missing("confidence"))?,
        "confidence",
    )?;
    if !(0.0..=1.0).contains(&confidence) {
        return Err(invalid(
            "confidence",
            format!("{confidence} is outside [0, 1]"),
        ));
    }
    Ok(HoiPrediction {
        time,
        human,
        object: instance.track,
        object_class: instance.class,
        interaction: Interaction::from_name(interaction),
        horizon_s,
        confidence,
    })
}

/// A prediction as its JSON object (without a time stamp).
pub fn prediction_to_json(p: &HoiPrediction) -> Map<String, Value> {
    let mut o = Map::new();
    o.insert("human".into(), json!(p.human.0));
    o.insert("object".into(), json!(p.instance().to_string()));
    o.insert("interaction".into(), json!(p.interaction.name()));
    o.insert("horizon_s".into(), json!(p.horizon_s));
    o.insert("confidence".into(), json!(p.confidence));
    o
}

/// Reads one object: `{"id":"cup#2","position":[x,y,z],"orientation":[qw,qx,qy,qz]}`
/// (metres; orientation optional, identity when absent), stamping it with `time`.
pub fn object_from_json(v: &Value, time: Duration) -> Result<TrackedObject, WireError> {
    let o = v.as_object().ok_or(WireError::NotAnObject)?;
    let instance = o
        .get("id")
        .ok_or(WireError::Missing("id"))?
        .as_str()
        .ok_or_else(|| invalid("id", "expected `class#id`"))?
        .parse::<ObjectInstance>()
        .map_err(|e| invalid("id", e.to_string()))?;
    let numbers = |field: &'static str, n: usize| -> Result<Option<Vec<f64>>, WireError> {
        match o.get(field) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::Array(a)) if a.len() == n => a
                .iter()
                .map(|x| finite(x, field))
                .collect::<Result<_, _>>()
                .map(Some),
            Some(_) => Err(invalid(field, format!("expected an array of {n} numbers"))),
        }
    };
    let p = numbers("position", 3)?.ok_or(WireError::Missing("position"))?;
    let q = numbers("orientation", 4)?.unwrap_or_else(|| vec![1.0, 0.0, 0.0, 0.0]);
    let pose = ObjectPose::from_array([p[0], p[1], p[2], q[0], q[1], q[2], q[3]])
        .ok_or_else(|| invalid("orientation", "a zero quaternion"))?;
    Ok(TrackedObject {
        instance,
        pose,
        time,
    })
}

/// An object as its JSON object.
pub fn object_to_json(o: &TrackedObject) -> Value {
    let a = o.pose.to_array();
    json!({
        "id": o.instance.to_string(),
        "position": [a[0], a[1], a[2]],
        "orientation": [a[3], a[4], a[5], a[6]],
    })
}

/// The fields of a trace `prediction` event (the engine adds `event`, `tick` and `time_s`,
/// the time the prediction was published): the prediction's JSON object plus `t`, the time
/// of the observation it rests on, in seconds.
pub fn prediction_event_fields(p: &HoiPrediction) -> Map<String, Value> {
    let mut o = prediction_to_json(p);
    o.insert("t".into(), json!(p.time.as_secs_f64()));
    o
}

/// Reads a trace `prediction` event back: the prediction (its time from `t`, else from
/// `time_s`) and the time it was published (`time_s`, else `t`), in seconds.
pub fn prediction_from_event(v: &Value) -> Result<(HoiPrediction, Duration), WireError> {
    let o = v.as_object().ok_or(WireError::NotAnObject)?;
    let seconds = |field: &'static str| -> Result<Option<f64>, WireError> {
        match o.get(field) {
            None | Some(Value::Null) => Ok(None),
            Some(x) => {
                let s = finite(x, field)?;
                if s < 0.0 {
                    Err(invalid(field, "negative"))
                } else {
                    Ok(Some(s))
                }
            }
        }
    };
    let observed = seconds("t")?;
    let published = seconds("time_s")?;
    let t = observed.or(published).ok_or(WireError::Missing("t"))?;
    let at = published.or(observed).unwrap_or(t);
    let p = prediction_from_json(v, Duration::from_secs_f64(t))?;
    Ok((p, Duration::from_secs_f64(at)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_message_round_trips() {
        let line = r#"{"v":1,"t":12.5,"predictions":[{"human":1,"object":"cup#2","interaction":"next_to","horizon_s":3,"confidence":0.71},{"human":"1","object":4,"object_class":"bottle","interaction":"wink_at","confidence":0.1}],"objects":[{"id":"cup#2","position":[0.5,0.1,0.8]}]}"#;
        let m = StreamMessage::parse_line(line).unwrap();
        assert_eq!(m.sender_time_s, Some(12.5));
        assert_eq!(m.predictions.len(), 2);
        assert_eq!(m.predictions[0].instance().to_string(), "cup#2");
        assert_eq!(m.predictions[0].interaction, Interaction::NextTo);
        assert_eq!(m.predictions[1].horizon_s, 0.0);
        assert_eq!(m.predictions[1].interaction.name(), "wink_at");
        assert_eq!(m.objects[0].pose.to_array()[3], 1.0);
        assert_eq!(StreamMessage::parse_line(&m.to_line()).unwrap(), m);
    }

    #[test]
    fn bad_messages_say_what_is_wrong() {
        let err = |l: &str| StreamMessage::parse_line(l).unwrap_err().to_string();
        assert!(err("{not json").starts_with("not JSON"));
        assert_eq!(err("[1]"), "expected a JSON object");
        assert!(err(r#"{"predictions":[]}"#).contains("missing schema version"));
        assert!(err(r#"{"v":2}"#).contains("unsupported schema version 2"));
        assert_eq!(
            err(
                r#"{"v":1,"predictions":[{"human":1,"object":"cup#2","interaction":"hold","confidence":1.5}]}"#
            ),
            "predictions[0]: field `confidence`: 1.5 is outside [0, 1]"
        );
        assert!(err(r#"{"v":1,"predictions":[{"human":1,"object":"cup","interaction":"hold","confidence":0.5}]}"#).contains("`cup` is not an object instance"));
        assert!(
            err(r#"{"v":1,"objects":[{"id":"cup#1","position":[1,2]}]}"#).contains("objects[0]")
        );
    }

    #[test]
    fn trace_events_round_trip() {
        let p = HoiPrediction {
            time: Duration::from_millis(1500),
            human: TrackId(1),
            object: TrackId(2),
            object_class: "cup".into(),
            interaction: Interaction::Hold,
            horizon_s: 0.0,
            confidence: 0.9,
        };
        let mut ev = prediction_event_fields(&p);
        ev.insert("event".into(), json!("prediction"));
        ev.insert("time_s".into(), json!(1.6));
        let (q, at) = prediction_from_event(&Value::Object(ev)).unwrap();
        assert_eq!(q, p);
        assert_eq!(at, Duration::from_secs_f64(1.6));
    }
}
