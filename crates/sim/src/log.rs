//! The per-step log: what really happened, for figures and analysis.
//!
//! One [`StepRecord`] per [`fuzzynav_hal::RobotIo::wait`] call (one control
//! cycle, as the navigator drives it): true pose, track speeds, the motor
//! command in force, cumulative encoder pulses, collisions, and the pods'
//! latest readings. Write it as CSV (one row per record, three columns per
//! pod) or JSON (an object with the pod count, the record array and the
//! collisions in full).

use std::io::{self, Write};

use fuzzynav_hal::PodReading;
use serde::Serialize;

use crate::scene::ObstacleId;
use crate::simulator::Collision;

/// A recorded pod reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct PodSample {
    /// Raw 8-bit sonar reading.
    pub sonar: u8,
    /// Infrared presence.
    pub infrared: bool,
    /// Tactile contact.
    pub tactile: bool,
}

impl From<PodReading> for PodSample {
    fn from(r: PodReading) -> Self {
        PodSample {
            sonar: r.sonar,
            infrared: r.infrared,
            tactile: r.tactile,
        }
    }
}

fn samples<S: serde::Serializer>(pods: &[PodReading], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(pods.iter().map(|&p| PodSample::from(p)))
}

/// The state at the end of one `wait` call.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepRecord {
    /// Simulated time, seconds.
    pub time: f64,
    /// True x, metres.
    pub x: f64,
    /// True y, metres.
    pub y: f64,
    /// True heading, radians.
    pub theta: f64,
    /// Left track speed, m/s.
    pub left_speed: f64,
    /// Right track speed, m/s.
    pub right_speed: f64,
    /// DAC counts in force: left forward, left reverse, right forward,
    /// right reverse.
    pub motors: [u8; 4],
    /// Encoder pulses since the start (left, right).
    pub pulses: [u64; 2],
    /// Collisions that began during this step.
    pub new_collisions: usize,
    /// Collisions so far.
    pub total_collisions: usize,
    /// What the robot is touching at the end of the step.
    pub contact: Option<ObstacleId>,
    /// Each pod's latest reading (as last read by the robot side).
    #[serde(serialize_with = "samples")]
    pub pods: Vec<PodReading>,
}

/// A run's per-step records.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct SimLog {
    /// Number of sensor pods (columns per record).
    pub pod_count: usize,
    /// The records, in time order.
    pub records: Vec<StepRecord>,
    /// Every collision recorded while logging, in order (the CSV carries
    /// only their counts per record; JSON carries these in full).
    pub collisions: Vec<Collision>,
}

impl SimLog {
    /// An empty log for a robot with `pod_count` pods.
    pub fn new(pod_count: usize) -> SimLog {
        SimLog {
            pod_count,
            records: Vec::new(),
            collisions: Vec::new(),
        }
    }

    /// Write as CSV with a header row.
    pub fn write_csv<W: Write>(&self, mut w: W) -> io::Result<()> {
        write!(
            w,
            "time,x,y,theta,left_speed,right_speed,left_forward,left_reverse,right_forward,right_reverse,\
             left_pulses,right_pulses,new_collisions,total_collisions,contact"
        )?;
        for i in 0..self.pod_count {
            write!(w, ",pod{i}_sonar,pod{i}_infrared,pod{i}_tactile")?;
        }
        writeln!(w)?;
        for r in &self.records {
            write!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                r.time,
                r.x,
                r.y,
                r.theta,
                r.left_speed,
                r.right_speed,
                r.motors[0],
                r.motors[1],
                r.motors[2],
                r.motors[3],
                r.pulses[0],
                r.pulses[1],
                r.new_collisions,
                r.total_collisions,
                r.contact.map(|c| c.to_string()).unwrap_or_default()
            )?;
            for p in &r.pods {
                write!(
                    w,
                    ",{},{},{}",
                    p.sonar,
                    u8::from(p.infrared),
                    u8::from(p.tactile)
                )?;
            }
            writeln!(w)?;
        }
        Ok(())
    }

    /// Write as one JSON object:
    /// `{"pod_count": n, "records": [...], "collisions": [...]}`.
    pub fn write_json<W: Write>(&self, w: W) -> io::Result<()> {
        serde_json::to_writer(w, self).map_err(io::Error::other)
    }
}
