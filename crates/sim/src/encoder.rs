//! Track encoders, counted like the Tag robot's timer counters.
//!
//! A light sensor on each axle sees `NUMSEG` = 3 segments per revolution of
//! a 0.015 m wheel riding on the track; a timer counter counts the pulses.
//! The counter only counts: it does not know the direction of rotation, and
//! the wheel's position between two pulses is kept (a partial revolution is
//! not lost when the counter is read and cleared). Slip between track and
//! ground is invisible to it: the wheel measures the track, not the floor.

use fuzzynav_hal::constants::METRES_PER_PULSE;

/// One track's encoder wheel and timer counter.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Encoder {
    /// Travel since the last whole pulse, metres, in `0 … METRES_PER_PULSE`.
    partial: f64,
    /// Pulses counted since the counter was last cleared.
    count: u32,
}

impl Encoder {
    /// A counter at zero with the wheel just past a segment edge.
    pub fn new() -> Encoder {
        Encoder::default()
    }

    /// Let the track travel `distance` metres (either sign): the wheel turns
    /// and every segment edge that passes adds one pulse.
    pub fn travel(&mut self, distance: f64) {
        self.partial += distance.abs();
        if self.partial >= METRES_PER_PULSE {
            let pulses = (self.partial / METRES_PER_PULSE).floor();
            self.partial -= pulses * METRES_PER_PULSE;
            // Guard the remainder against rounding just below zero or at one.
            self.partial = self.partial.clamp(0.0, METRES_PER_PULSE);
            // A 16-bit timer would wrap; a u32 never does in practice.
            self.count = self.count.saturating_add(pulses as u32);
        }
    }

    /// Pulses counted since the last clear.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// Read the counter and clear it; the wheel's partial turn remains.
    pub fn read_and_clear(&mut self) -> u32 {
        std::mem::take(&mut self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_pulses_with_remainder_kept_across_reads() {
        let mut e = Encoder::new();
        e.travel(METRES_PER_PULSE * 2.5);
        assert_eq!(e.read_and_clear(), 2);
        assert_eq!(e.count(), 0);
        e.travel(METRES_PER_PULSE * 0.6);
        assert_eq!(e.read_and_clear(), 1, "the half pulse left over counts");
    }

    #[test]
    fn direction_is_not_counted() {
        let mut e = Encoder::new();
        e.travel(-METRES_PER_PULSE * 3.2);
        assert_eq!(e.count(), 3);
    }

    #[test]
    fn many_small_steps_count_like_one_long_one() {
        let mut e = Encoder::new();
        for _ in 0..10_000 {
            e.travel(0.001);
        }
        // 10 m of track: 10 / (2π·0.015/3) = 318.3 pulses.
        assert_eq!(e.count(), 318);
    }
}
