//! The boundary between SI units and the link's wire units (decimetres,
//! millimetres, milliradians), and the endpoint arguments both programs
//! take: one place for the conversions, used by the robot daemon and the
//! PC client alike.

use anyhow::bail;
use fuzzynav_geom::{Shape, Vec2};
use fuzzynav_link::decimetres::{self, Rounding};
use fuzzynav_link::{MapObject, ObjectKind, WirePoint};
use fuzzynav_world::Scenario;

/// The link's rounding for `scenario`'s profile: the thesis's truncation
/// for the thesis profile, rounding otherwise
/// ([`fuzzynav_nav::ProfileSettings::path_rounding`]).
pub fn rounding(scenario: &Scenario) -> Rounding {
    fuzzynav_nav::ProfileSettings::of(scenario.navigator.profile).path_rounding
}

/// Metres to wire decimetres (16-bit), or an error naming the value
/// (the link's one conversion, [`fuzzynav_link::decimetres`]).
pub fn to_dm(v: f64, rounding: Rounding, what: &str) -> anyhow::Result<i16> {
    Ok(decimetres::to_decimetres(v, rounding, what)?)
}

/// A point in metres as a wire point.
pub fn wire_point(p: Vec2, rounding: Rounding, what: &str) -> anyhow::Result<WirePoint> {
    Ok(decimetres::wire_point([p.x, p.y], rounding, what)?)
}

/// A wire point in metres.
pub fn from_wire(p: WirePoint) -> Vec2 {
    let [x, y] = decimetres::to_metres(p);
    Vec2::new(x, y)
}

/// The planned path as DOWNLOAD_PATH points (way-points on the same
/// decimetre merged).
pub fn wire_path(path: &[Vec2], rounding: Rounding) -> anyhow::Result<Vec<WirePoint>> {
    Ok(decimetres::wire_path(
        path.iter().map(|p| [p.x, p.y]),
        rounding,
    )?)
}

/// The scenario's known obstacles as DOWNLOAD_MAP objects (circles as the
/// thesis's nine points, rectangles as their corners).
pub fn wire_map(scenario: &Scenario) -> anyhow::Result<Vec<MapObject>> {
    let rounding = rounding(scenario);
    let mut out = Vec::new();
    for o in &scenario.known {
        let what = format!("obstacle `{}`", o.id);
        let object = match &o.shape {
            Shape::Circle(c) => {
                let r = to_dm(c.radius, rounding, &what)?.max(1);
                MapObject::circle(wire_point(c.center, rounding, &what)?, r)
            }
            Shape::Polygon(p) => MapObject {
                kind: ObjectKind::Polygon,
                points: p
                    .vertices()
                    .iter()
                    .map(|v| wire_point(*v, rounding, &what))
                    .collect::<anyhow::Result<_>>()?,
            },
            Shape::Rect(r) => MapObject {
                kind: ObjectKind::Polygon,
                points: r
                    .corners()
                    .iter()
                    .map(|v| wire_point(*v, rounding, &what))
                    .collect::<anyhow::Result<_>>()?,
            },
        };
        out.push(object);
    }
    Ok(out)
}

/// Where a link endpoint argument points.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Endpoint {
    /// `tcp://HOST:PORT`: the `HOST:PORT` part.
    Tcp(String),
    /// A serial port's path.
    Serial(String),
}

/// Parse `--connect`/`--listen` (`tcp://HOST:PORT`) or `--serial`.
pub fn endpoint(tcp: Option<&str>, serial: Option<&str>, flag: &str) -> anyhow::Result<Endpoint> {
    match (tcp, serial) {
        (Some(url), None) => {
            let Some(addr) = url.strip_prefix("tcp://") else {
                bail!("{flag} {url}: expected tcp://HOST:PORT");
            };
            if !addr.contains(':') {
                bail!("{flag} {url}: the address needs a port, e.g. tcp://127.0.0.1:7010");
            }
            Ok(Endpoint::Tcp(addr.to_string()))
        }
        (None, Some(path)) => Ok(Endpoint::Serial(path.to_string())),
        (Some(_), Some(_)) => bail!("give either {flag} or --serial, not both"),
        (None, None) => bail!("give {flag} tcp://HOST:PORT or --serial PATH"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimetres_round_and_range_check() {
        assert_eq!(to_dm(1.04, Rounding::Round, "x").unwrap(), 10);
        assert_eq!(to_dm(1.06, Rounding::Truncate, "x").unwrap(), 10);
        assert_eq!(to_dm(-0.26, Rounding::Round, "x").unwrap(), -3);
        assert!(to_dm(-0.26, Rounding::Truncate, "x").is_err());
        assert!(to_dm(4000.0, Rounding::Round, "x").is_err());
        assert!(to_dm(f64::NAN, Rounding::Round, "x").is_err());
    }

    #[test]
    fn path_points_merged_by_rounding_are_sent_once() {
        let p = [
            Vec2::new(1.0, 1.0),
            Vec2::new(1.02, 1.01),
            Vec2::new(2.0, 1.0),
        ];
        assert_eq!(
            wire_path(&p, Rounding::Round).unwrap(),
            vec![WirePoint::new(10, 10), WirePoint::new(20, 10)]
        );
    }

    #[test]
    fn endpoints_parse_and_reject() {
        assert!(
            matches!(endpoint(Some("tcp://127.0.0.1:7010"), None, "--connect"), Ok(Endpoint::Tcp(a)) if a == "127.0.0.1:7010")
        );
        assert!(endpoint(Some("udp://x:1"), None, "--connect").is_err());
        assert!(endpoint(Some("tcp://localhost"), None, "--connect").is_err());
        assert!(endpoint(None, None, "--connect").is_err());
    }
}
