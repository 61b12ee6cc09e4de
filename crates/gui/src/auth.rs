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

fn host_name(host: &str) -> &str {
    if let Some(rest) = host.strip_prefix('[') {
        // [::1]:8080
        return rest.split(']').next().unwrap_or(rest);
    }
    match host.rsplit_once(':') {
        Some((name, port)) if port.chars().all(|c| c.is_ascii_digit()) => name,
        _ => host,
    }
}

fn is_loopback_host(host: &str) -> bool {
    let name = host_name(host);
    name.eq_ignore_ascii_case("localhost")
        || name
            .parse::<std::net::IpAddr>()
            .is_ok_and(|ip| ip.is_loopback())
}

fn origin_matches_host(origin: &str, host: &str) -> bool {
    let rest = origin
        .strip_prefix("http://")
        .or_else(|| origin.strip_prefix("https://"));
    rest.is_some_and(|r| r.trim_end_matches('/').eq_ignore_ascii_case(host))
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

    #[test]
    fn rebinding_hosts_are_refused_on_loopback() {
        let a = Access::for_bind("127.0.0.1:8080".parse().unwrap(), false).unwrap();
        assert!(a
            .check(None, None, Some("attacker.example:8080"), None, false)
            .is_err());
        assert!(a.check(None, None, None, None, false).is_err());
    }
}
