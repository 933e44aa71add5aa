//! Any bytes into the hoi-bt/1 YAML loader: it may reject them, it must not panic. Valid
//! documents are also printed and read back, which must give an equal definition.
#![no_main]

use bt_engine::def::SourceMap;
use bt_engine::format::yaml;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut sm = SourceMap::new();
    let f = sm.add_text("fuzz.yaml", None, text);
    if let Ok(def) = yaml::parse(text, f, &sm) {
        let printed = yaml::print(&def);
        let g = sm.add_text("printed.yaml", None, printed.as_str());
        let back = yaml::parse(&printed, g, &sm);
        assert!(back.as_ref().is_ok_and(|b| *b == def), "YAML print/parse changed the definition:\n{printed}");
    }
});
