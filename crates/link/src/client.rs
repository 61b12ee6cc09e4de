//! The PC side: requests with stop-and-wait ARQ, as the thesis's `send_pkt`
//! loops (`while (send_pkt(DOWNLOAD_PATH) != 1);`) but bounded and typed.

use crate::arq::ArqConfig;
use crate::error::{EncodeError, LinkError};
use crate::frame::{Decoder, Event, Frame};
use crate::message::{kind, MapObject, Message, WirePoint};
use crate::transport::Transport;
use crate::{v1, v2, Version};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// Counters of a client.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ClientStats {
    /// Requests completed (any reply, refusals included).
    pub requests: u64,
    /// Frames put on the transport (copies and retransmissions included).
    pub frames_sent: u64,
    /// Retransmissions after a timeout or SEND_AGAIN.
    pub retransmissions: u64,
    /// Timeouts waiting for a reply.
    pub timeouts: u64,
    /// SEND_AGAIN replies received.
    pub send_again: u64,
    /// Stops sent because the stop signal was raised.
    pub preempted: u64,
}

/// What to do after looking at the frames received so far.
enum Verdict {
    Reply(Message),
    Resend,
    Wait,
}

/// The PC end of the link.
pub struct Client<T: Transport> {
    transport: T,
    decoder: Decoder,
    cfg: ArqConfig,
    seq: [u8; 2],
    stats: ClientStats,
    events: Vec<Event>,
    buf: Vec<u8>,
    stop: Option<Arc<AtomicBool>>,
    session: Option<u32>,
}

impl<T: Transport> std::fmt::Debug for Client<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Client")
            .field("cfg", &self.cfg)
            .field("stats", &self.stats)
            .finish()
    }
}

impl<T: Transport> Client<T> {
    /// A client over `transport`. v2 sequence numbers start at 0; use
    /// [`Client::with_first_seq`] to start elsewhere (a PC that restarts
    /// against a robot that kept running).
    pub fn new(transport: T, cfg: ArqConfig) -> Self {
        let mut cfg = cfg;
        cfg.fragment = cfg.fragment.clamp(1, v2::MAX_PAYLOAD);
        cfg.max_attempts = cfg.max_attempts.max(1);
        cfg.urgent_copies = cfg.urgent_copies.max(1);
        Client {
            transport,
            decoder: Decoder::new(cfg.version),
            cfg,
            seq: [0, 0],
            stats: ClientStats::default(),
            events: Vec::new(),
            buf: vec![0; 4096],
            stop: None,
            session: None,
        }
    }

    /// Start both channels' sequence numbers at `seq`.
    pub fn with_first_seq(mut self, seq: u8) -> Self {
        self.seq = [seq, seq];
        self
    }

    /// Raise `flag` (from a Ctrl-C handler, say) to have the client send a
    /// stop at once, even in the middle of a download; the flag is lowered
    /// when the stop has been sent.
    pub fn set_stop_signal(&mut self, flag: Arc<AtomicBool>) {
        self.stop = Some(flag);
    }

    /// Counters so far.
    pub fn stats(&self) -> ClientStats {
        self.stats
    }

    /// The decoder's counters (damaged replies, garbage...).
    pub fn decoder_stats(&self) -> crate::frame::DecoderStats {
        self.decoder.stats()
    }

    /// The settings in use.
    pub fn config(&self) -> &ArqConfig {
        &self.cfg
    }

    /// The transport.
    pub fn transport(&self) -> &T {
        &self.transport
    }

    /// The transport's clock.
    pub fn now(&self) -> Duration {
        self.transport.now()
    }

    /// v2: open a session (OPEN_SESSION) and tag every later frame with the
    /// identifier the robot returns, so the robot can tell this PC's
    /// frames from any a previous PC left in the line. Returns the
    /// identifier; `None` in v1, which has no sessions.
    pub fn open_session(&mut self) -> Result<Option<u32>, LinkError> {
        if self.cfg.version == Version::V1 {
            return Ok(None);
        }
        self.session = None;
        match self.request(&Message::OpenSession)? {
            Message::Session(id) => {
                self.session = Some(id);
                Ok(Some(id))
            }
            Message::Refused(r) => Err(LinkError::Refused {
                what: "OPEN_SESSION",
                reason: r.reason,
            }),
            other => Err(LinkError::UnexpectedReply {
                what: "OPEN_SESSION",
                got: other.name(),
            }),
        }
    }

    /// The session this client's frames carry (v2, after
    /// [`Client::open_session`]).
    pub fn session(&self) -> Option<u32> {
        self.session
    }

    /// Send DOWNLOAD_PATH and wait for the robot's acceptance.
    pub fn download_path(&mut self, points: &[WirePoint]) -> Result<(), LinkError> {
        self.expect_ack(Message::DownloadPath(points.to_vec()))
    }

    /// Send DOWNLOAD_MAP and wait for the robot's acceptance.
    pub fn download_map(&mut self, objects: &[MapObject]) -> Result<(), LinkError> {
        self.expect_ack(Message::DownloadMap(objects.to_vec()))
    }

    /// Stop the robot (DOWNLOAD_MOTORS, all channels 0, on the urgent channel).
    pub fn stop(&mut self) -> Result<(), LinkError> {
        self.expect_ack(Message::stop())
    }

    /// RQST_SENSOR_INF: returns the robot's [`Message::Telemetry`] (v2) or
    /// [`Message::SensorReply`] (v1).
    pub fn sensors(&mut self) -> Result<Message, LinkError> {
        let reply = self.request(&Message::RequestSensors)?;
        match reply {
            Message::Telemetry(_) | Message::SensorReply(_) => Ok(reply),
            other => Err(LinkError::UnexpectedReply {
                what: "RQST_SENSOR_INF",
                got: other.name(),
            }),
        }
    }

    fn expect_ack(&mut self, msg: Message) -> Result<(), LinkError> {
        let what = msg.name();
        match self.request(&msg)? {
            Message::Ack => Ok(()),
            Message::Refused(r) => Err(LinkError::Refused {
                what,
                reason: r.reason,
            }),
            other => Err(LinkError::UnexpectedReply {
                what,
                got: other.name(),
            }),
        }
    }

    /// Wait `duration` on the transport's clock (the thesis's `delay(200)`
    /// between polls), discarding stray replies; a raised stop signal is
    /// served at once.
    pub fn wait(&mut self, duration: Duration) -> Result<(), LinkError> {
        let deadline = self.transport.now() + duration;
        loop {
            self.serve_stop_signal()?;
            let now = self.transport.now();
            if now >= deadline {
                return Ok(());
            }
            let slice = (deadline - now).min(Duration::from_millis(50));
            let n = self.transport.recv(&mut self.buf, slice)?;
            self.decoder.push(&self.buf[..n], &mut self.events);
            self.events.clear();
        }
    }

    fn serve_stop_signal(&mut self) -> Result<(), LinkError> {
        let raised = self
            .stop
            .as_ref()
            .is_some_and(|f| f.swap(false, Ordering::SeqCst));
        if raised {
            self.stats.preempted += 1;
            self.stop()?;
        }
        Ok(())
    }

    /// Send one request and return the robot's reply (ACKNOWLGE, telemetry,
    /// or a refusal), retrying per the [`ArqConfig`].
    pub fn request(&mut self, msg: &Message) -> Result<Message, LinkError> {
        let payload = msg.payload(self.cfg.version)?;
        let reply = match self.cfg.version {
            Version::V1 => {
                let mut frame = Vec::new();
                v1::encode_frame(msg.type_byte(), &payload, &mut frame)?;
                self.exchange(&frame, msg, 0, 1)?
            }
            Version::V2 => self.request_v2(msg, &payload)?,
        };
        self.stats.requests += 1;
        Ok(reply)
    }

    fn request_v2(&mut self, msg: &Message, payload: &[u8]) -> Result<Message, LinkError> {
        if payload.len() > self.cfg.max_message {
            return Err(EncodeError::TooLong {
                len: payload.len(),
                max: self.cfg.max_message,
            }
            .into());
        }
        let urgent = matches!(msg, Message::DownloadMotors(_));
        let channel = usize::from(urgent);
        let session = self
            .session
            .filter(|_| !matches!(msg, Message::OpenSession));
        let fragment = match session {
            Some(_) => self.cfg.fragment.min(v2::MAX_PAYLOAD - v2::SESSION_LEN),
            None => self.cfg.fragment,
        };
        let chunks: Vec<&[u8]> = if payload.is_empty() || urgent {
            vec![payload]
        } else {
            payload.chunks(fragment).collect()
        };
        let mut body = Vec::new();
        let last = chunks.len() - 1;
        let mut frame = Vec::new();
        for (i, chunk) in chunks.iter().enumerate() {
            let mut flags = if urgent { v2::flags::URGENT } else { 0 };
            if i == 0 {
                flags |= v2::flags::FIRST;
            }
            if i < last {
                flags |= v2::flags::MORE;
            }
            body.clear();
            if let Some(id) = session {
                flags |= v2::flags::SESSION;
                body.extend_from_slice(&id.to_le_bytes());
            }
            body.extend_from_slice(chunk);
            let seq = self.seq[channel];
            self.seq[channel] = seq.wrapping_add(1);
            frame.clear();
            v2::encode_frame(msg.type_byte(), flags, seq, &body, &mut frame)?;
            let copies = if urgent { self.cfg.urgent_copies } else { 1 };
            let reply = self.exchange(&frame, msg, seq, copies)?;
            if i < last {
                match reply {
                    Message::Ack => continue,
                    other => return Ok(other),
                }
            }
            return Ok(reply);
        }
        unreachable!("at least one chunk is always sent")
    }

    fn expected_reply_len(&self, msg: &Message) -> usize {
        let payload = match (msg, self.cfg.version) {
            (Message::RequestSensors, Version::V2) => 32,
            (Message::RequestSensors, Version::V1) => 13,
            (Message::OpenSession, _) => 4,
            // An ACKNOWLGE; a (rare) longer refusal arriving after the
            // timeout is answered again from the robot's cache.
            (_, _) => 0,
        };
        let overhead = match self.cfg.version {
            Version::V1 => v1::OVERHEAD,
            Version::V2 => v2::OVERHEAD,
        };
        overhead + payload + payload / 4 + 2
    }

    /// Send `frame` (`copies` times) until a matching reply arrives.
    fn exchange(
        &mut self,
        frame: &[u8],
        msg: &Message,
        seq: u8,
        copies: u32,
    ) -> Result<Message, LinkError> {
        let urgent = matches!(msg, Message::DownloadMotors(_));
        let reply_len = self.expected_reply_len(msg);
        let timeout = self.cfg.timeout(frame.len() * copies as usize, reply_len);
        for attempt in 1..=self.cfg.max_attempts {
            if attempt > 1 {
                self.stats.retransmissions += 1;
            }
            for _ in 0..copies {
                self.transport.send(frame)?;
                self.stats.frames_sent += 1;
            }
            let deadline = self.transport.now() + timeout;
            loop {
                if !urgent && self.stop.as_ref().is_some_and(|f| f.load(Ordering::SeqCst)) {
                    // Serve the stop, then send this frame again: its reply
                    // may have been passed over meanwhile; the robot drops
                    // the copy if it already has it.
                    self.serve_stop_signal()?;
                    break;
                }
                let now = self.transport.now();
                if now >= deadline {
                    self.stats.timeouts += 1;
                    break;
                }
                let n = self.transport.recv(&mut self.buf, deadline - now)?;
                if n == 0 {
                    continue;
                }
                self.decoder.push(&self.buf[..n], &mut self.events);
                match self.judge(msg, seq, urgent) {
                    Verdict::Reply(m) => return Ok(m),
                    Verdict::Resend => break,
                    Verdict::Wait => {}
                }
            }
        }
        Err(LinkError::NoReply {
            what: msg.name(),
            attempts: self.cfg.max_attempts,
        })
    }

    /// Look at the decoded frames: a reply to this request wins; a
    /// SEND_AGAIN for it asks for a resend; anything else is stale.
    fn judge(&mut self, msg: &Message, seq: u8, urgent: bool) -> Verdict {
        let events = std::mem::take(&mut self.events);
        let mut verdict = Verdict::Wait;
        for ev in &events {
            let Event::Frame(f) = ev else {
                // A damaged reply: it will not come again by itself.
                verdict = Verdict::Resend;
                continue;
            };
            if let Some(v) = self.match_reply(f, msg, seq, urgent) {
                match v {
                    Verdict::Reply(_) => {
                        verdict = v;
                        break;
                    }
                    Verdict::Resend => verdict = Verdict::Resend,
                    Verdict::Wait => {}
                }
            }
        }
        let mut events = events;
        events.clear();
        self.events = events;
        if matches!(verdict, Verdict::Resend) {
            self.stats.send_again += 1;
        }
        verdict
    }

    fn match_reply(&self, f: &Frame, msg: &Message, seq: u8, urgent: bool) -> Option<Verdict> {
        let version = self.cfg.version;
        if version == Version::V2 {
            let same_channel = (f.flags & v2::flags::URGENT != 0) == urgent;
            if f.kind == kind::SEND_AGAIN {
                let for_us = f.flags & v2::flags::NO_SEQ != 0 || (same_channel && f.seq == seq);
                return for_us.then_some(Verdict::Resend);
            }
            if !same_channel || f.seq != seq {
                return None;
            }
        } else if f.kind == kind::SEND_AGAIN {
            return Some(Verdict::Resend);
        }
        let expected: &[u8] = match (msg, version) {
            (Message::RequestSensors, Version::V2) => &[kind::TELEMETRY, kind::REFUSED],
            (Message::RequestSensors, Version::V1) => &[kind::SENSOR_REPLY],
            (Message::OpenSession, _) => &[kind::SESSION, kind::REFUSED],
            (_, Version::V2) => &[kind::ACKNOWLGE, kind::REFUSED],
            (_, Version::V1) => &[kind::ACKNOWLGE],
        };
        if !expected.contains(&f.kind) {
            return None;
        }
        match Message::decode(version, f.kind, &f.payload) {
            Ok(m) => Some(Verdict::Reply(m)),
            // A reply that passed its check but does not parse: ask again.
            Err(_) => Some(Verdict::Resend),
        }
    }
}

impl<T: Transport> Client<T> {
    /// Give the transport back.
    pub fn into_transport(self) -> T {
        self.transport
    }
}
