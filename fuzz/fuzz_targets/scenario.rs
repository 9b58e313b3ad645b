//! The scenario reader with `--set` overrides: the input is scenario TOML, then optionally a NUL
//! byte and NUL-separated `key.path=value` overrides. Both readers (single robot and network) see
//! the text; any error is fine, a panic or an abort is a finding.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(input) = std::str::from_utf8(data) else {
        return;
    };
    let mut parts = input.split('\0');
    let text = parts.next().unwrap_or_default();
    let overrides: Vec<String> = parts.map(str::to_owned).collect();
    let effective = if overrides.is_empty() {
        text.to_owned()
    } else {
        match lacs_scenario::apply_overrides("fuzz.toml", text, &overrides) {
            Ok(t) => t,
            Err(e) => {
                let _ = e.to_string();
                return;
            }
        }
    };
    if let Err(e) = lacs_scenario::parse("fuzz.toml", &effective) {
        let _ = e.to_string();
    }
    if let Err(e) = lacs_scenario::parse_network("fuzz.toml", &effective) {
        let _ = e.to_string();
    }
});
