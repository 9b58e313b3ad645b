//! The URDF reader: any text either becomes a model or an error, never a panic or an abort.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = lacs_multibody::urdf::model_from_urdf_str(text, "fuzz.urdf") {
        let _ = e.to_string();
    }
});
