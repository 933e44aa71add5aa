//! The bytes on the wire: request and reply headers, status records, transitions, error
//! texts and MessagePack as nlohmann::json writes it (BehaviorTree.CPP 4.10's
//! `groot2_protocol.h` and `Groot2Publisher`).

use bt_engine::Status;
use serde_json::Value as Json;

/// The protocol byte BehaviorTree.CPP writes in every reply header (requests are not checked).
pub const PROTOCOL_ID: u8 = 2;
/// The size of a request header: `u8 protocol | u8 type | u32 request id LE`.
pub const REQUEST_HEADER_LEN: usize = 6;
/// The size of a reply header: the request header echoed, then the tree's 16-byte UUID.
pub const REPLY_HEADER_LEN: usize = REQUEST_HEADER_LEN + 16;

/// BehaviorTree.CPP's error texts (sent as `["error", text]`, without a header).
pub mod errors {
    /// Frame 0 was not 6 bytes.
    pub const WRONG_HEADER: &str = "wrong request header";
    /// An unknown request type.
    pub const NOT_RECOGNIZED: &str = "Request not recognized";
    /// `B`, `I`, `R`, `U` or `r` without frame 1.
    pub const TWO_PARTS: &str = "must be 2 parts message";
    /// `U` or `R` for a node or hook that does not exist.
    pub const NODE_NOT_FOUND: &str = "Node ID not found";
    /// `B` naming `ROOT` while a SubTree's root blackboard is exported too.
    pub const RESERVED_ROOT: &str = "blackboard dump request uses reserved name [ROOT] together with an external root blackboard export";
    /// `B` naming a SubTree called `ROOT` and one whose root blackboard is exported as `ROOT`.
    pub const OVERWRITE_ROOT: &str = "blackboard dump request would overwrite subtree [ROOT] with an external root blackboard export";
    /// Our own refusal (BehaviorTree.CPP has no such switch: it accepts every hook).
    pub const HOOKS_NOT_ALLOWED: &str = "hooks that change node results are disabled on this server \
         (hoi-bt: start the run with --groot-hooks)";
}

/// Request types (`groot2_protocol.h`'s `RequestType`).
pub mod request {
    /// The tree as XML.
    pub const FULLTREE: u8 = b'T';
    /// Every node's status.
    pub const STATUS: u8 = b'S';
    /// Blackboards by SubTree instance name.
    pub const BLACKBOARD: u8 = b'B';
    /// Insert (or update) a hook.
    pub const HOOK_INSERT: u8 = b'I';
    /// Remove a hook.
    pub const HOOK_REMOVE: u8 = b'R';
    /// Published on PUB when a breakpoint is reached.
    pub const BREAKPOINT_REACHED: u8 = b'N';
    /// Release a breakpoint.
    pub const BREAKPOINT_UNLOCK: u8 = b'U';
    /// The hooks as JSON.
    pub const HOOKS_DUMP: u8 = b'D';
    /// Remove every hook.
    pub const REMOVE_ALL_HOOKS: u8 = b'A';
    /// Disable every hook.
    pub const DISABLE_ALL_HOOKS: u8 = b'X';
    /// `start` / `stop` recording transitions.
    pub const TOGGLE_RECORDING: u8 = b'r';
    /// The recorded transitions (drained).
    pub const GET_TRANSITIONS: u8 = b't';
}

/// A parsed request header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RequestHeader {
    /// The protocol byte as sent (BehaviorTree.CPP does not check it).
    pub protocol: u8,
    /// The request type.
    pub kind: u8,
    /// The client's request id.
    pub id: u32,
}

impl RequestHeader {
    /// Parses frame 0; `None` unless it is exactly 6 bytes.
    pub fn parse(frame: &[u8]) -> Option<Self> {
        let b: &[u8; REQUEST_HEADER_LEN] = frame.try_into().ok()?;
        Some(RequestHeader {
            protocol: b[0],
            kind: b[1],
            id: u32::from_le_bytes([b[2], b[3], b[4], b[5]]),
        })
    }

    /// The 6 bytes of this header with `protocol` as given.
    pub fn to_bytes(self) -> [u8; REQUEST_HEADER_LEN] {
        let id = self.id.to_le_bytes();
        [self.protocol, self.kind, id[0], id[1], id[2], id[3]]
    }

    /// The 22-byte reply header: this header with the protocol forced to 2, then `uuid`.
    pub fn reply(self, uuid: &[u8; 16]) -> Vec<u8> {
        let mut out = Vec::with_capacity(REPLY_HEADER_LEN);
        out.extend_from_slice(
            &RequestHeader {
                protocol: PROTOCOL_ID,
                ..self
            }
            .to_bytes(),
        );
        out.extend_from_slice(uuid);
        out
    }
}

/// A node status as a STATUS byte (IDLE 0, RUNNING 1, SUCCESS 2, FAILURE 3, SKIPPED 4).
pub fn status_code(s: Status) -> u8 {
    match s {
        Status::Idle => 0,
        Status::Running => 1,
        Status::Success => 2,
        Status::Failure => 3,
        Status::Skipped => 4,
    }
}

/// The STATUS byte after a change from `prev` to `new`: a node back in IDLE is sent as
/// `10 + prev` (12 = "idle, was SUCCESS"), as `Groot2Publisher::callback` does.
pub fn status_after(prev: Status, new: Status) -> u8 {
    if new == Status::Idle {
        10 + status_code(prev)
    } else {
        status_code(new)
    }
}

/// The STATUS byte of a node known only by its current and last non-IDLE status (used to
/// fill the buffer when a tree is attached): 0 for a node never ticked.
pub fn status_from_state(status: Status, last_non_idle: Status) -> u8 {
    match (status, last_non_idle) {
        (Status::Idle, Status::Idle) => 0,
        (Status::Idle, last) => 10 + status_code(last),
        (s, _) => status_code(s),
    }
}

/// A status from its protocol name (`convertFromString<NodeStatus>`).
pub fn status_from_name(name: &str) -> Result<Status, String> {
    Ok(match name {
        "IDLE" => Status::Idle,
        "RUNNING" => Status::Running,
        "SUCCESS" => Status::Success,
        "FAILURE" => Status::Failure,
        "SKIPPED" => Status::Skipped,
        other => return Err(format!("Cannot convert this to NodeStatus: {other}")),
    })
}

/// A status's protocol name (`toStr(NodeStatus)`).
pub fn status_name(s: Status) -> &'static str {
    match s {
        Status::Idle => "IDLE",
        Status::Running => "RUNNING",
        Status::Success => "SUCCESS",
        Status::Failure => "FAILURE",
        Status::Skipped => "SKIPPED",
    }
}

/// Appends one 3-byte STATUS record: `u16 uid LE, u8 status`.
pub fn push_status_record(out: &mut Vec<u8>, uid: u16, code: u8) {
    out.extend_from_slice(&uid.to_le_bytes());
    out.push(code);
}

/// One recorded transition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Transition {
    /// Microseconds since recording started.
    pub micros: u64,
    /// The node's uid (BehaviorTree.CPP's numbering).
    pub uid: u16,
    /// The new status (its plain code: IDLE is 0 here, not 10 + X).
    pub status: u8,
}

/// Appends one 9-byte transition record: 6-byte LE µs, `u16 uid`, `u8 status`.
pub fn push_transition(out: &mut Vec<u8>, t: &Transition) {
    out.extend_from_slice(&t.micros.to_le_bytes()[..6]);
    out.extend_from_slice(&t.uid.to_le_bytes());
    out.push(t.status);
}

/// MessagePack of a JSON value exactly as `nlohmann::json::to_msgpack` writes it: object keys
/// sorted (nlohmann's objects are `std::map`s), the smallest integer form, and a double written
/// as float32 when that is lossless (`0.5` is `ca 3f000000`; rmp-serde would write float64).
pub fn msgpack(value: &Json) -> Vec<u8> {
    let mut out = Vec::new();
    write_msgpack(&mut out, value);
    out
}

fn write_msgpack(out: &mut Vec<u8>, v: &Json) {
    match v {
        Json::Null => out.push(0xc0),
        Json::Bool(false) => out.push(0xc2),
        Json::Bool(true) => out.push(0xc3),
        Json::Number(n) => {
            if let Some(u) = n.as_u64() {
                write_unsigned(out, u);
            } else if let Some(i) = n.as_i64() {
                write_negative(out, i);
            } else {
                write_float(out, n.as_f64().unwrap_or(f64::NAN));
            }
        }
        Json::String(s) => write_str(out, s),
        Json::Array(items) => {
            write_len(out, items.len(), 0x90, 15, 0xdc, 0xdd);
            for item in items {
                write_msgpack(out, item);
            }
        }
        Json::Object(map) => {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            write_len(out, keys.len(), 0x80, 15, 0xde, 0xdf);
            for k in keys {
                write_str(out, k);
                if let Some(value) = map.get(k) {
                    write_msgpack(out, value);
                }
            }
        }
    }
}

fn write_unsigned(out: &mut Vec<u8>, u: u64) {
    if u < 128 {
        out.push(u as u8);
    } else if let Ok(b) = u8::try_from(u) {
        out.extend_from_slice(&[0xcc, b]);
    } else if let Ok(h) = u16::try_from(u) {
        out.push(0xcd);
        out.extend_from_slice(&h.to_be_bytes());
    } else if let Ok(w) = u32::try_from(u) {
        out.push(0xce);
        out.extend_from_slice(&w.to_be_bytes());
    } else {
        out.push(0xcf);
        out.extend_from_slice(&u.to_be_bytes());
    }
}

fn write_negative(out: &mut Vec<u8>, i: i64) {
    if i >= -32 {
        out.push(i as i8 as u8);
    } else if let Ok(b) = i8::try_from(i) {
        out.push(0xd0);
        out.extend_from_slice(&b.to_be_bytes());
    } else if let Ok(h) = i16::try_from(i) {
        out.push(0xd1);
        out.extend_from_slice(&h.to_be_bytes());
    } else if let Ok(w) = i32::try_from(i) {
        out.push(0xd2);
        out.extend_from_slice(&w.to_be_bytes());
    } else {
        out.push(0xd3);
        out.extend_from_slice(&i.to_be_bytes());
    }
}

fn write_float(out: &mut Vec<u8>, f: f64) {
    let single = f as f32;
    if f >= f64::from(f32::MIN) && f <= f64::from(f32::MAX) && f64::from(single) == f {
        out.push(0xca);
        out.extend_from_slice(&single.to_be_bytes());
    } else {
        out.push(0xcb);
        out.extend_from_slice(&f.to_be_bytes());
    }
}

fn write_str(out: &mut Vec<u8>, s: &str) {
    let n = s.len();
    if n <= 31 {
        out.push(0xa0 | n as u8);
    } else if let Ok(b) = u8::try_from(n) {
        out.extend_from_slice(&[0xd9, b]);
    } else if let Ok(h) = u16::try_from(n) {
        out.push(0xda);
        out.extend_from_slice(&h.to_be_bytes());
    } else {
        out.push(0xdb);
        out.extend_from_slice(&(n as u32).to_be_bytes());
    }
    out.extend_from_slice(s.as_bytes());
}

fn write_len(out: &mut Vec<u8>, n: usize, fix: u8, fix_max: usize, b16: u8, b32: u8) {
    if n <= fix_max {
        out.push(fix | n as u8);
    } else if let Ok(h) = u16::try_from(n) {
        out.push(b16);
        out.extend_from_slice(&h.to_be_bytes());
    } else {
        out.push(b32);
        out.extend_from_slice(&(n as u32).to_be_bytes());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hex(s: &str) -> Vec<u8> {
        let s: String = s.chars().filter(|c| !c.is_whitespace()).collect();
        (0..s.len())
            .step_by(2)
            .map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap())
            .collect()
    }

    const UUID: &str = "3966dfc2abc74c1ea8eb1d0150e4a969";

    fn uuid() -> [u8; 16] {
        hex(UUID).try_into().unwrap()
    }

    #[test]
    fn fulltree_header_is_echoed_with_the_uuid() {
        let h = RequestHeader::parse(&hex("025401020304")).unwrap();
        assert_eq!(h.kind, request::FULLTREE);
        assert_eq!(h.id, 0x0403_0201);
        assert_eq!(h.reply(&uuid()), hex(&format!("025401020304{UUID}")));
    }

    #[test]
    fn status_and_blackboard_headers_are_echoed() {
        let s = RequestHeader::parse(&hex("02530a0b0c0d")).unwrap();
        assert_eq!(s.id, 0x0d0c_0b0a);
        assert_eq!(s.reply(&uuid()), hex(&format!("02530a0b0c0d{UUID}")));
        let b = RequestHeader::parse(&hex("024207000000")).unwrap();
        assert_eq!(b.reply(&uuid()), hex(&format!("024207000000{UUID}")));
    }

    #[test]
    fn the_protocol_byte_is_not_checked_but_forced_to_2_in_the_reply() {
        let h = RequestHeader::parse(&hex("015401020304")).unwrap();
        assert_eq!(h.protocol, 1);
        assert_eq!(h.reply(&uuid())[0], 2);
        assert_eq!(h.reply(&uuid()).len(), REPLY_HEADER_LEN);
    }

    #[test]
    fn a_header_that_is_not_6_bytes_is_refused() {
        assert_eq!(RequestHeader::parse(&hex("0254")), None);
        assert_eq!(RequestHeader::parse(&hex("02540102030405")), None);
        assert_eq!(errors::WRONG_HEADER, "wrong request header");
        assert_eq!(errors::NOT_RECOGNIZED, "Request not recognized");
    }

    #[test]
    fn status_records_pack_as_the_fixture() {
        use Status::*;
        // uid1 RUNNING, 2 SUCCESS, 3 SUCCESS, 7 RUNNING, 8 RUNNING, 9 SUCCESS, 10 RUNNING,
        // 4/5/6 idle after SUCCESS.
        let nodes = [
            (1, Running, Running),
            (2, Success, Success),
            (3, Success, Success),
            (7, Running, Running),
            (8, Running, Running),
            (9, Success, Success),
            (10, Running, Running),
            (4, Idle, Success),
            (5, Idle, Success),
            (6, Idle, Success),
        ];
        let mut out = Vec::new();
        for (uid, status, last) in nodes {
            push_status_record(&mut out, uid, status_from_state(status, last));
        }
        assert_eq!(
            out,
            hex("0100 01 0200 02 0300 02 0700 01 0800 01 0900 02 0a00 01 0400 0c 0500 0c 0600 0c")
        );
        assert_eq!(out.len(), 30);
        assert_eq!(status_after(Success, Idle), 12);
        assert_eq!(status_after(Running, Idle), 11);
        assert_eq!(status_after(Idle, Failure), 3);
        assert_eq!(status_from_state(Idle, Idle), 0);
    }

    #[test]
    fn the_reference_blackboard_is_byte_identical() {
        let bb = serde_json::json!({"MainTree": {"counter": 5567, "score": 0.87, "target": "mug"}});
        let expected = hex(
            "81 a8 4d61696e54726565 83 a7 636f756e746572 cd15bf a5 73636f7265 \
             cb3febd70a3d70a3d7 a6 746172676574 a3 6d7567",
        );
        assert_eq!(msgpack(&bb), expected);
        assert_eq!(expected.len(), 48);
        // rmp-serde reads it back to the same value.
        let back: serde_json::Value = rmp_serde::from_slice(&expected).unwrap();
        assert_eq!(back, bb);
    }

    #[test]
    fn msgpack_follows_nlohmann_for_keys_numbers_and_strings() {
        // Keys sorted whatever the insertion order.
        let mut m = serde_json::Map::new();
        m.insert("b".into(), Json::from(1));
        m.insert("a".into(), Json::Null);
        assert_eq!(msgpack(&Json::Object(m)), hex("82 a161 c0 a162 01"));
        // A float32-exact double is written as float32.
        assert_eq!(msgpack(&Json::from(0.5)), hex("ca3f000000"));
        assert_eq!(msgpack(&Json::from(-1)), hex("ff"));
        assert_eq!(msgpack(&Json::from(-33)), hex("d0df"));
        assert_eq!(msgpack(&Json::from(200)), hex("ccc8"));
        assert_eq!(msgpack(&Json::from(70000)), hex("ce00011170"));
        assert_eq!(msgpack(&Json::from("x".repeat(40)))[..2], hex("d928"));
        assert_eq!(msgpack(&Json::Bool(true)), hex("c3"));
        assert_eq!(msgpack(&Json::Null), hex("c0"));
        assert_eq!(msgpack(&serde_json::json!([1, 2])), hex("920102"));
    }

    #[test]
    fn transitions_are_9_bytes() {
        let mut out = Vec::new();
        push_transition(
            &mut out,
            &Transition {
                micros: 0x0102_0304_0506,
                uid: 10,
                status: 2,
            },
        );
        assert_eq!(out, hex("060504030201 0a00 02"));
    }

    #[test]
    fn status_names_round_trip() {
        for s in [
            Status::Idle,
            Status::Running,
            Status::Success,
            Status::Failure,
            Status::Skipped,
        ] {
            assert_eq!(status_from_name(status_name(s)), Ok(s));
        }
        assert_eq!(
            status_from_name("DONE"),
            Err("Cannot convert this to NodeStatus: DONE".to_string())
        );
    }
}
