//! The network graph reader (a graph file or a network scenario's `[graph]` table): any text
//! either becomes a digraph or an error, never a panic or an abort.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = lacs_scenario::network::parse_graph("fuzz.toml", text) {
        let _ = e.to_string();
    }
});
