//! Simple polygons (concave allowed), validated and stored counter-clockwise.

use crate::error::GeomError;
use crate::rect::Rect;
use crate::segment::{Segment, SegmentIntersection};
use crate::vec2::{orient, Vec2};

/// A simple polygon: at least three vertices, finite, enclosing positive
/// area, no edge crossing or overlapping another. Concave polygons are
/// allowed. Vertices are stored counter-clockwise whatever order they were
/// given in, so the interior is always on the left of every edge.
///
/// The polygon is closed implicitly (the last vertex joins the first).
/// A closing vertex equal to the first is dropped when building.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Polygon {
    vertices: Vec<Vec2>,
    #[cfg_attr(feature = "serde", serde(skip))]
    bbox: Rect,
    #[cfg_attr(feature = "serde", serde(skip))]
    area: f64,
}

/// Where a point lies relative to a polygon.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointLocation {
    /// Strictly inside.
    Inside,
    /// Exactly on an edge or vertex.
    Boundary,
    /// Strictly outside.
    Outside,
}

impl Polygon {
    /// Validate `vertices` and build the polygon (normalised to CCW).
    ///
    /// Errors name the offending vertex or edge: fewer than three vertices,
    /// a non-finite coordinate, two consecutive equal vertices, zero area,
    /// or two edges that cross, touch or overlap (not simple).
    pub fn new(vertices: impl Into<Vec<Vec2>>) -> Result<Polygon, GeomError> {
        let mut v: Vec<Vec2> = vertices.into();
        if let Some(i) = v.iter().position(|p| !p.is_finite()) {
            return Err(GeomError::NonFiniteVertex { index: i });
        }
        if v.len() > 3 && v.first() == v.last() {
            v.pop();
        }
        if v.len() < 3 {
            return Err(GeomError::TooFewVertices { count: v.len() });
        }
        let n = v.len();
        for i in 0..n {
            if v[i] == v[(i + 1) % n] {
                return Err(GeomError::DuplicateVertex {
                    index: i,
                    next: (i + 1) % n,
                });
            }
        }
        if v.iter().all(|&p| orient(v[0], v[1], p) == 0.0) {
            return Err(GeomError::ZeroArea);
        }
        check_simple(&v)?;
        let signed = signed_area(&v);
        if signed == 0.0 || !signed.is_finite() {
            return Err(GeomError::ZeroArea);
        }
        let reversed = signed < 0.0;
        if reversed {
            v.reverse();
        }
        let bbox = Rect::bounding(v.iter().copied()).expect("at least three vertices");
        Ok(Polygon {
            vertices: v,
            bbox,
            area: signed.abs(),
        })
    }

    /// The regular `n`-gon with circumradius `radius` around `center`, first
    /// corner at angle `phase` (radians).
    pub fn regular(center: Vec2, radius: f64, n: usize, phase: f64) -> Result<Polygon, GeomError> {
        if radius.is_nan() || radius <= 0.0 || !radius.is_finite() {
            return Err(GeomError::NonPositiveRadius { radius });
        }
        let pts: Vec<Vec2> = (0..n)
            .map(|i| {
                center
                    + Vec2::from_angle(phase + std::f64::consts::TAU * i as f64 / n as f64) * radius
            })
            .collect();
        Polygon::new(pts)
    }

    /// The rectangle `r` as a polygon (CCW from its min corner).
    pub fn from_rect(r: &Rect) -> Result<Polygon, GeomError> {
        Polygon::new(r.corners().to_vec())
    }

    /// The vertices, counter-clockwise.
    #[inline]
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }

    /// Number of vertices (and of edges).
    #[inline]
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always false: a valid polygon has at least three vertices.
    #[inline]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Edge `i`, from vertex `i` to vertex `i + 1` (wrapping).
    #[inline]
    pub fn edge(&self, i: usize) -> Segment {
        let n = self.vertices.len();
        Segment::new(self.vertices[i % n], self.vertices[(i + 1) % n])
    }

    /// The edges in order; the interior is on the left of each.
    pub fn edges(&self) -> impl Iterator<Item = Segment> + '_ {
        (0..self.vertices.len()).map(move |i| self.edge(i))
    }

    /// Axis-aligned bounding box.
    #[inline]
    pub fn bounding_box(&self) -> Rect {
        self.bbox
    }

    /// Enclosed area, m² (exact shoelace formula; always positive).
    #[inline]
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Perimeter, metres.
    pub fn perimeter(&self) -> f64 {
        self.edges().map(|e| e.length()).sum()
    }

    /// Centre of area (of a uniform lamina), by the exact formula
    /// `c = Σ (pᵢ + pᵢ₊₁)(pᵢ × pᵢ₊₁) / 6A`, computed relative to the first
    /// vertex to keep rounding small far from the origin. For a concave
    /// polygon it may lie outside the polygon (thesis ch. 5 §3, fig. 2).
    pub fn centroid(&self) -> Vec2 {
        let o = self.vertices[0];
        let mut acc = Vec2::ZERO;
        let mut a2 = 0.0;
        for e in self.edges() {
            let (p, q) = (e.a - o, e.b - o);
            let c = p.cross(q);
            a2 += c;
            acc += (p + q) * c;
        }
        o + acc / (3.0 * a2)
    }

    /// Whether every interior angle is at most 180°.
    pub fn is_convex(&self) -> bool {
        let n = self.len();
        (0..n).all(|i| {
            orient(
                self.vertices[i],
                self.vertices[(i + 1) % n],
                self.vertices[(i + 2) % n],
            ) >= 0.0
        })
    }

    /// Where `p` lies: inside, on the boundary, or outside. Exact for the
    /// given floating-point coordinates (winding number with exact
    /// orientation tests), so points on edges and vertices are never
    /// misclassified and rays through vertices are not double-counted.
    pub fn locate(&self, p: Vec2) -> PointLocation {
        if !self.bbox.contains(p) {
            return PointLocation::Outside;
        }
        let mut winding = 0i32;
        let n = self.vertices.len();
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            if within(a.x, b.x, p.x) && within(a.y, b.y, p.y) && orient(a, b, p) == 0.0 {
                return PointLocation::Boundary;
            }
            // Half-open rule on y: an edge counts once per upward or
            // downward crossing, so vertices on the ray are not counted twice.
            if a.y <= p.y {
                if b.y > p.y && orient(a, b, p) > 0.0 {
                    winding += 1;
                }
            } else if b.y <= p.y && orient(a, b, p) < 0.0 {
                winding -= 1;
            }
        }
        if winding != 0 {
            PointLocation::Inside
        } else {
            PointLocation::Outside
        }
    }

    /// Whether `p` lies inside or on the boundary (the polygon is closed).
    #[inline]
    pub fn contains(&self, p: Vec2) -> bool {
        self.locate(p) != PointLocation::Outside
    }

    /// Distance from `p` to the nearest edge (whether `p` is in or out).
    pub fn distance_to_boundary(&self, p: Vec2) -> f64 {
        self.edges()
            .map(|e| e.distance_squared_to_point(p))
            .fold(f64::INFINITY, f64::min)
            .sqrt()
    }

    /// The boundary point nearest `p`.
    pub fn closest_boundary_point(&self, p: Vec2) -> Vec2 {
        let mut best = (f64::INFINITY, self.vertices[0]);
        for e in self.edges() {
            let q = e.closest_point(p);
            let d = q.distance_squared(p);
            if d < best.0 {
                best = (d, q);
            }
        }
        best.1
    }

    /// Whether the segment touches the closed polygon (crosses an edge or
    /// lies inside).
    pub fn intersects_segment(&self, s: &Segment) -> bool {
        if !self.bbox.intersects(&s.bounding_box()) {
            return false;
        }
        self.contains(s.a) || self.edges().any(|e| e.intersects(s))
    }

    /// The polygon moved by `d`.
    pub fn translated(&self, d: Vec2) -> Polygon {
        Polygon {
            vertices: self.vertices.iter().map(|&p| p + d).collect(),
            bbox: Rect {
                min: self.bbox.min + d,
                max: self.bbox.max + d,
            },
            area: self.area,
        }
    }

    /// The polygon rotated by `theta` radians about `pivot`.
    pub fn rotated_about(&self, pivot: Vec2, theta: f64) -> Polygon {
        let vertices: Vec<Vec2> = self
            .vertices
            .iter()
            .map(|&p| pivot + (p - pivot).rotated(theta))
            .collect();
        let bbox = Rect::bounding(vertices.iter().copied()).expect("non-empty");
        Polygon {
            vertices,
            bbox,
            area: self.area,
        }
    }
}

/// The signed area (shoelace formula) of a closed vertex ring, positive
/// when counter-clockwise. Computed relative to the first vertex.
pub fn signed_area(v: &[Vec2]) -> f64 {
    if v.len() < 3 {
        return 0.0;
    }
    let o = v[0];
    let mut a2 = 0.0;
    for i in 1..v.len() - 1 {
        a2 += (v[i] - o).cross(v[i + 1] - o);
    }
    a2 / 2.0
}

#[inline]
fn within(a: f64, b: f64, x: f64) -> bool {
    x >= a.min(b) && x <= a.max(b)
}

/// Reject rings whose edges meet anywhere but at the shared vertex of
/// neighbouring edges. O(n²) with a bounding-box test first; polygons in
/// scenarios have tens of vertices.
fn check_simple(v: &[Vec2]) -> Result<(), GeomError> {
    let n = v.len();
    let edge = |i: usize| Segment::new(v[i], v[(i + 1) % n]);
    let boxes: Vec<Rect> = (0..n).map(|i| edge(i).bounding_box()).collect();
    for i in 0..n {
        let ei = edge(i);
        for j in (i + 1)..n {
            if !boxes[i].intersects(&boxes[j]) {
                continue;
            }
            let ej = edge(j);
            let adjacent_next = j == i + 1;
            let adjacent_prev = i == 0 && j == n - 1;
            let err = |p: Vec2| GeomError::SelfIntersection {
                edge_a: i,
                edge_b: j,
                x: p.x,
                y: p.y,
            };
            match ei.intersection(&ej) {
                SegmentIntersection::None => {}
                SegmentIntersection::Overlap(s) => return Err(err(s.a)),
                // Neighbouring edges meet at their shared vertex; any
                // other contact means the ring is not simple.
                SegmentIntersection::Point(p) if !(adjacent_next || adjacent_prev) => {
                    return Err(err(p))
                }
                SegmentIntersection::Point(_) => {}
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(pts: &[(f64, f64)]) -> Result<Polygon, GeomError> {
        Polygon::new(pts.iter().map(|&p| Vec2::from(p)).collect::<Vec<_>>())
    }

    #[test]
    fn clockwise_input_is_normalised_and_area_is_positive() {
        let p = poly(&[(0.0, 0.0), (0.0, 2.0), (3.0, 2.0), (3.0, 0.0)]).unwrap();
        assert_eq!(p.area(), 6.0);
        assert!(signed_area(p.vertices()) > 0.0);
        assert_eq!(p.centroid(), Vec2::new(1.5, 1.0));
    }

    #[test]
    fn concave_centroid_and_area() {
        // An L made of a 2×1 and a 1×1 block: area 3, centroid by parts.
        let p = poly(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ])
        .unwrap();
        assert!((p.area() - 3.0).abs() < 1e-12);
        let expect = (Vec2::new(1.0, 0.5) * 2.0 + Vec2::new(0.5, 1.5)) / 3.0;
        assert!((p.centroid() - expect).length() < 1e-12);
        assert!(!p.is_convex());
    }

    #[test]
    fn invalid_polygons_are_named() {
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, 0.0)]),
            Err(GeomError::TooFewVertices { count: 2 })
        );
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, f64::NAN), (1.0, 1.0)]),
            Err(GeomError::NonFiniteVertex { index: 1 })
        );
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]),
            Err(GeomError::ZeroArea)
        );
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 1.0)]),
            Err(GeomError::DuplicateVertex { index: 1, next: 2 })
        );
        // A bow-tie crosses itself.
        assert!(matches!(
            poly(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]),
            Err(GeomError::SelfIntersection { .. })
        ));
        // A spike that doubles back along its own edge.
        assert!(matches!(
            poly(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (2.0, 1.0), (0.0, 1.0)]),
            Err(GeomError::SelfIntersection { .. })
        ));
        // A vertex touching a non-neighbouring edge.
        assert!(matches!(
            poly(&[(0.0, 0.0), (4.0, 0.0), (4.0, 2.0), (2.0, 0.0), (0.0, 2.0)]),
            Err(GeomError::SelfIntersection { .. })
        ));
        // A repeated closing vertex is accepted.
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.0, 0.0)])
                .unwrap()
                .len(),
            3
        );
    }

    #[test]
    fn point_location_handles_vertices_and_edges() {
        let p = poly(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ])
        .unwrap();
        assert_eq!(p.locate(Vec2::new(0.5, 0.5)), PointLocation::Inside);
        assert_eq!(p.locate(Vec2::new(1.5, 1.5)), PointLocation::Outside);
        assert_eq!(p.locate(Vec2::new(1.0, 1.0)), PointLocation::Boundary);
        assert_eq!(p.locate(Vec2::new(1.5, 1.0)), PointLocation::Boundary);
        assert_eq!(p.locate(Vec2::new(0.0, 1.5)), PointLocation::Boundary);
        assert_eq!(p.locate(Vec2::new(2.0, 0.0)), PointLocation::Boundary);
        // Horizontal ray through the reflex vertex (1, 1) from the left.
        assert_eq!(p.locate(Vec2::new(0.5, 1.0)), PointLocation::Inside);
        assert_eq!(p.locate(Vec2::new(-0.5, 1.0)), PointLocation::Outside);
        assert_eq!(p.locate(Vec2::new(3.0, 1.0)), PointLocation::Outside);
        assert_eq!(p.locate(Vec2::new(1.5, 2.0)), PointLocation::Outside);
    }
}
