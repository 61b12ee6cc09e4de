//! What the scene classes share: a generated scene written as scenario TOML
//! (so every scene goes through the same validation as a file, and its text
//! can be saved and read back), the clearance promised at the start and the
//! goal, and the check that the true world — known and unmapped obstacles —
//! leaves the robot a way through.

use fuzzynav_geom::{ShapeQuery, Vec2};
use fuzzynav_world::Scenario;

use super::scene::Piece;

/// The Tag robot's enclosing radius, metres: the default footprint's
/// (0.30 × 0.26 m) reach from its centre. The scenes are generated for
/// the default robot; a test checks this against the scenario's value.
pub const ROBOT_RADIUS: f64 = 0.198_494_332_412_792_07;

/// Least clearance of every generated scene's start and goal from every
/// obstacle (known, unmapped, and moving ones at any time) and from the
/// walls, metres: the robot radius plus 5 cm. The classes' generators keep
/// more where they can (a known obstacle must also clear the planner's
/// grown outline, radius + margin).
pub const CLEARANCE: f64 = ROBOT_RADIUS + 0.05;

/// Cell of the grid the passability check searches, metres.
const PASS_CELL: f64 = 0.05;

/// A moving obstacle of a generated scene: a disc pacing between its place
/// at t = 0 and `to`, back and forth.
#[derive(Clone)]
pub(super) struct Mover {
    /// Centre at t = 0.
    pub c: [f64; 2],
    /// Radius, metres.
    pub r: f64,
    /// The other end of its beat.
    pub to: [f64; 2],
    /// Speed, m/s.
    pub speed: f64,
}

/// A generated scene before it is written as TOML.
pub(super) struct Spec {
    /// Class name (for the scene's name and description).
    pub class: &'static str,
    /// Scene seed.
    pub seed: u64,
    /// Arena width and height, metres.
    pub size: [f64; 2],
    /// Start position.
    pub start: [f64; 2],
    /// Start heading, degrees.
    pub heading_deg: f64,
    /// Goal.
    pub goal: [f64; 2],
    /// The planner's margin, metres.
    pub margin: f64,
    /// The planner's merge gap, metres (`None`: the default).
    pub merge_gap: Option<f64>,
    /// Obstacles on the planner's map.
    pub known: Vec<Piece>,
    /// Obstacles the map does not know.
    pub unmapped: Vec<Piece>,
    /// Moving obstacles.
    pub moving: Vec<Mover>,
    /// Track slip: mean fraction lost, its standard deviation per step,
    /// and the speed noise (the scenario's `[sim]` `slip`, `slip_noise`,
    /// `speed_noise`); `None` leaves the simulator noise-free in motion.
    pub slip: Option<[f64; 3]>,
}

impl Spec {
    /// An empty scene of `class` and `seed`.
    pub fn new(class: &'static str, seed: u64, size: [f64; 2]) -> Spec {
        Spec {
            class,
            seed,
            size,
            start: [0.0; 2],
            heading_deg: 0.0,
            goal: [0.0; 2],
            margin: 0.1,
            merge_gap: None,
            known: Vec::new(),
            unmapped: Vec::new(),
            moving: Vec::new(),
            slip: None,
        }
    }

    /// The robot's growth in the planner's configuration space.
    pub fn growth(&self) -> f64 {
        ROBOT_RADIUS + self.margin
    }

    /// The scenario file's text.
    pub fn toml(&self) -> String {
        let (seed, class) = (self.seed, self.class);
        // TOML integers are i64 (see scene.rs).
        let sim_seed = seed & i64::MAX as u64;
        let [w, h] = self.size;
        let mut t = format!(
            "name = \"campaign-{class}-{seed}\"\n\
             description = \"Campaign scene of class {class}, seed {seed} (fuzzynav run --campaign-seed {seed} --class {class})\"\n\
             seed = {sim_seed}\n\
             goal = [{:.3}, {:.3}]\n\n\
             [arena]\nwidth = {w:.3}\nheight = {h:.3}\n\n\
             [robot]\nstart = {{ x = {:.3}, y = {:.3}, heading = {:.1} }}\n\n\
             [planner]\nname = \"visibility\"\nmargin = {}\n",
            self.goal[0], self.goal[1], self.start[0], self.start[1], self.heading_deg, self.margin
        );
        if let Some(g) = self.merge_gap {
            t += &format!("merge_gap = {g}\n");
        }
        if let Some([slip, noise, speed]) = self.slip {
            t += &format!("\n[sim]\nslip = {slip}\nslip_noise = {noise}\nspeed_noise = {speed}\n");
        }
        for (i, k) in self.known.iter().enumerate() {
            t += &format!("\n[[known]]\nid = \"k{i}\"\n{}\n", k.toml());
        }
        for (i, u) in self.unmapped.iter().enumerate() {
            t += &format!("\n[[unmapped]]\nid = \"u{i}\"\n{}\n", u.toml());
        }
        for (i, m) in self.moving.iter().enumerate() {
            t += &format!(
                "\n[[moving]]\nid = \"m{i}\"\ncircle = {{ center = [{:.3}, {:.3}], radius = {:.3} }}\n\
                 waypoints = [[{:.3}, {:.3}]]\nspeed = {:.4}\nrepeat = \"reverse\"\n",
                m.c[0], m.c[1], m.r, m.to[0], m.to[1], m.speed
            );
        }
        t
    }

    /// The scenario, if it is valid.
    pub fn scenario(&self) -> Option<Scenario> {
        let source = format!("campaign {} scene {}", self.class, self.seed);
        Scenario::from_toml_str(&self.toml(), &source).ok()
    }

    /// Clearance of `p` from the walls and every static obstacle so far.
    pub fn clearance_of(&self, p: [f64; 2]) -> f64 {
        let [w, h] = self.size;
        let q = Vec2::new(p[0], p[1]);
        let walls = p[0].min(p[1]).min(w - p[0]).min(h - p[1]);
        self.known
            .iter()
            .chain(&self.unmapped)
            .map(|o| o.shape().distance_to_point(q))
            .fold(walls, f64::min)
    }
}

/// The shortest path the known map gives from start to goal, if any (as
/// [`Mission`](crate::Mission) plans it before pushing it clear of the
/// obstacles), so scenes do not change with that post-processing.
pub(super) fn known_path(s: &Scenario) -> Option<Vec<Vec2>> {
    let space = crate::plan_space(s).ok()?;
    crate::setup::shortest_path(s, &space).ok()
}

/// Least clearance of `p` from the walls and every obstacle of `s` (moving
/// ones anywhere along their beat), metres.
pub fn scene_clearance(s: &Scenario, p: Vec2) -> f64 {
    let mut c = s.arena.distance_to_wall(p);
    for o in s.static_obstacles() {
        c = c.min(o.shape.distance_to_point(p));
    }
    for m in &s.moving {
        let r = m.shape.bounding_box().width() / 2.0;
        let from = m.shape.centroid();
        let mut way = vec![from];
        if let fuzzynav_world::Motion::Waypoints { points, .. } = &m.motion {
            way.extend_from_slice(points);
        }
        for w in way.windows(2) {
            let seg = fuzzynav_geom::Segment::new(w[0], w[1]);
            c = c.min(seg.distance_to_point(p) - r);
        }
        c = c.min(m.shape.distance_to_point(p));
    }
    c
}

/// Whether a disc of radius [`CLEARANCE`] (the robot plus 5 cm) can go from
/// the start to the goal of `s` without touching a wall, a known or an
/// unmapped obstacle: a search over a 5 cm grid of the arena. Moving
/// obstacles are left out (they pace back and forth, so they never close a
/// way for good). Scenes that fail it are never generated: the unmapped
/// obstacles may not block every way through.
pub fn passable(s: &Scenario) -> bool {
    way_through(
        [s.arena.width, s.arena.height],
        s.static_obstacles().map(|o| &o.shape),
        s.start().position(),
        s.goal(),
    )
}

/// [`passable`] for an arena of `size` holding `shapes`.
pub(super) fn way_through<'a>(
    size: [f64; 2],
    shapes: impl Iterator<Item = &'a fuzzynav_geom::Shape>,
    start: Vec2,
    goal: Vec2,
) -> bool {
    let [w, h] = size;
    let nx = (w / PASS_CELL).ceil() as usize;
    let ny = (h / PASS_CELL).ceil() as usize;
    if nx == 0 || ny == 0 || nx * ny > 4_000_000 {
        return false;
    }
    let centre =
        |i: usize, j: usize| Vec2::new((i as f64 + 0.5) * PASS_CELL, (j as f64 + 0.5) * PASS_CELL);
    let mut blocked = vec![false; nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            let c = centre(i, j);
            if c.x.min(c.y).min(w - c.x).min(h - c.y) < CLEARANCE {
                blocked[j * nx + i] = true;
            }
        }
    }
    let cell = |v: f64, n: usize| ((v / PASS_CELL).floor().max(0.0) as usize).min(n - 1);
    for shape in shapes {
        let bb = shape.bounding_box();
        let (i0, i1) = (
            cell(bb.min.x - CLEARANCE, nx),
            cell(bb.max.x + CLEARANCE, nx),
        );
        let (j0, j1) = (
            cell(bb.min.y - CLEARANCE, ny),
            cell(bb.max.y + CLEARANCE, ny),
        );
        for j in j0..=j1 {
            for i in i0..=i1 {
                let k = j * nx + i;
                if !blocked[k] && shape.distance_to_point(centre(i, j)) < CLEARANCE {
                    blocked[k] = true;
                }
            }
        }
    }
    let at = |p: Vec2| cell(p.y, ny) * nx + cell(p.x, nx);
    let (from, to) = (at(start), at(goal));
    // The start and goal cells' centres may lie a little closer to
    // something than the points themselves: they count as free (both
    // points are checked for clearance on their own).
    blocked[from] = false;
    blocked[to] = false;
    let mut seen = vec![false; nx * ny];
    let mut queue = std::collections::VecDeque::from([from]);
    seen[from] = true;
    while let Some(k) = queue.pop_front() {
        if k == to {
            return true;
        }
        let (i, j) = ((k % nx) as isize, (k / nx) as isize);
        for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let (a, b) = (i + di, j + dj);
            if a < 0 || b < 0 || a >= nx as isize || b >= ny as isize {
                continue;
            }
            let n = b as usize * nx + a as usize;
            if !seen[n] && !blocked[n] {
                seen[n] = true;
                queue.push_back(n);
            }
        }
    }
    false
}
