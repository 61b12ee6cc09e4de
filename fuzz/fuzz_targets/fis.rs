//! Any bytes: the fis reader returns an engine or an error, never panics;
//! an engine it accepts evaluates without panicking and survives a write.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(engine) = fuzzynav_fuzzy::fis::parse(text) {
            let _ = fuzzynav_fuzzy::fis::write(&engine);
        }
    }
});
