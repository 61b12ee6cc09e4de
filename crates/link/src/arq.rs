//! Stop-and-wait ARQ settings shared by the PC client and the robot.

use crate::v2;
use crate::Version;
use std::time::Duration;

/// How the PC side retries, and how large a message may be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArqConfig {
    /// Protocol version spoken.
    pub version: Version,
    /// Payload bytes per v2 frame: longer messages are split into
    /// fragments, each acknowledged, so one bit error costs one fragment,
    /// not the whole map. 1…[`v2::MAX_PAYLOAD`].
    pub fragment: usize,
    /// Sends of one frame before the request fails.
    pub max_attempts: u32,
    /// Line time of one byte (10 bit times on an 8N1 line; zero for TCP).
    pub byte_time: Duration,
    /// Fixed allowance per exchange on top of the line time: latency both
    /// ways and the robot's processing.
    pub turnaround: Duration,
    /// Copies of each urgent (stop) frame sent back to back: the robot
    /// drops the extra ones as duplicates, and a stop survives one lost
    /// frame without waiting for a timeout.
    pub urgent_copies: u32,
    /// Largest message (reassembled payload) accepted, bytes.
    pub max_message: usize,
}

impl ArqConfig {
    /// Settings for a serial radio line of `bit_rate` bit/s.
    pub fn radio(version: Version, bit_rate: u32) -> Self {
        ArqConfig {
            version,
            fragment: 64,
            max_attempts: 40,
            byte_time: crate::transport::byte_time(bit_rate),
            turnaround: Duration::from_millis(150),
            urgent_copies: 2,
            max_message: 8192,
        }
    }

    /// Settings for TCP (no line time; a generous turnaround for a
    /// loaded machine).
    pub fn tcp(version: Version) -> Self {
        ArqConfig {
            byte_time: Duration::ZERO,
            turnaround: Duration::from_millis(500),
            fragment: v2::MAX_PAYLOAD,
            max_attempts: 10,
            ..Self::radio(version, 1200)
        }
    }

    /// How long to wait for the reply to a transmission of `sent` bytes
    /// whose reply will be about `reply` bytes long.
    pub fn timeout(&self, sent: usize, reply: usize) -> Duration {
        self.byte_time * (sent + reply) as u32 + self.turnaround
    }
}

impl Default for ArqConfig {
    /// v2 over the thesis's 1200 bit/s radio.
    fn default() -> Self {
        Self::radio(Version::V2, 1200)
    }
}
