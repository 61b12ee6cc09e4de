//! Byte pipes the protocol runs over, behind one trait.
//!
//! A [`Transport`] moves bytes and owns the clock the ARQ times out by:
//! wall-clock time for [`TcpTransport`] and [`SerialTransport`], a shared
//! virtual clock for the [`sim`] radio, so reliability tests over hours of
//! simulated 1200 bit/s traffic run in seconds.

use std::io;
use std::time::Duration;

pub mod serial;
pub mod sim;
pub mod tcp;

pub use serial::SerialTransport;
pub use sim::{RadioConfig, RadioStats, SimRadio, SimTransport};
pub use tcp::TcpTransport;

/// A full-duplex byte pipe with a clock.
pub trait Transport: Send {
    /// Queue `bytes` for sending (the whole slice, in order).
    fn send(&mut self, bytes: &[u8]) -> io::Result<()>;

    /// Wait up to `timeout` for bytes; returns how many were read into
    /// `buf`, 0 when the time ran out. A closed peer is an error
    /// ([`io::ErrorKind::UnexpectedEof`]).
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<usize>;

    /// The transport's clock: time since some fixed start.
    fn now(&self) -> Duration;
}

impl<T: Transport + ?Sized> Transport for Box<T> {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        (**self).send(bytes)
    }
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<usize> {
        (**self).recv(buf, timeout)
    }
    fn now(&self) -> Duration {
        (**self).now()
    }
}

impl<T: Transport + ?Sized> Transport for &mut T {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        (**self).send(bytes)
    }
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<usize> {
        (**self).recv(buf, timeout)
    }
    fn now(&self) -> Duration {
        (**self).now()
    }
}

/// Time one byte takes on an asynchronous serial line: start bit, eight
/// data bits, stop bit (8N1, as the thesis's `COM_CHR8 | COM_STOP1 |
/// COM_NOPARITY | COM_1200`).
pub fn byte_time(bits_per_second: u32) -> Duration {
    Duration::from_secs_f64(10.0 / f64::from(bits_per_second.max(1)))
}

/// Time `bytes` bytes take on an 8N1 line of `bits_per_second`, exact to
/// the nanosecond (no per-byte rounding accumulates).
pub fn line_time(bytes: usize, bits_per_second: u32) -> Duration {
    let bits = bytes as u128 * 10 * 1_000_000_000;
    Duration::from_nanos((bits / u128::from(bits_per_second.max(1))) as u64)
}
