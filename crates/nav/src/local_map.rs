//! A local map built from the sonars (beyond the thesis, ch. 6): an
//! occupancy grid in the world frame, filled cycle by cycle from the pose
//! estimate, the pod mounts and the raw 8-bit readings.
//!
//! The thesis's sonars give no clean range. Table 1 (ch. 5 §2.3.1) maps
//! range to a *band* of readings about 20 counts wide: 255 anywhere up to
//! 0.62 m, a roughly linear fall from 0.77 m to 1.40 m, and a floor of about
//! 6 beyond 1.6 m. The map inverts the table honestly: a reading is
//! consistent with every range whose band contains it, so it yields an
//! interval `[near, far]` ([`reading_interval`]). The space before `near`
//! is free; the arc `[near, far]` is occupied only when the interval is
//! short, i.e. in the linear part of the table. A saturated 255 ("something
//! within 0.62 m, anywhere") and the floor ("nothing, or an echo lost to a
//! specular reflection") mark no occupied cell; the floor clears space only
//! weakly, because a lost echo looks the same as an empty corridor.
//!
//! Evidence is summed as log-odds per cell and clamped, so one stray reading
//! never makes an obstacle and a real one survives a few lost echoes. The
//! map is deterministic: no random state, only what it was shown.

use fuzzynav_geom::{Pose, Rect, Vec2};
use fuzzynav_hal::{PodMount, PodReading};

/// Thesis table 1 (the simulator reads the same: [`fuzzynav_hal::sonar`]).
pub use fuzzynav_hal::sonar::TABLE_1 as SONAR_TABLE;

/// Rounding slack, counts, when asking whether a reading lies in a band.
const BAND_SLACK: f64 = 2.0;

/// The table's band (lowest, highest reading) at `range` m, linear between
/// rows; 255 closer than the first row, the last row beyond it.
pub fn reading_band(range: f64) -> (f64, f64) {
    let first = SONAR_TABLE[0];
    if range <= first.0 {
        return (f64::from(first.1), f64::from(first.2));
    }
    for w in SONAR_TABLE.windows(2) {
        let ((r0, lo0, hi0), (r1, lo1, hi1)) = (w[0], w[1]);
        if range <= r1 {
            let u = (range - r0) / (r1 - r0);
            let lerp = |a: u8, b: u8| f64::from(a) + u * (f64::from(b) - f64::from(a));
            return (lerp(lo0, lo1), lerp(hi0, hi1));
        }
    }
    let last = SONAR_TABLE[SONAR_TABLE.len() - 1];
    (f64::from(last.1), f64::from(last.2))
}

/// The ranges a reading is consistent with, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReadingInterval {
    /// Nearest range whose band contains the reading: space before it is
    /// free (as far as the sonar can tell).
    pub near: f64,
    /// Farthest such range; [`SONAR_TABLE`]'s last row means "or beyond".
    pub far: f64,
}

impl ReadingInterval {
    /// Whether the reading places an echo well enough to mark it on a map:
    /// a short interval, not open towards the far end of the table.
    pub fn locates_echo(&self, max_spread: f64) -> bool {
        self.far - self.near <= max_spread && self.far < SONAR_TABLE[SONAR_TABLE.len() - 2].0
    }
}

/// Invert table 1: the interval of ranges (0 … 1.97 m, 1 cm steps) whose
/// band contains `reading`. 255 gives `[0, ≈0.7]`, the floor `[≈1.5, 1.97]`,
/// a reading in the linear part an interval a few centimetres long.
pub fn reading_interval(reading: u8) -> ReadingInterval {
    let x = f64::from(reading);
    let end = SONAR_TABLE[SONAR_TABLE.len() - 1].0;
    let mut near = f64::INFINITY;
    let mut far = f64::NEG_INFINITY;
    let steps = (end * 100.0).round() as usize;
    for i in 0..=steps {
        let r = i as f64 / 100.0;
        let (lo, hi) = reading_band(r);
        if x >= lo - BAND_SLACK && x <= hi + BAND_SLACK {
            near = near.min(r);
            far = far.max(r);
        }
    }
    if near > far {
        // Between bands (cannot happen with table 1's overlapping rows):
        // claim nothing.
        return ReadingInterval {
            near: 0.0,
            far: end,
        };
    }
    ReadingInterval { near, far }
}

/// How the grid weighs the evidence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalMapConfig {
    /// Side of a cell, metres.
    pub cell: f64,
    /// Log-odds added to a cell on a located echo's arc.
    pub hit: f32,
    /// Log-odds added (negative) to a cell before a located echo.
    pub miss: f32,
    /// Log-odds added (negative) to a cell before a floor reading: weak,
    /// since a lost echo reads the same as empty space.
    pub miss_no_echo: f32,
    /// Evidence is clamped to `±clamp`, so the map can change its mind.
    pub clamp: f32,
    /// A cell whose log-odds exceed this is occupied.
    pub occupied_above: f32,
    /// Longest reading interval, metres, that still places an echo.
    pub max_spread: f64,
    /// The robot's radius: the cells under the robot are free.
    pub robot_radius: f64,
}

impl Default for LocalMapConfig {
    fn default() -> Self {
        LocalMapConfig {
            cell: 0.1,
            hit: 0.9,
            miss: 0.4,
            miss_no_echo: 0.15,
            clamp: 5.0,
            occupied_above: 2.0,
            max_spread: 0.3,
            robot_radius: 0.2,
        }
    }
}

/// The sonar occupancy grid over a rectangle of the world.
#[derive(Debug, Clone)]
pub struct LocalMap {
    config: LocalMapConfig,
    bounds: Rect,
    nx: usize,
    ny: usize,
    log_odds: Vec<f32>,
}

impl LocalMap {
    /// An empty (all-unknown) map of `bounds`. A non-positive or non-finite
    /// cell size falls back to the default 0.1 m.
    pub fn new(bounds: Rect, mut config: LocalMapConfig) -> LocalMap {
        if !(config.cell.is_finite() && config.cell > 0.0) {
            config.cell = LocalMapConfig::default().cell;
        }
        let nx = ((bounds.width() / config.cell).ceil() as usize).max(1);
        let ny = ((bounds.height() / config.cell).ceil() as usize).max(1);
        LocalMap {
            config,
            bounds,
            nx,
            ny,
            log_odds: vec![0.0; nx * ny],
        }
    }

    /// The settings.
    pub fn config(&self) -> &LocalMapConfig {
        &self.config
    }

    /// The rectangle the map covers.
    pub fn bounds(&self) -> Rect {
        self.bounds
    }

    /// Grid size (columns, rows).
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    fn cell_of(&self, p: Vec2) -> Option<(usize, usize)> {
        let c = self.config.cell;
        let fx = (p.x - self.bounds.min.x) / c;
        let fy = (p.y - self.bounds.min.y) / c;
        if !(fx >= 0.0 && fy >= 0.0) {
            return None;
        }
        let (ix, iy) = (fx as usize, fy as usize);
        (ix < self.nx && iy < self.ny).then_some((ix, iy))
    }

    fn center(&self, ix: usize, iy: usize) -> Vec2 {
        let c = self.config.cell;
        Vec2::new(
            self.bounds.min.x + (ix as f64 + 0.5) * c,
            self.bounds.min.y + (iy as f64 + 0.5) * c,
        )
    }

    /// The evidence at `p` (log-odds; 0 = unknown), or `None` outside.
    pub fn log_odds_at(&self, p: Vec2) -> Option<f32> {
        self.cell_of(p)
            .map(|(ix, iy)| self.log_odds[iy * self.nx + ix])
    }

    /// Whether the cell at `p` is occupied.
    pub fn is_occupied(&self, p: Vec2) -> bool {
        self.log_odds_at(p)
            .is_some_and(|l| l > self.config.occupied_above)
    }

    /// Fold one cycle's readings in: `readings[i]` came from `mounts[i]`
    /// (robot frame) while the robot stood at `pose` (world frame).
    /// Non-finite poses are ignored.
    pub fn update(&mut self, pose: Pose, mounts: &[PodMount], readings: &[PodReading]) {
        if !pose.is_finite() {
            return;
        }
        for (m, r) in mounts.iter().zip(readings) {
            self.integrate_beam(pose, m, r.sonar);
        }
        self.clear_disc(pose.position(), self.config.robot_radius);
    }

    fn integrate_beam(&mut self, pose: Pose, mount: &PodMount, reading: u8) {
        let origin = pose.transform_point(Vec2::new(mount.x, mount.y));
        let axis = Vec2::from_angle(pose.theta + mount.direction);
        let half = 0.5 * mount.beam_width.abs();
        let cos_half = half.min(std::f64::consts::FRAC_PI_2).cos();
        let iv = reading_interval(reading);
        let max_range = if mount.max_range.is_finite() && mount.max_range > 0.0 {
            mount.max_range
        } else {
            iv.far
        };
        let located = iv.locates_echo(self.config.max_spread);
        let no_echo = !located && iv.near > 1.0;
        let half_cell = 0.5 * self.config.cell;
        let free_to = iv.near.min(max_range) - half_cell;
        let reach = if located { iv.far + half_cell } else { free_to };
        if reach <= 0.0 {
            return;
        }
        let miss = if no_echo {
            self.config.miss_no_echo
        } else {
            self.config.miss
        };
        let (lo, hi) = (
            origin - Vec2::new(reach, reach),
            origin + Vec2::new(reach, reach),
        );
        let clamp = self.config.clamp;
        let c = self.config.cell;
        let ix0 = ((lo.x - self.bounds.min.x) / c).floor().max(0.0) as usize;
        let iy0 = ((lo.y - self.bounds.min.y) / c).floor().max(0.0) as usize;
        let ix1 = (((hi.x - self.bounds.min.x) / c).ceil().max(0.0) as usize).min(self.nx);
        let iy1 = (((hi.y - self.bounds.min.y) / c).ceil().max(0.0) as usize).min(self.ny);
        for iy in iy0..iy1 {
            for ix in ix0..ix1 {
                let d = self.center(ix, iy) - origin;
                let dist = d.length();
                if dist > reach || dist < 1e-9 || d.dot(axis) < cos_half * dist {
                    continue;
                }
                let delta = if dist < free_to {
                    -miss
                } else if located && dist >= iv.near - half_cell {
                    self.config.hit
                } else {
                    continue;
                };
                let l = &mut self.log_odds[iy * self.nx + ix];
                *l = (*l + delta).clamp(-clamp, clamp);
            }
        }
    }

    /// Index ranges (columns, rows), half-open, of the cells whose centres
    /// may lie within `radius` of `center`: the disc's bounding box, so a
    /// query near the robot costs cells near the robot, not the whole map.
    fn cells_around(
        &self,
        center: Vec2,
        radius: f64,
    ) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let c = self.config.cell;
        let lo = |v: f64, o: f64| ((v - radius - o) / c).floor().max(0.0) as usize;
        let hi =
            |v: f64, o: f64, n: usize| (((v + radius - o) / c).ceil().max(0.0) as usize + 1).min(n);
        let o = self.bounds.min;
        (
            lo(center.x, o.x).min(self.nx)..hi(center.x, o.x, self.nx),
            lo(center.y, o.y).min(self.ny)..hi(center.y, o.y, self.ny),
        )
    }

    /// Mark the cells within `radius` of `center` free (the robot stands
    /// there, so nothing else does).
    pub fn clear_disc(&mut self, center: Vec2, radius: f64) {
        let r = radius.max(0.0);
        if !(center.x.is_finite() && center.y.is_finite() && r.is_finite()) {
            return;
        }
        let (xs, ys) = self.cells_around(center, r);
        for iy in ys {
            for ix in xs.clone() {
                if self.center(ix, iy).distance(center) <= r {
                    let l = &mut self.log_odds[iy * self.nx + ix];
                    *l = l.min(-self.config.clamp);
                }
            }
        }
    }

    /// The centres of the occupied cells within `radius` of `center`: what
    /// the sonars have placed near the robot, for checks of a manoeuvre the
    /// pilot does not make itself (a turn on the spot).
    pub fn occupied_near(&self, center: Vec2, radius: f64) -> Vec<Vec2> {
        let r = radius.max(0.0);
        if !(center.x.is_finite() && center.y.is_finite() && r.is_finite()) {
            return Vec::new();
        }
        let th = self.config.occupied_above;
        let (xs, ys) = self.cells_around(center, r);
        let mut out = Vec::new();
        for iy in ys {
            for ix in xs.clone() {
                let p = self.center(ix, iy);
                if self.log_odds[iy * self.nx + ix] > th && p.distance(center) <= r {
                    out.push(p);
                }
            }
        }
        out
    }

    /// Add one hit's evidence ([`LocalMapConfig::hit`]) to the cell at `p`
    /// (points outside the map are ignored).
    pub fn mark_occupied(&mut self, p: Vec2) {
        if let Some((ix, iy)) = self.cell_of(p) {
            let clamp = self.config.clamp;
            let l = &mut self.log_odds[iy * self.nx + ix];
            *l = (*l + self.config.hit).clamp(-clamp, clamp);
        }
    }

    /// The occupied cells as rectangles: runs along x merged, then equal
    /// runs on consecutive rows stacked, so a wall is one or a few boxes.
    pub fn occupied_rects(&self) -> Vec<Rect> {
        let th = self.config.occupied_above;
        // (x0, x1, y0, y1) in cells, half-open; `open` holds last row's runs.
        let mut done = Vec::new();
        let mut open: Vec<(usize, usize, usize, usize)> = Vec::new();
        for iy in 0..self.ny {
            let row = &self.log_odds[iy * self.nx..(iy + 1) * self.nx];
            let mut runs = Vec::new();
            let mut ix = 0;
            while ix < self.nx {
                if row[ix] > th {
                    let s = ix;
                    while ix < self.nx && row[ix] > th {
                        ix += 1;
                    }
                    runs.push((s, ix));
                } else {
                    ix += 1;
                }
            }
            let mut next = Vec::new();
            for (s, e) in runs {
                if let Some(k) = open.iter().position(|b| b.0 == s && b.1 == e) {
                    let mut b = open.swap_remove(k);
                    b.3 = iy + 1;
                    next.push(b);
                } else {
                    next.push((s, e, iy, iy + 1));
                }
            }
            done.append(&mut open);
            open = next;
        }
        done.append(&mut open);
        done.sort_unstable();
        let c = self.config.cell;
        let o = self.bounds.min;
        done.into_iter()
            .map(|(x0, x1, y0, y1)| {
                Rect::from_corners(
                    Vec2::new(o.x + x0 as f64 * c, o.y + y0 as f64 * c),
                    Vec2::new(o.x + x1 as f64 * c, o.y + y1 as f64 * c),
                )
            })
            .collect()
    }

    /// How many cells are occupied.
    pub fn occupied_count(&self) -> usize {
        let th = self.config.occupied_above;
        self.log_odds.iter().filter(|&&l| l > th).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mount() -> PodMount {
        PodMount {
            x: 0.0,
            y: 0.0,
            direction: 0.0,
            beam_width: 0.35,
            max_range: 2.0,
        }
    }

    /// The middle of table 1's band at `range`, as the sonar would read.
    fn read(range: f64) -> PodReading {
        let (lo, hi) = reading_band(range);
        PodReading {
            sonar: (0.5 * (lo + hi)).round() as u8,
            infrared: false,
            tactile: false,
        }
    }

    fn no_echo() -> PodReading {
        PodReading {
            sonar: 6,
            infrared: false,
            tactile: false,
        }
    }

    fn map() -> LocalMap {
        LocalMap::new(
            Rect::from_corners(Vec2::ZERO, Vec2::new(4.0, 4.0)),
            LocalMapConfig::default(),
        )
    }

    #[test]
    fn interval_inverts_the_table() {
        // Linear part: a few centimetres around the true range.
        for r in [0.8, 0.95, 1.1, 1.25] {
            let iv = reading_interval(read(r).sonar);
            assert!(iv.near <= r && iv.far >= r, "{r}: {iv:?}");
            assert!(iv.locates_echo(0.3), "{r}: {iv:?}");
        }
        // Saturated: somewhere within ~0.7 m, not located.
        let iv = reading_interval(255);
        assert_eq!(iv.near, 0.0);
        assert!(!iv.locates_echo(0.3));
        // Floor: nothing closer than ~1.5 m, not located.
        let iv = reading_interval(6);
        assert!(iv.near > 1.4 && !iv.locates_echo(0.3), "{iv:?}");
    }

    #[test]
    fn a_wall_seen_repeatedly_becomes_occupied_and_the_way_there_free() {
        let mut m = map();
        let pose = Pose::new(1.0, 2.0, 0.0);
        for _ in 0..5 {
            m.update(pose, &[mount()], &[read(1.0)]);
        }
        assert!(m.is_occupied(Vec2::new(2.0, 2.0)));
        for x in [1.3, 1.5, 1.7] {
            let l = m.log_odds_at(Vec2::new(x, 2.0)).unwrap();
            assert!(l < 0.0, "x = {x}: {l}");
        }
        // Behind the wall and outside the beam: unknown.
        assert_eq!(m.log_odds_at(Vec2::new(2.6, 2.0)), Some(0.0));
        assert_eq!(m.log_odds_at(Vec2::new(1.5, 3.0)), Some(0.0));
        let rects = m.occupied_rects();
        assert!(!rects.is_empty());
        assert!(rects.iter().all(|r| r.min.x > 1.8 && r.max.x < 2.2));
    }

    #[test]
    fn one_stray_echo_among_lost_ones_makes_no_obstacle() {
        let mut m = map();
        let pose = Pose::new(1.0, 2.0, 0.0);
        for i in 0..10 {
            let r = if i == 4 { read(1.0) } else { no_echo() };
            m.update(pose, &[mount()], &[r]);
        }
        assert_eq!(m.occupied_count(), 0);
        assert!(m.occupied_rects().is_empty());
    }

    #[test]
    fn a_real_obstacle_survives_a_few_lost_echoes() {
        let mut m = map();
        let pose = Pose::new(1.0, 2.0, 0.0);
        for i in 0..10 {
            let r = if i % 3 == 0 { no_echo() } else { read(1.0) };
            m.update(pose, &[mount()], &[r]);
        }
        assert!(m.is_occupied(Vec2::new(2.0, 2.0)));
    }

    #[test]
    fn free_space_stays_free_and_saturated_readings_claim_nothing() {
        let mut m = map();
        for i in 0..20 {
            let pose = Pose::new(0.5 + 0.1 * f64::from(i), 2.0, 0.0);
            m.update(pose, &[mount()], &[no_echo()]);
            m.update(pose, &[mount()], &[read(0.5)]);
        }
        assert_eq!(m.occupied_count(), 0);
        assert!(m.log_odds_at(Vec2::new(2.5, 2.0)).unwrap() < 0.0);
    }

    #[test]
    fn the_world_frame_follows_pose_and_mount() {
        // Robot at (2, 1) facing north; pod on its left looking left (west).
        let mut m = map();
        let pose = Pose::new(2.0, 1.0, std::f64::consts::FRAC_PI_2);
        let left = PodMount {
            x: 0.0,
            y: 0.1,
            direction: std::f64::consts::FRAC_PI_2,
            ..mount()
        };
        for _ in 0..4 {
            m.update(pose, &[left], &[read(1.0)]);
        }
        // Pod at (1.9, 1.0) looking west: the echo is near x = 0.9.
        assert!(m.is_occupied(Vec2::new(0.9, 1.0)));
        assert!(!m.is_occupied(Vec2::new(3.0, 1.0)));
    }

    #[test]
    fn the_robot_footprint_is_free_and_stacked_runs_merge() {
        let mut m = map();
        for iy in 10..20 {
            for ix in 5..8 {
                m.log_odds[iy * m.nx + ix] = 4.0;
            }
        }
        let rects = m.occupied_rects();
        assert_eq!(rects.len(), 1);
        let r = rects[0];
        assert!((r.min.x - 0.5).abs() < 1e-9 && (r.max.y - 2.0).abs() < 1e-9);
        m.clear_disc(Vec2::new(0.65, 1.5), 0.2);
        assert!(!m.is_occupied(Vec2::new(0.65, 1.5)));
        assert!(m.is_occupied(Vec2::new(0.75, 1.95)));
    }

    #[test]
    fn occupied_near_lists_only_occupied_cells_within_the_radius() {
        let mut m = map();
        for _ in 0..3 {
            m.mark_occupied(Vec2::new(1.25, 1.05));
            m.mark_occupied(Vec2::new(2.55, 1.05));
        }
        // Two hits only: not yet occupied (2.0 needs three net hits).
        for _ in 0..2 {
            m.mark_occupied(Vec2::new(1.05, 1.35));
        }
        let near = m.occupied_near(Vec2::new(1.0, 1.0), 0.5);
        assert_eq!(near.len(), 1, "{near:?}");
        assert!(near[0].distance(Vec2::new(1.25, 1.05)) < 1e-9);
        assert!(m.occupied_near(Vec2::new(1.0, 1.0), 0.1).is_empty());
        assert_eq!(m.occupied_near(Vec2::new(1.9, 1.0), 1.0).len(), 2);
        // Off the map or not finite: nothing, no panic.
        assert!(m.occupied_near(Vec2::new(-9.0, -9.0), 0.5).is_empty());
        assert!(m.occupied_near(Vec2::new(f64::NAN, 1.0), 0.5).is_empty());
    }

    #[test]
    fn clear_disc_frees_the_disc_and_nothing_beyond_it() {
        let mut m = map();
        for p in [
            Vec2::new(2.05, 2.05),
            Vec2::new(2.35, 2.05),
            Vec2::new(3.95, 3.95),
        ] {
            for _ in 0..3 {
                m.mark_occupied(p);
            }
        }
        m.clear_disc(Vec2::new(2.0, 2.0), 0.2);
        assert!(!m.is_occupied(Vec2::new(2.05, 2.05)));
        assert!(m.is_occupied(Vec2::new(2.35, 2.05)));
        assert!(m.is_occupied(Vec2::new(3.95, 3.95)));
        // A disc at the map's corner, partly outside, clears what it covers.
        m.clear_disc(Vec2::new(4.0, 4.0), 0.2);
        assert!(!m.is_occupied(Vec2::new(3.95, 3.95)));
        m.clear_disc(Vec2::new(f64::INFINITY, 0.0), 0.2);
    }
}
