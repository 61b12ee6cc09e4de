//! The boundary between SI units and the link's wire units (decimetres,
//! millimetres, milliradians), and the endpoint arguments both programs
//! take: one place for the conversions, used by the robot daemon and the
//! PC client alike.

use anyhow::bail;
use fuzzynav_geom::{Shape, Vec2};
use fuzzynav_link::{MapObject, ObjectKind, WirePoint};
use fuzzynav_world::Scenario;

/// Metres to wire decimetres (16-bit), or an error naming the value.
pub fn to_dm(v: f64, what: &str) -> anyhow::Result<i16> {
    let d = (v * 10.0).round();
    if !(d.is_finite() && d >= f64::from(i16::MIN) && d <= f64::from(i16::MAX)) {
        bail!(
            "{what} = {} m does not fit the link's 16-bit decimetres (±3276.7 m)",
            fuzzynav_world::number::num(v)
        );
    }
    Ok(d as i16)
}

/// A point in metres as a wire point.
pub fn wire_point(p: Vec2, what: &str) -> anyhow::Result<WirePoint> {
    Ok(WirePoint::new(to_dm(p.x, what)?, to_dm(p.y, what)?))
}

/// A wire point in metres.
pub fn from_wire(p: WirePoint) -> Vec2 {
    Vec2::new(f64::from(p.x) / 10.0, f64::from(p.y) / 10.0)
}

/// The planned path as DOWNLOAD_PATH points.
pub fn wire_path(path: &[Vec2]) -> anyhow::Result<Vec<WirePoint>> {
    let mut out: Vec<WirePoint> = Vec::with_capacity(path.len());
    for (i, p) in path.iter().enumerate() {
        let w = wire_point(*p, &format!("path point {i}"))?;
        // Rounding to decimetres can merge close way-points.
        if out.last() != Some(&w) {
            out.push(w);
        }
    }
    Ok(out)
}

/// The scenario's known obstacles as DOWNLOAD_MAP objects (circles as the
/// thesis's nine points, rectangles as their corners).
pub fn wire_map(scenario: &Scenario) -> anyhow::Result<Vec<MapObject>> {
    let mut out = Vec::new();
    for o in &scenario.known {
        let what = format!("obstacle `{}`", o.id);
        let object = match &o.shape {
            Shape::Circle(c) => {
                let r = to_dm(c.radius, &what)?.max(1);
                MapObject::circle(wire_point(c.center, &what)?, r)
            }
            Shape::Polygon(p) => MapObject {
                kind: ObjectKind::Polygon,
                points: p
                    .vertices()
                    .iter()
                    .map(|v| wire_point(*v, &what))
                    .collect::<anyhow::Result<_>>()?,
            },
            Shape::Rect(r) => MapObject {
                kind: ObjectKind::Polygon,
                points: r
                    .corners()
                    .iter()
                    .map(|v| wire_point(*v, &what))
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
        assert_eq!(to_dm(1.04, "x").unwrap(), 10);
        assert_eq!(to_dm(-0.26, "x").unwrap(), -3);
        assert!(to_dm(4000.0, "x").is_err());
        assert!(to_dm(f64::NAN, "x").is_err());
    }

    #[test]
    fn path_points_merged_by_rounding_are_sent_once() {
        let p = [
            Vec2::new(1.0, 1.0),
            Vec2::new(1.02, 1.01),
            Vec2::new(2.0, 1.0),
        ];
        assert_eq!(
            wire_path(&p).unwrap(),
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
