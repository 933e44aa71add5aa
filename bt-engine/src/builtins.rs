//! Registration of the built-in nodes.

use crate::actions::{
    AlwaysFailure, AlwaysSuccess, Script, SetBlackboard, Sleep, TestAction, UnsetBlackboard,
    WasEntryUpdated,
};
use crate::conditions::{ScriptCondition, TestCondition};
use crate::controls::{
    CASE_PORTS, Fallback, IfThenElse, Parallel, ParallelAll, ReactiveFallback, ReactiveSequence,
    Sequence, SequenceWithMemory, Switch, TryCatch, WhileDoElse, check_parallel,
    check_parallel_all, check_reactive_sequence,
};
use crate::decorators::{
    Delay, EntryUpdated, ForceFailure, ForceSuccess, Inverter, KeepRunningUntilFailure, LoopKind,
    LoopNode, Precondition, Repeat, RetryUntilSuccessful, RunOnce, Timeout, check_loop,
};
use crate::node::InlineNode;
use crate::port::PortSpec;
use crate::registry::{ChildRule, NodeConfig, NodeManifest, Registry, RegistryError};
use crate::script::script_port_type;
use crate::status::Status;
use crate::value::Value;

fn literal_id(cfg: &NodeConfig) -> Result<String, String> {
    cfg.literal("id")
        .map(str::to_string)
        .ok_or_else(|| "`id` must be a literal name, not a blackboard entry".to_string())
}

/// Registers the engine's built-in nodes.
pub fn register(r: &mut Registry) -> Result<(), RegistryError> {
    r.register(
        NodeManifest::control("Sequence", |_| Ok(Sequence::new()))
            .describe("Ticks children in order until one fails; remembers the running child"),
    )?;
    r.register(
        NodeManifest::control("AsyncSequence", |_| Ok(Sequence::asynchronous())).describe(
            "A Sequence that yields RUNNING after each child that completed synchronously",
        ),
    )?;
    r.register(
        NodeManifest::control("Fallback", |_| Ok(Fallback::new()))
            .describe("Ticks children in order until one succeeds; remembers the running child"),
    )?;
    r.register(
        NodeManifest::control("AsyncFallback", |_| Ok(Fallback::asynchronous()))
            .describe("A Fallback that yields RUNNING after each child that failed synchronously"),
    )?;
    r.register(
        NodeManifest::control("ReactiveSequence", |_| Ok(ReactiveSequence::default()))
            .describe("Re-ticks all children from the first every tick; fails as soon as one fails")
            .with_check(check_reactive_sequence),
    )?;
    r.register(
        NodeManifest::control("ReactiveFallback", |_| Ok(ReactiveFallback::default())).describe(
            "Re-ticks all children from the first every tick; succeeds as soon as one succeeds",
        ),
    )?;
    r.register(
        NodeManifest::decorator("Inverter", |_| Ok(Inverter))
            .inline(InlineNode::Inverter)
            .describe("Turns SUCCESS into FAILURE and FAILURE into SUCCESS"),
    )?;
    r.register(
        NodeManifest::decorator("Repeat", |_| Ok(Repeat::default()))
            .describe("Repeats a succeeding child num_cycles times")
            .port(
                // Not `required`: as in BT.CPP, a missing value is a tick-time error.
                PortSpec::input::<i64>("num_cycles")
                    .description("Repeat a successful child up to N times; -1 repeats forever"),
            ),
    )?;
    r.register(
        NodeManifest::sync_action("Script", |_| Ok(Script::default()))
            .describe("Runs a script on the blackboard; always SUCCESS")
            .port(
                PortSpec::input::<String>("code")
                    .with_type(script_port_type())
                    .description("Piece of code that can be parsed"),
            ),
    )?;
    r.register(
        NodeManifest::condition("ScriptCondition", |_| Ok(ScriptCondition::default()))
            .describe("SUCCESS if the script evaluates to true")
            .port(
                PortSpec::input::<String>("code")
                    .with_type(script_port_type())
                    .description("Piece of code that can be parsed. Must return false or true"),
            ),
    )?;
    r.register(
        NodeManifest::decorator("Precondition", |_| Ok(Precondition::default()))
            .describe("Ticks the child if the script `if` holds, else returns `else`")
            .port(
                PortSpec::input::<String>("if")
                    .with_type(script_port_type())
                    .description("The condition, checked before the child starts"),
            )
            .port(
                PortSpec::input::<Status>("else")
                    .default("FAILURE")
                    .description("Return status if condition is false"),
            ),
    )?;
    r.register(
        NodeManifest::sync_action("AlwaysSuccess", |_| Ok(AlwaysSuccess))
            .inline(InlineNode::AlwaysSuccess)
            .describe("Returns SUCCESS"),
    )?;
    r.register(
        NodeManifest::sync_action("AlwaysFailure", |_| Ok(AlwaysFailure))
            .inline(InlineNode::AlwaysFailure)
            .describe("Returns FAILURE"),
    )?;
    r.register(
        NodeManifest::stateful_action("TestAction", |cfg| Ok(TestAction::new(literal_id(cfg)?)))
            .describe(
                "Testing aid: RUNNING for `running` ticks, then `result`; counts \
                 <id>_ticks, <id>_starts and <id>_halts",
            )
            .port(
                PortSpec::input::<String>("id")
                    .required()
                    .description("Name under which the counters are kept"),
            )
            .port(
                PortSpec::input::<i64>("running").default("0").description(
                    "Ticks that return RUNNING, the starting tick included; -1 forever",
                ),
            )
            .port(
                PortSpec::input::<Status>("result")
                    .default("SUCCESS")
                    .description("SUCCESS or FAILURE, returned when done (read at completion)"),
            ),
    )?;
    r.register(
        NodeManifest::condition("TestCondition", |cfg| {
            Ok(TestCondition::new(literal_id(cfg)?))
        })
        .describe("Testing aid: SUCCESS iff `value` reads as true; counts <id>_ticks")
        .port(
            PortSpec::input::<String>("id")
                .required()
                .description("Name under which the tick counter is kept"),
        )
        .port(
            PortSpec::input::<Value>("value")
                .description("The value to test (true, a non-zero number, or `true`/`1`)"),
        ),
    )?;
    register_library(r)
}

fn loop_manifest(tag: &str, kind: LoopKind, value: PortSpec) -> NodeManifest {
    let check = match kind {
        LoopKind::Int => check_loop::<0>,
        LoopKind::Bool => check_loop::<1>,
        LoopKind::Double => check_loop::<2>,
        LoopKind::Str => check_loop::<3>,
    };
    NodeManifest::decorator(tag, move |cfg| {
        let fixed = match cfg.literal("queue") {
            Some(text) => Some(
                kind.parse_queue(text)
                    .map_err(|e| format!("port `queue`: {e}"))?,
            ),
            None => None,
        };
        Ok(LoopNode::new(kind, fixed))
    })
    .describe("Pops one element of `queue` per iteration into `value` and ticks the child")
    .port(PortSpec::inout::<Value>("queue").required().description(
        "The elements: a literal \"1;2;3\" or a {key} holding a list or such a string",
    ))
    .port(
        PortSpec::input::<Status>("if_empty")
            .default("SUCCESS")
            .description("Status to return if queue is empty: SUCCESS, FAILURE, SKIPPED"),
    )
    .port(value)
    .with_check(check)
}

fn entry_port(description: &'static str) -> PortSpec {
    PortSpec::input::<Value>("entry")
        .required()
        .description(description)
}

/// The rest of BehaviorTree.CPP's node library (controls, decorators and leaves beyond the
/// core set above). Script, ScriptCondition and Precondition come with the script language.
fn register_library(r: &mut Registry) -> Result<(), RegistryError> {
    // ---- controls ----
    r.register(
        NodeManifest::control("SequenceWithMemory", |_| Ok(SequenceWithMemory::default()))
            .describe(
                "A Sequence that resumes at the failed or halted child instead of restarting",
            ),
    )?;
    r.register(
        NodeManifest::control("Parallel", |_| Ok(Parallel::default()))
            .describe("Ticks all children; succeeds or fails when a threshold is reached")
            .port(
                PortSpec::input::<i64>("success_count")
                    .default("-1")
                    .description("number of children that need to succeed to trigger a SUCCESS"),
            )
            .port(
                PortSpec::input::<i64>("failure_count")
                    .default("1")
                    .description("number of children that need to fail to trigger a FAILURE"),
            )
            .with_check(check_parallel),
    )?;
    r.register(
        NodeManifest::control("ParallelAll", |_| Ok(ParallelAll::default()))
            .describe("Ticks all children until all completed; fails if max_failures failed")
            .port(
                PortSpec::input::<i64>("max_failures")
                    .default("1")
                    .description(
                        "If the number of children returning FAILURE exceeds this value, \
                 ParallelAll returns FAILURE",
                    ),
            )
            .with_check(check_parallel_all),
    )?;
    r.register(
        NodeManifest::control("IfThenElse", |_| Ok(IfThenElse::default()))
            .describe("Ticks child 1 if child 0 succeeds, else child 2 (or fails)")
            .with_children(ChildRule::Between(2, 3)),
    )?;
    r.register(
        NodeManifest::control("WhileDoElse", |_| Ok(WhileDoElse))
            .describe("Re-checks child 0 every tick and runs child 1 while it holds, else child 2")
            .with_children(ChildRule::Between(2, 3)),
    )?;
    for n in 2..=6usize {
        let mut m = NodeManifest::control(&format!("Switch{n}"), move |_| Ok(Switch::new(n)))
            .describe(format!(
                "Ticks the child of the first case_i equal to `variable`, else the last of {} \
                 children",
                n + 1
            ))
            .with_children(ChildRule::Exactly(n + 1))
            .port(PortSpec::input::<String>("variable"));
        for port in CASE_PORTS.iter().take(n) {
            m = m.port(PortSpec::input::<String>(*port));
        }
        r.register(m)?;
    }
    r.register(
        NodeManifest::control("TryCatch", |_| Ok(TryCatch::default()))
            .describe(
                "Runs children 0..N-1 as a Sequence; on failure runs the last child and fails",
            )
            .with_children(ChildRule::AtLeast(2))
            .port(
                PortSpec::input::<bool>("catch_on_halt")
                    .default("false")
                    .description(
                        "If true, execute the catch child when the node is halted during \
                         the try-block",
                    ),
            ),
    )?;

    // ---- decorators ----
    r.register(
        NodeManifest::decorator("ForceSuccess", |_| Ok(ForceSuccess))
            .inline(InlineNode::ForceSuccess)
            .describe("Returns SUCCESS when the child completes"),
    )?;
    r.register(
        NodeManifest::decorator("ForceFailure", |_| Ok(ForceFailure))
            .inline(InlineNode::ForceFailure)
            .describe("Returns FAILURE when the child completes"),
    )?;
    r.register(
        NodeManifest::decorator("RetryUntilSuccessful", |_| {
            Ok(RetryUntilSuccessful::default())
        })
        .describe("Ticks a failing child again, up to num_attempts times")
        .port(
            PortSpec::input::<i64>("num_attempts").required().description(
                "Execute again a failing child up to N times. Use -1 to create an infinite loop.",
            ),
        ),
    )?;
    r.register(
        NodeManifest::decorator("KeepRunningUntilFailure", |_| Ok(KeepRunningUntilFailure))
            .describe("Restarts a succeeding child and returns RUNNING until it fails"),
    )?;
    r.register(
        NodeManifest::decorator("Delay", |_| Ok(Delay::default()))
            .describe("Waits delay_msec milliseconds, then ticks the child")
            .port(
                PortSpec::input::<u64>("delay_msec")
                    .required()
                    .unit("ms")
                    .description("Tick the child after a few milliseconds"),
            ),
    )?;
    r.register(
        NodeManifest::decorator("Timeout", |_| Ok(Timeout::default()))
            .describe("Halts the child and fails if it runs longer than msec milliseconds")
            .port(
                PortSpec::input::<u64>("msec")
                    .required()
                    .unit("ms")
                    .description(
                        "After a certain amount of time, halt() the child if it is still running.",
                    ),
            ),
    )?;
    r.register(
        NodeManifest::decorator("RunOnce", |_| Ok(RunOnce::default()))
            .describe("Runs the child to completion once; later ticks skip or repeat its result")
            .port(
                PortSpec::input::<bool>("then_skip")
                    .default("true")
                    .description(
                        "If true, skip after the first execution, otherwise return the same \
                 NodeStatus returned once by the child.",
                    ),
            ),
    )?;
    r.register(loop_manifest(
        "LoopInt",
        LoopKind::Int,
        PortSpec::output::<i64>("value"),
    ))?;
    r.register(loop_manifest(
        "LoopBool",
        LoopKind::Bool,
        PortSpec::output::<bool>("value"),
    ))?;
    r.register(loop_manifest(
        "LoopDouble",
        LoopKind::Double,
        PortSpec::output::<f64>("value"),
    ))?;
    r.register(loop_manifest(
        "LoopString",
        LoopKind::Str,
        PortSpec::output::<String>("value"),
    ))?;
    r.register(
        NodeManifest::decorator("SkipUnlessUpdated", |_| {
            Ok(EntryUpdated::skip_unless_updated())
        })
        .describe("Ticks the child only if `entry` was written since the last look, else SKIPPED")
        .port(entry_port(
            "Skip this branch unless the blackboard value was updated",
        )),
    )?;
    r.register(
        NodeManifest::decorator("WaitValueUpdate", |_| Ok(EntryUpdated::wait_value_update()))
            .describe("Returns RUNNING until `entry` is written, then ticks the child")
            .port(entry_port(
                "Sleep until the entry in the blackboard is updated",
            )),
    )?;

    // ---- leaves ----
    r.register(
        NodeManifest::sync_action("SetBlackboard", |_| Ok(SetBlackboard))
            .describe("Writes `value` into the entry named by output_key")
            .port(
                PortSpec::input::<Value>("value")
                    .required()
                    .description("Value to be written into the output_key"),
            )
            .port(
                PortSpec::inout::<String>("output_key")
                    .required()
                    .description("Name of the blackboard entry where the value should be written"),
            ),
    )?;
    r.register(
        NodeManifest::sync_action("UnsetBlackboard", |_| Ok(UnsetBlackboard))
            .describe("Removes a blackboard entry")
            .port(
                PortSpec::input::<String>("key")
                    .required()
                    .description("Key of the entry to remove"),
            ),
    )?;
    r.register(
        NodeManifest::stateful_action("Sleep", |_| Ok(Sleep::default()))
            .describe("Returns RUNNING for msec milliseconds, then SUCCESS")
            .port(PortSpec::input::<u64>("msec").required().unit("ms")),
    )?;
    r.register(
        NodeManifest::sync_action("WasEntryUpdated", |_| Ok(WasEntryUpdated::default()))
            .describe("SUCCESS if `entry` was written since the last look, else FAILURE")
            .port(entry_port("Entry to check")),
    )?;
    Ok(())
}
