//! Registration of the built-in nodes.

use crate::actions::{AlwaysFailure, AlwaysSuccess, Script, TestAction};
use crate::conditions::{ScriptCondition, TestCondition};
use crate::controls::{Fallback, ReactiveFallback, ReactiveSequence, Sequence};
use crate::decorators::{Inverter, Precondition, Repeat};
use crate::def::NodeDef;
use crate::diagnostic::Diagnostic;
use crate::port::PortSpec;
use crate::registry::{NodeConfig, NodeManifest, Registry, RegistryError};
use crate::script::script_port_type;
use crate::status::Status;
use crate::value::Value;

fn literal_id(cfg: &NodeConfig) -> Result<String, String> {
    cfg.literal("id")
        .map(str::to_string)
        .ok_or_else(|| "`id` must be a literal name, not a blackboard entry".to_string())
}

/// BT.CPP's VerifyXML: "A ReactiveSequence cannot have more than one async child."
fn at_most_one_async_child(def: &NodeDef) -> Vec<Diagnostic> {
    def.children
        .iter()
        .filter(|c| c.type_name == "AsyncSequence")
        .skip(1)
        .map(|c| {
            Diagnostic::at(
                c.span,
                "a ReactiveSequence cannot have more than one AsyncSequence child",
                "second AsyncSequence",
            )
            .with_help("the reactive parent would interleave them; use one, or a Sequence")
        })
        .collect()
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
            .with_check(at_most_one_async_child),
    )?;
    r.register(
        NodeManifest::control("ReactiveFallback", |_| Ok(ReactiveFallback::default())).describe(
            "Re-ticks all children from the first every tick; succeeds as soon as one succeeds",
        ),
    )?;
    r.register(
        NodeManifest::decorator("Inverter", |_| Ok(Inverter))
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
            .describe("Returns SUCCESS"),
    )?;
    r.register(
        NodeManifest::sync_action("AlwaysFailure", |_| Ok(AlwaysFailure))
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
    Ok(())
}
