//! Learned perception: the HOI4ABOT model in candle (the `model` feature), and everything
//! around it: the synthetic frame encoder for simulated observations, the object-class table,
//! data sets from `hoi-bt sim --record` episodes, training, evaluation and prediction.
//!
//! [`hoi4abot`] holds the model itself (one file in candle-transformers style: a
//! [`Config`] with named presets, [`Model::new`], [`Model::forward`]). Shapes, the parameter
//! count and the choices a re-implementation has to make are in `docs/perception.md`.

pub mod hoi4abot;

pub mod batch;
pub mod class_table;
pub mod dataset;
pub mod dinov2;
pub mod evaluation;
pub mod predictor;
pub mod record;
pub mod synthetic_encoder;
pub mod trainer;
pub mod training;
pub mod weights;

pub use hoi4abot::{
    Config, HORIZONS_S, Model, ModelError, Output, Pair, PairBatch, Trace, TrainStage, VarRole,
    Variant, trainable_vars, var_role,
};
