//! Who may use the GUI server: the bind-address rule, the access token and
//! the websocket origin check.
//!
//! The security model (docs/gui.md): on a loopback address the server
//! trusts local users, as any local development server does, but still
//! refuses websocket upgrades whose `Origin` is another site (so a web page
//! in the same browser cannot drive the robot) and requests whose `Host`
//! is not a loopback name (DNS rebinding). Binding any other address needs
//! `--allow-remote`, prints a warning, and then every page and websocket
//! request must carry a random 128-bit token, either as `?token=` (the URL
//! printed at start) or as the cookie the page sets from it, as Jupyter
//! does.

use std::net::SocketAddr;

/// Cookie that carries the token after the first page load.
pub const COOKIE: &str = "fuzzynav_token";

/// Why a bind address was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BindError {
    /// A non-loopback address without `--allow-remote`.
    #[error(
        "{0} is not a loopback address: anyone who can reach it could drive the robot; \
         pass --allow-remote to serve it anyway (a random access token is then required)"
    )]
    NotLoopback(SocketAddr),
}

/// The access policy of one server.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Access {
    /// Token every request must carry, or `None` on loopback.
    pub token: Option<String>,
    /// The server listens on loopback only.
    pub loopback: bool,
}

impl Access {
    /// Decide the policy for a bind address: loopback needs nothing,
    /// anything else needs `allow_remote` and gets a fresh random token.
    pub fn for_bind(addr: SocketAddr, allow_remote: bool) -> Result<Access, BindError> {
        if addr.ip().is_loopback() {
            return Ok(Access {
                token: None,
                loopback: true,
            });
        }
        if !allow_remote {
            return Err(BindError::NotLoopback(addr));
        }
        Ok(Access {
            token: Some(random_token()),
            loopback: false,
        })
    }

    /// Check one request. `query` is the raw query string, `cookie` the raw
    /// `Cookie` header, `host` and `origin` the headers of those names.
    /// `websocket` asks for the origin check too.
    pub fn check(
        &self,
        query: Option<&str>,
        cookie: Option<&str>,
        host: Option<&str>,
        origin: Option<&str>,
        websocket: bool,
    ) -> Result<(), &'static str> {
        if host.is_some_and(|h| host_name(h).is_none()) {
            return Err("the Host header is not a host name or address with an optional port");
        }
        if self.loopback && !host.is_some_and(is_loopback_host) {
            return Err("the Host header must name this machine (localhost or a loopback address)");
        }
        if websocket {
            // Browsers always send Origin on websocket upgrades; it must be
            // this server, not some other page the user has open.
            match (origin, host) {
                (Some(origin), Some(host)) if origin_matches_host(origin, host) => {}
                (None, _) => {} // non-browser clients (tests, scripts)
                _ => return Err("websocket Origin is not this server"),
            }
        }
        let Some(token) = &self.token else {
            return Ok(());
        };
        let given = query
            .and_then(|q| query_param(q, "token"))
            .or_else(|| cookie.and_then(|c| cookie_value(c, COOKIE)));
        match given {
            Some(g) if constant_time_eq(g.as_bytes(), token.as_bytes()) => Ok(()),
            Some(_) => Err("wrong access token"),
            None => Err("this server needs the access token printed when it started"),
        }
    }
}

/// 128 random bits from the OS, as 32 hex digits.
pub fn random_token() -> String {
    let mut bytes = [0u8; 16];
    // The OS random source failing is not something to recover from: a
    // predictable token would be worse than not starting.
    getrandom::fill(&mut bytes).expect("the operating system's random source failed");
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

fn query_param<'a>(query: &'a str, key: &str) -> Option<&'a str> {
    query.split('&').find_map(|pair| {
        let (k, v) = pair.split_once('=')?;
        (k == key).then_some(v)
    })
}

fn cookie_value<'a>(header: &'a str, name: &str) -> Option<&'a str> {
    header.split(';').find_map(|pair| {
        let (k, v) = pair.trim().split_once('=')?;
        (k == name).then_some(v)
    })
}

/// The one value of header `name`: `None` when absent; an error when it
/// is given twice (which of two `Host` headers a proxy or browser obeyed is
/// anybody's guess) or holds anything but visible ASCII (such a header is
/// refused, never taken as absent).
pub fn single_header<'a>(
    headers: &'a axum::http::HeaderMap,
    name: &axum::http::HeaderName,
) -> Result<Option<&'a str>, String> {
    let mut values = headers.get_all(name).iter();
    let Some(first) = values.next() else {
        return Ok(None);
    };
    if values.next().is_some() {
        return Err(format!("more than one {name} header"));
    }
    first
        .to_str()
        .map(Some)
        .map_err(|_| format!("the {name} header holds bytes other than visible ASCII"))
}

fn valid_port(port: &str) -> bool {
    !port.is_empty() && port.bytes().all(|b| b.is_ascii_digit()) && port.parse::<u16>().is_ok()
}

/// The host of a `Host` value (`name[:port]`, `v4[:port]`, `[v6][:port]`),
/// or `None` when it is anything else (`[::1]evil.com`, two ports, stray
/// characters).
fn host_name(host: &str) -> Option<&str> {
    if let Some(rest) = host.strip_prefix('[') {
        let (inside, after) = rest.split_once(']')?;
        let ok = after.is_empty() || after.strip_prefix(':').is_some_and(valid_port);
        return (ok && inside.parse::<std::net::Ipv6Addr>().is_ok()).then_some(inside);
    }
    let name = match host.rsplit_once(':') {
        Some((name, port)) if valid_port(port) => name,
        Some(_) => return None,
        None => host,
    };
    let ok = !name.is_empty()
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'.');
    ok.then_some(name)
}

fn is_loopback_host(host: &str) -> bool {
    host_name(host).is_some_and(|name| {
        name.eq_ignore_ascii_case("localhost")
            || name
                .parse::<std::net::IpAddr>()
                .is_ok_and(|ip| ip.is_loopback())
    })
}

/// Whether `origin` is exactly `http://HOST` or `https://HOST` for this
/// request's `Host` value (no path, no trailing slash).
fn origin_matches_host(origin: &str, host: &str) -> bool {
    let rest = origin
        .strip_prefix("http://")
        .or_else(|| origin.strip_prefix("https://"));
    rest.is_some_and(|r| host_name(r).is_some() && r.eq_ignore_ascii_case(host))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn remote() -> Access {
        Access::for_bind("0.0.0.0:8080".parse().unwrap(), true).unwrap()
    }

    #[test]
    fn loopback_needs_no_token_and_no_flag() {
        let a = Access::for_bind("127.0.0.1:8080".parse().unwrap(), false).unwrap();
        assert_eq!(a.token, None);
        assert!(a
            .check(None, None, Some("127.0.0.1:8080"), None, false)
            .is_ok());
        assert!(a
            .check(None, None, Some("localhost:8080"), None, true)
            .is_ok());
        let v6 = Access::for_bind("[::1]:8080".parse().unwrap(), false).unwrap();
        assert!(v6
            .check(None, None, Some("[::1]:8080"), None, false)
            .is_ok());
    }

    #[test]
    fn other_addresses_need_the_flag() {
        for addr in ["0.0.0.0:8080", "192.168.1.5:80", "[::]:8080"] {
            let err = Access::for_bind(addr.parse().unwrap(), false).unwrap_err();
            assert!(err.to_string().contains("--allow-remote"));
        }
    }

    #[test]
    fn remote_access_needs_the_right_token() {
        let a = remote();
        let token = a.token.clone().unwrap();
        assert_eq!(token.len(), 32);
        let host = Some("10.0.0.2:8080");
        assert!(a.check(None, None, host, None, false).is_err());
        assert!(a
            .check(Some("token=deadbeef"), None, host, None, false)
            .is_err());
        let q = format!("x=1&token={token}");
        assert!(a.check(Some(&q), None, host, None, false).is_ok());
        let c = format!("theme=dark; {COOKIE}={token}");
        assert!(a.check(None, Some(&c), host, None, true).is_ok());
        let wrong = format!("{COOKIE}={}", "0".repeat(32));
        assert_eq!(
            a.check(None, Some(&wrong), host, None, false),
            Err("wrong access token")
        );
    }

    #[test]
    fn tokens_are_fresh_each_time() {
        assert_ne!(remote().token, remote().token);
    }

    #[test]
    fn cross_site_websockets_are_refused() {
        let a = Access::for_bind("127.0.0.1:8080".parse().unwrap(), false).unwrap();
        let host = Some("127.0.0.1:8080");
        assert!(a
            .check(None, None, host, Some("http://127.0.0.1:8080"), true)
            .is_ok());
        assert!(a
            .check(None, None, host, Some("https://evil.example"), true)
            .is_err());
        assert!(a
            .check(None, None, host, Some("http://127.0.0.1:9999"), true)
            .is_err());
        // Plain page loads carry no such check.
        assert!(a
            .check(None, None, host, Some("https://evil.example"), false)
            .is_ok());
    }

    /// Issue 15, item 8: junk after a bracketed address, two ports, stray
    /// characters: refused, however the name starts.
    #[test]
    fn malformed_hosts_are_refused() {
        let a = Access::for_bind("127.0.0.1:8080".parse().unwrap(), false).unwrap();
        for host in [
            "[::1]evil.com",
            "[::1]:8080evil.com",
            "[::1]:",
            "[evil.com]:80",
            "127.0.0.1:8080:80",
            "127.0.0.1:99999",
            "localhost:80 evil.com",
            "localhost/evil",
            "",
        ] {
            assert!(
                a.check(None, None, Some(host), None, false).is_err(),
                "{host:?} accepted"
            );
        }
        for host in [
            "[::1]",
            "[::1]:8080",
            "localhost",
            "127.0.0.1:8080",
            "LOCALHOST:1",
        ] {
            assert!(
                a.check(None, None, Some(host), None, false).is_ok(),
                "{host:?} refused"
            );
        }
        // With a token (remote), a malformed Host is refused too.
        let r = remote();
        let q = format!("token={}", r.token.clone().unwrap());
        assert!(r
            .check(Some(&q), None, Some("[::1]evil.com"), None, false)
            .is_err());
        assert!(r
            .check(Some(&q), None, Some("10.0.0.2:8080"), None, false)
            .is_ok());
    }

    /// Issue 15, item 8: a second Host header, and headers with non-ASCII
    /// bytes, are refused rather than read as the first or as absent.
    #[test]
    fn duplicate_and_non_ascii_headers_are_refused() {
        use axum::http::{header, HeaderMap, HeaderValue};
        let mut h = HeaderMap::new();
        assert_eq!(single_header(&h, &header::HOST), Ok(None));
        h.append(header::HOST, HeaderValue::from_static("127.0.0.1:8080"));
        assert_eq!(single_header(&h, &header::HOST), Ok(Some("127.0.0.1:8080")));
        h.append(header::HOST, HeaderValue::from_static("evil.example"));
        assert!(single_header(&h, &header::HOST)
            .unwrap_err()
            .contains("more than one"));
        let mut o = HeaderMap::new();
        o.insert(
            header::ORIGIN,
            HeaderValue::from_bytes(b"http://127.0.0.1:8080\xE9").unwrap(),
        );
        assert!(single_header(&o, &header::ORIGIN)
            .unwrap_err()
            .contains("ASCII"));
    }

    #[test]
    fn rebinding_hosts_are_refused_on_loopback() {
        let a = Access::for_bind("127.0.0.1:8080".parse().unwrap(), false).unwrap();
        assert!(a
            .check(None, None, Some("attacker.example:8080"), None, false)
            .is_err());
        assert!(a.check(None, None, None, None, false).is_err());
    }
}
