//! # hoi-metrics — how well perception and collaboration went
//!
//! Two families of numbers, each computed exactly as its reference defines it:
//! VidHOI triplet mAP and person-wise top-k recall/precision (as ST-Gaze computes
//! them), and the human–robot fluency metrics H-IDLE, R-IDLE, C-ACT and F-DEL
//! (Hoffman 2019) that the pouring experiment reports.
//!
//! Pure functions over plain data: no I/O beyond reading the result formats.
