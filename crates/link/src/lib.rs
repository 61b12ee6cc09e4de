//! The PC–robot link: the thesis's packet protocol (v1), a robust v2, the
//! ARQ on top, and the transports underneath.
//!
//! Hunt's robot and PC talk over a 1200 bit/s full-duplex FM radio modem
//! (thesis appendix A) in frames of `DLE STX type count data checksum`
//! (appendix C). [`v1`] is that format byte for byte, so a thesis robot
//! could still be driven. [`v2`], the default, keeps its spirit (DLE STX
//! framing, the same type bytes and payloads) and fixes its weaknesses:
//! DLE stuffing so data can never fake a frame start, CRC-16/CCITT-FALSE
//! instead of an additive sum, per-channel sequence numbers so a
//! retransmitted command is never executed twice, fragmentation, a
//! frame-length limit, SEND_AGAIN and refusals. The full format is in
//! `docs/protocol.md`.
//!
//! **Design decision:** the protocol core is sans-I/O. The [`v1`]/[`v2`]
//! codecs, the [`server::Responder`] and the [`message`] types only turn
//! bytes into events and back; the [`client::Client`] and
//! [`server::Server`] drive them over any [`transport::Transport`] and take
//! their time from the transport's clock. That is what lets the same code
//! run over TCP, a serial port, or the [`transport::sim`] radio whose
//! virtual clock makes hours of noisy 1200 bit/s traffic a test of seconds.
//! Messages carry wire data only (decimetre `i16` points, raw sensor
//! bytes): this crate depends on no other fuzzynav crate; the binary
//! converts to and from SI.
//!
//! ```
//! use fuzzynav_link::{v2, Decoder, Event, Message, Version, WirePoint};
//!
//! // A path download as v2 puts it on the wire, then decoded again.
//! let msg = Message::DownloadPath(vec![WirePoint::new(5, 5), WirePoint::new(40, 16)]);
//! let payload = msg.payload(Version::V2).unwrap();
//! let mut wire = Vec::new();
//! v2::encode_frame(msg.type_byte(), v2::flags::FIRST, 0, &payload, &mut wire).unwrap();
//!
//! let mut decoder = Decoder::new(Version::V2);
//! let mut events = Vec::new();
//! decoder.push(b"line noise", &mut events); // skipped
//! decoder.push(&wire, &mut events);
//! let Event::Frame(frame) = &events[0] else { panic!() };
//! assert_eq!(Message::decode(Version::V2, frame.kind, &frame.payload).unwrap(), msg);
//! ```
#![deny(missing_docs)]

pub mod arq;
pub mod client;
pub mod crc;
pub mod decimetres;
pub mod error;
pub mod frame;
pub mod message;
pub mod server;
pub mod transport;
pub mod v1;
pub mod v2;

pub use arq::ArqConfig;
pub use client::{Client, ClientStats};
pub use decimetres::{DecimetreError, Rounding};
pub use error::{EncodeError, LinkError, PayloadError};
pub use frame::{Decoder, DecoderStats, Event, Frame};
pub use message::{
    MapObject, Message, Mode, MotorValues, ObjectKind, Pod, Refusal, RefusalCode, SensorReport,
    Sensors, Telemetry, WirePoint,
};
pub use server::{Responder, ResponderStats, Server, SessionPolicy};
pub use transport::Transport;

/// Protocol version.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Version {
    /// The thesis's frames, exactly.
    V1,
    /// Stuffed, CRC-checked, sequenced frames (the default).
    #[default]
    V2,
}

impl std::str::FromStr for Version {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "v1" | "1" => Ok(Version::V1),
            "v2" | "2" => Ok(Version::V2),
            other => Err(format!(
                "unknown protocol version `{other}` (expected v1 or v2)"
            )),
        }
    }
}
