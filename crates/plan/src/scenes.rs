//! Random benchmark scenes (workspace obstacles, before growing): convex
//! obstacles, concave ones, clusters close enough to be merged, corridors,
//! mazes and spirals — the situations where planners differ, thesis figs.
//! 2 and 8 included. Every scene comes from a seed.

use fuzzynav_geom::{Polygon, Rect, Vec2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What a scene is made of.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SceneKind {
    /// Scattered convex polygons.
    Convex,
    /// Scattered L, U and T shapes.
    Concave,
    /// Groups of shapes closer than the robot can pass (merged when grown).
    Clusters,
    /// Parallel walls, each with one gap.
    Corridors,
    /// A grid maze.
    Maze,
    /// A square spiral with the goal or start inside.
    Spiral,
}

impl SceneKind {
    /// Every kind, in table order.
    pub const ALL: [SceneKind; 6] = [
        SceneKind::Convex,
        SceneKind::Concave,
        SceneKind::Clusters,
        SceneKind::Corridors,
        SceneKind::Maze,
        SceneKind::Spiral,
    ];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            SceneKind::Convex => "convex",
            SceneKind::Concave => "concave",
            SceneKind::Clusters => "clusters",
            SceneKind::Corridors => "corridors",
            SceneKind::Maze => "maze",
            SceneKind::Spiral => "spiral",
        }
    }
}

/// A generated scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Its kind.
    pub kind: SceneKind,
    /// Arena `[0, size] × [0, size]`, metres.
    pub size: f64,
    /// Workspace obstacles.
    pub obstacles: Vec<Polygon>,
    /// Suggested start and goal (may need checking against the grown space).
    pub start: Vec2,
    /// Suggested goal.
    pub goal: Vec2,
}

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn rotated(points: &[Vec2], c: Vec2, theta: f64) -> Vec<Vec2> {
    points.iter().map(|&p| c + (p - c).rotated(theta)).collect()
}

fn rect_poly(x0: f64, y0: f64, x1: f64, y1: f64) -> Option<Polygon> {
    Polygon::new(vec![v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1)]).ok()
}

/// Thicken a polyline into a wall polygon of width `w` (mitred corners;
/// right-angle turns assumed).
fn thicken(line: &[Vec2], w: f64) -> Option<Polygon> {
    let n = line.len();
    let normal = |a: Vec2, b: Vec2| (b - a).normalized().map(|d| d.perp());
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    for i in 0..n {
        let n1 = if i > 0 {
            normal(line[i - 1], line[i])?
        } else {
            normal(line[0], line[1])?
        };
        let n2 = if i + 1 < n {
            normal(line[i], line[i + 1])?
        } else {
            n1
        };
        let off = if i == 0 || i + 1 == n { n1 } else { n1 + n2 };
        left.push(line[i] + off * (w / 2.0));
        right.push(line[i] - off * (w / 2.0));
    }
    right.reverse();
    left.extend(right);
    Polygon::new(left).ok()
}

/// Generate a scene of `kind` with about `count` obstacles (for the
/// scattered kinds) from `seed`.
pub fn generate(kind: SceneKind, count: usize, seed: u64) -> Scene {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let size = 20.0;
    let mut obstacles = Vec::new();
    let (mut start, mut goal) = (v(0.6, 0.6), v(size - 0.6, size - 0.6));
    let place = |rng: &mut ChaCha8Rng| {
        v(
            rng.gen_range(1.5..size - 1.5),
            rng.gen_range(1.5..size - 1.5),
        )
    };
    match kind {
        SceneKind::Convex => {
            for _ in 0..count {
                let c = place(&mut rng);
                let r = rng.gen_range(0.3..1.2);
                let sides = rng.gen_range(3..9);
                if let Ok(p) =
                    Polygon::regular(c, r, sides, rng.gen_range(0.0..std::f64::consts::TAU))
                {
                    obstacles.push(p);
                }
            }
        }
        SceneKind::Concave => {
            for _ in 0..count {
                let c = place(&mut rng);
                let s = rng.gen_range(0.8..2.0);
                let t = s * rng.gen_range(0.2..0.35);
                let shape: Vec<Vec2> = match rng.gen_range(0..3) {
                    // L
                    0 => vec![v(0.0, 0.0), v(s, 0.0), v(s, t), v(t, t), v(t, s), v(0.0, s)],
                    // U (open to +y)
                    1 => vec![
                        v(0.0, 0.0),
                        v(s, 0.0),
                        v(s, s),
                        v(s - t, s),
                        v(s - t, t),
                        v(t, t),
                        v(t, s),
                        v(0.0, s),
                    ],
                    // T
                    _ => vec![
                        v(0.5 * (s - t), 0.0),
                        v(0.5 * (s + t), 0.0),
                        v(0.5 * (s + t), s - t),
                        v(s, s - t),
                        v(s, s),
                        v(0.0, s),
                        v(0.0, s - t),
                        v(0.5 * (s - t), s - t),
                    ],
                };
                let shifted: Vec<Vec2> =
                    shape.iter().map(|&p| p + c - v(s / 2.0, s / 2.0)).collect();
                if let Ok(p) = Polygon::new(rotated(
                    &shifted,
                    c,
                    rng.gen_range(0.0..std::f64::consts::TAU),
                )) {
                    obstacles.push(p);
                }
            }
        }
        SceneKind::Clusters => {
            let groups = count.div_ceil(3).max(1);
            for _ in 0..groups {
                let c = place(&mut rng);
                for _ in 0..rng.gen_range(2..5) {
                    let o = c + v(rng.gen_range(-0.9..0.9), rng.gen_range(-0.9..0.9));
                    let (w, h) = (rng.gen_range(0.3..0.9), rng.gen_range(0.3..0.9));
                    if let Some(p) =
                        rect_poly(o.x - w / 2.0, o.y - h / 2.0, o.x + w / 2.0, o.y + h / 2.0)
                    {
                        obstacles.push(p);
                    }
                }
            }
        }
        SceneKind::Corridors => {
            let walls = count.clamp(1, 8);
            let gap = 1.2;
            for k in 0..walls {
                let y = size * (k as f64 + 1.0) / (walls as f64 + 1.0);
                let x = rng.gen_range(1.0..size - 1.0 - gap);
                if x > 0.5 {
                    obstacles.extend(rect_poly(0.0, y - 0.15, x, y + 0.15));
                }
                if x + gap < size - 0.5 {
                    obstacles.extend(rect_poly(x + gap, y - 0.15, size, y + 0.15));
                }
            }
            start = v(size / 2.0, 0.6);
            goal = v(size / 2.0, size - 0.6);
        }
        SceneKind::Maze => {
            // Depth-first maze on an n × n grid of cells inside [2, 18]².
            let n = 4 + (count % 5);
            let cell = 16.0 / n as f64;
            let wall = 0.2;
            let at = |i: usize, j: usize| v(2.0 + i as f64 * cell, 2.0 + j as f64 * cell);
            // Walls: east of (i, j) and north of (i, j); all present at first.
            let mut east = vec![vec![true; n]; n];
            let mut north = vec![vec![true; n]; n];
            let mut seen = vec![vec![false; n]; n];
            let mut stack = vec![(0usize, 0usize)];
            seen[0][0] = true;
            while let Some(&(i, j)) = stack.last() {
                let mut next = Vec::new();
                if i + 1 < n && !seen[i + 1][j] {
                    next.push((i + 1, j));
                }
                if i > 0 && !seen[i - 1][j] {
                    next.push((i - 1, j));
                }
                if j + 1 < n && !seen[i][j + 1] {
                    next.push((i, j + 1));
                }
                if j > 0 && !seen[i][j - 1] {
                    next.push((i, j - 1));
                }
                if next.is_empty() {
                    stack.pop();
                    continue;
                }
                let (a, b) = next[rng.gen_range(0..next.len())];
                match (a as i64 - i as i64, b as i64 - j as i64) {
                    (1, 0) => east[i][j] = false,
                    (-1, 0) => east[a][b] = false,
                    (0, 1) => north[i][j] = false,
                    _ => north[a][b] = false,
                }
                seen[a][b] = true;
                stack.push((a, b));
            }
            let h = wall / 2.0;
            for i in 0..n {
                for j in 0..n {
                    let p = at(i, j);
                    // The last column's east walls form the outer wall,
                    // opened at the exit (top-right cell).
                    if east[i][j] && !(i + 1 == n && j + 1 == n) {
                        obstacles.extend(rect_poly(
                            p.x + cell - h,
                            p.y - h,
                            p.x + cell + h,
                            p.y + cell + h,
                        ));
                    }
                    if north[i][j] {
                        obstacles.extend(rect_poly(
                            p.x - h,
                            p.y + cell - h,
                            p.x + cell + h,
                            p.y + cell + h,
                        ));
                    }
                }
            }
            // South and west outer walls, the entrance at the bottom-left cell.
            obstacles.extend(rect_poly(
                2.0 + cell - h,
                2.0 - h,
                2.0 + n as f64 * cell + h,
                2.0 + h,
            ));
            obstacles.extend(rect_poly(
                2.0 - h,
                2.0 - h,
                2.0 + h,
                2.0 + n as f64 * cell + h,
            ));
            start = at(0, 0) + v(cell / 2.0, -1.2);
            goal = at(n - 1, n - 1) + v(cell / 2.0, cell / 2.0);
        }
        SceneKind::Spiral => {
            let pitch = rng.gen_range(1.6..2.4);
            // A square spiral inward: three full legs, then pairs of legs
            // each shorter by the pitch.
            let mut pts = vec![v(1.5, size - 1.5)];
            let (mut q, mut d) = (pts[0], v(0.0, -1.0));
            let mut legs = vec![size - 3.0, size - 3.0, size - 3.0];
            let mut l = size - 3.0 - pitch;
            while l > pitch {
                legs.push(l);
                legs.push(l);
                l -= pitch;
            }
            for leg in legs {
                q += d * leg;
                pts.push(q);
                d = d.perp();
            }
            obstacles.extend(thicken(&pts, 0.3));
            let c = v(size / 2.0, size / 2.0);
            if rng.gen_bool(0.5) {
                start = v(0.6, size - 0.6);
                goal = c + v(rng.gen_range(-0.3..0.3), rng.gen_range(-0.3..0.3));
            } else {
                start = c;
                goal = v(size - 0.6, 0.6);
            }
        }
    }
    Scene {
        kind,
        size,
        obstacles,
        start,
        goal,
    }
}

/// The arena rectangle of a scene.
pub fn arena(scene: &Scene) -> Rect {
    Rect::from_corners(Vec2::ZERO, v(scene.size, scene.size))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_generates_valid_obstacles_deterministically() {
        for kind in SceneKind::ALL {
            for seed in 0..5 {
                let a = generate(kind, 30, seed);
                let b = generate(kind, 30, seed);
                assert!(
                    !a.obstacles.is_empty(),
                    "{kind:?} seed {seed}: no obstacles"
                );
                assert_eq!(a.obstacles, b.obstacles);
                assert_eq!((a.start, a.goal), (b.start, b.goal));
            }
        }
    }
}
