//! Protocol v2: the thesis's frame made robust (the default).
//!
//! ```text
//! DLE STX | type flags seq len_lo len_hi payload[len] crc_lo crc_hi | DLE ETX
//! 0x10 0x02 <------------- stuffed: every DLE sent as DLE DLE ------> 0x10 0x03
//! ```
//! * **Stuffing**: inside the frame a data DLE is doubled, so DLE STX and
//!   DLE ETX can only ever be delimiters; a receiver that lost sync finds
//!   the next frame at the next DLE STX, whatever the data held.
//! * **CRC-16/CCITT-FALSE** (see [`crate::crc`]) over type … payload,
//!   unstuffed, low byte first, replacing the 16-bit sum.
//! * **flags** ([`flags`]) and **seq** carry the ARQ state: channel, the
//!   fragment position and an 8-bit sequence number per channel.
//! * **len** is checked against the bytes between the delimiters, and a
//!   frame longer than the limit ([`MAX_PAYLOAD`] by default) is dropped as
//!   soon as it passes the limit, so garbage cannot make a receiver buffer
//!   without bound.

use crate::crc::{crc16, Crc16};
use crate::error::EncodeError;
use crate::frame::{DecoderStats, Event, Frame, DLE, ETX, STX};

/// Largest payload of one frame. Messages longer than a fragment are split.
pub const MAX_PAYLOAD: usize = 1024;
/// Header bytes after DLE STX: type, flags, seq, len (2).
pub const HEADER_LEN: usize = 5;
/// Bytes a frame adds around its payload before stuffing:
/// DLE STX, header, CRC, DLE ETX.
pub const OVERHEAD: usize = 2 + HEADER_LEN + 2 + 2;

/// Bits of the flags byte.
pub mod flags {
    /// The frame belongs to the urgent channel (stop), which has its own
    /// sequence numbers so a stop never waits behind a long download.
    pub const URGENT: u8 = 0x01;
    /// First fragment of a message: the receiver starts a new reassembly.
    pub const FIRST: u8 = 0x02;
    /// More fragments follow.
    pub const MORE: u8 = 0x04;
    /// The payload starts with the 4-byte session identifier (little-endian)
    /// the robot handed out in its SESSION reply; the message follows it.
    /// Frames of a session that is no longer the robot's current one are
    /// refused, so nothing a departed PC left in the line is executed.
    pub const SESSION: u8 = 0x08;
    /// A reply whose sequence number is unknown (SEND_AGAIN for a frame
    /// that arrived too damaged to read it).
    pub const NO_SEQ: u8 = 0x80;
    /// The bits a request may set; a request with any other bit set is
    /// refused (the bits are reserved for later versions, and a receiver
    /// that ignored them could misread what the sender meant).
    pub const REQUEST_BITS: u8 = URGENT | FIRST | MORE | SESSION;
}

/// Bytes of the session identifier a [`flags::SESSION`] frame carries.
pub const SESSION_LEN: usize = 4;

/// Split a frame payload into its session identifier (when `flag_bits`
/// has [`flags::SESSION`]) and the message bytes; `None` when the flag is
/// set but the payload is too short to hold the identifier.
pub fn split_session(flag_bits: u8, payload: &[u8]) -> Option<(Option<u32>, &[u8])> {
    if flag_bits & flags::SESSION == 0 {
        return Some((None, payload));
    }
    let (id, rest) = payload.split_first_chunk::<SESSION_LEN>()?;
    Some((Some(u32::from_le_bytes(*id)), rest))
}

/// Append one v2 frame (stuffed) to `out`.
pub fn encode_frame(
    type_byte: u8,
    flag_bits: u8,
    seq: u8,
    payload: &[u8],
    out: &mut Vec<u8>,
) -> Result<(), EncodeError> {
    if payload.len() > MAX_PAYLOAD {
        return Err(EncodeError::TooLong {
            len: payload.len(),
            max: MAX_PAYLOAD,
        });
    }
    let len = (payload.len() as u16).to_le_bytes();
    let header = [type_byte, flag_bits, seq, len[0], len[1]];
    let mut crc = Crc16::new();
    crc.update(&header);
    crc.update(payload);
    let crc = crc.value().to_le_bytes();
    out.reserve(OVERHEAD + payload.len() + payload.len() / 16);
    out.extend_from_slice(&[DLE, STX]);
    for &b in header.iter().chain(payload).chain(&crc) {
        if b == DLE {
            out.push(DLE);
        }
        out.push(b);
    }
    out.extend_from_slice(&[DLE, ETX]);
    Ok(())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Hunt,
    HuntDle,
    Body,
    BodyDle,
}

/// Streaming v2 decoder.
///
/// State machine: *hunt* (skip to DLE STX) → *body* (unstuff; DLE DLE is a
/// data DLE) → DLE ETX ends the frame, DLE STX abandons it and starts a new
/// one, DLE + anything else or a body past the limit abandons it and hunts.
#[derive(Debug, Clone)]
pub struct Decoder {
    state: State,
    body: Vec<u8>,
    max_body: usize,
    stats: DecoderStats,
}

impl Default for Decoder {
    fn default() -> Self {
        Self::new()
    }
}

impl Decoder {
    /// A decoder accepting payloads up to [`MAX_PAYLOAD`].
    pub fn new() -> Self {
        Self::with_limit(MAX_PAYLOAD)
    }

    /// A decoder accepting payloads up to `max_payload` bytes (at most
    /// [`MAX_PAYLOAD`]); longer frames are dropped and counted.
    pub fn with_limit(max_payload: usize) -> Self {
        let max_payload = max_payload.min(MAX_PAYLOAD);
        Decoder {
            state: State::Hunt,
            body: Vec::new(),
            max_body: HEADER_LEN + max_payload + 2,
            stats: DecoderStats::default(),
        }
    }

    /// Counters so far.
    pub fn stats(&self) -> DecoderStats {
        self.stats
    }

    /// Feed bytes; events are appended to `out`.
    pub fn push(&mut self, bytes: &[u8], out: &mut Vec<Event>) {
        for &b in bytes {
            self.byte(b, out);
        }
    }

    fn byte(&mut self, b: u8, out: &mut Vec<Event>) {
        match self.state {
            State::Hunt => {
                if b == DLE {
                    self.state = State::HuntDle;
                } else {
                    self.stats.garbage_bytes += 1;
                }
            }
            State::HuntDle => {
                if b == STX {
                    self.body.clear();
                    self.state = State::Body;
                } else if b == DLE {
                    // The first DLE was garbage; this one may start a frame.
                    self.stats.garbage_bytes += 1;
                } else {
                    self.stats.garbage_bytes += 2;
                    self.state = State::Hunt;
                }
            }
            State::Body => {
                if b == DLE {
                    self.state = State::BodyDle;
                } else {
                    self.data(b);
                }
            }
            State::BodyDle => match b {
                DLE => {
                    self.state = State::Body;
                    self.data(DLE);
                }
                ETX => {
                    self.state = State::Hunt;
                    self.finish(out);
                }
                STX => {
                    self.stats.aborted += 1;
                    self.body.clear();
                    self.state = State::Body;
                }
                _ => {
                    self.stats.corrupt += 1;
                    out.push(Event::Corrupt);
                    self.state = State::Hunt;
                }
            },
        }
    }

    fn data(&mut self, b: u8) {
        if self.body.len() == self.max_body {
            self.stats.oversized += 1;
            self.body.clear();
            self.state = State::Hunt;
        } else {
            self.body.push(b);
        }
    }

    fn finish(&mut self, out: &mut Vec<Event>) {
        let body = &self.body;
        let ok = body.len() >= HEADER_LEN + 2 && {
            let len = usize::from(u16::from_le_bytes([body[3], body[4]]));
            let (content, crc) = body.split_at(body.len() - 2);
            body.len() == HEADER_LEN + len + 2
                && crc16(content) == u16::from_le_bytes([crc[0], crc[1]])
        };
        if ok {
            self.stats.frames += 1;
            out.push(Event::Frame(Frame {
                kind: body[0],
                flags: body[1],
                seq: body[2],
                payload: body[HEADER_LEN..body.len() - 2].to_vec(),
            }));
        } else {
            self.stats.corrupt += 1;
            out.push(Event::Corrupt);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode_all(bytes: &[u8]) -> (Vec<Event>, DecoderStats) {
        let mut d = Decoder::new();
        let mut ev = Vec::new();
        d.push(bytes, &mut ev);
        (ev, d.stats())
    }

    #[test]
    fn dle_in_data_is_doubled_and_restored() {
        let mut f = Vec::new();
        encode_frame(0xF1, flags::FIRST, 0x10, &[DLE, STX, DLE, ETX], &mut f).unwrap();
        // seq 0x10 and every data DLE doubled.
        assert_eq!(
            f,
            [
                DLE,
                STX,
                0xF1,
                0x02,
                DLE,
                DLE,
                0x04,
                0x00,
                DLE,
                DLE,
                STX,
                DLE,
                DLE,
                ETX,
                f[f.len() - 4],
                f[f.len() - 3],
                DLE,
                ETX
            ]
        );
        let (ev, _) = decode_all(&f);
        assert_eq!(
            ev,
            vec![Event::Frame(Frame {
                kind: 0xF1,
                flags: flags::FIRST,
                seq: 0x10,
                payload: vec![DLE, STX, DLE, ETX]
            })]
        );
    }

    #[test]
    fn oversized_frame_is_dropped_and_the_next_decoded() {
        let mut d = Decoder::with_limit(8);
        let mut ev = Vec::new();
        let mut f = Vec::new();
        encode_frame(0xF1, 0, 0, &[1; 20], &mut f).unwrap();
        encode_frame(0x01, 0, 1, &[], &mut f).unwrap();
        d.push(&f, &mut ev);
        assert_eq!(d.stats().oversized, 1);
        assert_eq!(ev.len(), 1);
        assert!(matches!(&ev[0], Event::Frame(fr) if fr.kind == 0x01 && fr.seq == 1));
    }

    #[test]
    fn new_stx_inside_a_frame_restarts() {
        let mut f = vec![DLE, STX, 0xF1, 0x00];
        encode_frame(0x01, 0, 7, &[], &mut f).unwrap();
        let (ev, st) = decode_all(&f);
        assert_eq!(st.aborted, 1);
        assert!(matches!(&ev[..], [Event::Frame(fr)] if fr.seq == 7));
    }

    #[test]
    fn lying_length_is_corrupt() {
        let mut f = Vec::new();
        encode_frame(0xF1, 0, 0, &[1, 2, 3, 4], &mut f).unwrap();
        f[5] = 3; // len 4 → 3; the CRC now fails too, either way it is rejected
        let (ev, st) = decode_all(&f);
        assert_eq!(ev, vec![Event::Corrupt]);
        assert_eq!(st.corrupt, 1);
    }
}
