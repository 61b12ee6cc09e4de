//! The robot's hardware interface, as the robot-side software sees it.
//!
//! The thesis robot (Hunt 1998, ch. 5 §2) is read and driven through a few
//! registers: three sensor pods (ultrasonic, infrared, tactile), two timer
//! counters that count encoder pulses, four DAC outputs (forward and reverse
//! per track) and a clock. [`RobotIo`] is exactly that surface and nothing
//! more.
//!
//! **Design decision:** the robot side (`fuzzynav-nav`) depends on this crate
//! only, never on the simulator. Nothing here can report the true pose, so
//! software that runs against the simulator runs unchanged against a real
//! robot. Time is driven through the interface too ([`RobotIo::wait`]): a real
//! robot sleeps, the simulator advances its physics, which makes simulated
//! runs deterministic and as fast as the CPU allows.
//!
//! Raw units are kept where the thesis kept them (8-bit sonar readings, DAC
//! counts, pulse counts); [`constants`] holds the conversions to SI.
//!
//! ```
//! use fuzzynav_hal::{MotorCommand, constants};
//! // Both tracks forward at the same DAC count: straight ahead.
//! let cmd = MotorCommand::forward(0x40, 0x40);
//! assert_eq!(cmd.left_forward, 0x40);
//! assert_eq!(cmd.left_reverse, constants::DAC_STOP);
//! ```
#![deny(missing_docs)]

use std::time::Duration;

pub mod constants;
pub mod motor;
pub mod sonar;

/// What one sensor pod reports in one read.
///
/// A pod is an ultrasonic range finder, an infrared proximity detector and a
/// tactile (bump) switch looking the same way (thesis ch. 5 §2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PodReading {
    /// Raw 8-bit sonar reading: 255 means very close (≤ 0.62 m), about 6
    /// means nothing within range (thesis table 1). High reading = near.
    pub sonar: u8,
    /// Infrared detector sees something within its short range.
    pub infrared: bool,
    /// Tactile switch is pressed: the robot is touching something.
    pub tactile: bool,
}

/// Where a pod is mounted on the robot, in the robot frame (x forward,
/// y to the left, metres; direction in radians, counter-clockwise from
/// forward). This is the robot's own build data, not a world measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PodMount {
    /// Forward offset of the transducer from the robot centre, metres.
    pub x: f64,
    /// Leftward offset of the transducer from the robot centre, metres.
    pub y: f64,
    /// Looking direction relative to the robot heading, radians (CCW +).
    pub direction: f64,
    /// Full sonar beam width, radians.
    pub beam_width: f64,
    /// Maximum sonar range, metres.
    pub max_range: f64,
}

/// Pulses counted on each track's encoder since the counters were last
/// cleared. The counters do not know the direction of rotation; the robot
/// side takes it from the motor command it gave (as the thesis code does).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EncoderCounts {
    /// Pulses from the left track's encoder wheel.
    pub left: u32,
    /// Pulses from the right track's encoder wheel.
    pub right: u32,
}

/// The four DAC outputs that drive the two tracks.
///
/// As in the robot code (`calc_motor_value`), each track has a forward and a
/// reverse channel; a channel at [`constants::DAC_STOP`] (0x20) gives no
/// motion and [`constants::DAC_FULL`] (0x55) full speed. Only one channel per
/// track should be above 0x20 at a time; if both are, the net drive is the
/// difference (the simulator documents its exact rule).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MotorCommand {
    /// Left track, forward channel DAC count.
    pub left_forward: u8,
    /// Left track, reverse channel DAC count.
    pub left_reverse: u8,
    /// Right track, forward channel DAC count.
    pub right_forward: u8,
    /// Right track, reverse channel DAC count.
    pub right_reverse: u8,
}

impl MotorCommand {
    /// All four channels at [`constants::DAC_STOP`]: the robot stands still.
    pub const STOP: MotorCommand = MotorCommand {
        left_forward: constants::DAC_STOP,
        left_reverse: constants::DAC_STOP,
        right_forward: constants::DAC_STOP,
        right_reverse: constants::DAC_STOP,
    };

    /// Both tracks forward at the given DAC counts, reverse channels idle.
    pub fn forward(left: u8, right: u8) -> MotorCommand {
        MotorCommand {
            left_forward: left,
            right_forward: right,
            ..MotorCommand::STOP
        }
    }
}

impl Default for MotorCommand {
    fn default() -> Self {
        MotorCommand::STOP
    }
}

/// Why a hardware operation failed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum HalError {
    /// A pod index beyond [`RobotIo::pod_count`].
    #[error("sensor pod {index} does not exist (the robot has {count} pods)")]
    NoSuchPod {
        /// The index asked for.
        index: usize,
        /// How many pods there are.
        count: usize,
    },
    /// The device stopped answering or reported a fault.
    #[error("hardware fault: {0}")]
    Fault(String),
}

/// The robot's hardware, as the robot-side software may use it.
///
/// Implemented by the simulator (`fuzzynav-sim`) and, one day, by a driver
/// for a real robot. Pods are numbered as [`RobotIo::pod_mounts`] lists them;
/// the Tag robot's default order is left, front, right.
pub trait RobotIo {
    /// How the robot's pods are mounted; `pod_mounts().len()` pods exist.
    fn pod_mounts(&self) -> &[PodMount];

    /// Number of sensor pods.
    fn pod_count(&self) -> usize {
        self.pod_mounts().len()
    }

    /// Read one pod's sonar, infrared and tactile sensors.
    fn read_pod(&mut self, index: usize) -> Result<PodReading, HalError>;

    /// Read both encoder pulse counters and clear them to zero, as the robot
    /// code does each control cycle.
    fn read_and_clear_encoders(&mut self) -> Result<EncoderCounts, HalError>;

    /// Set the four motor DAC outputs; they hold until the next write.
    fn write_motors(&mut self, command: MotorCommand) -> Result<(), HalError>;

    /// Time since the robot started.
    fn now(&self) -> Duration;

    /// Let `duration` pass: a real robot sleeps, a simulator steps its world.
    fn wait(&mut self, duration: Duration) -> Result<(), HalError>;
}

/// A [`RobotIo`] that passes everything through to `inner` and keeps the
/// last reading of each pod in `readings`, so telemetry or a local map sees
/// exactly what the pilot saw — without reading the pods a second time
/// (which would draw fresh sensor noise and change the run).
pub struct PodRecorder<'a> {
    /// The hardware (or simulator) being driven.
    pub inner: &'a mut dyn RobotIo,
    /// Last reading of each pod, indexed like [`RobotIo::pod_mounts`].
    pub readings: &'a mut Vec<PodReading>,
}

impl RobotIo for PodRecorder<'_> {
    fn pod_mounts(&self) -> &[PodMount] {
        self.inner.pod_mounts()
    }
    fn read_pod(&mut self, index: usize) -> Result<PodReading, HalError> {
        let r = self.inner.read_pod(index)?;
        if self.readings.len() <= index {
            self.readings.resize(index + 1, PodReading::default());
        }
        self.readings[index] = r;
        Ok(r)
    }
    fn read_and_clear_encoders(&mut self) -> Result<EncoderCounts, HalError> {
        self.inner.read_and_clear_encoders()
    }
    fn write_motors(&mut self, command: MotorCommand) -> Result<(), HalError> {
        self.inner.write_motors(command)
    }
    fn now(&self) -> Duration {
        self.inner.now()
    }
    fn wait(&mut self, duration: Duration) -> Result<(), HalError> {
        self.inner.wait(duration)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pod `i` reads `10 + i` and counts how often it was read.
    struct Fake {
        mounts: Vec<PodMount>,
        reads: usize,
    }

    impl RobotIo for Fake {
        fn pod_mounts(&self) -> &[PodMount] {
            &self.mounts
        }
        fn read_pod(&mut self, index: usize) -> Result<PodReading, HalError> {
            self.reads += 1;
            Ok(PodReading {
                sonar: 10 + index as u8,
                ..PodReading::default()
            })
        }
        fn read_and_clear_encoders(&mut self) -> Result<EncoderCounts, HalError> {
            Ok(EncoderCounts::default())
        }
        fn write_motors(&mut self, _: MotorCommand) -> Result<(), HalError> {
            Ok(())
        }
        fn now(&self) -> Duration {
            Duration::ZERO
        }
        fn wait(&mut self, _: Duration) -> Result<(), HalError> {
            Ok(())
        }
    }

    #[test]
    fn pod_recorder_keeps_what_was_read_without_reading_again() {
        let mount = PodMount {
            x: 0.0,
            y: 0.0,
            direction: 0.0,
            beam_width: 0.5,
            max_range: 2.0,
        };
        let mut fake = Fake {
            mounts: vec![mount; 3],
            reads: 0,
        };
        let mut readings = Vec::new();
        let mut rec = PodRecorder {
            inner: &mut fake,
            readings: &mut readings,
        };
        assert_eq!(rec.read_pod(2).unwrap().sonar, 12);
        assert_eq!(rec.read_pod(0).unwrap().sonar, 10);
        assert_eq!(rec.pod_count(), 3);
        assert_eq!(fake.reads, 2);
        assert_eq!(
            readings.iter().map(|r| r.sonar).collect::<Vec<_>>(),
            [10, 0, 12]
        );
    }
}
