//! The messages that cross the link, in wire units, and their payload bytes.
//!
//! Payload layouts are the thesis's (appendix C, robot `packet.c` and PC
//! `download.c`): every 16-bit field little-endian ("low byte first"), path
//! and map coordinates in decimetres. v2 adds [`Telemetry`] and
//! [`Refusal`]; everything else has the same payload bytes in v1 and v2.
//!
//! Messages carry plain wire data (decimetre `i16` points, raw sensor bytes,
//! DAC counts): this crate knows nothing of geometry; the binary converts.

use crate::error::{EncodeError, PayloadError};
use crate::Version;

/// Message type bytes (the frame's type field).
pub mod kind {
    /// PC → robot: the planned path (`packet.h`: `DOWNLOAD_PATH 0xF1`).
    pub const DOWNLOAD_PATH: u8 = 0xF1;
    /// PC → robot: the known map (`DOWNLOAD_MAP 0xF2`).
    pub const DOWNLOAD_MAP: u8 = 0xF2;
    /// PC → robot: four DAC values; all zero stops the robot (`DOWNLOAD_MOTORS 0xF3`).
    pub const DOWNLOAD_MOTORS: u8 = 0xF3;
    /// PC → robot: ask for sensors and position (`RQST_SENSOR_INF 0x03`).
    pub const RQST_SENSOR_INF: u8 = 0x03;
    /// Robot → PC: request accepted (`ACKNOWLGE 0x01`).
    pub const ACKNOWLGE: u8 = 0x01;
    /// Either way: the last frame arrived damaged, send it again (`SEND_AGAIN 0x02`).
    pub const SEND_AGAIN: u8 = 0x02;
    /// Robot → PC: sensor bytes and position (`send('d')` in `download_sensors`).
    pub const SENSOR_REPLY: u8 = b'd';
    /// Robot → PC, v2 only: extended telemetry (answers RQST_SENSOR_INF in v2).
    pub const TELEMETRY: u8 = b'T';
    /// Robot → PC, v2 only: request refused, with a reason (ASCII NAK).
    pub const REFUSED: u8 = 0x15;
    /// PC → robot, v2 only: open a session (ASCII ENQ); the robot answers
    /// SESSION with a fresh identifier that later frames must carry.
    pub const OPEN_SESSION: u8 = 0x05;
    /// Robot → PC, v2 only: the session identifier (answers OPEN_SESSION).
    pub const SESSION: u8 = b'S';
}

/// The most path points a path message may hold in v2, which fragments
/// long payloads; v1 holds [`crate::v1::MAX_PATH_POINTS`] (the thesis's
/// `MAXPATHLEN`, 200), refused with a clear error beyond.
pub const MAX_PATH_POINTS: usize = 1024;
/// The most objects a map message may hold.
pub const MAX_MAP_OBJECTS: usize = 255;
/// The most points one map object may hold.
pub const MAX_OBJECT_POINTS: usize = 255;
/// Longest refusal reason, in bytes.
pub const MAX_REASON: usize = 200;

/// A point on the wire: decimetres, 16-bit, as `download_path` sends it
/// (`xval = x*10`, low byte first).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct WirePoint {
    /// East, decimetres.
    pub x: i16,
    /// North, decimetres.
    pub y: i16,
}

impl WirePoint {
    /// A point from decimetre coordinates.
    pub const fn new(x: i16, y: i16) -> Self {
        WirePoint { x, y }
    }
}

/// The thesis's object types (`defs.h`: `POLY 1`, `CIRCLE 2`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ObjectKind {
    /// A polygon given by its vertices.
    Polygon = 1,
    /// A circle sent as nine points: eight on the perimeter and the first
    /// again (`put_circle_on_pkt` sends `numpoints = 9`).
    Circle = 2,
}

/// One obstacle of the map message.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct MapObject {
    /// Polygon or circle.
    pub kind: ObjectKind,
    /// Vertices (polygon) or perimeter points (circle), decimetres.
    pub points: Vec<WirePoint>,
}

impl MapObject {
    /// A circle as the thesis PC sends it: the points north, north-east,
    /// east, south-east, south, south-west, west, north-west on the
    /// perimeter, then north again (`calc_circ_extent`, world frame: north
    /// is +y).
    pub fn circle(center: WirePoint, radius_dm: i16) -> Self {
        let r = f64::from(radius_dm);
        let d = r * std::f64::consts::FRAC_1_SQRT_2;
        let offsets = [
            (0.0, r),
            (d, d),
            (r, 0.0),
            (d, -d),
            (0.0, -r),
            (-d, -d),
            (-r, 0.0),
            (-d, d),
            (0.0, r),
        ];
        let clamp = |v: f64| v.round().clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16;
        let points = offsets
            .iter()
            .map(|&(dx, dy)| {
                WirePoint::new(
                    clamp(f64::from(center.x) + dx),
                    clamp(f64::from(center.y) + dy),
                )
            })
            .collect();
        MapObject {
            kind: ObjectKind::Circle,
            points,
        }
    }
}

/// One sensor pod's three bytes, in the order `download_sensors` sends them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Pod {
    /// Raw 8-bit sonar reading (255 = very near).
    pub ultra: u8,
    /// Infrared detector (0 or 1).
    pub infra: u8,
    /// Tactile switch (0 or 1).
    pub touch: u8,
}

/// The three pods: left, front, right (the order of `download_sensors`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Sensors {
    /// Left pod.
    pub left: Pod,
    /// Front pod.
    pub front: Pod,
    /// Right pod.
    pub right: Pod,
}

/// The thesis's sensor reply `'d'`: nine sensor bytes, then the position
/// `Xn`, `Yn` in decimetres (13 bytes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct SensorReport {
    /// Sensor bytes.
    pub sensors: Sensors,
    /// Estimated position, decimetres.
    pub position: WirePoint,
}

/// The four DAC values of DOWNLOAD_MOTORS, in `download_motors` order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct MotorValues {
    /// Right track, forward channel.
    pub right_forward: u8,
    /// Right track, reverse channel.
    pub right_reverse: u8,
    /// Left track, forward channel.
    pub left_forward: u8,
    /// Left track, reverse channel.
    pub left_reverse: u8,
}

impl MotorValues {
    /// What `stop_motors` sends: every channel 0x00 (below the DAC's
    /// no-motion value 0x20, so both tracks stop).
    pub const STOP: MotorValues = MotorValues {
        right_forward: 0,
        right_reverse: 0,
        left_forward: 0,
        left_reverse: 0,
    };

    /// True when no channel is above the DAC's no-motion count 0x20.
    pub fn is_stop(&self) -> bool {
        [
            self.right_forward,
            self.right_reverse,
            self.left_forward,
            self.left_reverse,
        ]
        .iter()
        .all(|&v| v <= 0x20)
    }
}

/// What the robot is doing, as telemetry reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Waiting for a path and a map.
    Idle = 0,
    /// Tracing the path.
    Tracing = 1,
    /// Avoiding an unmapped obstacle.
    Avoiding = 2,
    /// At the goal, motors stopped.
    Arrived = 3,
    /// Stopped by the PC.
    Stopped = 4,
    /// Stopped by a failure (collision, navigator error).
    Failed = 5,
}

impl Mode {
    fn from_byte(b: u8) -> Result<Mode, PayloadError> {
        Ok(match b {
            0 => Mode::Idle,
            1 => Mode::Tracing,
            2 => Mode::Avoiding,
            3 => Mode::Arrived,
            4 => Mode::Stopped,
            5 => Mode::Failed,
            other => {
                return Err(PayloadError::Range {
                    field: "mode",
                    value: other.into(),
                })
            }
        })
    }
}

/// v2's extended telemetry (32 bytes): what the PC needs to draw the robot
/// and its pilot's state, at millimetre resolution instead of `'d'`'s
/// decimetres.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Telemetry {
    /// Control cycles run since the path was accepted (the telemetry
    /// sequence: the PC sees whether it missed cycles).
    pub cycle: u32,
    /// Estimated x (east), millimetres.
    pub x_mm: i32,
    /// Estimated y (north), millimetres.
    pub y_mm: i32,
    /// Estimated heading, milliradians, CCW from +x, in −3142…3142.
    pub heading_mrad: i16,
    /// The pilot's weight K × 1000 (0…1000).
    pub k_milli: u16,
    /// Steering S × 100 (S is about ±85).
    pub s_centi: i16,
    /// Speed V × 100 (V is about 0…30).
    pub v_centi: i16,
    /// What the robot is doing.
    pub mode: Mode,
    /// Index of the path segment being traced.
    pub segment: u16,
    /// The nine sensor bytes.
    pub sensors: Sensors,
}

impl Telemetry {
    /// The thesis's `'d'` reply carrying the same reading: sensors and the
    /// position rounded to decimetres (what a v1 robot sends).
    pub fn to_sensor_report(&self) -> SensorReport {
        let dm = |mm: i32| {
            (f64::from(mm) / 100.0)
                .round()
                .clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16
        };
        SensorReport {
            sensors: self.sensors,
            position: WirePoint::new(dm(self.x_mm), dm(self.y_mm)),
        }
    }
}

/// Why the robot refused a request.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RefusalCode {
    /// The path failed validation.
    InvalidPath = 1,
    /// The map failed validation.
    InvalidMap = 2,
    /// The message is larger than the robot accepts.
    TooLarge = 3,
    /// The robot cannot do this now (for example a map before any path).
    NotNow = 4,
}

/// v2's error reply: the robot refused the request and did not act on it.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Refusal {
    /// Category.
    pub code: RefusalCode,
    /// Human-readable reason (at most [`MAX_REASON`] bytes on the wire).
    pub reason: String,
}

impl Refusal {
    /// A refusal with a reason.
    pub fn new(code: RefusalCode, reason: impl Into<String>) -> Self {
        Refusal {
            code,
            reason: reason.into(),
        }
    }
}

/// Every message of both protocol versions.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Message {
    /// DOWNLOAD_PATH: the way-points, start first.
    DownloadPath(Vec<WirePoint>),
    /// DOWNLOAD_MAP: the known obstacles.
    DownloadMap(Vec<MapObject>),
    /// DOWNLOAD_MOTORS: DAC values; [`MotorValues::STOP`] stops the robot.
    DownloadMotors(MotorValues),
    /// RQST_SENSOR_INF: ask for sensors and position.
    RequestSensors,
    /// `'d'`: the thesis's sensor reply.
    SensorReply(SensorReport),
    /// v2 telemetry.
    Telemetry(Telemetry),
    /// ACKNOWLGE.
    Ack,
    /// SEND_AGAIN.
    SendAgain,
    /// v2 refusal.
    Refused(Refusal),
    /// v2 OPEN_SESSION: start a session on this link.
    OpenSession,
    /// v2 SESSION: the identifier of the session just opened.
    Session(u32),
}

impl Message {
    /// The stop command (`stop_motors`).
    pub const fn stop() -> Message {
        Message::DownloadMotors(MotorValues::STOP)
    }

    /// The frame type byte.
    pub fn type_byte(&self) -> u8 {
        match self {
            Message::DownloadPath(_) => kind::DOWNLOAD_PATH,
            Message::DownloadMap(_) => kind::DOWNLOAD_MAP,
            Message::DownloadMotors(_) => kind::DOWNLOAD_MOTORS,
            Message::RequestSensors => kind::RQST_SENSOR_INF,
            Message::SensorReply(_) => kind::SENSOR_REPLY,
            Message::Telemetry(_) => kind::TELEMETRY,
            Message::Ack => kind::ACKNOWLGE,
            Message::SendAgain => kind::SEND_AGAIN,
            Message::Refused(_) => kind::REFUSED,
            Message::OpenSession => kind::OPEN_SESSION,
            Message::Session(_) => kind::SESSION,
        }
    }

    /// The thesis's name of the type, for messages and logs.
    pub fn name(&self) -> &'static str {
        type_name(self.type_byte())
    }

    /// True for the messages the PC sends (requests), false for replies.
    pub fn is_request(&self) -> bool {
        matches!(
            self,
            Message::DownloadPath(_)
                | Message::DownloadMap(_)
                | Message::DownloadMotors(_)
                | Message::RequestSensors
                | Message::OpenSession
        )
    }

    /// Append the payload bytes to `out`.
    pub fn encode_payload(&self, version: Version, out: &mut Vec<u8>) -> Result<(), EncodeError> {
        match self {
            Message::DownloadPath(points) => {
                if points.len() > MAX_PATH_POINTS {
                    return Err(EncodeError::Count {
                        what: "path point",
                        count: points.len(),
                    });
                }
                if version == Version::V1 {
                    check_v1_path(points)?;
                }
                for p in points {
                    put_point(out, *p);
                }
            }
            Message::DownloadMap(objects) => {
                if objects.len() > MAX_MAP_OBJECTS {
                    return Err(EncodeError::Count {
                        what: "map object",
                        count: objects.len(),
                    });
                }
                put_u16(out, objects.len() as u16);
                for o in objects {
                    if o.points.len() > MAX_OBJECT_POINTS {
                        return Err(EncodeError::Count {
                            what: "object point",
                            count: o.points.len(),
                        });
                    }
                    put_u16(out, o.kind as u16);
                    put_u16(out, o.points.len() as u16);
                    for p in &o.points {
                        put_point(out, *p);
                    }
                }
            }
            Message::DownloadMotors(m) => {
                out.extend_from_slice(&[
                    m.right_forward,
                    m.right_reverse,
                    m.left_forward,
                    m.left_reverse,
                ]);
            }
            Message::RequestSensors | Message::Ack | Message::SendAgain => {}
            Message::SensorReply(r) => {
                put_sensors(out, &r.sensors);
                put_point(out, r.position);
            }
            Message::Telemetry(t) => {
                if version == Version::V1 {
                    return Err(EncodeError::WrongVersion(kind::TELEMETRY));
                }
                out.extend_from_slice(&t.cycle.to_le_bytes());
                out.extend_from_slice(&t.x_mm.to_le_bytes());
                out.extend_from_slice(&t.y_mm.to_le_bytes());
                out.extend_from_slice(&t.heading_mrad.to_le_bytes());
                out.extend_from_slice(&t.k_milli.to_le_bytes());
                out.extend_from_slice(&t.s_centi.to_le_bytes());
                out.extend_from_slice(&t.v_centi.to_le_bytes());
                out.push(t.mode as u8);
                out.extend_from_slice(&t.segment.to_le_bytes());
                put_sensors(out, &t.sensors);
            }
            Message::OpenSession => {
                if version == Version::V1 {
                    return Err(EncodeError::WrongVersion(kind::OPEN_SESSION));
                }
            }
            Message::Session(id) => {
                if version == Version::V1 {
                    return Err(EncodeError::WrongVersion(kind::SESSION));
                }
                out.extend_from_slice(&id.to_le_bytes());
            }
            Message::Refused(r) => {
                if version == Version::V1 {
                    return Err(EncodeError::WrongVersion(kind::REFUSED));
                }
                out.push(r.code as u8);
                let mut end = r.reason.len().min(MAX_REASON);
                while !r.reason.is_char_boundary(end) {
                    end -= 1;
                }
                out.extend_from_slice(&r.reason.as_bytes()[..end]);
            }
        }
        Ok(())
    }

    /// The payload bytes as a new vector.
    pub fn payload(&self, version: Version) -> Result<Vec<u8>, EncodeError> {
        let mut out = Vec::new();
        self.encode_payload(version, &mut out)?;
        Ok(out)
    }

    /// Decode a payload of the given type. Never panics, whatever the bytes.
    pub fn decode(
        version: Version,
        type_byte: u8,
        payload: &[u8],
    ) -> Result<Message, PayloadError> {
        let mut r = Reader {
            buf: payload,
            pos: 0,
        };
        let msg = match type_byte {
            kind::DOWNLOAD_PATH => {
                if payload.len() % 4 != 0 {
                    return Err(PayloadError::Trailing(payload.len() % 4));
                }
                let mut points = Vec::with_capacity(payload.len() / 4);
                while r.remaining() > 0 {
                    points.push(r.point()?);
                }
                if points.len() > MAX_PATH_POINTS {
                    return Err(PayloadError::Range {
                        field: "path points",
                        value: points.len() as i64,
                    });
                }
                Message::DownloadPath(points)
            }
            kind::DOWNLOAD_MAP => {
                let n = usize::from(r.u16()?);
                if n > MAX_MAP_OBJECTS {
                    return Err(PayloadError::Range {
                        field: "map objects",
                        value: n as i64,
                    });
                }
                let mut objects = Vec::with_capacity(n);
                for index in 0..n {
                    let k = r.u16()?;
                    let kind = match k {
                        1 => ObjectKind::Polygon,
                        2 => ObjectKind::Circle,
                        kind => return Err(PayloadError::ObjectKind { index, kind }),
                    };
                    let np = usize::from(r.u16()?);
                    if np > MAX_OBJECT_POINTS {
                        return Err(PayloadError::Range {
                            field: "object points",
                            value: np as i64,
                        });
                    }
                    r.need(np * 4)?;
                    let mut points = Vec::with_capacity(np);
                    for _ in 0..np {
                        points.push(r.point()?);
                    }
                    objects.push(MapObject { kind, points });
                }
                Message::DownloadMap(objects)
            }
            kind::DOWNLOAD_MOTORS => {
                let b = r.take(4)?;
                Message::DownloadMotors(MotorValues {
                    right_forward: b[0],
                    right_reverse: b[1],
                    left_forward: b[2],
                    left_reverse: b[3],
                })
            }
            kind::RQST_SENSOR_INF => Message::RequestSensors,
            kind::ACKNOWLGE => Message::Ack,
            kind::SEND_AGAIN => Message::SendAgain,
            kind::SENSOR_REPLY => {
                let sensors = r.sensors()?;
                let position = r.point()?;
                Message::SensorReply(SensorReport { sensors, position })
            }
            kind::TELEMETRY => {
                if version == Version::V1 {
                    return Err(PayloadError::WrongVersion(type_byte));
                }
                let cycle = r.u32()?;
                let x_mm = r.u32()? as i32;
                let y_mm = r.u32()? as i32;
                let heading_mrad = r.u16()? as i16;
                let k_milli = r.u16()?;
                let s_centi = r.u16()? as i16;
                let v_centi = r.u16()? as i16;
                let mode = Mode::from_byte(r.take(1)?[0])?;
                let segment = r.u16()?;
                let sensors = r.sensors()?;
                if k_milli > 1000 {
                    return Err(PayloadError::Range {
                        field: "k_milli",
                        value: k_milli.into(),
                    });
                }
                Message::Telemetry(Telemetry {
                    cycle,
                    x_mm,
                    y_mm,
                    heading_mrad,
                    k_milli,
                    s_centi,
                    v_centi,
                    mode,
                    segment,
                    sensors,
                })
            }
            kind::REFUSED => {
                if version == Version::V1 {
                    return Err(PayloadError::WrongVersion(type_byte));
                }
                let code = match r.take(1)?[0] {
                    1 => RefusalCode::InvalidPath,
                    2 => RefusalCode::InvalidMap,
                    3 => RefusalCode::TooLarge,
                    4 => RefusalCode::NotNow,
                    other => {
                        return Err(PayloadError::Range {
                            field: "refusal code",
                            value: other.into(),
                        })
                    }
                };
                let rest = r.take(r.remaining())?;
                if rest.len() > MAX_REASON {
                    return Err(PayloadError::Range {
                        field: "reason length",
                        value: rest.len() as i64,
                    });
                }
                let reason = std::str::from_utf8(rest)
                    .map_err(|_| PayloadError::Utf8)?
                    .to_owned();
                Message::Refused(Refusal { code, reason })
            }
            kind::OPEN_SESSION | kind::SESSION if version == Version::V1 => {
                return Err(PayloadError::WrongVersion(type_byte));
            }
            kind::OPEN_SESSION => Message::OpenSession,
            kind::SESSION => Message::Session(r.u32()?),
            other => return Err(PayloadError::UnknownType(other)),
        };
        if r.remaining() > 0 {
            return Err(PayloadError::Trailing(r.remaining()));
        }
        Ok(msg)
    }

    /// Check a request's contents before acting on it: the robot refuses
    /// (and does not move) when this fails.
    ///
    /// Structural checks only: a path needs at least two points and no
    /// zero-length segment; polygons need at least three vertices; circles
    /// exactly nine points. Checks against the robot's arena belong to the
    /// robot program, which knows it.
    pub fn validate(&self) -> Result<(), Refusal> {
        match self {
            Message::DownloadPath(points) => {
                if points.len() < 2 {
                    return Err(Refusal::new(
                        RefusalCode::InvalidPath,
                        format!("a path needs at least 2 points, got {}", points.len()),
                    ));
                }
                if let Some(i) = points.windows(2).position(|w| w[0] == w[1]) {
                    return Err(Refusal::new(
                        RefusalCode::InvalidPath,
                        format!("path points {i} and {} coincide", i + 1),
                    ));
                }
                Ok(())
            }
            Message::DownloadMap(objects) => {
                for (i, o) in objects.iter().enumerate() {
                    match o.kind {
                        ObjectKind::Polygon if o.points.len() < 3 => {
                            return Err(Refusal::new(
                                RefusalCode::InvalidMap,
                                format!("polygon {i} has {} points, needs 3", o.points.len()),
                            ))
                        }
                        ObjectKind::Circle if o.points.len() != 9 => {
                            return Err(Refusal::new(
                                RefusalCode::InvalidMap,
                                format!("circle {i} has {} points, needs 9", o.points.len()),
                            ))
                        }
                        _ => {}
                    }
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
}

/// The thesis's name of a type byte.
pub fn type_name(type_byte: u8) -> &'static str {
    match type_byte {
        kind::DOWNLOAD_PATH => "DOWNLOAD_PATH",
        kind::DOWNLOAD_MAP => "DOWNLOAD_MAP",
        kind::DOWNLOAD_MOTORS => "DOWNLOAD_MOTORS",
        kind::RQST_SENSOR_INF => "RQST_SENSOR_INF",
        kind::ACKNOWLGE => "ACKNOWLGE",
        kind::SEND_AGAIN => "SEND_AGAIN",
        kind::SENSOR_REPLY => "SENSOR_REPLY('d')",
        kind::TELEMETRY => "TELEMETRY('T')",
        kind::REFUSED => "REFUSED",
        kind::OPEN_SESSION => "OPEN_SESSION",
        kind::SESSION => "SESSION('S')",
        _ => "UNKNOWN",
    }
}

/// What the thesis's robot can store: at most `MAXPATHLEN` points, each
/// coordinate an `unsigned int`.
fn check_v1_path(points: &[WirePoint]) -> Result<(), EncodeError> {
    if points.len() > crate::v1::MAX_PATH_POINTS {
        return Err(EncodeError::Limit {
            what: "path point",
            count: points.len(),
            max: crate::v1::MAX_PATH_POINTS,
        });
    }
    if let Some((index, p)) = points.iter().enumerate().find(|(_, p)| p.x < 0 || p.y < 0) {
        return Err(EncodeError::Negative {
            what: "path point",
            index,
            x: p.x,
            y: p.y,
        });
    }
    Ok(())
}

fn put_u16(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn put_point(out: &mut Vec<u8>, p: WirePoint) {
    out.extend_from_slice(&p.x.to_le_bytes());
    out.extend_from_slice(&p.y.to_le_bytes());
}

fn put_sensors(out: &mut Vec<u8>, s: &Sensors) {
    for pod in [s.left, s.front, s.right] {
        out.extend_from_slice(&[pod.ultra, pod.infra, pod.touch]);
    }
}

struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn remaining(&self) -> usize {
        self.buf.len() - self.pos
    }
    fn need(&self, n: usize) -> Result<(), PayloadError> {
        if self.remaining() < n {
            Err(PayloadError::Truncated {
                needed: self.pos + n,
                had: self.buf.len(),
            })
        } else {
            Ok(())
        }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], PayloadError> {
        self.need(n)?;
        let s = &self.buf[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    fn u16(&mut self) -> Result<u16, PayloadError> {
        let b = self.take(2)?;
        Ok(u16::from_le_bytes([b[0], b[1]]))
    }
    fn u32(&mut self) -> Result<u32, PayloadError> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn point(&mut self) -> Result<WirePoint, PayloadError> {
        let x = self.u16()? as i16;
        let y = self.u16()? as i16;
        Ok(WirePoint { x, y })
    }
    fn sensors(&mut self) -> Result<Sensors, PayloadError> {
        let b = self.take(9)?;
        let pod = |i: usize| Pod {
            ultra: b[i],
            infra: b[i + 1],
            touch: b[i + 2],
        };
        Ok(Sensors {
            left: pod(0),
            front: pod(3),
            right: pod(6),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn telemetry() -> Telemetry {
        Telemetry {
            cycle: 0x0102_0304,
            x_mm: -1234,
            y_mm: 5678,
            heading_mrad: -3141,
            k_milli: 750,
            s_centi: -8500,
            v_centi: 3000,
            mode: Mode::Avoiding,
            segment: 3,
            sensors: Sensors {
                left: Pod {
                    ultra: 200,
                    infra: 1,
                    touch: 0,
                },
                ..Sensors::default()
            },
        }
    }

    #[test]
    fn every_message_round_trips_in_v2() {
        let msgs = [
            Message::DownloadPath(vec![WirePoint::new(10, 20), WirePoint::new(-5, 300)]),
            Message::DownloadMap(vec![
                MapObject {
                    kind: ObjectKind::Polygon,
                    points: vec![
                        WirePoint::new(0, 0),
                        WirePoint::new(10, 0),
                        WirePoint::new(0, 10),
                    ],
                },
                MapObject::circle(WirePoint::new(40, 40), 5),
            ]),
            Message::stop(),
            Message::RequestSensors,
            Message::SensorReply(SensorReport {
                sensors: Sensors::default(),
                position: WirePoint::new(12, 34),
            }),
            Message::Telemetry(telemetry()),
            Message::Ack,
            Message::SendAgain,
            Message::Refused(Refusal::new(RefusalCode::InvalidPath, "outside the arena")),
            Message::OpenSession,
            Message::Session(0xDEAD_BEEF),
        ];
        for m in msgs {
            let p = m.payload(Version::V2).unwrap();
            assert_eq!(Message::decode(Version::V2, m.type_byte(), &p).unwrap(), m);
        }
    }

    #[test]
    fn telemetry_is_32_bytes_and_v2_only() {
        let m = Message::Telemetry(telemetry());
        assert_eq!(m.payload(Version::V2).unwrap().len(), 32);
        assert!(m.payload(Version::V1).is_err());
        let p = m.payload(Version::V2).unwrap();
        assert_eq!(
            Message::decode(Version::V1, kind::TELEMETRY, &p),
            Err(PayloadError::WrongVersion(kind::TELEMETRY))
        );
    }

    #[test]
    fn truncated_and_trailing_payloads_are_errors() {
        assert!(matches!(
            Message::decode(Version::V2, kind::DOWNLOAD_PATH, &[1, 2, 3]),
            Err(PayloadError::Trailing(3))
        ));
        assert!(matches!(
            Message::decode(Version::V2, kind::DOWNLOAD_MAP, &[1, 0, 1, 0, 5, 0, 1]),
            Err(PayloadError::Truncated { .. })
        ));
        assert!(matches!(
            Message::decode(Version::V2, kind::DOWNLOAD_MOTORS, &[0, 0, 0, 0, 0]),
            Err(PayloadError::Trailing(1))
        ));
        assert!(matches!(
            Message::decode(Version::V2, kind::DOWNLOAD_MAP, &[1, 0, 7, 0, 0, 0]),
            Err(PayloadError::ObjectKind { index: 0, kind: 7 })
        ));
        assert!(matches!(
            Message::decode(Version::V2, 0x99, &[]),
            Err(PayloadError::UnknownType(0x99))
        ));
    }

    #[test]
    fn validation_refuses_degenerate_paths_and_objects() {
        let one = Message::DownloadPath(vec![WirePoint::new(1, 1)]);
        assert_eq!(one.validate().unwrap_err().code, RefusalCode::InvalidPath);
        let dup = Message::DownloadPath(vec![WirePoint::new(1, 1), WirePoint::new(1, 1)]);
        assert!(dup.validate().is_err());
        let ok = Message::DownloadPath(vec![WirePoint::new(1, 1), WirePoint::new(2, 1)]);
        assert!(ok.validate().is_ok());
        let bad_poly = Message::DownloadMap(vec![MapObject {
            kind: ObjectKind::Polygon,
            points: vec![WirePoint::new(0, 0), WirePoint::new(1, 0)],
        }]);
        assert_eq!(
            bad_poly.validate().unwrap_err().code,
            RefusalCode::InvalidMap
        );
        assert!(
            Message::DownloadMap(vec![MapObject::circle(WirePoint::new(0, 0), 3)])
                .validate()
                .is_ok()
        );
    }

    #[test]
    fn circle_is_nine_points_closing_on_north() {
        let c = MapObject::circle(WirePoint::new(100, 50), 10);
        assert_eq!(c.points.len(), 9);
        assert_eq!(c.points[0], WirePoint::new(100, 60));
        assert_eq!(c.points[2], WirePoint::new(110, 50));
        assert_eq!(c.points[8], c.points[0]);
    }

    #[test]
    fn long_reason_is_cut_on_a_char_boundary() {
        let r = Message::Refused(Refusal::new(RefusalCode::NotNow, "é".repeat(150)));
        let p = r.payload(Version::V2).unwrap();
        assert!(p.len() <= 1 + MAX_REASON);
        assert!(Message::decode(Version::V2, kind::REFUSED, &p).is_ok());
    }
}
