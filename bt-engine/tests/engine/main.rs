//! Behaviour of the engine as a whole: hooks, caught panics, hot reload, traces, halt order.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod fan_out;
mod halt_order;
mod hooks;
mod hostile_files;
mod includes;
mod panics;
mod reload;
mod reload_pass;
mod scale;
mod support;
mod trace;
