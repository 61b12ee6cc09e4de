//! The distance field of the downloaded map: for every cell of a grid over
//! the map, the distance to the nearest known surface. Built once, when
//! the map arrives; each cycle the sensor model ([`super::sensor`]) reads
//! it instead of ray-casting the map's polygons, which is what keeps the
//! map matcher inside its share of the 200 ms cycle.
//!
//! The grid marks each cell whose centre lies in a known obstacle or
//! outside the walls ([`KnownMap::is_solid`]) and takes the exact
//! Euclidean distance transform of those cells (Felzenszwalb and
//! Huttenlocher's two-pass squared-distance transform). Rays are then
//! marched through it ("sphere tracing": each step is as long as the
//! distance to the nearest surface).

use fuzzynav_geom::{Rect, Vec2};

use crate::guard::KnownMap;

/// How far beyond the map's surfaces the grid reaches, metres: a pod's
/// full sonar range, so a robot standing at the map's edge still looks
/// into the grid.
const REACH: f64 = 2.5;
/// Most cells a grid may hold (a 60 × 60 m map at 3 cm): keeps a huge map
/// from taking all the robot's memory; a bigger map gets coarser cells.
const MAX_CELLS: usize = 4_000_000;

/// Distance to the nearest known surface on a grid.
#[derive(Debug, Clone)]
pub struct DistanceField {
    origin: Vec2,
    cell: f64,
    width: usize,
    height: usize,
    /// Metres to the nearest solid cell's centre, row-major from `origin`.
    distance: Vec<f32>,
    /// For solid cells at the surface: the outward normal of the nearest
    /// known surface (from the map's own outlines, so sharp at corners,
    /// where a distance field's gradient rounds them off); zero elsewhere.
    normals: Vec<[f32; 2]>,
}

impl DistanceField {
    /// The field of `map` on cells of side `cell` metres (made coarser if
    /// the map would need more than a few million cells). `None` for an
    /// empty map: it says nothing anywhere.
    pub fn new(map: &KnownMap, cell: f64) -> Option<DistanceField> {
        let extent = map.extent()?.expanded(REACH);
        let mut cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            0.03
        };
        let cells = |c: f64| {
            (
                (extent.width() / c).ceil() as usize + 1,
                (extent.height() / c).ceil() as usize + 1,
            )
        };
        while {
            let (w, h) = cells(cell);
            w.saturating_mul(h) > MAX_CELLS
        } {
            cell *= 1.5;
        }
        let (width, height) = cells(cell);
        let origin = extent.min;
        let solid = map.rasterise(origin, cell, width, height);
        let distance = distance_transform(&solid, width, height, cell);
        let free: Vec<bool> = solid.iter().map(|s| !s).collect();
        let inside = distance_transform(&free, width, height, cell);
        let mut normals = vec![[0.0f32; 2]; width * height];
        for j in 0..height {
            for i in 0..width {
                let k = j * width + i;
                if solid[k] && f64::from(inside[k]) <= 2.5 * cell {
                    let p = origin + Vec2::new(i as f64 * cell, j as f64 * cell);
                    if let Some((_, n)) = map.nearest_surface(p) {
                        normals[k] = [n.x as f32, n.y as f32];
                    }
                }
            }
        }
        Some(DistanceField {
            origin,
            cell,
            width,
            height,
            distance,
            normals,
        })
    }

    /// Side of a cell, metres.
    pub fn cell(&self) -> f64 {
        self.cell
    }

    /// The area the grid covers.
    pub fn bounds(&self) -> Rect {
        Rect::from_corners(
            self.origin,
            self.origin
                + Vec2::new(
                    (self.width - 1) as f64 * self.cell,
                    (self.height - 1) as f64 * self.cell,
                ),
        )
    }

    /// Distance from `p` to the nearest known surface, metres (0 inside
    /// one); beyond the grid, the distance to the grid's edge plus the
    /// edge cell's (the map holds nothing out there).
    #[inline]
    pub fn distance(&self, p: Vec2) -> f64 {
        let (k, outside) = self.index(p);
        f64::from(self.distance[k]) + outside
    }

    /// The cell holding `p` (clamped to the grid) and how far `p` lies
    /// beyond the grid's edge, metres.
    #[inline]
    fn index(&self, p: Vec2) -> (usize, f64) {
        let fx = (p.x - self.origin.x) / self.cell + 0.5;
        let fy = (p.y - self.origin.y) / self.cell + 0.5;
        let max_x = (self.width - 1) as f64;
        let max_y = (self.height - 1) as f64;
        let (cx, cy) = (fx.clamp(0.0, max_x), fy.clamp(0.0, max_y));
        let outside = ((fx - cx).abs() + (fy - cy).abs()) * self.cell;
        (cy as usize * self.width + cx as usize, outside)
    }

    /// March from `from` along the unit vector `dir` to the first known
    /// surface within `limit` metres: its range and the surface's outward
    /// normal (the field's gradient there), or `None`.
    pub fn march(&self, from: Vec2, dir: Vec2, limit: f64) -> Option<(f64, Vec2)> {
        let hit_within = 0.5 * self.cell;
        let mut t = 0.0;
        let mut last = from;
        while t <= limit {
            let p = from + dir * t;
            let d = self.distance(p);
            if d <= hit_within {
                return Some((t, self.normal(p, last, dir)));
            }
            last = p;
            t += (d - hit_within).max(0.5 * self.cell);
        }
        None
    }

    /// The surface's outward normal where a ray along `dir` enters it at
    /// `at`: the map's, stored with the cell, else the field's gradient at
    /// `before` (just outside), else `−dir`.
    fn normal(&self, at: Vec2, before: Vec2, dir: Vec2) -> Vec2 {
        let (k, outside) = self.index(at);
        let [nx, ny] = self.normals[k];
        if outside == 0.0 && (nx != 0.0 || ny != 0.0) {
            return Vec2::new(f64::from(nx), f64::from(ny));
        }
        let h = self.cell;
        let (dx, dy) = (Vec2::new(h, 0.0), Vec2::new(0.0, h));
        let gx = self.distance(before + dx) - self.distance(before - dx);
        let gy = self.distance(before + dy) - self.distance(before - dy);
        Vec2::new(gx, gy).normalized().unwrap_or(dir * -1.0)
    }
}

/// Exact Euclidean distance (metres, cells of side `cell`) from each cell
/// to the nearest `solid` one.
fn distance_transform(solid: &[bool], width: usize, height: usize, cell: f64) -> Vec<f32> {
    const FAR: f64 = 1e12;
    let mut sq: Vec<f64> = solid.iter().map(|&s| if s { 0.0 } else { FAR }).collect();
    let n = width.max(height);
    let mut f = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut v = vec![0usize; n];
    let mut z = vec![0.0; n + 1];
    // Columns, then rows.
    for i in 0..width {
        for j in 0..height {
            f[j] = sq[j * width + i];
        }
        transform_1d(&f[..height], &mut d[..height], &mut v, &mut z);
        for j in 0..height {
            sq[j * width + i] = d[j];
        }
    }
    for j in 0..height {
        f[..width].copy_from_slice(&sq[j * width..(j + 1) * width]);
        transform_1d(&f[..width], &mut d[..width], &mut v, &mut z);
        sq[j * width..(j + 1) * width].copy_from_slice(&d[..width]);
    }
    sq.iter()
        .map(|&s| (s.min(FAR).sqrt() * cell) as f32)
        .collect()
}

/// One dimension of the squared-distance transform: `d[q] = min_p (q − p)² + f[p]`.
fn transform_1d(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    if n == 0 {
        return;
    }
    let mut k = 0usize;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    let meet = |q: usize, p: usize| {
        ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64))
    };
    for q in 1..n {
        let mut s = meet(q, v[k]);
        // z[0] is −∞, so this stops at k = 0 at the latest.
        while s <= z[k] {
            k -= 1;
            s = meet(q, v[k]);
        }
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
    k = 0;
    for (q, out) in d.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        let dq = q as f64 - p as f64;
        *out = dq * dq + f[p];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_geom::{Circle, Shape};

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn the_field_is_the_distance_to_the_nearest_wall_or_obstacle() {
        let walls = Rect::new(v(0.0, 0.0), v(4.0, 3.0)).unwrap();
        let pillar = Shape::Circle(Circle::new(v(3.0, 1.5), 0.2).unwrap());
        let map = KnownMap::new([&pillar], Some(walls));
        let f = DistanceField::new(&map, 0.02).unwrap();
        let tol = 0.03;
        assert!((f.distance(v(1.0, 1.5)) - 1.0).abs() < tol);
        assert!((f.distance(v(2.0, 0.4)) - 0.4).abs() < tol);
        assert!((f.distance(v(2.5, 1.5)) - 0.3).abs() < tol);
        assert!(f.distance(v(3.0, 1.5)) < 1e-9, "inside the pillar");
        assert!(f.distance(v(-1.0, 1.5)) < 1e-9, "outside the walls");
        // A ray from (1, 1.5) east meets the pillar at 1.8 m, head on.
        let (r, n) = f.march(v(1.0, 1.5), v(1.0, 0.0), 2.0).unwrap();
        assert!((r - 1.8).abs() < tol, "{r}");
        assert!(n.x < -0.9, "{n:?}");
        // The square's corner: a ray at 40° meets its west face near the
        // corner, and the normal is the face's, not the corner's diagonal.
        let square = Shape::Rect(Rect::new(v(2.0, 2.0), v(3.0, 3.0)).unwrap());
        let g = DistanceField::new(&KnownMap::new([&square], None), 0.02).unwrap();
        let dir = Vec2::from_angle(40f64.to_radians());
        let (r, n) = g.march(v(1.0, 1.2), dir, 3.0).unwrap();
        assert!((r - 1.0 / 40f64.to_radians().cos()).abs() < 0.05, "{r}");
        assert!(n.x < -0.95, "{n:?}");
        // North it meets the wall at 1.5 m; not within 1.2 m.
        assert!((f.march(v(1.0, 1.5), v(0.0, 1.0), 2.0).unwrap().0 - 1.5).abs() < tol);
        assert!(f.march(v(1.0, 1.5), v(0.0, 1.0), 1.2).is_none());
    }

    #[test]
    fn an_empty_map_has_no_field_and_one_obstacle_is_seen_from_afar() {
        assert!(DistanceField::new(&KnownMap::default(), 0.03).is_none());
        let b = Shape::Circle(Circle::new(v(0.0, 0.0), 0.5).unwrap());
        let f = DistanceField::new(&KnownMap::new([&b], None), 0.03).unwrap();
        assert!((f.distance(v(2.0, 0.0)) - 1.5).abs() < 0.04);
        // Far beyond the grid the distance keeps growing.
        assert!(f.distance(v(50.0, 0.0)) > 40.0);
    }
}
