//! A robot daemon (`fuzzynav robot`) driven over the link, for
//! `fuzzynav gui --robot tcp://HOST:PORT`: the thesis's PC program proper.
//!
//! "Run" plans on the PC, downloads the known map and the path
//! (DOWNLOAD_MAP, DOWNLOAD_PATH, decimetres on the wire), then polls the
//! robot once per control cycle (RQST_SENSOR_INF; v2 answers with
//! telemetry: pose estimate, K, S, V, mode, segment, sensor bytes) and
//! streams what it reports. "Stop" sends the thesis's stop command
//! (DOWNLOAD_MOTORS with all channels off). There is no ground truth: the
//! trail is what the robot believes.

use super::backend::{Drive, Step};
use super::protocol::{Frame, PodMsg, PoseMsg, RunSummary};
use fuzzynav_geom::{Shape, Vec2};
use fuzzynav_link::transport::tcp::TcpTransport;
use fuzzynav_link::{
    ArqConfig, Client, MapObject, Message, Mode as WireMode, ObjectKind, Rounding, Sensors,
    Version, WirePoint,
};
use fuzzynav_world::Scenario;
use std::time::Instant;

/// A point as the link carries it: the link's one conversion, with the
/// profile's rounding (the thesis's truncation, or to the nearest dm).
fn wire(p: Vec2, rounding: Rounding, what: &str) -> Result<WirePoint, String> {
    fuzzynav_link::decimetres::wire_point([p.x, p.y], rounding, what).map_err(|e| e.to_string())
}

fn rounding(s: &Scenario) -> Rounding {
    fuzzynav_nav::ProfileSettings::of(s.navigator.profile).path_rounding
}

/// The scenario's known obstacles as the map message carries them.
pub fn map_objects(s: &Scenario) -> Result<Vec<MapObject>, String> {
    let r = rounding(s);
    let wire = |p: Vec2| wire(p, r, "a known obstacle's point");
    s.known
        .iter()
        .map(|o| {
            Ok(match &o.shape {
                Shape::Circle(c) => MapObject {
                    kind: ObjectKind::Circle,
                    // Eight perimeter points and the first again (put_circle_on_pkt).
                    points: (0..=8)
                        .map(|i| {
                            let a = std::f64::consts::TAU * (i % 8) as f64 / 8.0;
                            wire(c.center + Vec2::new(a.cos(), a.sin()) * c.radius)
                        })
                        .collect::<Result<_, String>>()?,
                },
                Shape::Polygon(p) => MapObject {
                    kind: ObjectKind::Polygon,
                    points: p
                        .vertices()
                        .iter()
                        .map(|v| wire(*v))
                        .collect::<Result<_, String>>()?,
                },
                Shape::Rect(r) => MapObject {
                    kind: ObjectKind::Polygon,
                    points: r
                        .corners()
                        .iter()
                        .map(|v| wire(*v))
                        .collect::<Result<_, String>>()?,
                },
            })
        })
        .collect()
}

/// The robot behind the link.
pub struct LinkDrive {
    client: Client<TcpTransport>,
    addr: String,
    pods: Vec<PodMsg>,
    track_width: f64,
    goal: Vec2,
    began: Instant,
    last: Option<Frame>,
    distance: f64,
    done: Option<RunSummary>,
}

impl LinkDrive {
    /// Connect to `tcp://HOST:PORT`, download the map and the path.
    pub fn connect(addr: &str, s: &Scenario, path: &[Vec2]) -> Result<LinkDrive, String> {
        let host = addr
            .strip_prefix("tcp://")
            .ok_or_else(|| format!("--robot {addr}: expected tcp://HOST:PORT"))?;
        let transport = TcpTransport::connect(host)
            .map_err(|e| format!("cannot reach the robot at {addr}: {e}"))?;
        let mut client = Client::new(transport, ArqConfig::tcp(Version::V2));
        client
            .open_session()
            .map_err(|e| format!("robot {addr}: cannot open a session: {e}"))?;
        client
            .download_map(&map_objects(s)?)
            .map_err(|e| format!("robot {addr}: map download failed: {e}"))?;
        let points =
            fuzzynav_link::decimetres::wire_path(path.iter().map(|p| [p.x, p.y]), rounding(s))
                .map_err(|e| e.to_string())?;
        client
            .download_path(&points)
            .map_err(|e| format!("robot {addr}: path download failed: {e}"))?;
        let pods = s
            .robot
            .pods
            .iter()
            .map(|p| PodMsg {
                x: p.position.x,
                y: p.position.y,
                direction: p.direction,
                beam_width: p.beam_width,
                max_range: p.range,
            })
            .collect();
        Ok(LinkDrive {
            client,
            addr: addr.to_owned(),
            pods,
            track_width: s.robot.track_width,
            goal: s.goal(),
            began: Instant::now(),
            last: None,
            distance: 0.0,
            done: None,
        })
    }

    fn summary(&self, outcome: &str, detail: String) -> RunSummary {
        let at = self
            .last
            .as_ref()
            .map(|f| Vec2::new(f.pose.x, f.pose.y))
            .unwrap_or(self.goal);
        RunSummary {
            outcome: outcome.into(),
            detail,
            time: self.began.elapsed().as_secs_f64(),
            distance: self.distance,
            collisions: 0,
            goal_error: (at - self.goal).length(),
        }
    }
}

fn sonar(s: &Sensors) -> (Vec<u8>, bool, bool) {
    let pods = [s.left, s.front, s.right];
    (
        pods.iter().map(|p| p.ultra).collect(),
        pods.iter().any(|p| p.infra != 0),
        pods.iter().any(|p| p.touch != 0),
    )
}

impl Drive for LinkDrive {
    fn pods(&self) -> Vec<PodMsg> {
        self.pods.clone()
    }
    fn track_width(&self) -> f64 {
        self.track_width
    }
    fn cycle_seconds(&self) -> f64 {
        fuzzynav_hal::constants::CONTROL_PERIOD
    }
    fn realtime(&self) -> bool {
        true
    }
    fn step(&mut self) -> Step {
        if let Some(s) = self.done.take() {
            return Step::Done(s);
        }
        let reply = match self.client.sensors() {
            Ok(m) => m,
            Err(e) => {
                let _ = self.client.stop();
                return Step::Done(self.summary("failed", format!("robot {}: {e}", self.addr)));
            }
        };
        let t = self.began.elapsed().as_secs_f64();
        let n = self.last.as_ref().map_or(0, |f| f.cycle + 1);
        let frame = match &reply {
            Message::Telemetry(tm) => {
                let (sonar, infrared, touching) = sonar(&tm.sensors);
                let mode = match tm.mode {
                    WireMode::Avoiding => "avoiding",
                    WireMode::Arrived => "arrived",
                    _ => "tracing",
                };
                Frame {
                    cycle: u64::from(tm.cycle),
                    t,
                    pose: PoseMsg {
                        x: f64::from(tm.x_mm) / 1000.0,
                        y: f64::from(tm.y_mm) / 1000.0,
                        theta: f64::from(tm.heading_mrad) / 1000.0,
                    },
                    true_pose: None,
                    sonar,
                    infrared,
                    touching,
                    k: f64::from(tm.k_milli) / 1000.0,
                    s: f64::from(tm.s_centi) / 100.0,
                    v: f64::from(tm.v_centi) / 100.0,
                    a: f64::NAN,
                    d: f64::NAN,
                    mode: mode.into(),
                    segment: usize::from(tm.segment),
                    collisions: 0,
                    moving: Vec::new(),
                    ellipse: None,
                }
            }
            Message::SensorReply(r) => {
                let (sonar, infrared, touching) = sonar(&r.sensors);
                let heading = self.last.as_ref().map_or(0.0, |f| f.pose.theta);
                Frame {
                    cycle: n,
                    t,
                    pose: PoseMsg {
                        x: f64::from(r.position.x) / 10.0,
                        y: f64::from(r.position.y) / 10.0,
                        theta: heading,
                    },
                    true_pose: None,
                    sonar,
                    infrared,
                    touching,
                    k: f64::NAN,
                    s: f64::NAN,
                    v: f64::NAN,
                    a: f64::NAN,
                    d: f64::NAN,
                    mode: "tracing".into(),
                    segment: 0,
                    collisions: 0,
                    moving: Vec::new(),
                    ellipse: None,
                }
            }
            other => {
                let _ = self.client.stop();
                return Step::Done(self.summary(
                    "failed",
                    format!("robot {}: unexpected reply {}", self.addr, other.name()),
                ));
            }
        };
        if let Some(prev) = &self.last {
            self.distance += (Vec2::new(frame.pose.x, frame.pose.y)
                - Vec2::new(prev.pose.x, prev.pose.y))
            .length();
        }
        self.last = Some(frame.clone());
        // Judged on this frame's pose (the one that says it ended), not the
        // one before: the summary's distance to the goal is where it stopped.
        if let Message::Telemetry(tm) = &reply {
            self.done = match tm.mode {
                WireMode::Arrived => Some(self.summary("reached", String::new())),
                WireMode::Failed => {
                    Some(self.summary("failed", "the robot reports a failure".into()))
                }
                WireMode::Stopped => Some(self.summary("stopped", "the robot stopped".into())),
                _ => None,
            };
        }
        Step::Frame(frame)
    }
    fn stop(&mut self) -> RunSummary {
        match self.client.stop() {
            Ok(()) => self.summary("stopped", "stop command acknowledged by the robot".into()),
            Err(e) => self.summary("failed", format!("the stop command failed: {e}")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_link::{Pod, Server, Telemetry};
    use std::sync::{Arc, Mutex};

    /// A scripted robot on a TCP port: acks map and path, drives along x
    /// for `cycles` requests, then reports arrival.
    fn fake_robot(cycles: u32) -> (String, Arc<Mutex<Vec<String>>>) {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = format!("tcp://{}", listener.local_addr().unwrap());
        let log = Arc::new(Mutex::new(Vec::new()));
        let seen = log.clone();
        std::thread::spawn(move || {
            let (stream, _) = listener.accept().unwrap();
            let mut server = Server::new(TcpTransport::new(stream).unwrap(), Version::V2, 65536);
            let mut n = 0u32;
            let mut handler = |m: Message| -> Message {
                seen.lock().unwrap().push(m.name().to_string());
                match m {
                    Message::RequestSensors => {
                        n += 1;
                        Message::Telemetry(Telemetry {
                            cycle: n,
                            x_mm: 1000 + 50 * n as i32,
                            y_mm: 2500,
                            heading_mrad: 0,
                            k_milli: 100,
                            s_centi: -250,
                            v_centi: 2000,
                            mode: if n >= cycles {
                                WireMode::Arrived
                            } else {
                                WireMode::Tracing
                            },
                            segment: 0,
                            sensors: Sensors {
                                left: Pod::default(),
                                front: Pod {
                                    ultra: 200,
                                    infra: 1,
                                    touch: 0,
                                },
                                right: Pod::default(),
                            },
                        })
                    }
                    _ => Message::Ack,
                }
            };
            let _ = server.serve_for(std::time::Duration::from_secs(20), &mut handler);
        });
        (addr, log)
    }

    fn scenario() -> Scenario {
        Scenario::from_toml_str(
            "goal = [7.0, 2.5]\n[arena]\nwidth = 8.0\nheight = 5.0\n[robot]\nstart = { x = 1.0, y = 2.5 }\n\
             [[known]]\nid = \"pillar\"\ncircle = { center = [4.0, 1.0], radius = 0.2 }\n",
            "t.toml",
        )
        .unwrap()
    }

    #[test]
    fn a_run_downloads_map_and_path_and_streams_telemetry() {
        let (addr, log) = fake_robot(5);
        let s = scenario();
        let path = [Vec2::new(1.0, 2.5), Vec2::new(7.0, 2.5)];
        let mut drive = LinkDrive::connect(&addr, &s, &path).unwrap();
        assert!(drive.realtime());
        let mut frames = Vec::new();
        let summary = loop {
            match drive.step() {
                Step::Frame(f) => frames.push(f),
                Step::Done(s) => break s,
            }
        };
        assert_eq!(summary.outcome, "reached");
        assert_eq!(frames.len(), 5);
        let last = frames.last().unwrap();
        assert!((last.pose.x - 1.25).abs() < 1e-9 && (last.pose.y - 2.5).abs() < 1e-9);
        assert!((last.k - 0.1).abs() < 1e-9 && (last.s + 2.5).abs() < 1e-9);
        assert_eq!(last.sonar, vec![0, 200, 0]);
        assert!(last.infrared && !last.touching);
        assert!(last.true_pose.is_none());
        let log = log.lock().unwrap();
        assert_eq!(&log[..2], ["DOWNLOAD_MAP", "DOWNLOAD_PATH"], "{log:?}");
    }

    #[test]
    fn stop_sends_the_stop_command() {
        let (addr, log) = fake_robot(1000);
        let s = scenario();
        let path = [Vec2::new(1.0, 2.5), Vec2::new(7.0, 2.5)];
        let mut drive = LinkDrive::connect(&addr, &s, &path).unwrap();
        assert!(matches!(drive.step(), Step::Frame(_)));
        assert_eq!(drive.stop().outcome, "stopped");
        assert_eq!(log.lock().unwrap().last().unwrap(), "DOWNLOAD_MOTORS");
    }

    #[test]
    fn a_missing_robot_is_a_clear_error() {
        let s = scenario();
        let path = [Vec2::new(1.0, 2.5), Vec2::new(7.0, 2.5)];
        let err = LinkDrive::connect("tcp://127.0.0.1:1", &s, &path)
            .err()
            .unwrap();
        assert!(err.contains("cannot reach the robot"), "{err}");
        let err = LinkDrive::connect("udp://x", &s, &path).err().unwrap();
        assert!(err.contains("tcp://HOST:PORT"), "{err}");
    }

    #[test]
    fn circles_go_on_the_wire_as_nine_points() {
        let objects = map_objects(&scenario()).unwrap();
        assert_eq!(objects.len(), 1);
        assert_eq!(objects[0].kind, ObjectKind::Circle);
        assert_eq!(objects[0].points.len(), 9);
        assert_eq!(objects[0].points[0], WirePoint::new(42, 10));
        assert_eq!(objects[0].points[8], objects[0].points[0]);
    }
}
