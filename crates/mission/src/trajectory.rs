//! The per-cycle record of a mission and its CSV form
//! (`trajectory.csv`).

use std::path::Path;

use fuzzynav_geom::Pose;
use fuzzynav_nav::CycleReport;

/// One control cycle, as recorded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryRow {
    /// The navigator's report for the cycle.
    pub report: CycleReport,
    /// Ground truth at the start of the cycle (from the simulator).
    pub truth: Pose,
    /// Distance of the true position from the planned path, metres.
    pub deviation: f64,
    /// Distance of the estimated position from the planned path, metres.
    pub estimated_deviation: f64,
    /// Clearance of the robot's footprint from the true world, metres.
    pub clearance: f64,
    /// Collisions counted so far.
    pub collisions: usize,
}

/// CSV header of the trajectory file; units in the names.
pub const TRAJECTORY_HEADER: &str = "cycle,t_s,true_x_m,true_y_m,true_theta_rad,est_x_m,est_y_m,est_theta_rad,\
segment,a_deg,d_cm,df,dl,dr,df2,k,st,vt,sa,va,s,v,left_dac,right_dac,mode,deviation_m,est_deviation_m,clearance_m,collisions,guarded,reflex";

/// Columns appended to [`TRAJECTORY_HEADER`] when the run used map
/// matching (`NavigatorConfig::localise`; the thesis profile never does,
/// so its files keep the header above): the odometry-only pose (eqs.
/// I–III from the start, what the robot would believe without the map),
/// the standard deviations of the map matcher's particle cloud and its
/// x–y covariance, and where the estimate `est_*` came from (`map`,
/// `partial`: some axes from the map and the rest from dead reckoning,
/// `odometry`: the map says nothing here), and whether this cycle's
/// readings told the matcher's hypotheses apart (`map_informed`, 0 or 1).
pub const LOCALISATION_HEADER: &str =
    "odo_x_m,odo_y_m,odo_theta_rad,sigma_x_m,sigma_y_m,sigma_theta_rad,cov_xy_m2,pose_source,map_informed";

/// A track's DAC count for the trajectory: the forward channel's, or the
/// reverse channel's negated while that one drives (the footprint guard
/// backs off that way when `GuardConfig::back_off` is on).
pub(crate) fn dac(forward: u8, reverse: u8) -> i32 {
    if reverse > forward {
        -i32::from(reverse)
    } else {
        i32::from(forward)
    }
}

/// Write the trajectory as CSV (one row per cycle; `guarded` is 1 where the
/// footprint guard replaced the pilot's command, `reflex` 1 where the
/// infrared reflex changed its steering; `s`, `v` are the pilot's own).
///
/// The file is written whole or not at all: into a temporary file beside
/// it, renamed into place (`fuzzynav_figure::files::write_atomically`).
pub fn write_trajectory(rows: &[TrajectoryRow], path: &Path) -> std::io::Result<()> {
    let mut out = Vec::with_capacity(200 * (rows.len() + 1));
    trajectory_csv(rows, &mut out)?;
    fuzzynav_figure::files::write_atomically(path, &out)
}

/// The trajectory as CSV text, written to `out`.
pub fn trajectory_csv(
    rows: &[TrajectoryRow],
    out: &mut impl std::io::Write,
) -> std::io::Result<()> {
    let localised = rows.iter().any(|r| r.report.localisation.is_some());
    if localised {
        writeln!(out, "{TRAJECTORY_HEADER},{LOCALISATION_HEADER}")?;
    } else {
        writeln!(out, "{TRAJECTORY_HEADER}")?;
    }
    for r in rows {
        let c = &r.report;
        let p = &c.pilot;
        write!(
            out,
            "{},{:.1},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{},{:.2},{:.2},{},{},{},{},{:.4},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{},{},{},{:.4},{:.4},{:.4},{},{},{}",
            c.cycle,
            c.time.as_secs_f64(),
            r.truth.x,
            r.truth.y,
            r.truth.theta,
            c.pose.x,
            c.pose.y,
            c.pose.theta,
            c.segment,
            c.path.a_deg,
            c.path.d_cm,
            c.sonar.df,
            c.sonar.dl,
            c.sonar.dr,
            c.sonar.df2,
            p.k,
            p.st,
            p.vt,
            p.sa,
            p.va,
            p.s,
            p.v,
            dac(c.motors.left_forward, c.motors.left_reverse),
            dac(c.motors.right_forward, c.motors.right_reverse),
            c.mode,
            r.deviation,
            r.estimated_deviation,
            r.clearance,
            r.collisions,
            u8::from(c.guarded),
            u8::from(c.reflex)
        )?;
        if localised {
            match &c.localisation {
                Some(l) => {
                    let v = &l.covariance;
                    write!(
                        out,
                        ",{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.6},{},{}",
                        l.odometry.x,
                        l.odometry.y,
                        l.odometry.theta,
                        v.xx.sqrt(),
                        v.yy.sqrt(),
                        v.tt.sqrt(),
                        v.xy,
                        l.source.as_str(),
                        u8::from(l.informed)
                    )?;
                }
                None => write!(out, ",,,,,,,,odometry,0")?,
            }
        }
        writeln!(out)?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv_of(scenario: &str, map_matching: bool) -> String {
        let (s, name) = crate::load_scenario(Some(std::path::Path::new(scenario)), None).unwrap();
        let options = crate::MissionOptions {
            max_time_s: Some(6.0),
            map_matching: Some(map_matching),
            ..crate::MissionOptions::default()
        };
        let mut m =
            crate::Mission::new(&s, &name, crate::load_pilot(None).unwrap(), options).unwrap();
        m.run_to_end(|_| {}).unwrap();
        let mut out = Vec::new();
        trajectory_csv(m.rows(), &mut out).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn map_matching_adds_its_columns_and_only_then() {
        let root = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/blocked_corridor.toml"
        );
        let on = csv_of(root, true);
        let header: Vec<&str> = on.lines().next().unwrap().split(',').collect();
        for col in LOCALISATION_HEADER.split(',') {
            assert!(header.contains(&col), "no column {col}");
        }
        let row: Vec<&str> = on.lines().nth(10).unwrap().split(',').collect();
        assert_eq!(row.len(), header.len());
        let at = |c: &str| row[header.iter().position(|h| *h == c).unwrap()];
        assert!(["map", "partial", "odometry"].contains(&at("pose_source")));
        let sigma: f64 = at("sigma_x_m").parse().unwrap();
        assert!(sigma > 0.0 && sigma < 1.0, "{sigma}");
        let off = csv_of(root, false);
        assert_eq!(off.lines().next().unwrap(), TRAJECTORY_HEADER);
    }
}
