//! Built-in leaves that check (BehaviorTree.CPP's `conditions/`), and `TestCondition`.

mod script_condition;
mod test_condition;

pub use script_condition::ScriptCondition;
pub use test_condition::TestCondition;
