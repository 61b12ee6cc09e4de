//! The GUI server under the load and input of issue 15 ("The GUI
//! server", items 6–8), over real sockets: idle websocket clients beside a
//! long run, silent and trickling HTTP connections, the connection cap,
//! and malformed Host/Origin headers.

use crate::auth::Access;
use crate::backend::tests::{scene, FakeBackend};
use crate::hub::{Hub, MAX_FRAMES};
use crate::limits::{bind, GuardedListener, Limits};
use crate::server::{router, App};
use futures_util::StreamExt;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpSocket, TcpStream};
use tokio_tungstenite::tungstenite::protocol::WebSocketConfig;
use tokio_tungstenite::tungstenite::Message as M;

async fn serve(hub: Arc<Hub>, limits: Limits) -> (SocketAddr, Arc<AtomicUsize>) {
    let listener = bind("127.0.0.1:0".parse().unwrap(), &limits).unwrap();
    let addr = listener.local_addr().unwrap();
    let app = App {
        hub,
        access: Arc::new(Access::for_bind(addr, false).unwrap()),
        limits,
    };
    let guarded = GuardedListener::new(listener, limits);
    let live = guarded.live();
    tokio::spawn(async move { axum::serve(guarded, router(app)).await });
    (addr, live)
}

/// Wait until the server has `n` connections open.
async fn until_live(live: &AtomicUsize, n: usize) {
    let t0 = Instant::now();
    while live.load(Ordering::SeqCst) != n {
        assert!(
            t0.elapsed() < Duration::from_secs(3),
            "{} connections open, expected {n}",
            live.load(Ordering::SeqCst)
        );
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
}

/// This process's resident memory, bytes.
fn rss() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
    let kb: u64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
    kb * 1024
}

/// Item 6: 200 websocket clients that never read, beside a run whose
/// trail holds the most frames the hub keeps (a snapshot of several MB):
/// the server's memory stays under 150 MB and a normal page gets the whole
/// trail and live telemetry throughout.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn idle_websocket_clients_cost_bounded_memory_and_a_normal_page_stays_current() {
    const IDLE: usize = 200;
    const BOUND: u64 = 150 << 20;
    // A long run made at once, then live telemetry at 50 Hz.
    let mut backend = FakeBackend::fast(10_000_000);
    backend.slow_after = Some((MAX_FRAMES as u64, Duration::from_millis(20)));
    let hub = Hub::new(Arc::new(backend), scene());
    hub.start(scene(), 1000.0).unwrap();
    let t0 = Instant::now();
    while hub.frames_after(1, MAX_FRAMES - 1).is_none() {
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "the run is too slow"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let (_, run) = hub.snapshot_head();
    let trail: usize = (0..MAX_FRAMES)
        .step_by(crate::protocol::FRAMES_PER_MESSAGE)
        .map(|i| hub.frames_after(run, i).unwrap().0.len())
        .sum();
    let (addr, _) = serve(hub.clone(), Limits::default()).await;
    let url = format!("ws://{addr}/ws");
    let before = rss();
    // The idle clients: a handshake, then never a read (small buffers on
    // their side, so the test itself stays small).
    let mut idle = Vec::new();
    for _ in 0..IDLE {
        let socket = TcpSocket::new_v4().unwrap();
        socket.set_recv_buffer_size(4096).unwrap();
        let stream = socket.connect(addr).await.unwrap();
        let cfg = WebSocketConfig::default().read_buffer_size(4096);
        let (ws, _) = tokio_tungstenite::client_async_with_config(url.as_str(), stream, Some(cfg))
            .await
            .unwrap();
        idle.push(ws);
    }
    // The normal page reads everything.
    let (mut page, _) = tokio_tungstenite::connect_async(url.as_str())
        .await
        .unwrap();
    let reader = tokio::spawn(async move {
        let mut frames = 0usize;
        let mut telemetry: Vec<Instant> = Vec::new();
        let began = Instant::now();
        while began.elapsed() < Duration::from_secs(3) {
            let next = tokio::time::timeout(Duration::from_secs(1), page.next()).await;
            let Ok(Some(Ok(M::Text(t)))) = next else {
                continue;
            };
            let v: serde_json::Value = serde_json::from_str(t.as_str()).unwrap();
            match v["type"].as_str().unwrap() {
                "frames" => frames += v["frames"].as_array().unwrap().len(),
                "telemetry" => telemetry.push(Instant::now()),
                _ => {}
            }
        }
        (frames, telemetry)
    });
    let mut peak = rss();
    while !reader.is_finished() {
        tokio::time::sleep(Duration::from_millis(50)).await;
        peak = peak.max(rss());
    }
    let (frames, telemetry) = reader.await.unwrap();
    let mb = |b: u64| b as f64 / f64::from(1 << 20);
    eprintln!(
        "load test: trail {:.1} MB in {MAX_FRAMES} frames; RSS {:.1} MB before the {IDLE} idle \
         clients, peak {:.1} MB with them; the normal page got {frames} trail frames and {} \
         telemetry messages in 3 s",
        mb(trail as u64),
        mb(before),
        mb(peak),
        telemetry.len()
    );
    assert!(
        trail > 3 << 20,
        "the snapshot is too small to test anything"
    );
    assert!(peak < BOUND, "peak RSS {:.1} MB", mb(peak));
    assert!(
        frames >= MAX_FRAMES,
        "the page got {frames} of the trail's frames"
    );
    // Live telemetry (50 Hz) kept coming, with no stall.
    assert!(
        telemetry.len() >= 75,
        "{} telemetry messages",
        telemetry.len()
    );
    let gap = telemetry
        .windows(2)
        .map(|w| w[1] - w[0])
        .max()
        .unwrap_or_default();
    assert!(
        gap < Duration::from_millis(500),
        "telemetry stalled {gap:?}"
    );
    drop(idle);
    hub.stop();
}

/// Send raw bytes and read until the peer closes or `limit` passes;
/// returns what arrived and whether the peer closed.
async fn exchange(addr: SocketAddr, bytes: &[u8], limit: Duration) -> (String, bool) {
    let mut s = TcpStream::connect(addr).await.unwrap();
    s.write_all(bytes).await.unwrap();
    read_until_closed(&mut s, limit).await
}

async fn read_until_closed(s: &mut TcpStream, limit: Duration) -> (String, bool) {
    let mut out = Vec::new();
    let mut buf = [0u8; 4096];
    let deadline = tokio::time::Instant::now() + limit;
    loop {
        match tokio::time::timeout_at(deadline, s.read(&mut buf)).await {
            Ok(Ok(0)) | Ok(Err(_)) => return (String::from_utf8_lossy(&out).into_owned(), true),
            Ok(Ok(n)) => out.extend_from_slice(&buf[..n]),
            Err(_) => return (String::from_utf8_lossy(&out).into_owned(), false),
        }
    }
}

fn short_limits() -> Limits {
    Limits {
        max_connections: 12,
        header_timeout: Duration::from_millis(1000),
        idle_timeout: Duration::from_millis(600),
        ..Limits::default()
    }
}

/// Item 7: silent and trickling connections are closed by the header
/// timeout, an idle keep-alive connection by the idle timeout, and past the
/// cap a connection is told why and closed; a valid request is served
/// meanwhile and after.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn silent_trickling_and_surplus_connections_are_closed() {
    let hub = Hub::new(Arc::new(FakeBackend::new(5)), scene());
    let limits = short_limits();
    let (addr, live) = serve(hub, limits).await;
    let get = format!("GET /app.js HTTP/1.1\r\nHost: {addr}\r\n\r\n");
    let t0 = Instant::now();
    let mut silent = Vec::new();
    for _ in 0..6 {
        silent.push(TcpStream::connect(addr).await.unwrap());
    }
    let mut trickling = Vec::new();
    for _ in 0..5 {
        trickling.push(TcpStream::connect(addr).await.unwrap());
    }
    until_live(&live, 11).await;
    // 11 open: one more is allowed, and served.
    let (reply, _) = exchange(addr, get.as_bytes(), Duration::from_millis(200)).await;
    assert!(reply.starts_with("HTTP/1.1 200"), "{reply}");
    until_live(&live, 11).await;
    // Fill the cap, then one more: 503 with the reason, then closed.
    let _twelfth = TcpStream::connect(addr).await.unwrap();
    until_live(&live, 12).await;
    let (reply, closed) = exchange(addr, get.as_bytes(), Duration::from_secs(2)).await;
    assert!(
        reply.starts_with("HTTP/1.1 503") && reply.contains("too many connections") && closed,
        "{reply}"
    );
    // Trickle a request head one byte every 50 ms: the header timeout
    // still ends it.
    let head = get.as_bytes().to_vec();
    let trickle = tokio::spawn(async move {
        for b in head.iter().take(40) {
            for s in trickling.iter_mut() {
                let _ = s.write_all(&[*b]).await;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        trickling
    });
    let mut trickling = trickle.await.unwrap();
    for s in silent.iter_mut().chain(trickling.iter_mut()) {
        let (_, closed) = read_until_closed(s, Duration::from_secs(2)).await;
        assert!(closed, "a silent or trickling connection stayed open");
    }
    assert!(t0.elapsed() >= limits.header_timeout);
    // A keep-alive connection that made one request and then fell silent
    // is closed by the idle timeout.
    let mut kept = TcpStream::connect(addr).await.unwrap();
    kept.write_all(get.as_bytes()).await.unwrap();
    let t1 = Instant::now();
    let (reply, closed) = read_until_closed(&mut kept, Duration::from_secs(3)).await;
    assert!(reply.starts_with("HTTP/1.1 200") && closed, "{reply}");
    assert!(
        t1.elapsed() >= Duration::from_millis(500),
        "{:?}",
        t1.elapsed()
    );
    // The cap has room again.
    let (reply, _) = exchange(addr, get.as_bytes(), Duration::from_millis(500)).await;
    assert!(reply.starts_with("HTTP/1.1 200"), "{reply}");
}

/// Item 8: two Host headers, `Host: [::1]evil.com`, and a websocket
/// Origin with non-ASCII bytes are refused (the last was taken as absent
/// and upgraded).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn duplicate_junk_and_non_ascii_headers_are_refused() {
    let hub = Hub::new(Arc::new(FakeBackend::new(5)), scene());
    let (addr, _) = serve(hub, Limits::default()).await;
    let status = |extra: Vec<u8>| async move {
        let mut req = b"GET /ws HTTP/1.1\r\n".to_vec();
        req.extend_from_slice(&extra);
        req.extend_from_slice(
            b"Connection: Upgrade\r\nUpgrade: websocket\r\nSec-WebSocket-Version: 13\r\n\
              Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n",
        );
        let (reply, _) = exchange(addr, &req, Duration::from_millis(500)).await;
        reply.lines().next().unwrap_or_default().to_owned()
    };
    let host = format!("Host: {addr}\r\n");
    assert!(status(host.clone().into_bytes())
        .await
        .starts_with("HTTP/1.1 101"));
    let two = format!("{host}Host: evil.example\r\n").into_bytes();
    assert!(status(two).await.starts_with("HTTP/1.1 403"));
    let junk = b"Host: [::1]evil.com\r\n".to_vec();
    assert!(status(junk).await.starts_with("HTTP/1.1 403"));
    let mut origin = host.into_bytes();
    origin.extend_from_slice(format!("Origin: http://{addr}").as_bytes());
    origin.extend_from_slice(b"\xC3\xA9\r\n");
    assert!(status(origin).await.starts_with("HTTP/1.1 403"));
}
