//! The sonar beams behind the pilot's three inputs DF, DL, DR: which pod
//! each one is, the range its reading stands for and the cone it covers.
//! Shared by the replays (`run --gif`, `run --mcap`) so both draw the
//! same cones.

use fuzzynav_geom::{Polygon, Pose, Vec2};
use fuzzynav_nav::input::SonarInputs;
use fuzzynav_world::SensorPod;

/// One of the pilot's three sonar inputs in a recorded cycle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Beam<'a> {
    /// `front`, `left` or `right`: the pilot input it feeds.
    pub side: &'static str,
    /// The pod looking that way (the most forward, leftmost, rightmost).
    pub pod: &'a SensorPod,
    /// The raw 8-bit reading the pilot was given (255 = nearest).
    pub reading: f64,
    /// The range the reading stands for, metres (the pod's range when
    /// nothing was heard).
    pub range_m: f64,
    /// Whether the reading is an echo (above the no-echo floor).
    pub heard: bool,
}

impl Beam<'_> {
    /// The cone the beam covers at `pose`, out to its range: the pod's
    /// position and an arc of nine points across its beam width.
    pub fn cone(&self, pose: &Pose) -> Option<Polygon> {
        let origin = pose.transform_point(self.pod.position);
        let dir = pose.theta + self.pod.direction;
        let half = self.pod.beam_width / 2.0;
        let mut pts = vec![origin];
        for k in 0..=8 {
            let a = dir - half + self.pod.beam_width * f64::from(k) / 8.0;
            pts.push(origin + Vec2::new(a.cos(), a.sin()) * self.range_m);
        }
        Polygon::new(pts).ok()
    }
}

/// The front, left and right beams of `sonar` on a robot with `pods`
/// (those it has: a robot without a side's pod gets no beam for it).
pub(crate) fn beams<'a>(pods: &'a [SensorPod], sonar: &SonarInputs) -> Vec<Beam<'a>> {
    let pick = |cmp: fn(f64, f64) -> bool| {
        pods.iter()
            .reduce(|a, b| if cmp(b.direction, a.direction) { b } else { a })
    };
    let front = pods
        .iter()
        .min_by(|a, b| a.direction.abs().total_cmp(&b.direction.abs()));
    let left = pick(|a, b| a > b);
    let right = pick(|a, b| a < b);
    let floor = f64::from(fuzzynav_sim::sonar::NO_ECHO_READING) + 0.5;
    [
        ("front", front, sonar.df),
        ("left", left, sonar.dl),
        ("right", right, sonar.dr),
    ]
    .into_iter()
    .filter_map(|(side, pod, reading)| {
        let pod = pod?;
        Some(Beam {
            side,
            pod,
            reading,
            range_m: range_of(reading).unwrap_or(pod.range).min(pod.range),
            heard: reading > floor,
        })
    })
    .collect()
}

/// The range a raw reading stands for (thesis table 1, midpoints of the
/// readings seen at each range, interpolated); `None` below the table's
/// far end (no echo).
pub(crate) fn range_of(reading: f64) -> Option<f64> {
    let table = fuzzynav_hal::sonar::TABLE_1;
    let mid = |&(r, lo, hi): &(f64, u8, u8)| (r, (f64::from(lo) + f64::from(hi)) / 2.0);
    let points: Vec<(f64, f64)> = table.iter().map(mid).collect();
    if reading >= points[0].1 {
        return Some(points[0].0);
    }
    for w in points.windows(2) {
        let ((r0, v0), (r1, v1)) = (w[0], w[1]);
        if reading <= v0 && reading >= v1 && v0 > v1 {
            return Some(r0 + (r1 - r0) * (v0 - reading) / (v0 - v1));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readings_map_back_to_ranges() {
        assert_eq!(range_of(255.0), Some(0.2));
        let r = range_of(100.0).unwrap();
        assert!(r > 0.62 && r < 2.0, "{r}");
        assert!(range_of(0.0).is_none() || range_of(0.0).unwrap() >= 1.5);
    }

    #[test]
    fn the_three_beams_are_the_extreme_pods_and_no_echo_is_not_heard() {
        let (s, _) = crate::load_scenario(None, None).unwrap();
        let sonar = SonarInputs {
            df: 200.0,
            dl: 6.0,
            dr: 100.0,
            df2: 200.0,
        };
        let b = beams(&s.robot.pods, &sonar);
        let sides: Vec<&str> = b.iter().map(|b| b.side).collect();
        assert_eq!(sides, ["front", "left", "right"]);
        assert!(b[0].pod.direction.abs() < 0.5);
        assert!(b[1].pod.direction > 0.5 && b[2].pod.direction < -0.5);
        assert!(b[0].heard && !b[1].heard && b[2].heard);
        assert!(b[0].range_m < b[2].range_m, "nearer echo, shorter cone");
        assert!(b[1].range_m <= b[1].pod.range);
        let cone = b[0].cone(&s.robot.start).unwrap();
        assert_eq!(cone.len(), 10);
    }
}
