//! Growing and merging obstacles: offsets, unions and closings of polygons
//! (the configuration-space construction of thesis ch. 3 §3.2 and ch. 5 §3).
//!
//! The polygon clipping itself is done by [`i_overlay`], a focused,
//! well-kept crate (it is also what `geo` uses for boolean operations).
//!
//! # Accuracy
//!
//! A true offset by `d` has circular arcs round convex corners; they are
//! approximated by polygon segments. To keep the approximation *safe* the
//! arcs are drawn on a slightly larger radius `d' = d / cos(φ/2)` (φ the
//! largest angle step), so every segment lies at least `d` from the
//! corner: the grown polygon **contains every point within `d`** of the
//! obstacle and **no point farther than `d + chord_error`**. The angle
//! step is chosen from the requested chord error; i_overlay's smallest step
//! (1.8°) bounds how small the error can be: about 1.3 × 10⁻⁴ · d
//! ([`effective_chord_error`]).

use crate::error::GeomError;
use crate::polygon::Polygon;
use crate::vec2::Vec2;
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;
use i_overlay::mesh::float::outline::offset::OutlineOffset;
use i_overlay::mesh::float::style::{LineJoin, OutlineStyle};

/// Smallest arc step i_overlay accepts, radians (0.01 π).
const MIN_STEP: f64 = 0.01 * std::f64::consts::PI;
/// Share of the chord error given to the arc approximation; the rest
/// covers i_overlay's integer snapping (far smaller in practice).
const ARC_SHARE: f64 = 0.5;

/// The chord error actually achieved for growth `d` when `requested` is
/// asked for: `requested`, unless that is below what the smallest arc step
/// allows.
pub fn effective_chord_error(d: f64, requested: f64) -> f64 {
    let floor = d.abs() * (1.0 / (MIN_STEP / 2.0).cos() - 1.0) / ARC_SHARE;
    requested.max(floor)
}

/// Arc step φ and the enlarged radius d' for growth `d`.
fn arc_plan(d: f64, chord_error: f64) -> (f64, f64) {
    let e = effective_chord_error(d, chord_error) * ARC_SHARE;
    let step = 2.0 * (d / (d + e)).acos();
    let step = step.clamp(MIN_STEP, 0.25 * std::f64::consts::PI);
    (step, d / (step / 2.0).cos())
}

fn contour(p: &Polygon) -> Vec<[f64; 2]> {
    p.vertices().iter().map(|&v| v.into()).collect()
}

/// The outer boundaries of i_overlay's shapes as polygons (holes dropped:
/// they are enclosed, unreachable from outside).
fn outers(shapes: Vec<Vec<Vec<[f64; 2]>>>) -> Result<Vec<Polygon>, GeomError> {
    shapes
        .into_iter()
        .filter_map(|s| s.into_iter().next())
        .map(|c| Polygon::new(c.into_iter().map(Vec2::from).collect::<Vec<_>>()))
        .collect()
}

/// `polygon` grown by `d > 0`: its Minkowski sum with a disc of radius `d`
/// (rounded convex corners), within `chord_error` (see the module docs).
/// Enclosed holes (a U closing up) are filled. Usually one polygon.
pub fn offset(polygon: &Polygon, d: f64, chord_error: f64) -> Result<Vec<Polygon>, GeomError> {
    if !(d.is_finite() && chord_error.is_finite()) {
        return Err(GeomError::NonFinite {
            what: "the growth distance",
        });
    }
    if d <= 0.0 {
        return Ok(vec![polygon.clone()]);
    }
    let (step, radius) = arc_plan(d, chord_error);
    let style = OutlineStyle::new(radius).line_join(LineJoin::Round(step));
    outers(vec![contour(polygon)].outline(&style))
}

/// The union of polygons: the outer boundaries of the merged regions.
pub fn union(polygons: &[Polygon]) -> Result<Vec<Polygon>, GeomError> {
    let contours: Vec<Vec<[f64; 2]>> = polygons.iter().map(contour).collect();
    let empty: Vec<Vec<[f64; 2]>> = Vec::new();
    outers(contours.overlay(&empty, OverlayRule::Union, FillRule::NonZero))
}

/// The union of polygons with its holes: each merged region's outer
/// boundary and the holes it encloses (regions walled in on every side).
pub fn union_with_holes(polygons: &[Polygon]) -> Result<Vec<(Polygon, Vec<Polygon>)>, GeomError> {
    let contours: Vec<Vec<[f64; 2]>> = polygons.iter().map(contour).collect();
    let empty: Vec<Vec<[f64; 2]>> = Vec::new();
    let to_polygon =
        |c: Vec<[f64; 2]>| Polygon::new(c.into_iter().map(Vec2::from).collect::<Vec<_>>());
    let mut out = Vec::new();
    for shape in contours.overlay(&empty, OverlayRule::Union, FillRule::NonZero) {
        let mut rings = shape.into_iter();
        let Some(outer) = rings.next() else { continue };
        // A hole too thin to be a valid polygon walls nothing in: skip it.
        let holes = rings.filter_map(|c| to_polygon(c).ok()).collect();
        out.push((to_polygon(outer)?, holes));
    }
    Ok(out)
}

/// Morphological closing by `gap / 2`: grow the union by half the gap,
/// then shrink it back. Pieces closer than `gap` join into one polygon
/// bridged across the gap (thesis fig. 9); each piece's own outline is kept
/// except that notches narrower than `gap` fill in.
pub fn closing(
    polygons: &[Polygon],
    gap: f64,
    chord_error: f64,
) -> Result<Vec<Polygon>, GeomError> {
    if gap <= 0.0 {
        return union(polygons);
    }
    // A hair more than half the gap, so pieces exactly `gap` apart overlap
    // rather than touch at a point.
    let h = gap / 2.0 * (1.0 + 1e-6) + 1e-9;
    let (step, radius) = arc_plan(h, chord_error);
    let out_style = OutlineStyle::new(radius).line_join(LineJoin::Round(step));
    let contours: Vec<Vec<[f64; 2]>> = polygons.iter().map(contour).collect();
    let mut grown: Vec<Vec<[f64; 2]>> = Vec::new();
    for c in contours {
        for s in vec![c].outline(&out_style) {
            if let Some(outer) = s.into_iter().next() {
                grown.push(outer);
            }
        }
    }
    let empty: Vec<Vec<[f64; 2]>> = Vec::new();
    let merged: Vec<Vec<[f64; 2]>> = grown
        .overlay(&empty, OverlayRule::Union, FillRule::NonZero)
        .into_iter()
        .filter_map(|s| s.into_iter().next())
        .collect();
    // Shrink back by the plain half gap (inscribed arcs make the shrunk
    // shape a little larger, never smaller: safe).
    let in_style = OutlineStyle::new(-radius).line_join(LineJoin::Round(step));
    let mut out = Vec::new();
    for m in merged {
        out.extend(outers(vec![m].outline(&in_style))?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rect::Rect;
    use crate::shape::ShapeQuery;

    fn square(x: f64, y: f64, s: f64) -> Polygon {
        Polygon::from_rect(&Rect::new(Vec2::new(x, y), Vec2::new(x + s, y + s)).unwrap()).unwrap()
    }

    #[test]
    fn offset_square_has_rounded_corners_within_the_chord_error() {
        let sq = square(0.0, 0.0, 1.0);
        let g = offset(&sq, 0.25, 0.002).unwrap();
        assert_eq!(g.len(), 1);
        let g = &g[0];
        let exact = 1.0 + 4.0 * 0.25 + std::f64::consts::PI * 0.25 * 0.25;
        assert!(
            (g.area() - exact).abs() < 4.0 * 0.002 + 0.01,
            "{}",
            g.area()
        );
        for v in g.vertices() {
            let d = sq.distance_to_point(*v);
            assert!(
                (0.25 - 1e-6..=0.252 + 1e-9).contains(&d),
                "vertex {v:?} at {d}"
            );
        }
    }

    #[test]
    fn union_keeps_the_holes_a_ring_encloses() {
        // Four bars framing a 1 × 1 hole.
        let bars = [
            Polygon::from_rect(&Rect::new(Vec2::new(0.0, 0.0), Vec2::new(3.0, 1.0)).unwrap())
                .unwrap(),
            Polygon::from_rect(&Rect::new(Vec2::new(0.0, 2.0), Vec2::new(3.0, 3.0)).unwrap())
                .unwrap(),
            Polygon::from_rect(&Rect::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 3.0)).unwrap())
                .unwrap(),
            Polygon::from_rect(&Rect::new(Vec2::new(2.0, 0.0), Vec2::new(3.0, 3.0)).unwrap())
                .unwrap(),
        ];
        let u = union_with_holes(&bars).unwrap();
        assert_eq!(u.len(), 1);
        assert!((u[0].0.area() - 9.0).abs() < 1e-6);
        assert_eq!(u[0].1.len(), 1);
        assert!((u[0].1[0].area().abs() - 1.0).abs() < 1e-6);
        assert!(u[0].1[0].contains_point(Vec2::new(1.5, 1.5)));
        assert_eq!(union(&bars).unwrap().len(), 1);
    }

    #[test]
    fn closing_bridges_a_narrow_gap_but_not_a_wide_one() {
        let a = square(0.0, 0.0, 1.0);
        let b = square(1.05, 0.0, 1.0);
        let c = square(3.0, 0.0, 1.0);
        let merged = closing(&[a.clone(), b.clone(), c.clone()], 0.1, 0.001).unwrap();
        assert_eq!(merged.len(), 2);
        let big = merged.iter().find(|p| p.area() > 1.5).unwrap();
        assert!(big.contains_point(Vec2::new(1.025, 0.5)));
        assert!(big.area() >= 2.0 + 0.05 - 1e-3);
        let apart = closing(&[a, c], 0.1, 0.001).unwrap();
        assert_eq!(apart.len(), 2);
    }
}
