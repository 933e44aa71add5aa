//! # hoi-metrics — how well perception and collaboration went
//!
//! Two families of numbers, each computed exactly as its reference defines it:
//! VidHOI triplet mAP and person-wise top-k recall/precision (as ST-Gaze computes
//! them), and the human–robot fluency metrics H-IDLE, R-IDLE, C-ACT and F-DEL
//! (Hoffman 2019) that the pouring experiment reports.
//!
//! Pure functions over plain data: no I/O beyond reading the result formats.

#![warn(missing_docs)]

pub mod error;
pub mod fluency;
pub mod results;
pub mod summary;
pub mod top_k;
pub mod triplet_map;

pub use error::InputError;
pub use fluency::{ActivityLog, FluencyMetrics, fluency};
pub use results::{BBox, FrameResult, ResultSet, iou};
pub use summary::{MeanCi, mean_ci95};
pub use top_k::{DEFAULT_KS, TopKMetrics, TopKOptions, person_wise_top_k};
pub use triplet_map::{ClassAp, MapOptions, MapReport, TripletClass, triplet_map, voc07_ap};

#[cfg(test)]
mod test_frames;
