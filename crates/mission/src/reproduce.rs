//! The thesis's experiments (ch. 5 §5, figs. 23–32) run with both
//! profiles over several simulator seeds, measured the way the thesis
//! judges them: reached, collisions, deviation from the path, slowing
//! down round unmapped obstacles, and the return to the path. The
//! reproduction table of `docs/pilot.md` is [`markdown_table`] of
//! [`reproduce`] (`fuzzynav reproduce`).

use fuzzynav_nav::{Mode, Pilot, Profile, ProfileSettings};
use fuzzynav_world::Scenario;
use rayon::prelude::*;

use crate::measure::arc_length_at;
use crate::{Mission, MissionOptions};

/// How far off the path (by its own estimate, which the thesis's figures
/// plot) the robot may be and count as "on the path", metres.
pub const ON_PATH: f64 = 0.05;

/// One run's measurements.
#[derive(Debug, Clone, PartialEq)]
pub struct RunMeasure {
    /// Reached the goal without a collision.
    pub reached: bool,
    /// Collided at least once.
    pub collided: bool,
    /// Largest true deviation from the path while tracing, metres.
    pub max_deviation_m: f64,
    /// Mean V while passing each unmapped obstacle (1 m before to 0.5 m
    /// after it along the path) over mean V on the approach (3 to 1.5 m
    /// before), averaged over the obstacles; `None` without unmapped
    /// obstacles.
    pub slow_down: Option<f64>,
    /// How far past the rear of an unmapped obstacle (or from the start,
    /// for a scene without one) the robot is last more than [`ON_PATH`] off
    /// the path, metres, the worst over the obstacles; `None` when it did
    /// not reach the goal.
    pub back_on_path_m: Option<f64>,
}

/// One experiment with one profile, over every seed.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentRow {
    /// The scenario's name.
    pub name: String,
    /// The profile.
    pub profile: Profile,
    /// One entry per seed.
    pub runs: Vec<RunMeasure>,
}

impl ExperimentRow {
    /// Runs that reached the goal.
    pub fn reached(&self) -> usize {
        self.runs.iter().filter(|r| r.reached).count()
    }

    /// Runs with a collision.
    pub fn collided(&self) -> usize {
        self.runs.iter().filter(|r| r.collided).count()
    }

    /// Mean of the runs' largest deviation, metres.
    pub fn mean_max_deviation_m(&self) -> f64 {
        mean(self.runs.iter().map(|r| r.max_deviation_m)).unwrap_or(0.0)
    }

    /// Mean slow-down ratio (see [`RunMeasure::slow_down`]).
    pub fn mean_slow_down(&self) -> Option<f64> {
        mean(self.runs.iter().filter_map(|r| r.slow_down))
    }

    /// Mean distance to be back on the path over the runs that reached.
    pub fn mean_back_on_path_m(&self) -> Option<f64> {
        mean(self.runs.iter().filter_map(|r| r.back_on_path_m))
    }
}

fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for v in values {
        sum += v;
        n += 1;
    }
    (n > 0).then(|| sum / n as f64)
}

/// Run `scenario` once with `profile` and simulator seed `seed`.
pub fn measure_run(scenario: &Scenario, profile: Profile, seed: u64) -> anyhow::Result<RunMeasure> {
    measure_with(scenario, ProfileSettings::of(profile), seed)
}

/// Run `scenario` once with `settings` (a profile, or one with a setting
/// switched) and simulator seed `seed`.
pub fn measure_with(
    scenario: &Scenario,
    settings: ProfileSettings,
    seed: u64,
) -> anyhow::Result<RunMeasure> {
    let options = MissionOptions {
        seed: Some(seed),
        profile: Some(settings.profile),
        settings: Some(settings),
        ..MissionOptions::default()
    };
    let mut m = Mission::new(scenario, &scenario.name, Pilot::thesis(), options)?;
    m.run_to_end(|_| {})?;
    let s = m.summary();
    let path = m.path().to_vec();
    let length = m.path_length();
    let along: Vec<f64> = m
        .rows()
        .iter()
        .map(|r| arc_length_at(&path, r.truth.position()))
        .collect();
    let obstacles: Vec<f64> = scenario
        .unmapped
        .iter()
        .map(|o| arc_length_at(&path, o.shape.centroid()))
        .collect();
    let mean_v = |lo: f64, hi: f64| {
        mean(
            m.rows()
                .iter()
                .zip(&along)
                .filter(|(_, &a)| a > lo && a < hi)
                .map(|(r, _)| r.report.pilot.v),
        )
    };
    let slow_down = mean(obstacles.iter().filter_map(|&o| {
        let approach = mean_v(o - 3.0, o - 1.5)?;
        let passing = mean_v(o - 1.0, o + 0.5)?;
        (approach > 0.0).then(|| passing / approach)
    }));
    // Measured from the rear of each obstacle (or the start) to the next
    // obstacle or 0.3 m before the goal.
    let mut starts: Vec<f64> = obstacles.iter().map(|o| o + 0.35).collect();
    if starts.is_empty() {
        starts.push(0.0);
    }
    let back_on_path_m = s.reached.then(|| {
        starts
            .iter()
            .map(|&from| {
                // Up to 1.5 m before the next obstacle (where the next
                // avoidance begins), or 0.3 m before the goal.
                let upto = obstacles
                    .iter()
                    .copied()
                    .filter(|&o| o > from)
                    .map(|o| o - 1.5)
                    .fold(length - 0.3, f64::min);
                m.rows()
                    .iter()
                    .zip(&along)
                    .filter(|(r, &a)| {
                        a > from
                            && a < upto
                            && r.report.mode != Mode::Arrived
                            && r.estimated_deviation > ON_PATH
                    })
                    .map(|(_, &a)| a - from)
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    });
    Ok(RunMeasure {
        reached: s.reached,
        collided: s.collisions > 0,
        max_deviation_m: s.max_deviation_m,
        slow_down,
        back_on_path_m,
    })
}

/// Every experiment with both profiles (thesis first), simulator seeds
/// `0..seeds`, in parallel on the calling rayon pool.
pub fn reproduce(experiments: &[Scenario], seeds: u64) -> anyhow::Result<Vec<ExperimentRow>> {
    let jobs: Vec<(usize, Profile, u64)> = (0..experiments.len())
        .flat_map(|i| {
            Profile::ALL
                .into_iter()
                .flat_map(move |p| (0..seeds).map(move |s| (i, p, s)))
        })
        .collect();
    let measured: Vec<anyhow::Result<RunMeasure>> = jobs
        .par_iter()
        .map(|&(i, p, s)| measure_run(&experiments[i], p, s))
        .collect();
    let mut rows: Vec<ExperimentRow> = Vec::new();
    for (&(i, profile, _), m) in jobs.iter().zip(measured) {
        let m = m?;
        match rows.last_mut() {
            Some(r) if r.name == experiments[i].name && r.profile == profile => r.runs.push(m),
            _ => rows.push(ExperimentRow {
                name: experiments[i].name.clone(),
                profile,
                runs: vec![m],
            }),
        }
    }
    Ok(rows)
}

/// What the thesis reports of each experiment (ch. 5 §5), by figure.
pub fn thesis_reports(name: &str) -> &'static str {
    let fig = name.get(3..5).unwrap_or("");
    match fig {
        "23" | "28" | "29" | "30" => "reached; converges very quickly, little or no deviation",
        "24" | "25" | "26" | "27" => {
            "reached; avoidance takes over completely, slows down slightly, converges on the path again"
        }
        "31" | "32" => "reached; much greater initial deviations, then converges",
        _ => "—",
    }
}

/// The rows as the markdown table of `docs/pilot.md`.
pub fn markdown_table(rows: &[ExperimentRow]) -> String {
    let mut out = String::from(
        "| experiment | thesis reports | profile | reached | collided | max deviation (m) | slow-down (V passing / approach) | last > 5 cm off, m past the obstacle (or start) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let n = r.runs.len();
        let slow = r
            .mean_slow_down()
            .map_or("—".to_string(), |v| format!("{v:.2}"));
        let back = r
            .mean_back_on_path_m()
            .map_or("—".to_string(), |v| format!("{v:.2}"));
        out += &format!(
            "| {} | {} | {} | {}/{n} | {}/{n} | {:.3} | {slow} | {back} |\n",
            r.name,
            thesis_reports(&r.name),
            r.profile,
            r.reached(),
            r.collided(),
            r.mean_max_deviation_m(),
        );
    }
    out
}

/// Totals of many runs: reached, collided, and the mean largest deviation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Totals {
    /// Runs.
    pub runs: usize,
    /// Runs that reached the goal without a collision.
    pub reached: usize,
    /// Runs with a collision.
    pub collided: usize,
    /// Mean of the runs' largest deviation while tracing, metres.
    pub mean_max_deviation_m: f64,
}

impl Totals {
    fn of(runs: &[RunMeasure]) -> Totals {
        Totals {
            runs: runs.len(),
            reached: runs.iter().filter(|r| r.reached).count(),
            collided: runs.iter().filter(|r| r.collided).count(),
            mean_max_deviation_m: mean(runs.iter().map(|r| r.max_deviation_m)).unwrap_or(0.0),
        }
    }

    fn cell(&self) -> String {
        format!(
            "{}/{} reached, {} collided, {:.3} m",
            self.reached, self.runs, self.collided, self.mean_max_deviation_m
        )
    }
}

/// Every experiment, every seed `0..seeds`, with `settings`.
pub fn totals(
    experiments: &[Scenario],
    settings: ProfileSettings,
    seeds: u64,
) -> anyhow::Result<Totals> {
    let jobs: Vec<(usize, u64)> = (0..experiments.len())
        .flat_map(|i| (0..seeds).map(move |s| (i, s)))
        .collect();
    let runs = jobs
        .par_iter()
        .map(|&(i, s)| measure_with(&experiments[i], settings, s))
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(Totals::of(&runs))
}

/// One setting's measured effect: the improved profile without it (the
/// setting at the thesis's value) and the thesis profile with it.
#[derive(Debug, Clone, PartialEq)]
pub struct Ablation {
    /// The setting's name ([`ProfileSettings::rows`]).
    pub setting: &'static str,
    /// fuzzynav with this setting at the thesis's value.
    pub fuzzynav_without: Totals,
    /// thesis with this setting at fuzzynav's value.
    pub thesis_with: Totals,
}

/// Each setting switched alone, both ways, over `experiments` and seeds
/// `0..seeds`; the first row (setting `none`) is the two profiles as they
/// are.
pub fn ablation(experiments: &[Scenario], seeds: u64) -> anyhow::Result<Vec<Ablation>> {
    let t = ProfileSettings::of(Profile::Thesis);
    let f = ProfileSettings::of(Profile::Fuzzynav);
    let mut out = vec![Ablation {
        setting: "none",
        fuzzynav_without: totals(experiments, f, seeds)?,
        thesis_with: totals(experiments, t, seeds)?,
    }];
    for (name, _) in f.rows() {
        let (Some(fw), Some(tw)) = (f.with_setting_of(name, &t), t.with_setting_of(name, &f))
        else {
            continue;
        };
        out.push(Ablation {
            setting: name,
            fuzzynav_without: totals(experiments, fw, seeds)?,
            thesis_with: totals(experiments, tw, seeds)?,
        });
    }
    Ok(out)
}

/// The ablation as a markdown table.
pub fn ablation_table(rows: &[Ablation]) -> String {
    let mut out = String::from(
        "| setting switched | fuzzynav with the thesis's value | thesis with fuzzynav's value |\n|---|---|---|\n",
    );
    for r in rows {
        out += &format!(
            "| `{}` | {} | {} |\n",
            r.setting,
            r.fuzzynav_without.cell(),
            r.thesis_with.cell()
        );
    }
    out
}

/// A model assumption of the simulator or of our reconstruction that may
/// be why the thesis profile fails where the thesis's robot passed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Assumption {
    /// None changed: the thesis profile as it is.
    AsIs,
    /// The simulator's specular model: faces struck at more than 30° to
    /// the normal return no echo (or a multipath one). Probe: off.
    Specular,
    /// The lost pod angles: we put the side pods on the front corners
    /// looking 30° out. Probe: 45° out, the first guess.
    PodAngles,
    /// The lost membership functions: appendix B's sets are redesigned.
    /// Probe: the improved profile's rule bases (weight.fcl's side sets
    /// starting at ~1 m).
    MembershipFunctions,
}

impl Assumption {
    /// All probes, the unchanged run first.
    pub const ALL: [Assumption; 4] = [
        Assumption::AsIs,
        Assumption::Specular,
        Assumption::PodAngles,
        Assumption::MembershipFunctions,
    ];

    /// What the probe changes, for the table.
    pub fn describe(self) -> &'static str {
        match self {
            Assumption::AsIs => "thesis profile as it is",
            Assumption::Specular => "specular model off (`sim.specular_angle = 90`)",
            Assumption::PodAngles => "side pods looking 45° out instead of 30°",
            Assumption::MembershipFunctions => {
                "controllers/ (weight.fcl's side sets from ~1 m) instead of controllers/thesis/"
            }
        }
    }

    /// The scenario and settings of the probe.
    pub fn apply(self, scenario: &Scenario) -> (Scenario, ProfileSettings) {
        let mut s = scenario.clone();
        let mut settings = ProfileSettings::of(Profile::Thesis);
        match self {
            Assumption::AsIs => {}
            Assumption::Specular => s.sim.specular_angle = std::f64::consts::FRAC_PI_2,
            Assumption::PodAngles => {
                for p in &mut s.robot.pods {
                    let d = p.direction.to_degrees();
                    if d.abs() > 1.0 {
                        p.direction = 45f64.to_radians().copysign(d);
                    }
                }
            }
            Assumption::MembershipFunctions => settings.shared_sets = false,
        }
        (s, settings)
    }
}

/// The thesis profile on `experiments` with each [`Assumption`] probed:
/// for each probe, each experiment's runs reaching the goal (seeds
/// `0..seeds`).
pub fn probe_assumptions(
    experiments: &[Scenario],
    seeds: u64,
) -> anyhow::Result<Vec<(Assumption, Vec<Totals>)>> {
    Assumption::ALL
        .iter()
        .map(|&a| {
            let per = experiments
                .iter()
                .map(|e| {
                    let (s, settings) = a.apply(e);
                    totals(std::slice::from_ref(&s), settings, seeds)
                })
                .collect::<anyhow::Result<Vec<_>>>()?;
            Ok((a, per))
        })
        .collect()
}

/// The probes as a markdown table, one column per experiment.
pub fn probe_table(experiments: &[Scenario], rows: &[(Assumption, Vec<Totals>)]) -> String {
    let mut out = String::from("| thesis profile, probe |");
    for e in experiments {
        out += &format!(" {} |", e.name);
    }
    out += "\n|---|";
    out += &"---|".repeat(experiments.len());
    out += "\n";
    for (a, per) in rows {
        out += &format!("| {} |", a.describe());
        for t in per {
            out += &format!(
                " {}/{} reached, {} collided |",
                t.reached, t.runs, t.collided
            );
        }
        out += "\n";
    }
    out
}
