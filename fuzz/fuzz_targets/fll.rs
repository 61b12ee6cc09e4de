//! Any bytes: the FLL reader returns an engine or an error, never panics.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = fuzzynav_fuzzy::load_str(text, fuzzynav_fuzzy::Format::Fll);
    }
});
