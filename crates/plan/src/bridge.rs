//! From the configuration space (and from scenarios or bare obstacle
//! lists through it) to the planners' [`PlanSpace`].
//!
//! The configuration space owns growing and merging; a [`PlanSpace`] is the
//! planners' flat copy of its grown outlines and free bounds, with the
//! chord and first-hit queries Warren's method needs. Both treat grown
//! obstacles as open sets, so a path one accepts the other accepts.

use crate::cspace::{CSpaceError, CSpaceSettings, ConfigSpace};
use crate::space::PlanSpace;
use fuzzynav_geom::{Polygon, Rect, Shape};
use fuzzynav_world::{Arena, CircleGrowth, Obstacle, Scenario};

impl PlanSpace {
    /// The planners' view of a configuration space: its grown (merged)
    /// outlines, labelled by their source obstacle ids, inside its free
    /// bounds.
    pub fn from_cspace(cs: &ConfigSpace) -> PlanSpace {
        let polys = cs.obstacles().iter().map(|o| o.polygon.clone()).collect();
        let labels = cs.obstacles().iter().map(|o| o.describe()).collect();
        let mut space = PlanSpace::new(polys, labels, cs.free_bounds());
        space.separated = cs.obstacles_apart();
        space.pockets = cs.obstacles().iter().map(|o| o.pockets.clone()).collect();
        space
    }
}

/// The configuration space of a scenario and its planning space.
pub fn space_from_scenario(s: &Scenario) -> Result<(ConfigSpace, PlanSpace), CSpaceError> {
    let cs = ConfigSpace::from_scenario(s)?;
    let ps = PlanSpace::from_cspace(&cs);
    Ok((cs, ps))
}

/// The configuration space of bare workspace polygons in a walled arena,
/// grown by `growth` (no margin) and merged where closer than `merge_gap`
/// (the thesis's construction; no adaptive margin).
pub fn space_from_obstacles(
    obstacles: &[Polygon],
    arena: Rect,
    growth: f64,
    merge_gap: f64,
) -> Result<(ConfigSpace, PlanSpace), CSpaceError> {
    let known: Vec<Obstacle> = obstacles
        .iter()
        .enumerate()
        .map(|(i, p)| Obstacle {
            id: format!("o{i}"),
            shape: Shape::Polygon(p.clone()),
        })
        .collect();
    let arena = Arena {
        width: arena.width(),
        height: arena.height(),
        walls: true,
    };
    let settings = CSpaceSettings {
        robot_radius: growth,
        margin: 0.0,
        merge_gap,
        chord_error: 0.005,
        circle_growth: CircleGrowth::Round,
        // Bare polygons grown by a given amount with no margin: the
        // thesis's construction, so `merge_gap` merges as it always did.
        adaptive: false,
    };
    let cs = ConfigSpace::new(&known, &arena, &settings)?;
    let ps = PlanSpace::from_cspace(&cs);
    Ok((cs, ps))
}
