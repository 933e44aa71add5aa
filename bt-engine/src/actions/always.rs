//! `AlwaysSuccess` and `AlwaysFailure`.

use crate::node::{NodeResult, SyncAction};
use crate::status::Status;
use crate::tree::Ctx;

/// Returns SUCCESS.
#[derive(Debug, Default, Clone, Copy)]
pub struct AlwaysSuccess;

impl SyncAction for AlwaysSuccess {
    fn tick(&mut self, _: &mut Ctx<'_>) -> NodeResult {
        Ok(Status::Success)
    }
}

/// Returns FAILURE.
#[derive(Debug, Default, Clone, Copy)]
pub struct AlwaysFailure;

impl SyncAction for AlwaysFailure {
    fn tick(&mut self, _: &mut Ctx<'_>) -> NodeResult {
        Ok(Status::Failure)
    }
}
