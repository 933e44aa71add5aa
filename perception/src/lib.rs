//! # hoi-perception — sensing human–object interactions
//!
//! What a collaborative robot knows about the people around it: HOI predictions
//! ("human 1 will be `next_to` cup 2 within 3 s, p = 0.71"), the tracked objects they
//! refer to, and the `Perception` sources that produce them (the simulator's oracle,
//! a JSON stream from an external model, a replayed log, and — behind the `model`
//! feature — the HOI4ABOT transformer in candle).
//!
//! This crate knows nothing of behavior trees: `hoi-nodes` binds it to the engine.
//! Status: the crate exists so the workspace follows DESIGN.md §2; its types arrive with
//! the perception issue.
