//! The robot side: answer each request once, as the thesis's `get_pkt`
//! does, but never act on a duplicate, a damaged frame or a request that
//! fails validation.

use crate::crc::Crc16;
use crate::error::PayloadError;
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
    /// Sessions opened (v2 OPEN_SESSION).
    pub sessions: u64,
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
    policy: SessionPolicy,
    session: Option<u32>,
    ids: SessionIds,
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
            policy: SessionPolicy::Optional,
            session: None,
            ids: SessionIds::new(),
        }
    }

    /// The same responder insisting (or not) on v2 sessions; v1 has none
    /// and ignores this.
    pub fn with_sessions(mut self, policy: SessionPolicy) -> Self {
        self.policy = policy;
        self
    }

    /// The current v2 session's identifier, once a PC opened one.
    pub fn session(&self) -> Option<u32> {
        self.session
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
                | kind::OPEN_SESSION
        ) {
            if Message::decode(Version::V2, f.kind, &f.payload).is_err() {
                self.stats.malformed += 1;
                self.send_again(Some(f.seq), f.flags, out);
            }
            return; // replies are not for the robot
        }
        let flags = f.flags & v2::flags::URGENT;
        let reserved = f.flags & !v2::flags::REQUEST_BITS;
        if reserved != 0 {
            self.stats.refused += 1;
            let why = format!(
                "reserved flag bits 0x{reserved:02X} set: this robot speaks v2 without them"
            );
            return reply_v2(&refusal(RefusalCode::NotNow, why), flags, f.seq, out);
        }
        let Some((session, payload)) = v2::split_session(f.flags, &f.payload) else {
            self.stats.refused += 1;
            let why = "SESSION flag set but the payload is too short for the 4-byte session id";
            return reply_v2(&refusal(RefusalCode::NotNow, why), flags, f.seq, out);
        };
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
        let reply = if f.kind == kind::OPEN_SESSION {
            self.open_session()
        } else if let Err(why) = self.check_session(session) {
            // Not cached: the frame belongs to no current exchange.
            self.stats.refused += 1;
            return reply_v2(&refusal(RefusalCode::NotNow, why), flags, f.seq, out);
        } else {
            self.accept_v2(f, payload, ch, handler)
        };
        let mut bytes = Vec::new();
        reply_v2(&reply, flags, f.seq, &mut bytes);
        if reply == Message::SendAgain {
            self.stats.send_again += 1;
        }
        out.extend_from_slice(&bytes);
        self.channels[ch].last = Some((f.seq, crc, bytes));
    }

    /// OPEN_SESSION: a fresh identifier, and every channel's state (reply
    /// caches, reassemblies) of the session before forgotten.
    fn open_session(&mut self) -> Message {
        let id = self.ids.next_id(self.session);
        self.session = Some(id);
        self.channels = [Channel::default(), Channel::default()];
        self.stats.sessions += 1;
        Message::Session(id)
    }

    /// Whether a request frame carrying `session` may be acted on.
    fn check_session(&self, session: Option<u32>) -> Result<(), String> {
        match (session, self.session) {
            (Some(id), Some(current)) if id == current => Ok(()),
            (Some(id), Some(current)) => Err(format!(
                "frame of session {id:08X}, but the current session is {current:08X}: \
                 the PC that sent it has gone or been replaced"
            )),
            (Some(id), None) => Err(format!(
                "frame of session {id:08X}, but no session is open: send OPEN_SESSION first"
            )),
            (None, _) if self.policy == SessionPolicy::Required => {
                Err("this robot acts only on frames of a session: send OPEN_SESSION first".into())
            }
            (None, _) => Ok(()),
        }
    }

    /// A new (not duplicate) v2 request frame: reassemble, decode,
    /// validate, execute. Returns the reply.
    fn accept_v2(
        &mut self,
        f: &Frame,
        payload: &[u8],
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
        if chan.assembly.len() + payload.len() > self.max_message {
            chan.assembling = None;
            chan.assembly.clear();
            self.stats.refused += 1;
            return Message::Refused(Refusal::new(
                RefusalCode::TooLarge,
                format!("message longer than {} bytes", self.max_message),
            ));
        }
        chan.assembly.extend_from_slice(payload);
        self.stats.fragments += 1;
        if f.flags & v2::flags::MORE != 0 {
            return Message::Ack;
        }
        chan.assembling = None;
        let payload = std::mem::take(&mut chan.assembly);
        let msg = match Message::decode(Version::V2, f.kind, &payload) {
            Ok(m) => m,
            Err(e) => {
                // The CRC passed: the bytes arrived as sent, so sending them
                // again cannot help. Say what is wrong with them.
                self.stats.malformed += 1;
                self.stats.refused += 1;
                return Message::Refused(undecodable(f.kind, &e));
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

/// Append the v2 frame of `reply` (to the request `seq` on the channel in
/// `flags`) to `out`.
fn reply_v2(reply: &Message, flags: u8, seq: u8, out: &mut Vec<u8>) {
    // Replies are short (a refusal reason is cut to MAX_REASON): encoding
    // cannot fail.
    let payload = reply.payload(Version::V2).unwrap_or_default();
    let _ = v2::encode_frame(reply.type_byte(), flags, seq, &payload, out);
}

fn refusal(code: RefusalCode, why: impl Into<String>) -> Message {
    Message::Refused(Refusal::new(code, why))
}

/// The refusal for a request whose payload passed its CRC but does not
/// decode: what the limit or the fault is, in the request's own terms.
fn undecodable(type_byte: u8, e: &PayloadError) -> Refusal {
    use crate::message::{MAX_MAP_OBJECTS, MAX_OBJECT_POINTS, MAX_PATH_POINTS};
    let what = crate::message::type_name(type_byte);
    match e {
        PayloadError::Range {
            field: "path points",
            value,
        } => Refusal::new(
            RefusalCode::TooLarge,
            format!("a path of {value} points: at most {MAX_PATH_POINTS} are accepted"),
        ),
        PayloadError::Range {
            field: "map objects",
            value,
        } => Refusal::new(
            RefusalCode::TooLarge,
            format!("a map of {value} objects: at most {MAX_MAP_OBJECTS} are accepted"),
        ),
        PayloadError::Range {
            field: "object points",
            value,
        } => Refusal::new(
            RefusalCode::TooLarge,
            format!("a map object of {value} points: at most {MAX_OBJECT_POINTS} are accepted"),
        ),
        other => {
            let code = match type_byte {
                kind::DOWNLOAD_PATH => RefusalCode::InvalidPath,
                kind::DOWNLOAD_MAP => RefusalCode::InvalidMap,
                _ => RefusalCode::NotNow,
            };
            Refusal::new(code, format!("{what} payload does not decode: {other}"))
        }
    }
}

/// Whether a v2 responder insists on sessions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SessionPolicy {
    /// Frames without a session identifier are acted on (a library user or
    /// test talking to its own responder); frames with one must carry the
    /// current session's.
    #[default]
    Optional,
    /// Every request but OPEN_SESSION must carry the current session's
    /// identifier (the robot daemon: nothing a departed PC left behind runs).
    Required,
}

/// Where session identifiers come from: distinct from one another, hard to
/// guess by a PC that never saw the SESSION reply (clock and counter mixed
/// by SplitMix64), never 0.
#[derive(Debug, Clone)]
struct SessionIds {
    state: u64,
}

impl SessionIds {
    fn new() -> Self {
        use std::sync::atomic::{AtomicU64, Ordering};
        static RESPONDERS: AtomicU64 = AtomicU64::new(0);
        let clock = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() as u64);
        let n = RESPONDERS.fetch_add(1, Ordering::Relaxed);
        SessionIds {
            state: clock ^ n.wrapping_mul(0xD1B5_4A32_D192_ED03),
        }
    }

    fn next_id(&mut self, current: Option<u32>) -> u32 {
        loop {
            self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            let id = (z ^ (z >> 31)) as u32;
            if id != 0 && Some(id) != current {
                return id;
            }
        }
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

    /// The same server insisting (or not) on v2 sessions (see
    /// [`Responder::with_sessions`]).
    pub fn with_sessions(mut self, policy: SessionPolicy) -> Self {
        self.responder = self.responder.with_sessions(policy);
        self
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
