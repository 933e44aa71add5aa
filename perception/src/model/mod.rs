//! Learned perception: the HOI4ABOT model in candle (the `model` feature).
//!
//! [`hoi4abot`] holds the model itself (one file in candle-transformers style: a
//! [`Config`] with named presets, [`Model::new`], [`Model::forward`]). Shapes, the parameter
//! count and the choices a re-implementation has to make are in `docs/perception.md`.

pub mod hoi4abot;

pub use hoi4abot::{
    Config, HORIZONS_S, Model, ModelError, Output, Pair, PairBatch, Trace, TrainStage, VarRole,
    Variant, trainable_vars, var_role,
};
