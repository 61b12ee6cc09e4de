//! What both versions' decoders produce: frames, damage reports, counters.

use crate::{v1, v2, Version};

/// Data-link escape: the first byte of every frame (`packet.h`: `DLE 0x10`).
pub const DLE: u8 = 0x10;
/// Start of text: the second byte of every frame (`STX 0x02`).
pub const STX: u8 = 0x02;
/// End of text: closes a v2 frame (v1 has no trailer).
pub const ETX: u8 = 0x03;

/// One frame as received, its check passed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// Type byte (see [`crate::message::kind`]).
    pub kind: u8,
    /// v2 flags (see [`v2::flags`]); 0 in v1.
    pub flags: u8,
    /// v2 sequence number; 0 in v1.
    pub seq: u8,
    /// The data bytes, unstuffed.
    pub payload: Vec<u8>,
}

/// What a decoder reports for a run of input bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Event {
    /// A frame whose check (sum or CRC) passed.
    Frame(Frame),
    /// A delimited frame whose check failed or whose length field lies:
    /// the receiver may answer SEND_AGAIN.
    Corrupt,
}

/// Decoder counters: what arrived and what was thrown away.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DecoderStats {
    /// Frames accepted.
    pub frames: u64,
    /// Frames rejected by their check or an inconsistent length.
    pub corrupt: u64,
    /// Frames dropped because they grew past the length limit.
    pub oversized: u64,
    /// Frames cut short by a new DLE STX (v2) and restarted there.
    pub aborted: u64,
    /// Bytes skipped while hunting for DLE STX.
    pub garbage_bytes: u64,
}

/// A streaming decoder of either version: feed it bytes as they arrive, in
/// any chunking; it never panics and never allocates more than one frame.
#[derive(Debug, Clone)]
pub enum Decoder {
    /// The thesis's framing.
    V1(v1::Decoder),
    /// Stuffed, CRC-checked framing.
    V2(v2::Decoder),
}

impl Decoder {
    /// A decoder for `version` with the default length limit.
    pub fn new(version: Version) -> Self {
        match version {
            Version::V1 => Decoder::V1(v1::Decoder::new()),
            Version::V2 => Decoder::V2(v2::Decoder::new()),
        }
    }

    /// Feed bytes; events are appended to `out`.
    pub fn push(&mut self, bytes: &[u8], out: &mut Vec<Event>) {
        match self {
            Decoder::V1(d) => d.push(bytes, out),
            Decoder::V2(d) => d.push(bytes, out),
        }
    }

    /// Counters so far.
    pub fn stats(&self) -> DecoderStats {
        match self {
            Decoder::V1(d) => d.stats(),
            Decoder::V2(d) => d.stats(),
        }
    }
}
