//! Adaptive margins: how much of the safety margin each obstacle (and
//! each arena wall) keeps, so that no passage the robot fits through is
//! closed and no start or way-point with the robot's clearance ends up
//! inside a grown obstacle. See the module docs of [`super`] for the rule
//! and why it keeps every passage open.

use super::CSpaceSettings;
use fuzzynav_geom::grow::effective_chord_error;
use fuzzynav_geom::{Polygon, Rect, Shape, ShapeQuery, Vec2};
use fuzzynav_world::{Arena, Obstacle};

/// The finest chord error an obstacle is grown with near a tight passage
/// (a circle of radius 0.25 m then has about 350 sides).
const FINEST_CHORD: f64 = 1e-5;

/// Two grown outlines whose bound on their separation is below this are
/// checked exactly, and merged when they touch.
pub(super) const TOUCH: f64 = 1e-7;

/// What every obstacle and wall keeps of the margin.
#[derive(Debug, Clone)]
pub(super) struct Margins {
    /// Margin of each known obstacle, metres (0 … margin).
    pub obstacle: Vec<f64>,
    /// Chord error each known obstacle is grown with (≤ the setting).
    pub chord: Vec<f64>,
    /// Margin of each wall: south, east, north, west.
    pub walls: [f64; 4],
    /// Pairs of obstacles the robot cannot pass between (their bare
    /// growths overlap or touch): they are merged.
    pub blocked: Vec<(usize, usize)>,
    /// Pairs whose grown outlines might touch (the bound on their
    /// separation is below [`TOUCH`]): checked exactly after growing.
    pub close: Vec<(usize, usize)>,
}

/// The margin both sides of a passage keep when the spare room (its width
/// less the robot's diameter, less the outlines' chord errors) is `spare`:
/// the free band left between the grown outlines is at least the merge gap
/// and at least half the spare room; the margin gives way first, and is
/// zero where not even the merge gap is left.
pub(super) fn give_way(spare: f64, margin: f64, gap: f64) -> f64 {
    if spare <= 0.0 {
        return 0.0;
    }
    let band = (spare / 2.0).max(gap.min(spare));
    ((spare - band) / 2.0).clamp(0.0, margin)
}

/// The spare room above which [`give_way`] keeps the full margin.
fn full_margin_above(margin: f64, gap: f64) -> f64 {
    (2.0 * margin + gap).max(4.0 * margin)
}

/// Distance between two obstacles (0 when they overlap).
fn shape_distance(a: &Shape, b: &Shape, chord: f64) -> f64 {
    match (a, b) {
        (Shape::Circle(p), Shape::Circle(q)) => {
            (p.center.distance(q.center) - p.radius - q.radius).max(0.0)
        }
        (Shape::Circle(c), other) | (other, Shape::Circle(c)) => {
            (other.distance_to_point(c.center) - c.radius).max(0.0)
        }
        _ => super::build::polygon_distance(&polygon_of(a, chord), &polygon_of(b, chord)),
    }
}

fn polygon_of(s: &Shape, chord: f64) -> Polygon {
    s.to_polygon(chord)
}

/// Distance from each side of the arena (south, east, north, west) to a
/// box inside it (negative when the box pokes through that side).
fn wall_distances(arena: &Rect, b: &Rect) -> [f64; 4] {
    [
        b.min.y - arena.min.y,
        arena.max.x - b.max.x,
        arena.max.y - b.max.y,
        b.min.x - arena.min.x,
    ]
}

/// Work out the margins (see [`Margins`]) of `known` in `arena`, keeping
/// `free_points` (start, way-points) free where they have the robot's
/// clearance.
pub(super) fn adaptive(
    known: &[Obstacle],
    arena: &Arena,
    s: &CSpaceSettings,
    free_points: &[Vec2],
) -> Margins {
    let n = known.len();
    let (r, m, gap, ce) = (s.robot_radius, s.margin, s.merge_gap, s.chord_error);
    let full = full_margin_above(m, gap);
    let boxes: Vec<Rect> = known.iter().map(|o| o.shape.bounding_box()).collect();
    let bounds = arena.bounds();
    // Chord error bound after growing by at most r + m (the clipper's
    // finest arc step sets a floor).
    let bulge = |chord: f64| effective_chord_error(r + m, chord);

    // Neighbours whose raw gap is small enough to matter: sweep along x.
    let reach = 2.0 * r + full + 2.0 * ce + 1e-9;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| boxes[a].min.x.total_cmp(&boxes[b].min.x));
    let mut pairs: Vec<(usize, usize, f64)> = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j].min.x > boxes[i].max.x + reach {
                break;
            }
            if boxes[j].min.y > boxes[i].max.y + reach || boxes[i].min.y > boxes[j].max.y + reach {
                continue;
            }
            let g = shape_distance(&known[i].shape, &known[j].shape, ce);
            if g < reach {
                pairs.push((i.min(j), i.max(j), g - 2.0 * r));
            }
        }
    }
    // Start, way-points: (obstacle, spare room beyond the robot radius).
    let site_reach = r + 2.0 * m + ce + 1e-9;
    let mut sites: Vec<(usize, f64)> = Vec::new();
    for &q in free_points.iter().filter(|q| q.is_finite()) {
        for i in 0..n {
            if boxes[i].distance_to_point(q) >= site_reach {
                continue;
            }
            let g = known[i].shape.distance_to_point(q);
            if g >= r && g < site_reach {
                sites.push((i, g - r));
            }
        }
    }

    // First the chord errors: finer near tight passages, so the polygons'
    // corners do not eat the room (at most an eighth of the spare room
    // for a passage, a quarter for a free point).
    let mut chord = vec![ce; n];
    for &(i, j, spare) in &pairs {
        if spare > 0.0 && spare < full + 2.0 * ce {
            let c = (spare / 8.0).clamp(FINEST_CHORD, ce);
            chord[i] = chord[i].min(c);
            chord[j] = chord[j].min(c);
        }
    }
    for &(i, spare) in &sites {
        chord[i] = chord[i].min((spare / 4.0).clamp(FINEST_CHORD, ce));
    }
    let mut walls_near: Vec<(usize, usize, f64)> = Vec::new(); // (obstacle, wall, spare)
    if arena.walls {
        for i in 0..n {
            for (w, g) in wall_distances(&bounds, &boxes[i]).into_iter().enumerate() {
                if g < reach {
                    let spare = g - 2.0 * r;
                    walls_near.push((i, w, spare));
                    if spare > 0.0 && spare < full + ce {
                        chord[i] = chord[i].min((spare / 8.0).clamp(FINEST_CHORD, ce));
                    }
                }
            }
        }
    }

    // Then the margins.
    let mut margin = vec![m; n];
    let mut walls = [m; 4];
    let mut blocked = Vec::new();
    let mut close = Vec::new();
    for &(i, j, spare) in &pairs {
        if spare <= 0.0 {
            blocked.push((i, j));
            continue;
        }
        let room = spare - bulge(chord[i]) - bulge(chord[j]);
        if room <= TOUCH {
            // Within the outlines' chord errors of the robot's width: the
            // passage cannot be kept open, so the margins need not give
            // way (the exact check below merges the pair if it touches).
            continue;
        }
        let g = give_way(room, m, gap);
        margin[i] = margin[i].min(g);
        margin[j] = margin[j].min(g);
    }
    for &(i, spare) in &sites {
        let room = spare - bulge(chord[i]);
        margin[i] = margin[i].min((room / 2.0).clamp(0.0, m));
    }
    for &(i, w, spare) in &walls_near {
        if spare <= 0.0 {
            continue;
        }
        let room = spare - bulge(chord[i]);
        if room <= TOUCH {
            continue;
        }
        let g = give_way(room, m, gap);
        margin[i] = margin[i].min(g);
        walls[w] = walls[w].min(g);
    }
    if arena.walls {
        // Walls facing each other in a narrow arena, and free points near walls.
        let across = [bounds.height(), bounds.width()];
        for (w, width) in [
            (0, across[0]),
            (1, across[1]),
            (2, across[0]),
            (3, across[1]),
        ] {
            let spare = width - 2.0 * r;
            if spare > 0.0 {
                walls[w] = walls[w].min(give_way(spare, m, gap));
            }
        }
        for &q in free_points.iter().filter(|q| q.is_finite()) {
            let d = [
                q.y - bounds.min.y,
                bounds.max.x - q.x,
                bounds.max.y - q.y,
                q.x - bounds.min.x,
            ];
            for (w, g) in d.into_iter().enumerate() {
                if g >= r {
                    walls[w] = walls[w].min(((g - r) / 2.0).clamp(0.0, m));
                }
            }
        }
    }
    // Pairs left so tight that their outlines might touch: check exactly.
    for &(i, j, spare) in &pairs {
        if spare > 0.0 && spare - margin[i] - margin[j] - bulge(chord[i]) - bulge(chord[j]) <= TOUCH
        {
            close.push((i, j));
        }
    }
    Margins {
        obstacle: margin,
        chord,
        walls,
        blocked,
        close,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_margin_gives_way_first_and_keeps_a_band() {
        let (m, gap) = (0.05, 0.1);
        // Room for full margins and the gap.
        assert_eq!(give_way(0.3, m, gap), m);
        assert_eq!(give_way(0.2, m, gap), m);
        // Less: the band stays at the merge gap, the margins share the rest.
        assert!((give_way(0.15, m, gap) - 0.025).abs() < 1e-12);
        // Not even the gap: no margin, all the room stays free.
        assert_eq!(give_way(0.08, m, gap), 0.0);
        assert_eq!(give_way(-0.1, m, gap), 0.0);
        // Without a merge gap the band is half the spare room.
        assert!((give_way(0.08, m, 0.0) - 0.02).abs() < 1e-12);
        // Continuous and never more than a quarter of the room.
        let mut last = 0.0;
        for k in 0..=400 {
            let spare = k as f64 * 0.001;
            for g in [0.0, 0.02, 0.1, 0.3] {
                let v = give_way(spare, m, g);
                assert!(v <= spare / 4.0 + 1e-15 && v <= m);
                assert!(spare - 2.0 * v >= (spare / 2.0).min(g.max(spare / 2.0)) - 1e-12);
            }
            let v = give_way(spare, m, gap);
            assert!(v >= last && v - last < 0.001);
            last = v;
        }
    }
}
