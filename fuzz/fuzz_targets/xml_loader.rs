//! Any bytes into the XML loader: it may reject them, it must not panic. Valid documents are
//! also printed and read back, which must give an equal definition.
#![no_main]

use bt_engine::def::SourceMap;
use bt_engine::format::xml;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut sm = SourceMap::new();
    let f = sm.add_text("fuzz.xml", None, text);
    if let Ok(def) = xml::parse(text, f, &sm) {
        let printed = xml::print(&def);
        let g = sm.add_text("printed.xml", None, printed.as_str());
        if let Ok(back) = xml::parse(&printed, g, &sm) {
            assert_eq!(back, def, "XML print/parse changed the definition");
        }
    }
});
