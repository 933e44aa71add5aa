//! Built-in leaves that check (BehaviorTree.CPP's `conditions/`), and `TestCondition`.

mod test_condition;

pub use test_condition::TestCondition;
