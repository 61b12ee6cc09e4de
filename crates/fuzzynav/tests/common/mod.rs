//! What the end-to-end tests that start `fuzzynav` processes share.

use std::process::Child;

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_fuzzynav");

/// The thesis's fig. 24 scenario (an unmapped box on the planned path),
/// the one `fuzzynav run` drives by default.
pub const SCENARIO: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenarios/fig24_unmapped_box.toml"
);

/// A child process killed when dropped (a failed test leaves nothing behind).
pub struct Proc(pub Child);

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}
