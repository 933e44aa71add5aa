//! `WaitValueUpdate`: an [`EntryUpdated`] decorator that returns RUNNING (without a
//! wake-up) until the entry is written, then ticks its child (BehaviorTree.CPP's
//! `WaitValueUpdate`, `decorators/wait_update.h`).

pub use super::skip_unless_updated::EntryUpdated as WaitValueUpdate;
