//! The client side of the protocol: [`Groot2Client`] asks a Groot2 publisher (hoi-bt's
//! [`crate::Groot2Server`] or BehaviorTree.CPP's `Groot2Publisher`) for its tree (`T`), its
//! statuses (`S`) and its blackboards (`B`) over a ZeroMQ REQ socket.
//!
//! Every request has a deadline. A REQ socket whose reply never came is stuck (ZeroMQ's REQ
//! state machine wants a reply before the next request), so after a timeout or a broken
//! connection the client drops the socket and the next request connects afresh: a server that
//! goes away and comes back is picked up again without the caller doing anything.

use std::time::Duration;

use zeromq::{ReqSocket, Socket, SocketRecv, SocketSend, ZmqMessage};

use crate::Groot2Error;
use crate::wire::{REPLY_HEADER_LEN, RequestHeader, request as kinds};

/// A reply's payload with the tree UUID its header carried.
#[derive(Debug, Clone, PartialEq)]
pub struct Reply<T> {
    /// The publisher's tree UUID (a new one after every reload on hoi-bt; a new one per
    /// publisher instance on BehaviorTree.CPP).
    pub uuid: [u8; 16],
    /// What came after the header.
    pub payload: T,
}

/// A synchronous Groot2 client (it runs its own single-threaded tokio runtime).
pub struct Groot2Client {
    runtime: tokio::runtime::Runtime,
    endpoint: String,
    socket: Option<ReqSocket>,
    next_id: u32,
    timeout: Duration,
}

impl std::fmt::Debug for Groot2Client {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Groot2Client")
            .field("endpoint", &self.endpoint)
            .field("connected", &self.socket.is_some())
            .field("timeout", &self.timeout)
            .finish()
    }
}

impl Groot2Client {
    /// A client of the publisher at `[HOST:]PORT` (default host 127.0.0.1); it connects on the
    /// first request. Each request waits at most `timeout` for its reply.
    pub fn new(address: &str, timeout: Duration) -> Result<Self, Groot2Error> {
        let (host, port) = crate::parse_address(address)?;
        let host = if host.contains(':') {
            format!("[{host}]")
        } else {
            host
        };
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(Groot2Error::Runtime)?;
        Ok(Groot2Client {
            runtime,
            endpoint: format!("tcp://{host}:{port}"),
            socket: None,
            next_id: 1,
            timeout,
        })
    }

    /// The ZeroMQ endpoint, `tcp://HOST:PORT`.
    pub fn endpoint(&self) -> &str {
        &self.endpoint
    }

    /// Whether the last request left a connected socket.
    pub fn is_connected(&self) -> bool {
        self.socket.is_some()
    }

    /// FULLTREE: the tree XML (`_uid` on every node, `_fullpath` on trees and SubTrees).
    pub fn tree(&mut self) -> Result<Reply<String>, Groot2Error> {
        let reply = self.request(kinds::FULLTREE, None)?;
        let xml = String::from_utf8(reply.payload)
            .map_err(|_| Groot2Error::Reply("the tree XML is not UTF-8".to_string()))?;
        Ok(Reply {
            uuid: reply.uuid,
            payload: xml,
        })
    }

    /// STATUS: `(uid, status byte)` records (0–4, or 10 + X for "idle, was X").
    pub fn statuses(&mut self) -> Result<Reply<Vec<(u16, u8)>>, Groot2Error> {
        let reply = self.request(kinds::STATUS, None)?;
        let bytes = &reply.payload;
        if bytes.len() % 3 != 0 {
            return Err(Groot2Error::Reply(format!(
                "a STATUS reply of {} bytes is not a whole number of 3-byte records",
                bytes.len()
            )));
        }
        let records = bytes
            .chunks_exact(3)
            .map(|r| (u16::from_le_bytes([r[0], r[1]]), r[2]))
            .collect();
        Ok(Reply {
            uuid: reply.uuid,
            payload: records,
        })
    }

    /// BLACKBOARD of the named instances (`MainTree`, SubTree instance names): the decoded
    /// msgpack, `{name: {key: value}}` (`null` when no name was known).
    pub fn blackboards(
        &mut self,
        names: &[String],
    ) -> Result<Reply<serde_json::Value>, Groot2Error> {
        let reply = self.request(kinds::BLACKBOARD, Some(names.join(";").into_bytes()))?;
        let value: serde_json::Value = rmp_serde::from_slice(&reply.payload)
            .map_err(|e| Groot2Error::Reply(format!("the blackboard reply is not msgpack: {e}")))?;
        Ok(Reply {
            uuid: reply.uuid,
            payload: value,
        })
    }

    /// One request of `kind` (with a second frame when given); the reply's UUID and the bytes
    /// of its second frame (empty for a header-only reply).
    pub fn request(
        &mut self,
        kind: u8,
        body: Option<Vec<u8>>,
    ) -> Result<Reply<Vec<u8>>, Groot2Error> {
        let id = self.next_id;
        self.next_id = self.next_id.wrapping_add(1);
        let header = RequestHeader {
            protocol: crate::wire::PROTOCOL_ID,
            kind,
            id,
        };
        let mut message = ZmqMessage::from(header.to_bytes().to_vec());
        if let Some(b) = body {
            message.push_back(b.into());
        }
        let endpoint = self.endpoint.clone();
        let timeout = self.timeout;
        let socket = self.socket.take();
        let result = self.runtime.block_on(async move {
            tokio::time::timeout(timeout, async move {
                let mut socket = match socket {
                    Some(s) => s,
                    None => {
                        let mut s = ReqSocket::new();
                        s.connect(&endpoint).await.map_err(|e| {
                            Groot2Error::Connect(format!("cannot connect to {endpoint}: {e}"))
                        })?;
                        s
                    }
                };
                socket
                    .send(message)
                    .await
                    .map_err(|e| Groot2Error::Connect(format!("sending to {endpoint}: {e}")))?;
                let reply = socket
                    .recv()
                    .await
                    .map_err(|e| Groot2Error::Connect(format!("reading from {endpoint}: {e}")))?;
                Ok::<_, Groot2Error>((socket, reply))
            })
            .await
        });
        let (socket, reply) = match result {
            Ok(Ok(pair)) => pair,
            // The socket is dropped: the next request connects again.
            Ok(Err(e)) => return Err(e),
            Err(_) => {
                return Err(Groot2Error::Connect(format!(
                    "no reply from {} within {} ms",
                    self.endpoint,
                    timeout.as_millis()
                )));
            }
        };
        self.socket = Some(socket);
        parse_reply(&header, reply.into_vec())
    }
}

/// Checks a reply's frames against the request: BehaviorTree.CPP's `["error", text]`, or the
/// 22-byte header echoing the request's type and id, then at most one payload frame.
pub fn parse_reply(
    request: &RequestHeader,
    frames: Vec<bytes::Bytes>,
) -> Result<Reply<Vec<u8>>, Groot2Error> {
    let mut frames = frames.into_iter();
    let head = frames
        .next()
        .ok_or_else(|| Groot2Error::Reply("an empty reply".to_string()))?;
    if head.as_ref() == b"error" {
        let text = frames
            .next()
            .map(|f| String::from_utf8_lossy(&f).into_owned())
            .unwrap_or_default();
        return Err(Groot2Error::Refused(text));
    }
    if head.len() != REPLY_HEADER_LEN {
        return Err(Groot2Error::Reply(format!(
            "a reply header of {} bytes (a Groot2 publisher sends {REPLY_HEADER_LEN})",
            head.len()
        )));
    }
    let echoed = RequestHeader::parse(&head[..6])
        .ok_or_else(|| Groot2Error::Reply("a malformed reply header".to_string()))?;
    if echoed.kind != request.kind || echoed.id != request.id {
        return Err(Groot2Error::Reply(format!(
            "the reply answers request `{}` #{}, not `{}` #{}",
            echoed.kind as char, echoed.id, request.kind as char, request.id
        )));
    }
    let mut uuid = [0u8; 16];
    uuid.copy_from_slice(&head[6..]);
    let payload = frames.next().map(|f| f.to_vec()).unwrap_or_default();
    Ok(Reply { uuid, payload })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hex(s: &str) -> Vec<u8> {
        (0..s.len())
            .step_by(2)
            .map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap())
            .collect()
    }

    /// The reference's STATUS fixture (groot2-protocol.md §2), read as a client reads it.
    #[test]
    fn the_reference_status_reply_parses() {
        let request = RequestHeader::parse(&hex("02530a0b0c0d")).unwrap();
        let frames = vec![
            bytes::Bytes::from(hex("02530a0b0c0d3966dfc2abc74c1ea8eb1d0150e4a969")),
            bytes::Bytes::from(hex(
                "0100010200020300020700010800010900020a000104000c05000c06000c",
            )),
        ];
        let reply = parse_reply(&request, frames).unwrap();
        assert_eq!(reply.uuid[..4], hex("3966dfc2")[..]);
        let records: Vec<(u16, u8)> = reply
            .payload
            .chunks_exact(3)
            .map(|r| (u16::from_le_bytes([r[0], r[1]]), r[2]))
            .collect();
        assert_eq!(records[0], (1, 1));
        assert_eq!(records[7], (4, 12));
        assert_eq!(records.len(), 10);
    }

    #[test]
    fn error_frames_and_mismatched_replies_are_errors() {
        let request = RequestHeader::parse(&hex("025401020304")).unwrap();
        let e = parse_reply(
            &request,
            vec!["error".into(), "Request not recognized".into()],
        )
        .unwrap_err();
        assert!(matches!(e, Groot2Error::Refused(ref t) if t == "Request not recognized"));
        // A reply to another request id.
        let e = parse_reply(
            &request,
            vec![bytes::Bytes::from(hex(
                "0254090203043966dfc2abc74c1ea8eb1d0150e4a969",
            ))],
        )
        .unwrap_err();
        assert!(e.to_string().contains("not `T`"), "{e}");
        let e = parse_reply(&request, vec![bytes::Bytes::from(hex("0254"))]).unwrap_err();
        assert!(e.to_string().contains("2 bytes"), "{e}");
    }

    #[test]
    fn the_reference_blackboard_bytes_decode() {
        let bytes = hex(concat!(
            "81a84d61696e54726565",
            "83a7636f756e746572cd15bf",
            "a573636f7265cb3febd70a3d70a3d7",
            "a6746172676574a36d7567"
        ));
        let v: serde_json::Value = rmp_serde::from_slice(&bytes).unwrap();
        assert_eq!(v["MainTree"]["counter"], 5567);
        assert_eq!(v["MainTree"]["target"], "mug");
        assert!((v["MainTree"]["score"].as_f64().unwrap() - 0.87).abs() < 1e-12);
    }

    #[test]
    fn a_server_that_is_not_there_times_out_and_the_client_stays_usable() {
        // A port nothing listens on (bound, then released).
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let mut c = Groot2Client::new(&port.to_string(), Duration::from_millis(200)).unwrap();
        assert!(c.tree().is_err());
        assert!(!c.is_connected());
        assert!(c.statuses().is_err());
    }
}
