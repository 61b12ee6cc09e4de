//! Axis-aligned rectangles (also used as bounding boxes).

use crate::error::GeomError;
use crate::vec2::Vec2;

/// An axis-aligned rectangle `[min.x, max.x] × [min.y, max.y]`.
///
/// Obstacles built with [`Rect::new`] are validated; bounding boxes built
/// with [`Rect::from_corners`] may be empty or degenerate.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Rect {
    /// Lower-left (south-west) corner.
    pub min: Vec2,
    /// Upper-right (north-east) corner.
    pub max: Vec2,
}

impl Rect {
    /// A validated rectangle with positive width and height.
    pub fn new(min: Vec2, max: Vec2) -> Result<Rect, GeomError> {
        if !min.is_finite() || !max.is_finite() {
            return Err(GeomError::NonFinite {
                what: "a rectangle corner",
            });
        }
        let (w, h) = (max.x - min.x, max.y - min.y);
        if w <= 0.0 || h <= 0.0 {
            return Err(GeomError::EmptyRect {
                width: w,
                height: h,
            });
        }
        Ok(Rect { min, max })
    }

    /// A validated rectangle from its centre and size.
    pub fn from_center_size(center: Vec2, width: f64, height: f64) -> Result<Rect, GeomError> {
        let h = Vec2::new(width / 2.0, height / 2.0);
        Rect::new(center - h, center + h)
    }

    /// The box spanned by two opposite corners (in any order; unchecked).
    #[inline]
    pub fn from_corners(a: Vec2, b: Vec2) -> Rect {
        Rect {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// The smallest box holding every point (`None` for no points).
    pub fn bounding<I: IntoIterator<Item = Vec2>>(points: I) -> Option<Rect> {
        let mut it = points.into_iter();
        let first = it.next()?;
        Some(it.fold(Rect::from_corners(first, first), |r, p| Rect {
            min: r.min.min(p),
            max: r.max.max(p),
        }))
    }

    /// Width (x extent).
    #[inline]
    pub fn width(&self) -> f64 {
        self.max.x - self.min.x
    }

    /// Height (y extent).
    #[inline]
    pub fn height(&self) -> f64 {
        self.max.y - self.min.y
    }

    /// Centre point.
    #[inline]
    pub fn center(&self) -> Vec2 {
        self.min.lerp(self.max, 0.5)
    }

    /// Area.
    #[inline]
    pub fn area(&self) -> f64 {
        self.width() * self.height()
    }

    /// The four corners, counter-clockwise from `min`.
    pub fn corners(&self) -> [Vec2; 4] {
        [
            self.min,
            Vec2::new(self.max.x, self.min.y),
            self.max,
            Vec2::new(self.min.x, self.max.y),
        ]
    }

    /// Whether `p` lies in the closed rectangle.
    #[inline]
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// Whether the closed rectangles share a point.
    #[inline]
    pub fn intersects(&self, o: &Rect) -> bool {
        self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
    }

    /// The box grown by `d` on every side.
    #[inline]
    pub fn expanded(&self, d: f64) -> Rect {
        Rect {
            min: self.min - Vec2::new(d, d),
            max: self.max + Vec2::new(d, d),
        }
    }

    /// The smallest box holding both.
    #[inline]
    pub fn union(&self, o: &Rect) -> Rect {
        Rect {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// Distance from `p` to the rectangle (0 inside).
    #[inline]
    pub fn distance_to_point(&self, p: Vec2) -> f64 {
        let dx = (self.min.x - p.x).max(0.0).max(p.x - self.max.x);
        let dy = (self.min.y - p.y).max(0.0).max(p.y - self.max.y);
        dx.hypot(dy)
    }
}
