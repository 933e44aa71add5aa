//! `InstanceList`: a typed list of object instances on the blackboard (the cups already
//! served, the cups given up on, each with an optional reason), and `AppendInstance`, the
//! node that adds one. `HoiCondition`'s `exclude` ports read such lists, so a tree keeps
//! sets of instances without encoding them in strings its scripts would have to parse.
//!
//! Literal form: entries separated by `;`, each `class#n` or `class#n:reason`
//! (`cup#1;cup#3:goal unreachable`); the empty string is the empty list. As JSON (traces,
//! the inspector, `--summary-json` readers): `[{"instance": "cup#1"}, {"instance":
//! "cup#3", "reason": "goal unreachable"}]`.

use std::any::Any;
use std::sync::Arc;

use bt_engine::value::CustomValue;
use bt_engine::{
    Ctx, NodeError, NodeManifest, NodeResult, PortSpec, PortValue, Status, SyncAction, Value,
};
use hoi_perception::ObjectInstance;

/// One entry of an [`InstanceList`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InstanceEntry {
    /// The object instance (`cup#2`).
    pub instance: ObjectInstance,
    /// Why it is listed, where that matters (`goal unreachable`).
    pub reason: Option<String>,
}

/// A list of distinct object instances, in the order they were added.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct InstanceList {
    entries: Vec<InstanceEntry>,
}

impl InstanceList {
    /// The empty list.
    pub fn new() -> Self {
        Self::default()
    }

    /// The entries, oldest first.
    pub fn entries(&self) -> &[InstanceEntry] {
        &self.entries
    }

    /// How many instances are listed.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether nothing is listed.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Whether `instance` is listed.
    pub fn contains(&self, instance: &ObjectInstance) -> bool {
        self.entries.iter().any(|e| &e.instance == instance)
    }

    /// Adds `instance` with `reason` unless it is listed already (a list is a set: the
    /// first entry of an instance stays, reason included). Returns whether it was added.
    pub fn add(&mut self, instance: ObjectInstance, reason: Option<String>) -> bool {
        if self.contains(&instance) {
            return false;
        }
        // `;` separates entries in the literal form.
        let reason = reason
            .map(|r| r.replace(';', ",").trim().to_owned())
            .filter(|r| !r.is_empty());
        self.entries.push(InstanceEntry { instance, reason });
        true
    }
}

impl CustomValue for InstanceList {
    fn type_name(&self) -> &str {
        "InstanceList"
    }
    fn to_json(&self) -> serde_json::Value {
        serde_json::Value::Array(
            self.entries
                .iter()
                .map(|e| {
                    let mut o = serde_json::Map::new();
                    o.insert("instance".into(), e.instance.to_string().into());
                    if let Some(r) = &e.reason {
                        o.insert("reason".into(), r.clone().into());
                    }
                    serde_json::Value::Object(o)
                })
                .collect(),
        )
    }
    fn to_literal(&self) -> String {
        self.entries
            .iter()
            .map(|e| match &e.reason {
                Some(r) => format!("{}:{r}", e.instance),
                None => e.instance.to_string(),
            })
            .collect::<Vec<_>>()
            .join(";")
    }
    fn eq_dyn(&self, other: &dyn CustomValue) -> bool {
        other
            .as_any()
            .downcast_ref::<InstanceList>()
            .is_some_and(|o| o == self)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

impl PortValue for InstanceList {
    const TYPE_NAME: &'static str = "InstanceList";

    fn parse(s: &str) -> Result<Self, String> {
        let mut list = InstanceList::new();
        for part in s.split(';').map(str::trim).filter(|p| !p.is_empty()) {
            let (instance, reason) = match part.split_once(':') {
                Some((i, r)) => (i.trim(), Some(r.trim().to_owned())),
                None => (part, None),
            };
            let instance = instance.parse::<ObjectInstance>().map_err(|e| {
                format!(
                    "`{part}` in the instance list `{s}`: {e} (expected `class#n` or `class#n:reason`, entries separated by `;`)"
                )
            })?;
            list.add(instance, reason);
        }
        Ok(list)
    }

    fn from_value(v: &Value) -> Result<Self, String> {
        match v {
            Value::Custom(_) => v
                .downcast_ref::<InstanceList>()
                .cloned()
                .ok_or_else(|| format!("expected InstanceList, found {}", v.type_name())),
            Value::Str(s) => Self::parse(s),
            other => Err(format!(
                "expected InstanceList, found {} `{}`",
                other.type_name(),
                other.to_literal()
            )),
        }
    }

    fn into_value(self) -> Value {
        Value::Custom(Arc::new(self))
    }
}

/// The `AppendInstance` node (see the module documentation).
#[derive(Debug, Default)]
pub struct AppendInstance;

impl SyncAction for AppendInstance {
    fn tick(&mut self, ctx: &mut Ctx<'_>) -> NodeResult {
        let mut list = ctx.try_input::<InstanceList>("list")?.unwrap_or_default();
        let instance = ctx
            .input::<String>("instance")?
            .parse::<ObjectInstance>()
            .map_err(|e| NodeError::new(format!("port `instance`: {e}")))?;
        let reason = ctx.try_input::<String>("reason")?;
        list.add(instance, reason);
        let count = list.len() as i64;
        ctx.set_output("list", list)?;
        if ctx.port_key("count").is_some() {
            ctx.set_output("count", Value::Int(count))?;
        }
        Ok(Status::Success)
    }
}

impl From<InstanceList> for Value {
    fn from(list: InstanceList) -> Self {
        list.into_value()
    }
}

/// The registry entry of `AppendInstance`.
pub fn append_instance_manifest() -> NodeManifest {
    NodeManifest::sync_action("AppendInstance", |_| Ok(AppendInstance))
        .describe(
            "adds an object instance (with an optional reason) to an instance list on the \
             blackboard, unless it is listed already; SUCCESS",
        )
        .port(
            PortSpec::inout::<InstanceList>("list")
                .required()
                .description(
                    "the list, a blackboard entry such as {served} (missing: the empty list); \
                     literal form `cup#1;cup#3:goal unreachable`",
                ),
        )
        .port(
            PortSpec::input::<String>("instance")
                .required()
                .description("the instance to add, e.g. {cup} (`cup#2`)"),
        )
        .port(PortSpec::input::<String>("reason").description(
            "why it is listed, e.g. {pour_failure} (`goal unreachable`); kept with the entry \
             (unset or a missing entry: no reason)",
        ))
        .port(
            PortSpec::output::<i64>("count")
                .description("the number of instances in the list afterwards (unitless)"),
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_parse_print_and_stay_sets() {
        let l = InstanceList::parse("cup#1; cup#3:goal unreachable").unwrap();
        assert_eq!(l.len(), 2);
        assert_eq!(l.entries()[1].reason.as_deref(), Some("goal unreachable"));
        assert_eq!(l.to_literal(), "cup#1;cup#3:goal unreachable");
        assert_eq!(InstanceList::parse(&l.to_literal()).unwrap(), l);
        assert!(InstanceList::parse("").unwrap().is_empty());
        let e = InstanceList::parse("cup#1;cup").unwrap_err();
        assert!(e.contains("`cup`"), "{e}");
        let mut m = l.clone();
        assert!(!m.add(ObjectInstance::new("cup", 1), Some("x".into())));
        assert_eq!(m, l);
        assert!(m.add(ObjectInstance::new("cup", 2), Some("a;b".into())));
        assert_eq!(m.to_literal(), "cup#1;cup#3:goal unreachable;cup#2:a,b");
        assert_eq!(
            m.to_json(),
            serde_json::json!([{"instance": "cup#1"}, {"instance": "cup#3", "reason": "goal unreachable"}, {"instance": "cup#2", "reason": "a,b"}])
        );
        assert_eq!(
            InstanceList::from_value(&m.clone().into_value()).unwrap(),
            m
        );
    }
}
