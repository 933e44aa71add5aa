//! # hoi-groot2 — the Groot2 monitor protocol, both ways
//! [`Groot2Server::start`] binds a ZeroMQ REP socket on PORT and a PUB socket on PORT+1
//! (127.0.0.1 unless another host is written) and answers as BehaviorTree.CPP 4.10's
//! `Groot2Publisher` does, byte for byte: the tree XML (`T`), statuses (`S`), blackboards
//! (`B`), hooks (`I R U A X D`, breakpoints announced with `N` on PUB), recording (`r t`),
//! error frames and the 5 s heartbeat. [`Groot2Handle::attach`] serves a [`bt_engine::Tree`];
//! [`Groot2Handle::publish`] after every tick applies hook changes, snapshots the blackboard
//! when asked, and puts every hook change in the trace. Hooks that change results are refused
//! unless [`ServerOptions::allow_result_hooks`]; the protocol has no authentication.
//! Protocol uids are the engine's plus one (BehaviorTree.CPP counts from 1), as traces write
//! them. The other way, [`Groot2Client`] asks any publisher (hoi-bt's or BehaviorTree.CPP's)
//! for `T`, `S` and `B`, and [`RemoteTree`] makes its XML and statuses an engine snapshot.

pub mod client;
pub mod hooks;
pub mod model;
pub mod remote;
mod server;
pub mod wire;

pub use client::Groot2Client;
pub use remote::RemoteTree;
pub use server::{Groot2Handle, Groot2Server, ServerOptions, parse_address};

/// What can go wrong starting or feeding a server.
#[derive(Debug, thiserror::Error)]
pub enum Groot2Error {
    /// The address is not `[HOST:]PORT`.
    #[error("`{address}` is not a Groot2 address: {reason}")]
    Address {
        /// The address as written.
        address: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A socket could not be bound.
    #[error("cannot listen on {address}: {source} (is another monitor or robot using the port?)")]
    Bind {
        /// `host:port`.
        address: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// ZeroMQ refused a socket.
    #[error("ZeroMQ: {0}")]
    Zmq(String),
    /// The server thread or its runtime could not start.
    #[error("cannot start the Groot2 server thread: {0}")]
    Runtime(std::io::Error),
    /// The tree cannot be described as BehaviorTree.CPP would.
    #[error("cannot serve this tree over Groot2: {0}")]
    Model(String),
    /// A client could not reach the publisher, or no reply came in time.
    #[error("{0}")]
    Connect(String),
    /// The publisher answered something that is not a Groot2 reply.
    #[error("not a Groot2 reply: {0}")]
    Reply(String),
    /// The publisher answered with an error frame (`["error", text]`).
    #[error("the publisher refused the request: {0}")]
    Refused(String),
    /// The tree XML a publisher sent cannot be read.
    #[error("cannot read the publisher's tree XML: {0}")]
    TreeXml(String),
}
