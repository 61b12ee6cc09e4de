//! Scene classes: the kinds of random scene a campaign can draw, each a
//! generator with its own seed stream (scene `seed` of a class is a pure
//! function of the class and the seed).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// A kind of random campaign scene.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum SceneClass {
    /// The original campaign room (the default, unchanged bit for bit): a
    /// room with known boxes and cylinders, start on the west side heading
    /// east, goal 1 m in front of the east wall, 1–2 unmapped obstacles on
    /// the planned path with a 1 m passage round each.
    #[default]
    Rooms,
    /// Open rooms with the start (any heading) and the goal anywhere, a few
    /// known and unmapped obstacles.
    Open,
    /// Corridors 0.6–3 m wide with right-angle bends, the walls known
    /// obstacles, the goal at the far end; an unmapped obstacle in some of
    /// the wide ones.
    Corridors,
    /// L- and U-shaped known obstacles (made of rectangles) between the
    /// start and the goal.
    Shapes,
    /// 10–60 small unmapped obstacles in a room whose map is empty.
    Clutter,
    /// Moving obstacles whose beats cross the planned path at about the
    /// time the robot passes.
    Moving,
    /// BARN-like fields of unmapped cylinders on a grid (our own
    /// cellular-automaton fields, not BARN's worlds).
    Barn,
    /// Long missions where dead-reckoning drift matters: a corridor with
    /// many bends, 40–80 m of path, 2–4 unmapped obstacles to detour
    /// round, track slip and speed noise on (issue 18, map matching).
    Long,
}

/// A class name that is not one of [`SceneClass::ALL`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownClass {
    /// The name given.
    pub name: String,
    /// Whether `all` would have been taken too ([`SceneClass::parse_list`]).
    pub all_allowed: bool,
}

impl fmt::Display for UnknownClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown scene class `{}` (the classes are {}{})",
            self.name,
            SceneClass::ALL.map(SceneClass::name).join(", "),
            if self.all_allowed { "; or `all`" } else { "" }
        )
    }
}

impl std::error::Error for UnknownClass {}

impl SceneClass {
    /// Every class, the default first.
    pub const ALL: [SceneClass; 8] = [
        SceneClass::Rooms,
        SceneClass::Open,
        SceneClass::Corridors,
        SceneClass::Shapes,
        SceneClass::Clutter,
        SceneClass::Moving,
        SceneClass::Barn,
        SceneClass::Long,
    ];

    /// The class's name, as `--class` takes it.
    pub fn name(self) -> &'static str {
        match self {
            SceneClass::Rooms => "rooms",
            SceneClass::Open => "open",
            SceneClass::Corridors => "corridors",
            SceneClass::Shapes => "shapes",
            SceneClass::Clutter => "clutter",
            SceneClass::Moving => "moving",
            SceneClass::Barn => "barn",
            SceneClass::Long => "long",
        }
    }

    /// Whether the class's scenes run with re-planning
    /// ([`crate::MissionOptions::replan`]): those with nothing of their
    /// obstacles on the map (`clutter`, `barn`), where the robot plans on
    /// the bare arena and only its sonar local map can show the way round
    /// — as `bench barn --map unknown` runs. Measured (docs/replanning.md):
    /// on seeds 1 and 1001 it lifts `clutter` from 51 % to 62 % and `barn`
    /// from 32 % to 47 % reached; in the classes with a map it does not
    /// help (the rooms campaign: +0.2 and 0 points).
    pub fn replans(self) -> bool {
        matches!(self, SceneClass::Clutter | SceneClass::Barn)
    }

    /// Whether this is the default class (`rooms`); results of the default
    /// class leave the class out of their JSON, so they read as before
    /// classes existed.
    pub fn is_default(&self) -> bool {
        *self == SceneClass::Rooms
    }

    /// The classes a `--class` argument names: one class, a comma-separated
    /// list, or `all`.
    pub fn parse_list(text: &str) -> Result<Vec<SceneClass>, UnknownClass> {
        if text.trim() == "all" {
            return Ok(SceneClass::ALL.to_vec());
        }
        let mut out = Vec::new();
        for part in text.split(',') {
            let c: SceneClass = part
                .trim()
                .parse()
                .map_err(|e: UnknownClass| UnknownClass {
                    all_allowed: true,
                    ..e
                })?;
            if !out.contains(&c) {
                out.push(c);
            }
        }
        Ok(out)
    }

    /// The salt that separates this class's seed stream from the others'.
    pub(super) fn salt(self) -> u64 {
        match self {
            SceneClass::Rooms => 0x5eed_f022_7a11_0001,
            SceneClass::Open => 0x0be4_c1a5_5000_0002,
            SceneClass::Corridors => 0xc022_1d02_5000_0003,
            SceneClass::Shapes => 0x5a4e_c1a5_5000_0004,
            SceneClass::Clutter => 0xc1a7_7e25_5000_0005,
            SceneClass::Moving => 0x3071_6e25_5000_0006,
            SceneClass::Barn => 0xba27_c1a5_5000_0007,
            SceneClass::Long => 0x1096_c1a5_5000_0008,
        }
    }
}

impl fmt::Display for SceneClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SceneClass {
    type Err = UnknownClass;
    fn from_str(s: &str) -> Result<SceneClass, UnknownClass> {
        SceneClass::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| UnknownClass {
                name: s.to_string(),
                all_allowed: false,
            })
    }
}

/// The scene of `class` and scene seed `seed`. Deterministic: the same
/// class and seed give the same scene, bit for bit; `rooms` is
/// [`scene`](super::scene). Every scene's known map has a path from the start to
/// the goal (a draw whose map has none is drawn again from the class's
/// stream), and, for every class but `rooms` (whose 1 m passages make it
/// so), the true world leaves a way through ([`passable`](super::passable)).
pub fn scene_of(class: SceneClass, seed: u64) -> anyhow::Result<fuzzynav_world::Scenario> {
    use rand::SeedableRng;
    if class == SceneClass::Rooms {
        return super::scene(seed);
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ class.salt());
    const ATTEMPTS: u32 = 400;
    for _ in 0..ATTEMPTS {
        let spec = match class {
            SceneClass::Rooms => None,
            SceneClass::Open => super::gen::open(seed, &mut rng),
            SceneClass::Corridors => super::gen::corridors(seed, &mut rng),
            SceneClass::Shapes => super::gen::shapes(seed, &mut rng),
            SceneClass::Clutter => super::gen::clutter(seed, &mut rng),
            SceneClass::Moving => super::gen::moving(seed, &mut rng),
            SceneClass::Barn => super::gen::barn(seed, &mut rng),
            SceneClass::Long => super::long::long(seed, &mut rng),
        };
        if let Some(s) = spec {
            return Ok(s);
        }
    }
    anyhow::bail!("campaign class {class}, seed {seed}: no valid scene in {ATTEMPTS} attempts")
}

#[cfg(test)]
mod tests {
    use super::super::{passable, scene_clearance, CLEARANCE, ROBOT_RADIUS};
    use super::*;
    use fuzzynav_geom::ShapeQuery;

    const SEEDS: std::ops::Range<u64> = 1..7;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_classes() {
        for c in SceneClass::ALL {
            assert_eq!(c.name().parse::<SceneClass>(), Ok(c));
            assert_eq!(c.to_string(), c.name());
        }
        let e = "room".parse::<SceneClass>().unwrap_err().to_string();
        assert!(
            e.contains("`room`") && e.contains("rooms, open, corridors"),
            "{e}"
        );
        assert_eq!(SceneClass::parse_list("all").unwrap(), SceneClass::ALL);
        assert_eq!(
            SceneClass::parse_list("barn, open,barn").unwrap(),
            [SceneClass::Barn, SceneClass::Open]
        );
        let e = SceneClass::parse_list("al").unwrap_err().to_string();
        assert!(e.contains("`al`") && e.ends_with("long; or `all`)"), "{e}");
        assert_eq!(SceneClass::default(), SceneClass::Rooms);
    }

    #[test]
    fn rooms_is_the_original_generator() {
        for seed in [1, 2, u64::MAX] {
            let a = scene_of(SceneClass::Rooms, seed).unwrap();
            let b = super::super::scene(seed).unwrap();
            assert_eq!(a, b);
        }
    }

    #[test]
    fn every_class_gives_valid_clear_solvable_scenes_deterministically() {
        let (default, _) = crate::load_scenario(None, None).unwrap();
        assert!((default.robot.radius - ROBOT_RADIUS).abs() < 1e-12);
        for class in SceneClass::ALL {
            for seed in SEEDS.chain([u64::MAX]) {
                let s = scene_of(class, seed).unwrap_or_else(|e| panic!("{e:#}"));
                assert_eq!(s, scene_of(class, seed).unwrap(), "{class} {seed}");
                assert_eq!(s.robot.radius, ROBOT_RADIUS);
                for p in [s.start().position(), s.goal()] {
                    let c = scene_clearance(&s, p);
                    assert!(c >= CLEARANCE, "{class} {seed}: clearance {c:.3} at {p:?}");
                }
                assert!(passable(&s), "{class} {seed}");
                assert!(super::super::build::known_path(&s).is_some());
                let shape = (s.known.len(), s.unmapped.len(), s.moving.len());
                match class {
                    SceneClass::Rooms => assert!(shape.1 >= 1),
                    SceneClass::Open => assert!(shape.1 >= 1 && shape.0 <= 4, "{shape:?}"),
                    SceneClass::Corridors => assert!(shape.0 >= 3 && shape.1 <= 1, "{shape:?}"),
                    SceneClass::Shapes => assert!(shape.0 >= 2 && shape.1 == 0, "{shape:?}"),
                    SceneClass::Clutter => {
                        assert!(shape.0 == 0 && (10..=60).contains(&shape.1), "{shape:?}")
                    }
                    SceneClass::Moving => assert!((1..=3).contains(&shape.2), "{shape:?}"),
                    SceneClass::Long => {
                        assert!(shape.0 >= 3 && (2..=4).contains(&shape.1), "{shape:?}");
                        let path = super::super::build::known_path(&s).unwrap();
                        let l = crate::path_length(&path);
                        assert!((40.0..=80.0).contains(&l), "{seed}: {l} m");
                        assert!(s.sim.slip_noise > 0.0 && s.sim.speed_noise > 0.0);
                    }
                    SceneClass::Barn => {
                        assert!(shape.0 == 0 && shape.1 > 0, "{shape:?}");
                        let r = s.unmapped[0].shape.bounding_box().width() / 2.0;
                        assert!((0.045..=0.075).contains(&r), "{r}");
                    }
                }
            }
        }
    }

    #[test]
    fn classes_differ_and_seeds_differ() {
        for seed in SEEDS {
            let all: Vec<_> = SceneClass::ALL
                .iter()
                .map(|&c| scene_of(c, seed).unwrap())
                .collect();
            for (i, a) in all.iter().enumerate() {
                for b in &all[i + 1..] {
                    assert_ne!((&a.known, &a.unmapped), (&b.known, &b.unmapped));
                }
            }
        }
        for class in SceneClass::ALL {
            assert_ne!(scene_of(class, 1).unwrap(), scene_of(class, 2).unwrap());
        }
    }

    #[test]
    fn moving_obstacles_cross_the_path_about_when_the_robot_passes() {
        for seed in SEEDS {
            let s = scene_of(SceneClass::Moving, seed).unwrap();
            let path = super::super::build::known_path(&s).unwrap();
            for m in &s.moving {
                // Somewhere along the path, the robot at the typical speed
                // and the mover come within 0.1 m (centres).
                let length = crate::path_length(&path);
                let near = (0..=(length / 0.02) as usize).any(|i| {
                    let d = i as f64 * 0.02;
                    let t = d / super::super::TYPICAL_SPEED;
                    let at = m.shape.centroid() + m.offset_at(t);
                    crate::point_at(&path, d).distance(at) < 0.1
                });
                assert!(near, "seed {seed}: {} never meets the robot", m.id);
            }
        }
    }

    #[test]
    fn a_corridor_leg_of_exactly_two_unmapped_clearances_is_drawn_without_panicking() {
        // Seed 1350 drew a 2.6 m leg for its unmapped obstacle: the range of
        // places 1.3 m clear of both ends was empty, and `gen_range` panicked.
        assert!(scene_of(SceneClass::Corridors, 1350).is_ok());
    }

    #[test]
    fn corridors_are_06_to_3_m_wide() {
        for seed in SEEDS {
            let s = scene_of(SceneClass::Corridors, seed).unwrap();
            // The start lies mid-corridor: its clearance is half the width.
            let half = s
                .known
                .iter()
                .map(|o| o.shape.distance_to_point(s.start().position()))
                .fold(f64::INFINITY, f64::min);
            assert!(
                (0.3 - 1e-9..=1.5 + 1e-9).contains(&half),
                "seed {seed}: {half}"
            );
        }
    }

    #[test]
    fn a_small_campaign_of_every_class_runs() {
        for class in SceneClass::ALL {
            let mut c = super::super::Campaign::new(1, 2);
            c.class = class;
            c.jobs = Some(2);
            let r = c.run(|_| {}).unwrap();
            assert_eq!(r.class, class);
            assert_eq!(r.scenes, 2);
            let t = super::super::ClassTable::of(&r);
            assert_eq!(t.other, 0, "{class}: {:?}", r.failures);
            let failed = t.collided_known
                + t.collided_unmapped
                + t.collided_moving
                + t.collided_wall
                + t.stuck
                + t.off_goal
                + t.timeout;
            assert_eq!(t.reached + failed, 2);
        }
    }

    #[test]
    fn the_classes_that_replan_are_those_with_nothing_on_the_map() {
        for class in SceneClass::ALL {
            let known: Vec<usize> = (1..=20)
                .map(|seed| scene_of(class, seed).unwrap().known.len())
                .collect();
            if class.replans() {
                assert!(known.iter().all(|&n| n == 0), "{class}: {known:?}");
            } else {
                assert!(known.iter().any(|&n| n > 0), "{class}: {known:?}");
            }
        }
        assert!(SceneClass::Clutter.replans() && SceneClass::Barn.replans());
        assert!(!SceneClass::Rooms.replans());
    }
}
