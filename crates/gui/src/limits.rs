//! What one client may cost the GUI server: a cap on connections, a time
//! limit for the request head, an idle timeout, a send timeout, and small
//! kernel send buffers.
//!
//! **Design decision:** the limits sit below HTTP, in the listener and a
//! wrapper around each accepted stream ([`Guarded`]), so they hold for
//! every connection whatever it turns out to be (a page load, a websocket,
//! a silent or trickling peer) and need nothing from hyper's own timers.
//! A connection over the cap gets a `503` saying why and is closed; a
//! stream whose first request head is not complete within
//! [`Limits::header_timeout`], that receives nothing for
//! [`Limits::idle_timeout`], or whose writes stay blocked for
//! [`Limits::send_timeout`] fails with `TimedOut`, which closes it.

use std::future::Future;
use std::io;
use std::net::SocketAddr;
use std::pin::Pin;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::Duration;
use tokio::io::{AsyncRead, AsyncWrite, AsyncWriteExt, ReadBuf};
use tokio::net::{TcpListener, TcpSocket, TcpStream};
use tokio::time::{Instant, Sleep};

/// The server's limits per connection and in all.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Most connections open at once (pages, websockets, idle peers).
    pub max_connections: usize,
    /// Time from accepting a connection to the end of its first request
    /// head (`\r\n\r\n`).
    pub header_timeout: Duration,
    /// Close a connection that has received nothing for this long.
    pub idle_timeout: Duration,
    /// Close a connection whose writes have been blocked this long (a peer
    /// that does not read); a page's websocket sends have the same limit.
    pub send_timeout: Duration,
    /// Websocket ping period: a live page's pong keeps it from idling out.
    pub ping_interval: Duration,
    /// Kernel send buffer per connection, bytes (what a non-reading peer
    /// can make the machine hold for it).
    pub send_buffer: u32,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_connections: 256,
            header_timeout: Duration::from_secs(10),
            idle_timeout: Duration::from_secs(60),
            send_timeout: Duration::from_secs(10),
            ping_interval: Duration::from_secs(20),
            send_buffer: 256 * 1024,
        }
    }
}

/// Bind `addr` with the kernel send buffer of `limits` (inherited by every
/// accepted connection).
pub fn bind(addr: SocketAddr, limits: &Limits) -> io::Result<TcpListener> {
    let socket = if addr.is_ipv4() {
        TcpSocket::new_v4()?
    } else {
        TcpSocket::new_v6()?
    };
    socket.set_reuseaddr(true)?;
    socket.set_send_buffer_size(limits.send_buffer)?;
    socket.bind(addr)?;
    socket.listen(1024)
}

/// A listener that enforces [`Limits`] on what it accepts.
pub struct GuardedListener {
    inner: TcpListener,
    live: Arc<AtomicUsize>,
    limits: Limits,
}

impl GuardedListener {
    /// Guard `inner` with `limits`.
    pub fn new(inner: TcpListener, limits: Limits) -> Self {
        GuardedListener {
            inner,
            live: Arc::new(AtomicUsize::new(0)),
            limits,
        }
    }

    /// Connections open now (a shared counter, for tests and logs).
    pub fn live(&self) -> Arc<AtomicUsize> {
        self.live.clone()
    }
}

/// What a connection over the cap is told before it is closed.
const OVER_CAP: &str = "too many connections to the fuzzynav GUI server; try again later\n";

async fn refuse(mut stream: TcpStream) {
    let reply = format!(
        "HTTP/1.1 503 Service Unavailable\r\nContent-Type: text/plain; charset=utf-8\r\n\
         Content-Length: {}\r\nConnection: close\r\n\r\n{OVER_CAP}",
        OVER_CAP.len()
    );
    let _ = tokio::time::timeout(Duration::from_secs(1), stream.write_all(reply.as_bytes())).await;
}

impl axum::serve::Listener for GuardedListener {
    type Io = Guarded<TcpStream>;
    type Addr = SocketAddr;

    async fn accept(&mut self) -> (Self::Io, Self::Addr) {
        loop {
            let (stream, addr) = match self.inner.accept().await {
                Ok(accepted) => accepted,
                // Out of file descriptors and the like: wait, and go on
                // serving the connections there are.
                Err(_) => {
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            };
            if self.live.load(Ordering::SeqCst) >= self.limits.max_connections {
                tokio::spawn(refuse(stream));
                continue;
            }
            let _ = stream.set_nodelay(true);
            return (Guarded::new(stream, self.live.clone(), self.limits), addr);
        }
    }

    fn local_addr(&self) -> io::Result<Self::Addr> {
        self.inner.local_addr()
    }
}

/// An accepted stream under [`Limits`]; counts itself among the live
/// connections until dropped.
pub struct Guarded<S> {
    inner: S,
    live: Arc<AtomicUsize>,
    limits: Limits,
    accepted: Instant,
    last_read: Instant,
    /// How many bytes of `\r\n\r\n` the last bytes read end with; 4 once
    /// the first request head is complete.
    head: u8,
    read_timer: Pin<Box<Sleep>>,
    write_blocked: Option<Instant>,
    write_timer: Pin<Box<Sleep>>,
}

impl<S> Guarded<S> {
    fn new(inner: S, live: Arc<AtomicUsize>, limits: Limits) -> Self {
        live.fetch_add(1, Ordering::SeqCst);
        let now = Instant::now();
        Guarded {
            inner,
            live,
            limits,
            accepted: now,
            last_read: now,
            head: 0,
            read_timer: Box::pin(tokio::time::sleep_until(now + limits.header_timeout)),
            write_blocked: None,
            write_timer: Box::pin(tokio::time::sleep_until(now + limits.send_timeout)),
        }
    }

    /// When reading must have made progress by.
    fn read_deadline(&self) -> (Instant, &'static str) {
        if self.head < 4 {
            (
                self.accepted + self.limits.header_timeout,
                "the request head did not arrive in time",
            )
        } else {
            (
                self.last_read + self.limits.idle_timeout,
                "the connection was idle too long",
            )
        }
    }

    fn saw(&mut self, bytes: &[u8]) {
        self.last_read = Instant::now();
        for &b in bytes {
            if self.head >= 4 {
                return;
            }
            let want = b"\r\n\r\n"[usize::from(self.head)];
            self.head = if b == want {
                self.head + 1
            } else if b == b'\r' {
                1
            } else {
                0
            };
        }
    }
}

impl<S> Drop for Guarded<S> {
    fn drop(&mut self) {
        self.live.fetch_sub(1, Ordering::SeqCst);
    }
}

fn timed_out(why: &'static str) -> io::Error {
    io::Error::new(io::ErrorKind::TimedOut, why)
}

impl<S: AsyncRead + Unpin> AsyncRead for Guarded<S> {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let before = buf.filled().len();
        match Pin::new(&mut self.inner).poll_read(cx, buf) {
            Poll::Ready(Ok(())) => {
                let new = &buf.filled()[before..];
                if !new.is_empty() {
                    self.saw(new);
                }
                Poll::Ready(Ok(()))
            }
            Poll::Ready(Err(e)) => Poll::Ready(Err(e)),
            Poll::Pending => {
                let (deadline, why) = self.read_deadline();
                if Instant::now() >= deadline {
                    return Poll::Ready(Err(timed_out(why)));
                }
                self.read_timer.as_mut().reset(deadline);
                match self.read_timer.as_mut().poll(cx) {
                    Poll::Ready(()) => Poll::Ready(Err(timed_out(why))),
                    Poll::Pending => Poll::Pending,
                }
            }
        }
    }
}

impl<S: AsyncWrite + Unpin> Guarded<S> {
    /// Track how long writing has been blocked; fail past the send timeout.
    fn blocked<T>(&mut self, cx: &mut Context<'_>, r: Poll<io::Result<T>>) -> Poll<io::Result<T>> {
        if r.is_ready() {
            self.write_blocked = None;
            return r;
        }
        let since = *self.write_blocked.get_or_insert_with(Instant::now);
        let deadline = since + self.limits.send_timeout;
        let why = "the peer took nothing for the send timeout";
        if Instant::now() >= deadline {
            return Poll::Ready(Err(timed_out(why)));
        }
        self.write_timer.as_mut().reset(deadline);
        match self.write_timer.as_mut().poll(cx) {
            Poll::Ready(()) => Poll::Ready(Err(timed_out(why))),
            Poll::Pending => Poll::Pending,
        }
    }
}

impl<S: AsyncWrite + Unpin> AsyncWrite for Guarded<S> {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        let r = Pin::new(&mut self.inner).poll_write(cx, buf);
        self.blocked(cx, r)
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        let r = Pin::new(&mut self.inner).poll_flush(cx);
        self.blocked(cx, r)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.inner).poll_shutdown(cx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_head_is_found_across_reads_and_only_a_blank_line_ends_it() {
        let live = Arc::new(AtomicUsize::new(0));
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_time()
            .build()
            .unwrap();
        let _guard = rt.enter();
        let mut g = Guarded::new((), live.clone(), Limits::default());
        assert_eq!(live.load(Ordering::SeqCst), 1);
        g.saw(b"GET / HTTP/1.1\r\nHost: x\r\n");
        assert!(g.head < 4);
        g.saw(b"\r");
        g.saw(b"\n");
        assert_eq!(g.head, 4);
        let mut h = Guarded::new((), live.clone(), Limits::default());
        h.saw(b"GET / HTTP/1.1\r\n\r\r\n");
        assert!(h.head < 4, "CR CR LF is not a blank line");
        drop((g, h));
        assert_eq!(live.load(Ordering::SeqCst), 0);
    }
}
