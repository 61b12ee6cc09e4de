//! The robot side: answer each request once, as the thesis's `get_pkt`
//! does, but never act on a duplicate, a damaged frame or a request that
//! fails validation.

use crate::crc::Crc16;
use crate::frame::{Decoder, Event, Frame};
use crate::message::{kind, Message, Refusal, RefusalCode};
use crate::transport::Transport;
use crate::{v1, v2, Version};
use std::io;
use std::time::Duration;

/// Counters of a responder.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ResponderStats {
    /// Requests handed to the robot program.
    pub executed: u64,
    /// Retransmitted requests answered from the reply cache, not executed.
    pub duplicates: u64,
    /// SEND_AGAIN replies sent (damaged frames, malformed payloads).
    pub send_again: u64,
    /// Frames that passed their check but whose payload did not decode.
    pub malformed: u64,
    /// Requests refused by validation (never executed).
    pub refused: u64,
    /// Fragments accepted into a reassembly.
    pub fragments: u64,
}

#[derive(Debug, Clone, Default)]
struct Channel {
    /// (seq, CRC of the frame contents, encoded reply) of the last request.
    last: Option<(u8, u16, Vec<u8>)>,
    assembly: Vec<u8>,
    assembling: Option<u8>,
}

/// Sans-I/O robot end: bytes in, reply bytes out, one call to the program's
/// handler per distinct request.
///
/// v2 duplicate suppression: per channel the responder remembers the last
/// request's sequence number and the CRC of its contents, with the encoded
/// reply; a frame matching both is a retransmission and gets the same reply
/// again without reaching the handler. (Matching the CRC too means a PC that
/// restarts its numbering is not mistaken for a retransmission unless it
/// sends the very same bytes.) In v1 there is nothing to tell a
/// retransmission from a new command, so each one is executed — the
/// thesis's weakness, kept so the difference can be shown.
#[derive(Debug, Clone)]
pub struct Responder {
    version: Version,
    decoder: Decoder,
    channels: [Channel; 2],
    stats: ResponderStats,
    max_message: usize,
    events: Vec<Event>,
}

impl Responder {
    /// A responder for `version` accepting messages up to `max_message`
    /// bytes (reassembled).
    pub fn new(version: Version, max_message: usize) -> Self {
        Responder {
            version,
            decoder: Decoder::new(version),
            channels: [Channel::default(), Channel::default()],
            stats: ResponderStats::default(),
            max_message,
            events: Vec::new(),
        }
    }

    /// Counters so far.
    pub fn stats(&self) -> ResponderStats {
        self.stats
    }

    /// The decoder's counters (damaged, oversized, garbage...).
    pub fn decoder_stats(&self) -> crate::frame::DecoderStats {
        self.decoder.stats()
    }

    /// Feed received bytes; reply bytes to transmit are appended to `out`.
    /// `handler` is called once per new, valid request and returns the
    /// reply: [`Message::Ack`], a [`Message::Telemetry`] for
    /// RQST_SENSOR_INF (turned into the `'d'` reply in v1), or a
    /// [`Message::Refused`] when the program rejects it (e.g. a path outside
    /// its arena) — in which case it must not have acted on it.
    pub fn handle(
        &mut self,
        input: &[u8],
        out: &mut Vec<u8>,
        handler: &mut dyn FnMut(Message) -> Message,
    ) {
        self.decoder.push(input, &mut self.events);
        let events = std::mem::take(&mut self.events);
        for ev in &events {
            match ev {
                Event::Corrupt => self.send_again(None, 0, out),
                Event::Frame(f) => match self.version {
                    Version::V1 => self.frame_v1(f, out, handler),
                    Version::V2 => self.frame_v2(f, out, handler),
                },
            }
        }
        let mut events = events;
        events.clear();
        self.events = events;
    }

    fn send_again(&mut self, seq: Option<u8>, flags: u8, out: &mut Vec<u8>) {
        self.stats.send_again += 1;
        // Encoding an empty payload cannot fail.
        let _ = match self.version {
            Version::V1 => v1::encode_frame(kind::SEND_AGAIN, &[], out),
            Version::V2 => match seq {
                Some(s) => {
                    v2::encode_frame(kind::SEND_AGAIN, flags & v2::flags::URGENT, s, &[], out)
                }
                None => v2::encode_frame(kind::SEND_AGAIN, v2::flags::NO_SEQ, 0, &[], out),
            },
        };
    }

    fn frame_v1(
        &mut self,
        f: &Frame,
        out: &mut Vec<u8>,
        handler: &mut dyn FnMut(Message) -> Message,
    ) {
        let msg = match Message::decode(Version::V1, f.kind, &f.payload) {
            Ok(m) if m.is_request() => m,
            Ok(_) => return, // a reply type: not for the robot
            Err(_) => {
                self.stats.malformed += 1;
                return self.send_again(None, 0, out);
            }
        };
        if msg.validate().is_err() {
            // v1 has no error reply; SEND_AGAIN at least does not say yes.
            self.stats.refused += 1;
            return self.send_again(None, 0, out);
        }
        self.stats.executed += 1;
        let reply = match handler(msg) {
            Message::Telemetry(t) => Message::SensorReply(t.to_sensor_report()),
            Message::Refused(_) => {
                self.stats.refused += 1;
                return self.send_again(None, 0, out);
            }
            other => other,
        };
        let payload = reply.payload(Version::V1).unwrap_or_default();
        let _ = v1::encode_frame(reply.type_byte(), &payload, out);
    }

    fn frame_v2(
        &mut self,
        f: &Frame,
        out: &mut Vec<u8>,
        handler: &mut dyn FnMut(Message) -> Message,
    ) {
        if !matches!(
            f.kind,
            kind::DOWNLOAD_PATH
                | kind::DOWNLOAD_MAP
                | kind::DOWNLOAD_MOTORS
                | kind::RQST_SENSOR_INF
        ) {
            if Message::decode(Version::V2, f.kind, &f.payload).is_err() {
                self.stats.malformed += 1;
                self.send_again(Some(f.seq), f.flags, out);
            }
            return; // replies are not for the robot
        }
        let ch = usize::from(f.flags & v2::flags::URGENT != 0);
        let mut crc = Crc16::new();
        crc.update(&[f.kind, f.flags, f.seq]);
        crc.update(&f.payload);
        let crc = crc.value();
        if let Some((seq, c, reply)) = &self.channels[ch].last {
            if *seq == f.seq && *c == crc {
                self.stats.duplicates += 1;
                out.extend_from_slice(reply);
                return;
            }
        }
        let reply = self.accept_v2(f, ch, handler);
        let mut bytes = Vec::new();
        let payload = reply.payload(Version::V2).unwrap_or_default();
        let flags = f.flags & v2::flags::URGENT;
        let _ = v2::encode_frame(reply.type_byte(), flags, f.seq, &payload, &mut bytes);
        if reply == Message::SendAgain {
            self.stats.send_again += 1;
        }
        out.extend_from_slice(&bytes);
        self.channels[ch].last = Some((f.seq, crc, bytes));
    }

    /// A new (not duplicate) v2 request frame: reassemble, decode,
    /// validate, execute. Returns the reply.
    fn accept_v2(
        &mut self,
        f: &Frame,
        ch: usize,
        handler: &mut dyn FnMut(Message) -> Message,
    ) -> Message {
        let chan = &mut self.channels[ch];
        if f.flags & v2::flags::FIRST != 0 {
            chan.assembly.clear();
            chan.assembling = Some(f.kind);
        } else if chan.assembling != Some(f.kind) {
            chan.assembling = None;
            chan.assembly.clear();
            self.stats.refused += 1;
            return Message::Refused(Refusal::new(
                RefusalCode::NotNow,
                "fragment without its first fragment",
            ));
        }
        if chan.assembly.len() + f.payload.len() > self.max_message {
            chan.assembling = None;
            chan.assembly.clear();
            self.stats.refused += 1;
            return Message::Refused(Refusal::new(
                RefusalCode::TooLarge,
                format!("message longer than {} bytes", self.max_message),
            ));
        }
        chan.assembly.extend_from_slice(&f.payload);
        self.stats.fragments += 1;
        if f.flags & v2::flags::MORE != 0 {
            return Message::Ack;
        }
        chan.assembling = None;
        let payload = std::mem::take(&mut chan.assembly);
        let msg = match Message::decode(Version::V2, f.kind, &payload) {
            Ok(m) => m,
            Err(_) => {
                self.stats.malformed += 1;
                return Message::SendAgain;
            }
        };
        if let Err(r) = msg.validate() {
            self.stats.refused += 1;
            return Message::Refused(r);
        }
        self.stats.executed += 1;
        let reply = handler(msg);
        if matches!(reply, Message::Refused(_)) {
            self.stats.refused += 1;
        }
        reply
    }
}

/// A [`Responder`] on a [`Transport`]: the robot daemon's receive loop.
pub struct Server<T: Transport> {
    transport: T,
    responder: Responder,
    buf: Vec<u8>,
    out: Vec<u8>,
}

impl<T: Transport> std::fmt::Debug for Server<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Server")
            .field("responder", &self.responder)
            .finish()
    }
}

impl<T: Transport> Server<T> {
    /// A server speaking `version` over `transport`.
    pub fn new(transport: T, version: Version, max_message: usize) -> Self {
        Server {
            transport,
            responder: Responder::new(version, max_message),
            buf: vec![0; 4096],
            out: Vec::new(),
        }
    }

    /// The responder (for its counters).
    pub fn responder(&self) -> &Responder {
        &self.responder
    }

    /// The transport's clock.
    pub fn now(&self) -> Duration {
        self.transport.now()
    }

    /// The transport.
    pub fn transport(&self) -> &T {
        &self.transport
    }

    /// Answer requests for `duration` on the transport's clock.
    pub fn serve_for(
        &mut self,
        duration: Duration,
        handler: &mut dyn FnMut(Message) -> Message,
    ) -> io::Result<()> {
        let deadline = self.transport.now() + duration;
        loop {
            let now = self.transport.now();
            if now >= deadline {
                return Ok(());
            }
            let n = self.transport.recv(&mut self.buf, deadline - now)?;
            if n == 0 {
                continue;
            }
            self.responder
                .handle(&self.buf[..n], &mut self.out, handler);
            if !self.out.is_empty() {
                self.transport.send(&self.out)?;
                self.out.clear();
            }
        }
    }
}
