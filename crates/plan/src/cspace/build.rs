//! Growing and merging the known obstacles (thesis ch. 3 §3.2, ch. 5 §3).

use super::{CSpaceError, CSpaceSettings, GrownObstacle};
use fuzzynav_geom::{grow, Circle, Polygon, Shape, ShapeQuery};
use fuzzynav_world::{CircleGrowth, Obstacle};

/// Grow one obstacle by `d` with chord error `chord` (the circle growth
/// from the settings).
pub(super) fn grow_one(
    o: &Obstacle,
    d: f64,
    chord: f64,
    s: &CSpaceSettings,
) -> Result<Vec<Polygon>, CSpaceError> {
    let err = |source| CSpaceError::Geometry {
        id: o.id.clone(),
        source,
    };
    let grown = match &o.shape {
        Shape::Circle(c) => match s.circle_growth {
            CircleGrowth::Round => {
                let big = Circle::new(c.center, c.radius + d).map_err(err)?;
                vec![big.to_polygon(chord)]
            }
            CircleGrowth::EightPoint => vec![c.eight_point_extent(d).map_err(err)?],
        },
        other => grow::offset(&other.to_polygon(chord), d, chord).map_err(err)?,
    };
    if grown.is_empty() {
        // An obstacle must never drop out of the map unnoticed.
        return Err(CSpaceError::Vanished { id: o.id.clone() });
    }
    Ok(grown)
}

/// Smallest distance between two polygons (0 when they overlap).
pub(super) fn polygon_distance(a: &Polygon, b: &Polygon) -> f64 {
    if a.contains_point(b.vertices()[0]) || b.contains_point(a.vertices()[0]) {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for ea in a.edges() {
        for eb in b.edges() {
            if ea
                .bounding_box()
                .expanded(best)
                .intersects(&eb.bounding_box())
            {
                best = best.min(ea.distance_to_segment(&eb));
                if best == 0.0 {
                    return 0.0;
                }
            }
        }
    }
    best
}

/// What the pieces `g` of a merge group share out: their outlines, their
/// source ids (sorted, once each) and the smallest growth among them.
fn merged_parts(pieces: &[GrownObstacle], g: &[usize]) -> (Vec<Polygon>, Vec<String>, f64) {
    let polys = g.iter().map(|&k| pieces[k].polygon.clone()).collect();
    let mut sources: Vec<String> = g
        .iter()
        .flat_map(|&k| pieces[k].sources.iter().cloned())
        .collect();
    sources.sort();
    sources.dedup();
    let growth = g
        .iter()
        .map(|&k| pieces[k].growth)
        .fold(f64::INFINITY, f64::min);
    (polys, sources, growth)
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Merge grown obstacles closer than `merge_gap` (or overlapping) into
/// one, repeating until no two are that close. Each result remembers the
/// ids of the source obstacles it came from.
pub(super) fn merge(
    mut pieces: Vec<GrownObstacle>,
    s: &CSpaceSettings,
) -> Result<Vec<GrownObstacle>, CSpaceError> {
    let gap = s.merge_gap;
    for _round in 0..pieces.len().max(1) {
        let n = pieces.len();
        let boxes: Vec<_> = pieces.iter().map(|p| p.polygon.bounding_box()).collect();
        let mut parent: Vec<usize> = (0..n).collect();
        let mut any = false;
        for i in 0..n {
            for j in (i + 1)..n {
                if !boxes[i].expanded(gap).intersects(&boxes[j]) {
                    continue;
                }
                if find(&mut parent, i) == find(&mut parent, j) {
                    continue;
                }
                if polygon_distance(&pieces[i].polygon, &pieces[j].polygon) <= gap {
                    let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                    parent[rj] = ri;
                    any = true;
                }
            }
        }
        if !any {
            break;
        }
        let mut groups: Vec<Vec<usize>> = vec![Vec::new(); n];
        for i in 0..n {
            let r = find(&mut parent, i);
            groups[r].push(i);
        }
        let mut next = Vec::with_capacity(n);
        for g in groups.into_iter().filter(|g| !g.is_empty()) {
            if g.len() == 1 {
                next.push(pieces[g[0]].clone());
                continue;
            }
            let (polys, sources, growth) = merged_parts(&pieces, &g);
            let merged = grow::closing(&polys, gap, s.chord_error).map_err(|source| {
                CSpaceError::Geometry {
                    id: super::short_list(&sources),
                    source,
                }
            })?;
            if merged.len() == 1 {
                next.push(GrownObstacle {
                    polygon: merged.into_iter().next().expect("one"),
                    sources,
                    growth,
                    pockets: Vec::new(),
                });
            } else {
                // Numerically not joined: keep the parts, each with the
                // sources whose outline it holds.
                let owners = owners(&merged, &pieces, &g);
                for (j, m) in merged.into_iter().enumerate() {
                    let own = sources_of(&owners, j, &pieces, &g);
                    next.push(GrownObstacle {
                        polygon: m,
                        sources: if own.is_empty() { sources.clone() } else { own },
                        growth,
                        pockets: Vec::new(),
                    });
                }
            }
        }
        if next.len() == n {
            pieces = next;
            break;
        }
        pieces = next;
    }
    Ok(pieces)
}

/// Merge the grown obstacles of the adaptive construction: the groups of
/// obstacles the robot cannot pass between (`blocked` pairs of obstacle
/// indices, plus `close` pairs whose outlines touch) become the union of
/// their outlines — no closing, so no gap between two members that the
/// robot fits through is filled. `pieces[k]` belongs to obstacle `owner[k]`.
/// Also says whether the results are known to be apart (no two touch).
pub(super) fn merge_touching(
    pieces: Vec<GrownObstacle>,
    owner: &[usize],
    obstacles: usize,
    blocked: &[(usize, usize)],
    close: &[(usize, usize)],
) -> Result<(Vec<GrownObstacle>, bool), CSpaceError> {
    let mut apart = true;
    let mut parent: Vec<usize> = (0..obstacles).collect();
    let join = |parent: &mut Vec<usize>, a: usize, b: usize| {
        let (ra, rb) = (find(parent, a), find(parent, b));
        if ra != rb {
            parent[rb.max(ra)] = ra.min(rb);
        }
    };
    for &(i, j) in blocked {
        join(&mut parent, i, j);
    }
    let mut by_obstacle: Vec<Vec<usize>> = vec![Vec::new(); obstacles];
    for (k, &o) in owner.iter().enumerate() {
        by_obstacle[o].push(k);
    }
    for &(i, j) in close {
        if find(&mut parent, i) == find(&mut parent, j) {
            continue;
        }
        let touch = by_obstacle[i].iter().any(|&a| {
            by_obstacle[j].iter().any(|&b| {
                polygon_distance(&pieces[a].polygon, &pieces[b].polygon) <= super::margin::TOUCH
            })
        });
        if touch {
            join(&mut parent, i, j);
        }
    }
    // Pieces of one obstacle stay together.
    let mut groups: Vec<Vec<usize>> = vec![Vec::new(); obstacles];
    for (k, &o) in owner.iter().enumerate() {
        let root = find(&mut parent, o);
        groups[root].push(k);
    }
    let mut out = Vec::with_capacity(pieces.len());
    for g in groups.into_iter().filter(|g| !g.is_empty()) {
        if g.len() == 1 {
            out.push(pieces[g[0]].clone());
            continue;
        }
        let (polys, sources, growth) = merged_parts(&pieces, &g);
        let merged = grow::union_with_holes(&polys).map_err(|source| CSpaceError::Geometry {
            id: super::short_list(&sources),
            source,
        })?;
        if merged.len() == 1 {
            let (polygon, pockets) = merged.into_iter().next().expect("one");
            out.push(GrownObstacle {
                polygon,
                sources,
                growth,
                pockets,
            });
        } else {
            // Numerically not joined (outlines meeting at a point): keep
            // the parts, each with the sources whose outline it holds.
            apart = false;
            let parts: Vec<Polygon> = merged.iter().map(|(m, _)| m.clone()).collect();
            let owners = owners(&parts, &pieces, &g);
            for (j, (m, pockets)) in merged.into_iter().enumerate() {
                let own = sources_of(&owners, j, &pieces, &g);
                out.push(GrownObstacle {
                    polygon: m,
                    sources: if own.is_empty() { sources.clone() } else { own },
                    growth,
                    pockets,
                });
            }
        }
    }
    Ok((out, apart))
}

/// For each piece of `g`, the index of the part of `parts` that holds it:
/// the one containing most of its vertices, else the one nearest its first
/// vertex — so every known obstacle stays listed as a source of some part
/// (a piece whose first vertex sat exactly on a part's outline used to be
/// listed nowhere).
fn owners(parts: &[Polygon], pieces: &[GrownObstacle], g: &[usize]) -> Vec<usize> {
    g.iter()
        .map(|&k| {
            let v = pieces[k].polygon.vertices();
            let inside = |m: &Polygon| v.iter().filter(|p| m.contains_point(**p)).count();
            let nearest = |m: &Polygon| {
                m.vertices()
                    .iter()
                    .map(|q| q.distance(v[0]))
                    .fold(f64::INFINITY, f64::min)
            };
            (0..parts.len())
                .max_by(|&a, &b| {
                    inside(&parts[a])
                        .cmp(&inside(&parts[b]))
                        .then(nearest(&parts[b]).total_cmp(&nearest(&parts[a])))
                })
                .unwrap_or(0)
        })
        .collect()
}

/// The sources of the pieces of `g` that [`owners`] gave to part `j`.
fn sources_of(owners: &[usize], j: usize, pieces: &[GrownObstacle], g: &[usize]) -> Vec<String> {
    g.iter()
        .zip(owners)
        .filter(|(_, &o)| o == j)
        .flat_map(|(&k, _)| pieces[k].sources.iter().cloned())
        .collect()
}
