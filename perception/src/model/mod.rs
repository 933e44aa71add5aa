//! The HOI4ABOT model and everything around it (feature `model`): the synthetic frame encoder
//! for simulated observations, the object-class table, data sets from `hoi-bt sim --record`
//! episodes, training and evaluation.

pub mod class_table;
pub mod dataset;
pub mod record;
pub mod synthetic_encoder;
pub mod training;
pub mod evaluation;
pub mod hoi4abot;
pub mod batch;
pub mod trainer;
pub mod weights;
pub mod predictor;
