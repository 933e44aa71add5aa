//! Any bytes into the script parser: it may reject them, it must not panic. Scripts it accepts
//! are printed and parsed back, which must give an equal syntax tree, and are evaluated on an
//! empty blackboard, which may fail but must not panic.
#![no_main]

use std::collections::HashMap;

use bt_engine::Value;
use bt_engine::script::{Script, ScriptEnv};
use libfuzzer_sys::fuzz_target;

struct MapEnv(HashMap<String, Value>);

impl ScriptEnv for MapEnv {
    fn get(&self, key: &str) -> Option<Value> {
        self.0.get(key).cloned()
    }
    fn exists(&self, key: &str) -> bool {
        self.0.contains_key(key)
    }
    fn set(&mut self, key: &str, value: Value) -> Result<(), String> {
        self.0.insert(key.to_string(), value);
        Ok(())
    }
    fn enum_value(&self, name: &str) -> Option<i64> {
        (name == "RED").then_some(1)
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(script) = Script::parse(text) {
        let printed = script.to_source();
        let back = Script::parse(&printed).expect("a printed script parses");
        assert_eq!(back, script, "print/parse changed the script");
        let _ = script.eval(&mut MapEnv(HashMap::new()));
    }
});
