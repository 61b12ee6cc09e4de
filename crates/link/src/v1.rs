//! Protocol v1: the thesis's frame, byte for byte (appendix C).
//!
//! ```text
//! DLE STX type count_lo count_hi data[count] sum_lo sum_hi
//! 0x10 0x02
//! ```
//! `sum` is the 16-bit sum of the data bytes only (`put_on_pkt`:
//! `tpkt.checksum = tpkt.checksum + c`), count and sum low byte first
//! (`send`: "2. transmit the count low byte first", "4. transmit the
//! checksum low byte first"). There is no byte stuffing, no trailer and no
//! sequence number. As `pktinteg` does, an ACKNOWLGE frame is accepted
//! whatever its checksum.
//!
//! Kept exactly so a thesis robot could be driven; its weaknesses are shown
//! by tests (`tests/v1_weaknesses.rs`) and fixed in [`crate::v2`].

use crate::error::EncodeError;
use crate::frame::{DecoderStats, Event, Frame, DLE, STX};
use crate::message::kind;

/// The largest data field (`packet.h`: `PKT_SIZE 1024`).
pub const MAX_PAYLOAD: usize = 1024;
/// Bytes a frame adds around its data: DLE STX type count(2) sum(2).
pub const OVERHEAD: usize = 7;
/// The most path points the thesis's robot stores (`MAXPATHLEN`, the
/// size of `ppath`); a v1 DOWNLOAD_PATH with more is refused before it is
/// sent (the robot would overrun `ppath`).
pub const MAX_PATH_POINTS: usize = 200;
/// Payload of the sensor reply `'d'`: nine sensor bytes and `Xn`, `Yn`.
pub const SENSOR_REPLY_PAYLOAD: usize = 13;

/// How long the robot's sensor reply takes on a line of `bit_rate` bit/s
/// (8 data bits, a start and a stop bit per byte), seconds: 20 bytes, about
/// 0.167 s at the thesis's 1200 bit/s. The thesis's control loop waits
/// `delay(200)` *after* `get_pkt()` answers, so its real cycle was 200 ms
/// plus this.
pub fn sensor_reply_time(bit_rate: u32) -> f64 {
    ((SENSOR_REPLY_PAYLOAD + OVERHEAD) * 10) as f64 / f64::from(bit_rate.max(1))
}

/// The thesis's checksum: the 16-bit wrapping sum of the data bytes.
pub fn checksum(data: &[u8]) -> u16 {
    data.iter().fold(0u16, |s, &b| s.wrapping_add(u16::from(b)))
}

/// Append one v1 frame to `out`.
pub fn encode_frame(type_byte: u8, data: &[u8], out: &mut Vec<u8>) -> Result<(), EncodeError> {
    if data.len() > MAX_PAYLOAD {
        return Err(EncodeError::TooLong {
            len: data.len(),
            max: MAX_PAYLOAD,
        });
    }
    let count = data.len() as u16;
    let sum = checksum(data);
    out.reserve(data.len() + OVERHEAD);
    out.extend_from_slice(&[DLE, STX, type_byte]);
    out.extend_from_slice(&count.to_le_bytes());
    out.extend_from_slice(data);
    out.extend_from_slice(&sum.to_le_bytes());
    Ok(())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Hunt,
    Dle,
    Type,
    CountLo,
    CountHi,
    Data,
    SumLo,
    SumHi,
}

/// Streaming v1 decoder, following `checkforpkt`/`headr`: hunt for DLE STX,
/// then take type, count, `count` data bytes and the sum, whatever they
/// contain. Unlike the thesis code it drops a count above
/// [`MAX_PAYLOAD`] (the thesis would overrun `rpkt.data`).
#[derive(Debug, Clone)]
pub struct Decoder {
    state: State,
    kind: u8,
    count: usize,
    sum_lo: u8,
    data: Vec<u8>,
    stats: DecoderStats,
}

impl Default for Decoder {
    fn default() -> Self {
        Self::new()
    }
}

impl Decoder {
    /// A decoder hunting for the first DLE STX.
    pub fn new() -> Self {
        Decoder {
            state: State::Hunt,
            kind: 0,
            count: 0,
            sum_lo: 0,
            data: Vec::new(),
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
                    self.state = State::Dle;
                } else {
                    self.stats.garbage_bytes += 1;
                }
            }
            State::Dle => {
                if b == STX {
                    self.state = State::Type;
                } else {
                    // `headr`: DLE followed by anything but STX is not a header.
                    self.stats.garbage_bytes += 2;
                    self.state = if b == DLE { State::Dle } else { State::Hunt };
                }
            }
            State::Type => {
                self.kind = b;
                self.state = State::CountLo;
            }
            State::CountLo => {
                self.count = usize::from(b);
                self.state = State::CountHi;
            }
            State::CountHi => {
                self.count |= usize::from(b) << 8;
                self.data.clear();
                if self.count > MAX_PAYLOAD {
                    self.stats.oversized += 1;
                    self.state = State::Hunt;
                } else if self.count == 0 {
                    self.state = State::SumLo;
                } else {
                    self.state = State::Data;
                }
            }
            State::Data => {
                self.data.push(b);
                if self.data.len() == self.count {
                    self.state = State::SumLo;
                }
            }
            State::SumLo => {
                self.sum_lo = b;
                self.state = State::SumHi;
            }
            State::SumHi => {
                self.state = State::Hunt;
                let sum = u16::from_le_bytes([self.sum_lo, b]);
                if self.kind == kind::ACKNOWLGE || sum == checksum(&self.data) {
                    self.stats.frames += 1;
                    out.push(Event::Frame(Frame {
                        kind: self.kind,
                        flags: 0,
                        seq: 0,
                        payload: std::mem::take(&mut self.data),
                    }));
                } else {
                    self.stats.corrupt += 1;
                    out.push(Event::Corrupt);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checksum_wraps_at_16_bits() {
        assert_eq!(checksum(&[0xFF; 258]), (0xFFu32 * 258 % 65536) as u16);
    }

    #[test]
    fn oversized_count_is_dropped_and_counted() {
        let mut d = Decoder::new();
        let mut ev = Vec::new();
        d.push(&[DLE, STX, 0xF1, 0x01, 0x04], &mut ev); // count 1025
        assert_eq!(d.stats().oversized, 1);
        let mut f = Vec::new();
        encode_frame(0x01, &[], &mut f).unwrap();
        d.push(&f, &mut ev);
        assert_eq!(ev.len(), 1);
    }

    #[test]
    fn too_long_data_is_an_encode_error() {
        let mut out = Vec::new();
        assert!(encode_frame(0xF1, &[0; 1025], &mut out).is_err());
        assert!(out.is_empty());
    }
}
