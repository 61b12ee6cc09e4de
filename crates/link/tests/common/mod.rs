//! Helpers shared by the integration tests (included with `mod common;`).
#![allow(dead_code)]

use fuzzynav_link::Transport;
use std::collections::VecDeque;
use std::io;
use std::time::Duration;

/// A transport that records what is sent and plays back scripted input:
/// each `recv` returns the next scripted chunk (or times out, advancing
/// its clock by the timeout).
#[derive(Default)]
pub struct Script {
    pub sent: Vec<Vec<u8>>,
    pub input: VecDeque<Vec<u8>>,
    pub now: Duration,
}

impl Transport for Script {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.sent.push(bytes.to_vec());
        Ok(())
    }
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<usize> {
        match self.input.pop_front() {
            Some(chunk) => {
                buf[..chunk.len()].copy_from_slice(&chunk);
                Ok(chunk.len())
            }
            None => {
                self.now += timeout;
                Ok(0)
            }
        }
    }
    fn now(&self) -> Duration {
        self.now
    }
}
