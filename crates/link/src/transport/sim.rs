//! The in-process simulated radio: the thesis's 1200 bit/s full-duplex FM
//! modem link (appendix A), with seeded noise, on a virtual clock.
//!
//! Each direction is a serial line: a byte takes 10 bit times (8N1), bytes
//! sent while the line is busy queue behind it, and every chunk handed to
//! [`Transport::send`] (one frame, in this crate's use) arrives whole at
//! `end of transmission + latency`, or not at all:
//! * **bit errors**: each data bit flips with the bit-error rate;
//! * **bursts**: optionally a Gilbert–Elliott channel: per bit the line
//!   enters a bad state with probability `enter` and leaves it with
//!   `leave`; in the bad state bits flip with the burst's own rate;
//! * **frame loss**: a whole chunk is lost with probability `frame_loss`
//!   (squelch, a fade), though it still occupies the line.
//!
//! **Virtual time.** The two endpoints are driven by two threads. Time
//! stands still while either thread computes and jumps forward, straight to
//! the next delivery or timeout, only once both wait in
//! [`Transport::recv`] (conservative discrete-event synchronisation). So
//! the timing is exact, hours of traffic take seconds, and a run depends
//! only on the seed. Each endpoint must be driven by its own thread (or be
//! dropped): a thread that holds an endpoint and never waits on it freezes
//! the clock.

use super::{line_time, Transport};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;
use std::io;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::Duration;

/// A Gilbert–Elliott burst-error model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Burst {
    /// Per-bit probability of entering the bad state.
    pub enter: f64,
    /// Per-bit probability of leaving the bad state.
    pub leave: f64,
    /// Bit-error rate in the bad state.
    pub bit_error_rate: f64,
}

/// The radio's properties (both directions alike).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadioConfig {
    /// Line rate, bit/s (1200 for the thesis's Am7910 modems).
    pub bit_rate: u32,
    /// Probability that a data bit flips (in the good state).
    pub bit_error_rate: f64,
    /// Optional burst errors.
    pub burst: Option<Burst>,
    /// Probability that a whole chunk (frame) is lost.
    pub frame_loss: f64,
    /// Delay added to every chunk (modem, radio, receiver).
    pub latency: Duration,
}

impl Default for RadioConfig {
    /// The thesis link on a good day: 1200 bit/s, no errors, 10 ms latency.
    fn default() -> Self {
        RadioConfig {
            bit_rate: 1200,
            bit_error_rate: 0.0,
            burst: None,
            frame_loss: 0.0,
            latency: Duration::from_millis(10),
        }
    }
}

/// Counters of one direction.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RadioStats {
    /// Chunks handed to the line.
    pub chunks: u64,
    /// Chunks lost whole.
    pub lost: u64,
    /// Chunks delivered with at least one flipped bit.
    pub corrupted: u64,
    /// Bits flipped in delivered chunks.
    pub bits_flipped: u64,
    /// Bytes handed to the line.
    pub bytes: u64,
}

#[derive(Debug)]
struct Line {
    busy_until: Duration,
    queue: VecDeque<(Duration, Vec<u8>)>,
    rng: ChaCha8Rng,
    bad: bool,
    stats: RadioStats,
}

#[derive(Debug)]
struct State {
    now: Duration,
    /// `lines[i]` carries bytes from endpoint `i` to endpoint `1 - i`.
    lines: [Line; 2],
    waiting: [Option<Duration>; 2],
    alive: [bool; 2],
    cfg: RadioConfig,
}

type Shared = Arc<(Mutex<State>, Condvar)>;

/// Constructor of a simulated radio link.
#[derive(Debug)]
pub struct SimRadio;

impl SimRadio {
    /// A radio link and its two ends (say PC and robot). Each direction
    /// draws its noise from its own stream seeded from `seed`.
    pub fn pair(cfg: RadioConfig, seed: u64) -> (SimTransport, SimTransport) {
        let line = |stream: u64| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(stream);
            Line {
                busy_until: Duration::ZERO,
                queue: VecDeque::new(),
                rng,
                bad: false,
                stats: RadioStats::default(),
            }
        };
        let shared: Shared = Arc::new((
            Mutex::new(State {
                now: Duration::ZERO,
                lines: [line(1), line(2)],
                waiting: [None, None],
                alive: [true, true],
                cfg,
            }),
            Condvar::new(),
        ));
        (
            SimTransport {
                shared: shared.clone(),
                id: 0,
            },
            SimTransport { shared, id: 1 },
        )
    }
}

/// One end of a [`SimRadio`].
#[derive(Debug)]
pub struct SimTransport {
    shared: Shared,
    id: usize,
}

impl SimTransport {
    fn lock(&self) -> MutexGuard<'_, State> {
        // A poisoned lock means the other thread panicked; the state is
        // still consistent (every update is a single assignment), go on.
        self.shared.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Counters of both directions: `[from this end, to this end]`.
    pub fn stats(&self) -> [RadioStats; 2] {
        let st = self.lock();
        [st.lines[self.id].stats, st.lines[1 - self.id].stats]
    }
}

impl Drop for SimTransport {
    fn drop(&mut self) {
        let mut st = self.lock();
        st.alive[self.id] = false;
        st.waiting[self.id] = None;
        drop(st);
        self.shared.1.notify_all();
    }
}

fn corrupt(line: &mut Line, cfg: &RadioConfig, bytes: &mut [u8]) -> u64 {
    let mut flipped = 0;
    if cfg.bit_error_rate <= 0.0 && cfg.burst.is_none() {
        return 0;
    }
    for byte in bytes.iter_mut() {
        for bit in 0..8 {
            let p = match cfg.burst {
                Some(b) => {
                    let switch = if line.bad { b.leave } else { b.enter };
                    if line.rng.gen::<f64>() < switch {
                        line.bad = !line.bad;
                    }
                    if line.bad {
                        b.bit_error_rate
                    } else {
                        cfg.bit_error_rate
                    }
                }
                None => cfg.bit_error_rate,
            };
            if p > 0.0 && line.rng.gen::<f64>() < p {
                *byte ^= 1 << bit;
                flipped += 1;
            }
        }
    }
    flipped
}

impl Transport for SimTransport {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        if bytes.is_empty() {
            return Ok(());
        }
        let mut guard = self.lock();
        let st = &mut *guard;
        let cfg = st.cfg;
        let now = st.now;
        let line = &mut st.lines[self.id];
        let start = line.busy_until.max(now);
        let end = start + line_time(bytes.len(), cfg.bit_rate);
        line.busy_until = end;
        line.stats.chunks += 1;
        line.stats.bytes += bytes.len() as u64;
        if cfg.frame_loss > 0.0 && line.rng.gen::<f64>() < cfg.frame_loss {
            line.stats.lost += 1;
        } else {
            let mut data = bytes.to_vec();
            let flipped = corrupt(line, &cfg, &mut data);
            if flipped > 0 {
                line.stats.corrupted += 1;
                line.stats.bits_flipped += flipped;
            }
            line.queue.push_back((end + cfg.latency, data));
        }
        drop(guard);
        self.shared.1.notify_all();
        Ok(())
    }

    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<usize> {
        let cv = &self.shared.1;
        let mut st = self.lock();
        let me = self.id;
        let peer = 1 - me;
        let deadline = st.now + timeout;
        loop {
            let now = st.now;
            if let Some((arrival, data)) = st.lines[peer].queue.front_mut() {
                if *arrival <= now {
                    let n = data.len().min(buf.len());
                    buf[..n].copy_from_slice(&data[..n]);
                    if n == data.len() {
                        st.lines[peer].queue.pop_front();
                    } else {
                        data.drain(..n);
                    }
                    st.waiting[me] = None;
                    return Ok(n);
                }
            }
            if now >= deadline {
                st.waiting[me] = None;
                return Ok(0);
            }
            if !st.alive[peer] && st.lines[peer].queue.is_empty() {
                st.waiting[me] = None;
                return Err(io::Error::new(
                    io::ErrorKind::UnexpectedEof,
                    "the other end of the radio is gone",
                ));
            }
            st.waiting[me] = Some(deadline);
            let all_wait = (0..2).all(|k| !st.alive[k] || st.waiting[k].is_some());
            if all_wait {
                // Advance the clock to the next thing anyone waits for.
                let mut next = Duration::MAX;
                for k in 0..2 {
                    if let Some(d) = st.waiting[k] {
                        next = next.min(d);
                        if let Some((arrival, _)) = st.lines[1 - k].queue.front() {
                            next = next.min(*arrival);
                        }
                    }
                }
                cv.notify_all();
                if next > st.now {
                    st.now = next;
                } else {
                    // Something is due now for the other end: let it run.
                    st = cv.wait(st).unwrap_or_else(|e| e.into_inner());
                }
            } else {
                st = cv.wait(st).unwrap_or_else(|e| e.into_inner());
            }
        }
    }

    fn now(&self) -> Duration {
        self.lock().now
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::thread;

    #[test]
    fn a_byte_takes_ten_bit_times_and_chunks_queue_on_the_line() {
        let cfg = RadioConfig {
            latency: Duration::ZERO,
            ..RadioConfig::default()
        };
        let (mut a, mut b) = SimRadio::pair(cfg, 1);
        let h = thread::spawn(move || {
            a.send(&[0u8; 12]).unwrap(); // 12 bytes = 100 ms
            a.send(&[1u8; 12]).unwrap(); // queued: arrives at 200 ms
            let mut buf = [0u8; 4];
            // Wait until b is done, then leave.
            let _ = a.recv(&mut buf, Duration::from_secs(10));
        });
        let mut buf = [0u8; 64];
        assert_eq!(b.recv(&mut buf, Duration::from_secs(1)).unwrap(), 12);
        assert_eq!(b.now(), Duration::from_millis(100));
        assert_eq!(b.recv(&mut buf, Duration::from_secs(1)).unwrap(), 12);
        assert_eq!(buf[0], 1);
        assert_eq!(b.now(), Duration::from_millis(200));
        // Nothing more: a timeout advances the virtual clock exactly.
        assert_eq!(b.recv(&mut buf, Duration::from_millis(50)).unwrap(), 0);
        assert_eq!(b.now(), Duration::from_millis(250));
        drop(b);
        h.join().unwrap();
    }

    #[test]
    fn noise_depends_only_on_the_seed() {
        let run = |seed| {
            let cfg = RadioConfig {
                bit_error_rate: 0.01,
                frame_loss: 0.2,
                ..RadioConfig::default()
            };
            let (mut a, mut b) = SimRadio::pair(cfg, seed);
            let h = thread::spawn(move || {
                for i in 0..50u8 {
                    a.send(&[i; 20]).unwrap();
                }
                a.stats()[0]
            });
            let mut got = Vec::new();
            let mut buf = [0u8; 256];
            loop {
                match b.recv(&mut buf, Duration::from_secs(5)) {
                    Ok(0) | Err(_) => break,
                    Ok(n) => got.extend_from_slice(&buf[..n]),
                }
            }
            (got, h.join().unwrap())
        };
        let (g1, s1) = run(7);
        let (g2, s2) = run(7);
        assert_eq!(g1, g2);
        assert_eq!(s1, s2);
        assert!(s1.lost > 0 && s1.corrupted > 0);
        let (g3, _) = run(8);
        assert_ne!(g1, g3);
    }

    #[test]
    fn peer_gone_is_an_error_not_a_hang() {
        let (mut a, b) = SimRadio::pair(RadioConfig::default(), 1);
        drop(b);
        let mut buf = [0u8; 4];
        assert!(a.recv(&mut buf, Duration::from_secs(1)).is_err());
    }
}
