//! The blackboard as a script sees it: a node's scope, its writes recorded and traced.

use std::collections::BTreeMap;

use crate::blackboard::{ScopeId, WriteStamp};
use crate::script::ScriptEnv;
use crate::tree::Env;
use crate::value::Value;

/// A [`ScriptEnv`] over a tree's blackboard, seen from one node.
pub(crate) struct NodeScriptEnv<'a> {
    pub env: &'a mut Env,
    pub scope: ScopeId,
    pub uid: Option<u32>,
}

impl ScriptEnv for NodeScriptEnv<'_> {
    fn get(&self, key: &str) -> Option<Value> {
        self.env.blackboard.get(self.scope, key).cloned()
    }

    fn exists(&self, key: &str) -> bool {
        self.env.blackboard.entry(self.scope, key).is_some()
    }

    fn set(&mut self, key: &str, value: Value) -> Result<(), String> {
        let stamp = WriteStamp {
            tick: self.env.tick,
            writer: self.uid,
            time: self.env.clock.now(),
        };
        let (scope, k) = self
            .env
            .blackboard
            .set_from_script(self.scope, key, value, stamp)
            .map_err(|e| e.to_string())?;
        self.env.emit_blackboard(scope, &k, self.uid);
        Ok(())
    }

    fn enum_value(&self, name: &str) -> Option<i64> {
        let enums: &BTreeMap<String, i64> = &self.env.enums;
        enums.get(name).copied()
    }
}
