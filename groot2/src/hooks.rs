//! Groot2's hooks as JSON (`groot2_protocol.h`'s `Hook`, `to_json` / `from_json`), with the
//! error texts nlohmann::json would throw for a malformed one.

use bt_engine::Status;
use serde_json::Value as Json;

use crate::wire::{status_from_name, status_name};

/// Before or after the node's tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Position {
    /// A pre-tick hook (`position: 0`).
    Pre,
    /// A post-tick hook (`position: 1`).
    Post,
}

impl Position {
    fn from_int(i: i64) -> Self {
        // BehaviorTree.CPP picks the pre-tick map for 0 and the post-tick one otherwise.
        if i == 0 {
            Position::Pre
        } else {
            Position::Post
        }
    }

    /// The protocol's number.
    pub fn as_int(self) -> i64 {
        match self {
            Position::Pre => 0,
            Position::Post => 1,
        }
    }

    /// `pre` / `post`, for log lines.
    pub fn word(self) -> &'static str {
        match self {
            Position::Pre => "pre-tick",
            Position::Post => "post-tick",
        }
    }
}

/// What a hook does when reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Wait for `U` (`mode: 0`).
    Breakpoint,
    /// Return `desired_status` at once (`mode: 1`); SUCCESS or FAILURE replace the node's result.
    Replace,
}

/// One hook as the client described it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HookSpec {
    /// Whether it fires.
    pub enabled: bool,
    /// The node's protocol uid.
    pub uid: u16,
    /// Breakpoint or replace.
    pub mode: Mode,
    /// Remove it after it fired once.
    pub once: bool,
    /// The status it returns (SUCCESS/FAILURE replace the result; others tick normally).
    pub desired_status: Status,
    /// Pre- or post-tick.
    pub position: Position,
}

/// `U`'s body.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unlock {
    /// The node's protocol uid.
    pub uid: u16,
    /// SUCCESS or FAILURE replace the result; any other text means "tick normally".
    pub desired_status: Status,
    /// Pre- or post-tick.
    pub position: Position,
    /// Remove the hook once released.
    pub remove_when_done: bool,
}

/// `R`'s body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HookKey {
    /// The node's protocol uid.
    pub uid: u16,
    /// Pre- or post-tick.
    pub position: Position,
}

fn type_word(v: &Json) -> &'static str {
    match v {
        Json::Null => "null",
        Json::Bool(_) => "boolean",
        Json::Number(_) => "number",
        Json::String(_) => "string",
        Json::Array(_) => "array",
        Json::Object(_) => "object",
    }
}

fn field<'a>(j: &'a Json, key: &str) -> Result<&'a Json, String> {
    match j {
        Json::Object(m) => m
            .get(key)
            .ok_or_else(|| format!("[json.exception.out_of_range.403] key '{key}' not found")),
        other => Err(format!(
            "[json.exception.type_error.304] cannot use at() with {}",
            type_word(other)
        )),
    }
}

fn get_bool(j: &Json, key: &str) -> Result<bool, String> {
    let v = field(j, key)?;
    v.as_bool().ok_or_else(|| {
        format!(
            "[json.exception.type_error.302] type must be boolean, but is {}",
            type_word(v)
        )
    })
}

fn get_int(j: &Json, key: &str) -> Result<i64, String> {
    let v = field(j, key)?;
    match v {
        Json::Number(n) => n
            .as_i64()
            .or_else(|| n.as_f64().map(|f| f as i64))
            .ok_or_else(|| "[json.exception.type_error.302] type must be number".to_string()),
        // nlohmann converts booleans to numbers too.
        Json::Bool(b) => Ok(i64::from(*b)),
        other => Err(format!(
            "[json.exception.type_error.302] type must be number, but is {}",
            type_word(other)
        )),
    }
}

fn get_string<'a>(j: &'a Json, key: &str) -> Result<&'a str, String> {
    let v = field(j, key)?;
    v.as_str().ok_or_else(|| {
        format!(
            "[json.exception.type_error.302] type must be string, but is {}",
            type_word(v)
        )
    })
}

fn get_uid(j: &Json) -> Result<u16, String> {
    let i = get_int(j, "uid")?;
    // `get<uint16_t>()` truncates as a static_cast does.
    Ok(i as u16)
}

/// Parses a request body as nlohmann::json does, with its error text.
pub fn parse_json(body: &[u8]) -> Result<Json, String> {
    serde_json::from_slice(body).map_err(|e| {
        format!(
            "[json.exception.parse_error.101] parse error at line {}, column {}: {e}",
            e.line(),
            e.column()
        )
    })
}

impl HookSpec {
    /// `from_json(json, Hook&)`.
    pub fn from_json(j: &Json) -> Result<HookSpec, String> {
        let enabled = get_bool(j, "enabled")?;
        let uid = get_uid(j)?;
        let once = get_bool(j, "once")?;
        let mode = if get_int(j, "mode")? == 0 {
            Mode::Breakpoint
        } else {
            Mode::Replace
        };
        let position = Position::from_int(get_int(j, "position")?);
        let desired_status = status_from_name(get_string(j, "desired_status")?)?;
        Ok(HookSpec {
            enabled,
            uid,
            mode,
            once,
            desired_status,
            position,
        })
    }

    /// `to_json(json, const Hook&)`, keys in nlohmann's (sorted) order.
    pub fn to_json(&self) -> Json {
        let mut m = serde_json::Map::new();
        m.insert(
            "desired_status".into(),
            Json::from(status_name(self.desired_status)),
        );
        m.insert("enabled".into(), Json::from(self.enabled));
        m.insert(
            "mode".into(),
            Json::from(match self.mode {
                Mode::Breakpoint => 0,
                Mode::Replace => 1,
            }),
        );
        m.insert("once".into(), Json::from(self.once));
        m.insert("position".into(), Json::from(self.position.as_int()));
        m.insert("uid".into(), Json::from(self.uid));
        Json::Object(m)
    }

    /// Whether firing it replaces the node's result without anyone releasing it.
    pub fn changes_results(&self) -> bool {
        self.mode == Mode::Replace
    }
}

impl Unlock {
    /// `U`'s fields; a `desired_status` other than SUCCESS/FAILURE means SKIPPED.
    pub fn from_json(j: &Json) -> Result<Unlock, String> {
        let uid = get_uid(j)?;
        let status = get_string(j, "desired_status")?;
        let position = Position::from_int(get_int(j, "position")?);
        let remove_when_done = get_bool(j, "remove_when_done")?;
        let desired_status = match status {
            "SUCCESS" => Status::Success,
            "FAILURE" => Status::Failure,
            _ => Status::Skipped,
        };
        Ok(Unlock {
            uid,
            desired_status,
            position,
            remove_when_done,
        })
    }
}

impl HookKey {
    /// `R`'s fields.
    pub fn from_json(j: &Json) -> Result<HookKey, String> {
        Ok(HookKey {
            uid: get_uid(j)?,
            position: Position::from_int(get_int(j, "position")?),
        })
    }
}

/// Whether a status replaces the node's result (BehaviorTree.CPP's `isStatusCompleted`).
pub fn is_completed(s: Status) -> bool {
    matches!(s, Status::Success | Status::Failure)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hook_round_trips_as_btcpp_dumps_it() {
        let j = serde_json::json!({"desired_status":"SUCCESS","enabled":true,"mode":0,"once":false,"position":0,"uid":10});
        let h = HookSpec::from_json(&j).unwrap();
        assert_eq!(h.uid, 10);
        assert_eq!(h.mode, Mode::Breakpoint);
        assert_eq!(
            serde_json::to_string(&h.to_json()).unwrap(),
            r#"{"desired_status":"SUCCESS","enabled":true,"mode":0,"once":false,"position":0,"uid":10}"#
        );
    }

    #[test]
    fn malformed_hooks_get_nlohmanns_texts() {
        let j = serde_json::json!({"enabled":true});
        assert_eq!(
            HookSpec::from_json(&j).unwrap_err(),
            "[json.exception.out_of_range.403] key 'uid' not found"
        );
        let j = serde_json::json!({"enabled":"yes"});
        assert_eq!(
            HookSpec::from_json(&j).unwrap_err(),
            "[json.exception.type_error.302] type must be boolean, but is string"
        );
        let j = serde_json::json!({"desired_status":"DONE","enabled":true,"mode":0,"once":false,"position":0,"uid":1});
        assert_eq!(
            HookSpec::from_json(&j).unwrap_err(),
            "Cannot convert this to NodeStatus: DONE"
        );
        assert!(
            parse_json(b"{nope")
                .unwrap_err()
                .starts_with("[json.exception.parse_error.101] parse error at line 1, column 2")
        );
    }

    #[test]
    fn unlock_reads_any_other_status_as_skipped() {
        let j = serde_json::json!({"uid":3,"desired_status":"RUNNING","position":0,"remove_when_done":true});
        let u = Unlock::from_json(&j).unwrap();
        assert_eq!(u.desired_status, Status::Skipped);
        assert!(u.remove_when_done);
        let j = serde_json::json!({"uid":3,"desired_status":"FAILURE","position":1,"remove_when_done":false});
        let u = Unlock::from_json(&j).unwrap();
        assert_eq!(
            (u.desired_status, u.position),
            (Status::Failure, Position::Post)
        );
    }
}
