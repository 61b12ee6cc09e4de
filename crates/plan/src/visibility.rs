//! Visibility-graph planner (Lozano-Pérez & Wesley; thesis ch. 3 §3.2): the
//! shortest path in the configuration space bends only at convex vertices of
//! the grown obstacles, so A* over those vertices finds it.
//!
//! Vertices are moved outward by a hair ([`VERTEX_OFFSET`]) so that the path
//! runs just outside the grown obstacles rather than along their boundary:
//! any collision checker, however it treats touching, accepts it, and the
//! length differs from the true optimum by less than a micrometre per bend.
//! The reduced graph (the default, and much faster) offers only edges a
//! shortest path can use: tangent at both ends and, where the obstacles are
//! known to be apart ([`PlanSpace::obstacles_separated`]), taut — bending
//! round the obstacle at a vertex, never away from it. `full_graph`
//! searches the full graph.
//!
//! Grown outlines are mostly arcs of many nearly collinear convex vertices
//! (a 50-obstacle scene has ~1,800), so vertices are grouped in short runs
//! along each outline and one cone test per run decides whether
//! any vertex of it can be tangent towards the vertex being expanded; whole
//! obstacles outside its tangent rays are skipped before that. Edges are
//! tested for collision only when the search pops them ([`crate::visgraph`]).
//! Nothing is kept between calls: each plan builds its vertex list from
//! the [`PlanSpace`]'s outlines.

use crate::budget::Budget;
use crate::error::PlanError;
use crate::planner::{PlanOptions, Planner};
use crate::space::PlanSpace;
use crate::visgraph::{shortest_path, VisibilityGraph};
use fuzzynav_geom::{orient, Vec2};
/// Outward offset of graph vertices from the grown obstacles, metres.
pub const VERTEX_OFFSET: f64 = 1e-7;

/// Visibility graph + A*.
#[derive(Clone, Debug)]
pub struct VisibilityPlanner {
    /// Test every edge instead of only the tangent (reduced) graph's.
    pub full_graph: bool,
    /// Budgets and post-processing (no shortcutting by default: the path is
    /// already the shortest).
    pub options: PlanOptions,
}

impl Default for VisibilityPlanner {
    fn default() -> Self {
        VisibilityPlanner {
            full_graph: false,
            options: PlanOptions {
                shortcut: false,
                ..PlanOptions::default()
            },
        }
    }
}

struct Graph<'s> {
    space: &'s PlanSpace,
    /// Whether to demand taut paths: only where obstacles are apart. Where
    /// two touch, a shortest path may pass their point of contact, which
    /// is no graph vertex, and the best path through graph vertices then
    /// need not be taut.
    taut: bool,
    positions: Vec<[f64; 2]>,
    /// For obstacle vertices: the vertex and the unit vectors towards its
    /// polygon neighbours (previous, next); NaN for start and goal.
    corner: Vec<[f64; 6]>,
    /// For obstacle vertices: the unit vector into the obstacle, halfway
    /// between its edges; NaN for start and goal.
    inward: Vec<Vec2>,
    /// Runs of consecutive convex vertices, each turning less than a
    /// quarter turn.
    chunks: Vec<Chunk>,
    /// Per obstacle: its chunk index range and bounding circle.
    groups: Vec<Group>,
}

/// A run of consecutive convex vertices of one outline whose edge
/// directions turn CCW from `a` (the first vertex's incoming edge) to `b`
/// (the last one's outgoing edge), less than a quarter turn in all.
///
/// A vertex is tangent towards a point only if the point lies on a line
/// through the vertex with a direction between its two edges'; for the
/// whole run those lines lie within `radius` of the double cone of
/// directions `a`…`b` placed at `center`. One test per run therefore
/// rules out most of an arc's vertices at once.
struct Chunk {
    range: (usize, usize),
    center: Vec2,
    radius: f64,
    a: Vec2,
    b: Vec2,
}

struct Group {
    chunks: (usize, usize),
    center: Vec2,
    radius: f64,
}

/// Distance from `c` to the cone of rays from the origin turning CCW from
/// unit direction `a` to unit direction `b` (less than a half turn).
#[inline]
fn cone_distance(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    if a.cross(c) >= 0.0 && c.cross(b) >= 0.0 {
        return 0.0;
    }
    let ray = |d: Vec2| {
        if c.dot(d) <= 0.0 {
            c.length_squared().sqrt()
        } else {
            d.cross(c).abs()
        }
    };
    ray(a).min(ray(b))
}

/// Where the successors of a vertex may lie, seen from it.
#[derive(Clone, Copy)]
enum Reach {
    /// Anywhere (start and goal).
    Anywhere,
    /// Near the lines through the corner `apex` with directions `a`…`b`
    /// (CCW) or their opposites: the tangent lines.
    Lines { apex: Vec2, a: Vec2, b: Vec2 },
    /// Near the rays from `apex` with directions `a`…`b` (CCW): the
    /// tangent directions a taut path can leave in.
    Rays { apex: Vec2, a: Vec2, b: Vec2 },
}

impl Reach {
    /// Whether a disc at `c` of radius `r` may hold a successor.
    #[inline]
    fn meets(&self, c: Vec2, r: f64) -> bool {
        match *self {
            Reach::Anywhere => true,
            Reach::Lines { apex, a, b } => {
                near_double_cone(a, b, c - apex, r * (1.0 + 1e-9) + 1e-9)
            }
            Reach::Rays { apex, a, b } => {
                let w = c - apex;
                let slack = VERTEX_OFFSET + 1e-8 * (1.0 + w.x.abs() + w.y.abs());
                cone_distance(a, b, w) <= r * (1.0 + 1e-9) + slack
            }
        }
    }
}

/// Whether a disc of radius `r` at `c` (relative to the apex) comes within
/// reach of the double cone of lines whose directions turn CCW from unit
/// `a` to unit `b` (less than a half turn). Outside it, the nearest point
/// is the foot of the perpendicular on one of the two boundary lines.
#[inline]
fn near_double_cone(a: Vec2, b: Vec2, c: Vec2, r: f64) -> bool {
    let (p, q) = (a.cross(c), c.cross(b));
    p * q >= 0.0 || p.abs().min(q.abs()) <= r
}

/// `v / |v|`, or `None` for a zero or non-finite vector (a plain square
/// root: coordinates here are metres, far from overflow).
#[inline]
fn unit(v: Vec2) -> Option<Vec2> {
    let l = v.length_squared().sqrt();
    (l > 0.0 && l.is_finite()).then(|| v * (1.0 / l))
}

impl VisibilityGraph for Graph<'_> {
    fn positions(&self) -> &[[f64; 2]] {
        &self.positions
    }

    #[inline]
    fn tangent_at(&self, at: usize, other: usize) -> bool {
        let [vx, vy, e1x, e1y, e2x, e2y] = self.corner[at];
        if vx.is_nan() {
            return true;
        }
        // A pruning filter, so plain floats with a little slack in favour
        // of keeping the edge (a wrong "keep" costs one segment test; only
        // a wrong "drop" could lengthen a path).
        let o = self.positions[other];
        let (dx, dy) = (o[0] - vx, o[1] - vy);
        let a = dx * e1y - dy * e1x;
        let b = dx * e2y - dy * e2x;
        // Unit edge vectors: the slack is relative to |d|² alone.
        a * b >= -1e-12 * (dx * dx + dy * dy)
    }

    /// Taut: a shortest path bends round the obstacle at `at`, turning
    /// towards its inside, or goes straight on; a bend away from it could
    /// be cut short. Again with slack in favour of keeping.
    #[inline]
    fn leaves(&self, from: Option<usize>, at: usize, to: usize) -> bool {
        if !self.tangent_at(at, to) {
            return false;
        }
        let m = self.inward[at];
        let Some(from) = from.filter(|_| self.taut && !m.x.is_nan()) else {
            return true;
        };
        let u = Vec2::from(self.positions[at]);
        let tin = u - Vec2::from(self.positions[from]);
        let tout = Vec2::from(self.positions[to]) - u;
        let s = tin.cross(tout);
        let (ni, no) = (tin.length_squared(), tout.length_squared());
        const EPS2: f64 = 1e-18;
        if s * s <= EPS2 * ni * no && tin.dot(tout) > 0.0 {
            return true;
        }
        let inside = |l: f64, n: f64| s * l >= 0.0 || l * l <= EPS2 * n;
        inside(tin.cross(m), ni) && inside(tout.cross(m), no)
    }

    fn candidates(
        &self,
        u: usize,
        from: Option<usize>,
        reduced: bool,
        _reach: f64,
        out: &mut Vec<(usize, usize)>,
    ) {
        out.push((0, 2));
        if !reduced {
            out.push((2, self.positions.len()));
            return;
        }
        let p = Vec2::from(self.positions[u]);
        let reach = self.reach(u, from.filter(|_| self.taut));
        // Offer only runs whose bounding circle comes within reach of u's
        // tangent lines (or taut rays), and that can be tangent towards u
        // themselves.
        for g in &self.groups {
            if !reach.meets(g.center, g.radius) {
                continue;
            }
            for ch in &self.chunks[g.chunks.0..g.chunks.1] {
                // Slack as generous as `tangent_at`'s, and then some.
                let w = p - ch.center;
                let r = ch.radius * (1.0 + 1e-9) + 1e-9 * (1.0 + w.x.abs() + w.y.abs());
                if near_double_cone(ch.a, ch.b, w, r) && reach.meets(ch.center, ch.radius) {
                    out.push(ch.range);
                }
            }
        }
    }

    fn visible(&self, a: usize, b: usize) -> bool {
        // The search only asks from vertices it has reached along free
        // segments (or the checked start), so `a` is free.
        self.space
            .is_segment_free_from_free(self.positions[a].into(), self.positions[b].into())
    }
}

impl Graph<'_> {
    /// Where successors of `u` reached from `from` may lie.
    fn reach(&self, u: usize, from: Option<usize>) -> Reach {
        let [vx, vy, e1x, e1y, e2x, e2y] = self.corner[u];
        if vx.is_nan() {
            return Reach::Anywhere;
        }
        // Tangent lines at u have directions from -e1 turning CCW to e2.
        let (ca, cb) = (Vec2::new(-e1x, -e1y), Vec2::new(e2x, e2y));
        let apex = Vec2::new(vx, vy);
        let lines = Reach::Lines { apex, a: ca, b: cb };
        let Some(t) =
            from.and_then(|f| unit(Vec2::from(self.positions[u]) - Vec2::from(self.positions[f])))
        else {
            return lines;
        };
        let side = t.cross(self.inward[u]);
        let apex = Vec2::from(self.positions[u]);
        // Arriving with the obstacle on the left (along ca…cb), a taut
        // path turns left: it leaves between its arrival direction and
        // cb. With the obstacle on the right, mirrored.
        let clamp = |t: Vec2, a: Vec2, b: Vec2| {
            if a.cross(t) < 0.0 {
                a
            } else if t.cross(b) < 0.0 {
                b
            } else {
                t
            }
        };
        if side > 1e-6 {
            Reach::Rays {
                apex,
                a: clamp(t, ca, cb),
                b: cb,
            }
        } else if side < -1e-6 {
            Reach::Rays {
                apex,
                a: -ca,
                b: clamp(t, -ca, -cb),
            }
        } else {
            lines
        }
    }
}

/// Longest run of vertices one [`Chunk`] holds.
const CHUNK_LEN: usize = 8;

/// A chunk being gathered.
struct Open {
    first: usize,
    last_vertex: usize,
    a: Vec2,
    b: Vec2,
    lo: Vec2,
    hi: Vec2,
}

impl Open {
    fn close(self, end: usize) -> Chunk {
        Chunk {
            range: (self.first, end),
            center: (self.lo + self.hi) * 0.5,
            radius: 0.5 * (self.hi - self.lo).length_squared().sqrt() + 2.0 * VERTEX_OFFSET,
            a: self.a,
            b: self.b,
        }
    }
}

impl VisibilityPlanner {
    fn graph<'s>(space: &'s PlanSpace, start: Vec2, goal: Vec2) -> Graph<'s> {
        let total = 2 + space.obstacles().iter().map(|p| p.len()).sum::<usize>();
        let mut positions = Vec::with_capacity(total);
        positions.extend([[start.x, start.y], [goal.x, goal.y]]);
        let mut corner = Vec::with_capacity(total);
        corner.extend([[f64::NAN; 6]; 2]);
        let mut inward = Vec::with_capacity(total);
        inward.extend([Vec2::new(f64::NAN, f64::NAN); 2]);
        let mut chunks = Vec::with_capacity(total / 4);
        let mut groups = Vec::with_capacity(space.obstacles().len());
        // Unit direction of each edge of the outline at hand.
        let mut dirs: Vec<Option<Vec2>> = Vec::new();
        for poly in space.obstacles() {
            let first_chunk = chunks.len();
            let v = poly.vertices();
            let n = v.len();
            dirs.clear();
            dirs.extend((0..n).map(|i| unit(v[if i + 1 == n { 0 } else { i + 1 }] - v[i])));
            let mut open: Option<Open> = None;
            for i in 0..n {
                let h = if i == 0 { n - 1 } else { i - 1 };
                let (p, c, q) = (v[h], v[i], v[if i + 1 == n { 0 } else { i + 1 }]);
                let (Some(d1), Some(d2)) = (dirs[h], dirs[i]) else {
                    continue;
                };
                // Convex vertex of a CCW polygon: a left turn (the exact
                // predicate only when the float turn is too small to trust).
                let turn = d1.cross(d2);
                if turn <= 1e-12 && (turn < -1e-12 || orient(p, c, q) <= 0.0) {
                    continue;
                }
                // perp() of a CCW edge points inward (left).
                let Some(inside) = unit(d1.perp() + d2.perp()) else {
                    continue;
                };
                let at = c - inside * VERTEX_OFFSET;
                // A vertex inside another obstacle is harmless (no segment
                // from it is free), so only the cheap bounds test here.
                if !space.in_bounds(at) {
                    continue;
                }
                let k = positions.len();
                positions.push([at.x, at.y]);
                corner.push([c.x, c.y, -d1.x, -d1.y, d2.x, d2.y]);
                inward.push(inside);
                // Extend the open run while it stays consecutive, short,
                // and within a quarter turn of its first edge.
                match &mut open {
                    Some(o)
                        if o.last_vertex + 1 == i
                            && k - o.first < CHUNK_LEN
                            && o.a.cross(d2) > 0.0
                            && o.a.dot(d2) > 0.0 =>
                    {
                        o.last_vertex = i;
                        o.b = d2;
                        o.lo = o.lo.min(c);
                        o.hi = o.hi.max(c);
                    }
                    _ => {
                        if let Some(o) = open.take() {
                            chunks.push(o.close(k));
                        }
                        open = Some(Open {
                            first: k,
                            last_vertex: i,
                            a: d1,
                            b: d2,
                            lo: c,
                            hi: c,
                        });
                    }
                }
            }
            if let Some(o) = open.take() {
                chunks.push(o.close(positions.len()));
            }
            let bb = poly.bounding_box();
            groups.push(Group {
                chunks: (first_chunk, chunks.len()),
                center: bb.center(),
                radius: 0.5 * (bb.width().hypot(bb.height())) + 2.0 * VERTEX_OFFSET,
            });
        }
        Graph {
            space,
            taut: space.obstacles_separated(),
            positions,
            corner,
            inward,
            chunks,
            groups,
        }
    }
}

impl Planner for VisibilityPlanner {
    fn name(&self) -> &'static str {
        "visibility"
    }

    fn options(&self) -> &PlanOptions {
        &self.options
    }

    fn search(
        &self,
        space: &PlanSpace,
        start: Vec2,
        goal: Vec2,
        budget: &Budget,
    ) -> Result<Vec<Vec2>, PlanError> {
        let g = Self::graph(space, start, goal);
        let n = g.positions.len();
        match shortest_path(&g, 0, 1, !self.full_graph, f64::INFINITY, budget) {
            Ok(Some((idx, _))) => Ok(idx.iter().map(|&i| Vec2::from(g.positions[i])).collect()),
            Ok(None) => Err(PlanError::NoPath {
                planner: self.name(),
                proof: format!(
                    "A* exhausted every vertex reachable in the {} visibility graph ({} vertices)",
                    if self.full_graph { "full" } else { "tangent" },
                    n
                ),
            }),
            Err(source) => Err(PlanError::Budget {
                planner: self.name(),
                source,
            }),
        }
    }
}
