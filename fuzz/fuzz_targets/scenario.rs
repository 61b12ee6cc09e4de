//! Any bytes as a scenario: validation refuses it with places, or it is
//! grown, planned and simulated for a few cycles — never a panic, whatever
//! numbers it holds (issue #15: absurd but finite sizes used to validate
//! and then panic in the clipper, or vanish from the map). The pipeline is
//! `fuzzynav_mission::pipeline::run_pipeline`, which the mutant corpus test
//! (`crates/mission/tests/scenario_mutants.rs`) also runs where cargo-fuzz
//! is not installed. Seed the corpus with `scenarios/*.toml`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = fuzzynav_mission::pipeline::run_pipeline(text, 5);
    }
});
