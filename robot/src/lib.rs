//! # hoi-robot — the acting side
//!
//! Everything a robot skill needs, usable without behavior trees: the `Robot` trait
//! (state, commands with ownership, safety limits, reachability), Franka Panda
//! kinematics, the Cartesian `ImpedanceController`, and Dynamic Movement Primitives
//! learned from one demonstration.
//!
//! Control maths is nalgebra `f64`; simulators and drivers convert at their boundary.

pub mod dmp;
