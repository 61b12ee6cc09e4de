//! The HTTP side: the embedded page, the websocket endpoint and the loop
//! that serves one page's websocket.

use super::assets;
use super::auth::{single_header, Access, COOKIE};
use super::hub::Hub;
use super::limits::Limits;
use super::protocol::{ClientMsg, ServerMsg, WS_FRAME_LIMIT};
use axum::extract::ws::{Message, Utf8Bytes, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::http::{header, HeaderMap, HeaderValue, StatusCode, Uri};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use std::sync::Arc;
use tokio::sync::broadcast::error::RecvError;

/// What every handler shares.
#[derive(Clone)]
pub struct App {
    /// The shared robot.
    pub hub: Arc<Hub>,
    /// Who may connect.
    pub access: Arc<Access>,
    /// Per-connection limits (the websocket send timeout and ping period).
    pub limits: Limits,
}

/// The router: `/` (page), `/app.js`, `/style.css`, `/favicon.svg`, `/ws`.
pub fn router(app: App) -> Router {
    Router::new()
        .route("/", get(index))
        .route("/{file}", get(asset))
        .route("/ws", get(websocket))
        .with_state(app)
}

fn check(app: &App, uri: &Uri, headers: &HeaderMap, websocket: bool) -> Result<(), Response> {
    let refuse =
        |why: &str| (StatusCode::FORBIDDEN, format!("403 forbidden: {why}\n")).into_response();
    let one = |name: header::HeaderName| single_header(headers, &name).map_err(|e| refuse(&e));
    let (cookie, host, origin) = (
        one(header::COOKIE)?,
        one(header::HOST)?,
        one(header::ORIGIN)?,
    );
    app.access
        .check(uri.query(), cookie, host, origin, websocket)
        .map_err(refuse)
}

fn with_security_headers(mut resp: Response, content_type: &'static str) -> Response {
    let h = resp.headers_mut();
    h.insert(header::CONTENT_TYPE, HeaderValue::from_static(content_type));
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(header::X_FRAME_OPTIONS, HeaderValue::from_static("DENY"));
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(
            "default-src 'self'; connect-src 'self'; img-src 'self' data: blob:; \
             style-src 'self'; script-src 'self'; frame-ancestors 'none'",
        ),
    );
    h.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    resp
}

async fn index(State(app): State<App>, uri: Uri, headers: HeaderMap) -> Response {
    if let Err(r) = check(&app, &uri, &headers, false) {
        return r;
    }
    let mut resp = with_security_headers(
        assets::INDEX_HTML.into_response(),
        "text/html; charset=utf-8",
    );
    if let Some(token) = &app.access.token {
        // The page's own requests (script, style, websocket) then carry it.
        let cookie = format!("{COOKIE}={token}; Path=/; HttpOnly; SameSite=Strict");
        if let Ok(v) = HeaderValue::from_str(&cookie) {
            resp.headers_mut().insert(header::SET_COOKIE, v);
        }
    }
    resp
}

async fn asset(
    State(app): State<App>,
    axum::extract::Path(file): axum::extract::Path<String>,
    uri: Uri,
    headers: HeaderMap,
) -> Response {
    if let Err(r) = check(&app, &uri, &headers, false) {
        return r;
    }
    match assets::get(&file) {
        Some((body, ctype)) => with_security_headers(body.into_response(), ctype),
        None => (StatusCode::NOT_FOUND, "404 not found\n").into_response(),
    }
}

async fn websocket(
    State(app): State<App>,
    uri: Uri,
    headers: HeaderMap,
    ws: WebSocketUpgrade,
) -> Response {
    if let Err(r) = check(&app, &uri, &headers, true) {
        return r;
    }
    // Small buffers: what a page costs is one piece of the trail at a time.
    ws.max_message_size(WS_FRAME_LIMIT)
        .max_frame_size(WS_FRAME_LIMIT)
        .read_buffer_size(16 * 1024)
        .write_buffer_size(0)
        .on_upgrade(move |socket| serve_page(app, socket))
}

/// Send one text message within the send timeout; false when the page
/// is gone or does not take it in time (it is then dropped).
async fn send_text(app: &App, socket: &mut WebSocket, text: Utf8Bytes) -> bool {
    let sent = tokio::time::timeout(app.limits.send_timeout, socket.send(Message::Text(text)));
    matches!(sent.await, Ok(Ok(())))
}

async fn send(app: &App, socket: &mut WebSocket, msg: &ServerMsg) -> bool {
    send_text(app, socket, Utf8Bytes::from(msg.to_json())).await
}

/// The snapshot, then the run's frames in pieces, each made only when the
/// page has taken the last.
async fn send_snapshot(app: &App, socket: &mut WebSocket) -> bool {
    let (head, run) = app.hub.snapshot_head();
    if !send(app, socket, &head).await {
        return false;
    }
    let mut from = 0;
    while let Some((json, n)) = app.hub.frames_after(run, from) {
        if !send_text(app, socket, Utf8Bytes::from(json)).await {
            return false;
        }
        from += n;
    }
    true
}

/// One page's websocket: broadcasts out, requests in, until either side
/// goes away or the page stops taking what it is sent.
async fn serve_page(app: App, mut socket: WebSocket) {
    let mut rx = app.hub.subscribe();
    if !send_snapshot(&app, &mut socket).await {
        return;
    }
    let mut ping = tokio::time::interval(app.limits.ping_interval);
    ping.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    ping.tick().await; // the first tick is immediate
    loop {
        tokio::select! {
            out = rx.recv() => match out {
                Ok(text) => {
                    if !send_text(&app, &mut socket, Utf8Bytes::from(&*text)).await {
                        break;
                    }
                }
                // This page fell behind: it gets the whole state afresh.
                Err(RecvError::Lagged(_)) => {
                    if !send_snapshot(&app, &mut socket).await {
                        break;
                    }
                }
                Err(RecvError::Closed) => break,
            },
            // A live page answers with a pong, which keeps its connection
            // from the idle timeout.
            _ = ping.tick() => {
                let sent = tokio::time::timeout(
                    app.limits.send_timeout,
                    socket.send(Message::Ping(Default::default())),
                );
                if !matches!(sent.await, Ok(Ok(()))) {
                    break;
                }
            }
            incoming = socket.recv() => match incoming {
                Some(Ok(Message::Text(text))) => {
                    if let Some(reply) = handle(&app, text.as_str()).await {
                        if !send(&app, &mut socket, &reply).await {
                            break;
                        }
                    }
                }
                Some(Ok(Message::Binary(_))) => {
                    let reply = ServerMsg::error(None, "binary messages are not understood: send JSON text");
                    if !send(&app, &mut socket, &reply).await {
                        break;
                    }
                }
                Some(Ok(Message::Close(_))) | None | Some(Err(_)) => break,
                Some(Ok(_)) => {} // ping/pong: answered by the websocket layer
            },
        }
    }
}

/// Best-effort `type` of a message that failed to parse, for the reply.
fn request_type(text: &str) -> Option<String> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    let t = v.get("type")?.as_str()?;
    (t.len() <= 32).then(|| t.to_owned())
}

/// Act on one message; the reply for this page only (broadcasts go to
/// every page through the hub).
pub async fn handle(app: &App, text: &str) -> Option<ServerMsg> {
    let msg = match ClientMsg::parse(text) {
        Ok(m) => m,
        Err(e) => return Some(ServerMsg::error(request_type(text).as_deref(), e)),
    };
    let kind = msg.kind();
    let hub = app.hub.clone();
    // Planning and scenario conversion are CPU work: off the async threads.
    let result = tokio::task::spawn_blocking(move || -> Result<Option<ServerMsg>, String> {
        match msg {
            ClientMsg::Plan { scene } => hub.plan(scene).map(|_| None),
            ClientMsg::Run {
                scene,
                speed,
                profile,
            } => {
                let profile = profile
                    .as_deref()
                    .and_then(fuzzynav_nav::Profile::from_name);
                hub.start_as(scene, speed, profile).map(|_| None)
            }
            ClientMsg::Stop {} => {
                if hub.stop() {
                    Ok(None)
                } else {
                    Err("the robot is not running".into())
                }
            }
            ClientMsg::ExportToml { scene } => {
                let text = hub.backend().export_toml(&scene)?;
                Ok(Some(ServerMsg::Toml {
                    name: file_name(&scene.name),
                    text,
                }))
            }
            ClientMsg::ImportToml { name, text } => {
                let scene = hub.backend().import_toml(&name, &text)?;
                hub.set_scene(scene);
                Ok(None)
            }
            ClientMsg::Fuzzy {
                controller,
                resolution,
                axes,
            } => hub.backend().fuzzy(&controller, resolution, axes).map(Some),
        }
    })
    .await;
    match result {
        Ok(Ok(reply)) => reply,
        Ok(Err(e)) => Some(ServerMsg::error(Some(kind), e)),
        Err(e) => Some(ServerMsg::error(Some(kind), format!("internal error: {e}"))),
    }
}

/// A safe file name for a scene: letters, digits, `-` and `_` only.
fn file_name(name: &str) -> String {
    let stem: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let stem = if stem.is_empty() {
        "scenario".into()
    } else {
        stem
    };
    format!("{stem}.toml")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::backend::tests::{scene, FakeBackend};

    fn app(access: Access) -> App {
        App {
            hub: Hub::new(Arc::new(FakeBackend::new(5)), scene()),
            access: Arc::new(access),
            limits: Limits::default(),
        }
    }

    fn loopback() -> Access {
        Access::for_bind("127.0.0.1:0".parse().unwrap(), false).unwrap()
    }

    fn error_text(reply: Option<ServerMsg>) -> String {
        match reply {
            Some(ServerMsg::Error { message, .. }) => message,
            other => panic!("expected an error reply, got {other:?}"),
        }
    }

    #[tokio::test]
    async fn bad_messages_get_error_replies_and_change_nothing() {
        let app = app(loopback());
        let e = error_text(handle(&app, r#"{"type":"run","speed":1}"#).await);
        assert!(e.contains("scene"), "{e}");
        let e = error_text(handle(&app, r#"{"type":"stop","x":1}"#).await);
        assert!(e.contains("unknown field"), "{e}");
        let Some(ServerMsg::Error { request, .. }) = handle(&app, r#"{"type":"run"}"#).await else {
            panic!()
        };
        assert_eq!(request.as_deref(), Some("run"));
        assert!(!app.hub.running());
    }

    #[tokio::test]
    async fn import_errors_come_back_to_the_page() {
        let app = app(loopback());
        let msg = serde_json::json!({"type":"import_toml","name":"x.toml","text":"bad"});
        let e = error_text(handle(&app, &msg.to_string()).await);
        assert!(e.contains("line 1"), "{e}");
    }

    #[tokio::test]
    async fn export_replies_with_toml_and_a_safe_name() {
        let app = app(loopback());
        let mut s = scene();
        s.name = "../etc/passwd".into();
        let msg = serde_json::json!({"type":"export_toml","scene":s});
        match handle(&app, &msg.to_string()).await {
            Some(ServerMsg::Toml { name, text }) => {
                assert_eq!(name, "___etc_passwd.toml");
                assert!(text.contains("passwd"));
            }
            other => panic!("{other:?}"),
        }
    }

    #[tokio::test]
    async fn stopping_an_idle_robot_is_an_error() {
        let app = app(loopback());
        let e = error_text(handle(&app, r#"{"type":"stop"}"#).await);
        assert!(e.contains("not running"));
    }

    /// End to end over a real socket: two pages see the same run.
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn two_pages_see_the_same_robot() {
        use tokio_tungstenite::tungstenite::Message as M;
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
        let addr = listener.local_addr().unwrap();
        let app = app(loopback());
        tokio::spawn(async move { axum::serve(listener, router(app)).await });
        let url = format!("ws://{addr}/ws");
        let (mut a, _) = tokio_tungstenite::connect_async(&url).await.unwrap();
        let (mut b, _) = tokio_tungstenite::connect_async(&url).await.unwrap();
        use futures_util::{SinkExt, StreamExt};
        let run = serde_json::json!({"type":"run","scene":scene(),"speed":50.0});
        a.send(M::Text(run.to_string().into())).await.unwrap();
        // Page b, which sent nothing, sees the run through to the end.
        let mut telemetry = 0;
        let mut types = Vec::new();
        while let Some(Ok(M::Text(t))) = b.next().await {
            let v: serde_json::Value = serde_json::from_str(t.as_str()).unwrap();
            let ty = v["type"].as_str().unwrap().to_owned();
            telemetry += (ty == "telemetry") as usize;
            types.push(ty.clone());
            if ty == "run_finished" {
                assert_eq!(v["summary"]["outcome"], "reached");
                break;
            }
        }
        assert_eq!(types[0], "snapshot");
        assert!(types.contains(&"plan".to_string()));
        assert_eq!(telemetry, 5);
    }

    #[tokio::test]
    async fn http_checks_token_and_origin() {
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
        let addr = listener.local_addr().unwrap();
        let mut access = loopback();
        access.token = Some("s3cret".into());
        tokio::spawn(async move { axum::serve(listener, router(app(access))).await });
        // Send one request and return the status line and headers.
        let get = |path: &str, extra: &str| {
            let req = format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\n{extra}\r\n");
            async move {
                use tokio::io::{AsyncReadExt, AsyncWriteExt};
                let mut s = tokio::net::TcpStream::connect(addr).await.unwrap();
                s.write_all(req.as_bytes()).await.unwrap();
                let mut out = Vec::new();
                let mut buf = [0u8; 4096];
                while !out.windows(4).any(|w| w == b"\r\n\r\n") {
                    let n = s.read(&mut buf).await.unwrap();
                    assert!(n > 0, "connection closed early");
                    out.extend_from_slice(&buf[..n]);
                }
                String::from_utf8_lossy(&out).into_owned()
            }
        };
        assert!(get("/", "").await.starts_with("HTTP/1.1 403"));
        let ok = get("/?token=s3cret", "").await;
        assert!(ok.starts_with("HTTP/1.1 200"), "{ok}");
        assert!(ok.contains("fuzzynav_token=s3cret"));
        assert!(get("/app.js", "Cookie: fuzzynav_token=s3cret\r\n")
            .await
            .starts_with("HTTP/1.1 200"));
        assert!(get("/app.js", "").await.starts_with("HTTP/1.1 403"));
        assert!(get("/nope.txt?token=s3cret", "")
            .await
            .starts_with("HTTP/1.1 404"));
        let ws_headers = "Connection: Upgrade\r\nUpgrade: websocket\r\n\
                          Sec-WebSocket-Version: 13\r\n\
                          Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n";
        let cross = format!("{ws_headers}Origin: https://evil.example\r\n");
        assert!(get("/ws?token=s3cret", &cross)
            .await
            .starts_with("HTTP/1.1 403"));
        let same = format!("{ws_headers}Origin: http://{addr}\r\n");
        assert!(get("/ws?token=s3cret", &same)
            .await
            .starts_with("HTTP/1.1 101"));
        assert!(get("/ws", &same).await.starts_with("HTTP/1.1 403"));
    }
}
