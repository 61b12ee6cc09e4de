//! The sensor pods: sonar cones, infrared beams and tactile switches.
//!
//! **Sonar.** Each pod casts `rays` rays evenly across its beam (edges
//! included) against the true world. A ray that strikes a surface within the
//! specular angle of its normal returns an echo at that range; beyond it the
//! echo is lost or — multi-path — the ray is mirrored and may return from a
//! second surface, so the sonar measures the whole bent path (thesis ch. 4
//! §3, fig. 3). The pod reports the first echo (the shortest range) of its
//! rays; echoes nearer than the minimum range are lost in the ring-down.
//! With cross-talk on, a pod sometimes hears its neighbour's ping return
//! from the neighbour's target, at range (out + back)/2, when that target
//! lies in its own beam. The range becomes a reading through table 1
//! ([`crate::sonar`]).
//!
//! **Infrared.** A few rays across a narrow beam; present if any meets a
//! surface within range. Light does not reflect specularly off walls at
//! these wavelengths (ch. 4 §3), so every hit counts.
//!
//! **Tactile.** Pressed while the robot touches an obstacle on the pod's
//! side (see the collision handling in the simulator).

use fuzzynav_geom::Vec2;
use fuzzynav_hal::{PodMount, PodReading};
use rand::Rng;

use crate::config::{InfraredParams, SonarParams, Specular};
use crate::geo::{Aabb, P};
use crate::simulator::Simulator;
use crate::sonar::{reading_for_range, NO_ECHO_READING};

/// Ray directions of every pod, in the pod's own frame (x along its axis).
#[derive(Debug, Clone)]
pub(crate) struct PodRays {
    /// Sonar ray directions, all pods back to back; pod `i` owns
    /// `sonar[start[i]..start[i + 1]]`.
    sonar: Vec<P>,
    start: Vec<usize>,
    /// Infrared ray directions (shared by all pods).
    infrared: Vec<P>,
    /// `cos` of the specular angle.
    cos_specular: f64,
    /// `cos` of half of each pod's beam (for cross-talk visibility).
    cos_half_beam: Vec<f64>,
}

fn fan(n: usize, width: f64) -> impl Iterator<Item = P> {
    (0..n).map(move |k| {
        let a = if n == 1 {
            0.0
        } else {
            -0.5 * width + width * k as f64 / (n - 1) as f64
        };
        Vec2::from_angle(a)
    })
}

impl PodRays {
    pub fn new(pods: &[PodMount], sonar: &SonarParams, ir: &InfraredParams) -> PodRays {
        let mut dirs = Vec::new();
        let mut start = vec![0];
        for p in pods {
            dirs.extend(fan(sonar.rays, p.beam_width));
            start.push(dirs.len());
        }
        PodRays {
            sonar: dirs,
            start,
            infrared: fan(ir.rays, ir.beam_width).collect(),
            cos_specular: sonar.specular_angle.cos(),
            cos_half_beam: pods.iter().map(|p| (0.5 * p.beam_width).cos()).collect(),
        }
    }
}

#[inline]
fn rot(p: P, c: f64, s: f64) -> P {
    Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y)
}

/// A direct echo: range and the point that returned it.
#[derive(Debug, Clone, Copy)]
struct Echo {
    range: f64,
    point: P,
}

/// Where a pod sits and looks, world frame.
#[derive(Debug, Clone, Copy)]
struct Frame {
    origin: P,
    cos: f64,
    sin: f64,
}

impl Simulator {
    /// Where pod `i` sits and looks now.
    fn pod_frame(&self, i: usize) -> Frame {
        let m = &self.config.robot.pods[i].mount;
        let (s, c) = self.pose.theta.sin_cos();
        let origin = self.pose.position() + rot(Vec2::new(m.x, m.y), c, s);
        let (sin, cos) = (self.pose.theta + m.direction).sin_cos();
        Frame { origin, cos, sin }
    }

    /// Gather the scene's candidates for pod `i`'s sonar cone; returns the
    /// box they cover.
    fn prepare_cone(&mut self, i: usize, f: Frame) -> Aabb {
        let max = self.config.robot.pods[i].mount.max_range;
        let (a, b) = (self.rays.start[i], self.rays.start[i + 1]);
        let mut bb = Aabb::around(f.origin, 0.0);
        for d in &self.rays.sonar[a..b] {
            bb.grow_to(f.origin + rot(*d, f.cos, f.sin) * max);
        }
        self.scene.prepare_rays(&bb);
        bb
    }

    /// Cast pod `i`'s sonar rays against the prepared candidates: the first
    /// direct echo's range and point; specular rays that may bounce are
    /// queued in `bounces` (if given).
    fn direct_echo(
        &self,
        i: usize,
        f: Frame,
        mut bounces: Option<&mut Vec<(P, P, f64)>>,
    ) -> Option<Echo> {
        let max = self.config.robot.pods[i].mount.max_range;
        let params = &self.config.sonar;
        let multipath = params.specular == Specular::MultiPath && params.max_bounces > 0;
        let (a, b) = (self.rays.start[i], self.rays.start[i + 1]);
        let mut direct: Option<Echo> = None;
        for k in a..b {
            let d = rot(self.rays.sonar[k], f.cos, f.sin);
            let Some(hit) = self.scene.cast_prepared(f.origin, d, max) else {
                continue;
            };
            if -d.dot(hit.normal) >= self.rays.cos_specular {
                if hit.distance >= params.min_range && direct.is_none_or(|e| hit.distance < e.range)
                {
                    direct = Some(Echo {
                        range: hit.distance,
                        point: f.origin + d * hit.distance,
                    });
                }
            } else if multipath {
                if let Some(q) = bounces.as_deref_mut() {
                    let reflected = d - hit.normal * (2.0 * d.dot(hit.normal));
                    q.push((f.origin + d * hit.distance, reflected, hit.distance));
                }
            }
        }
        direct
    }

    /// Follow a mirrored ray; the echo comes home if it meets a surface
    /// within the specular angle before `bounces` reflections and `max`
    /// metres of path.
    fn follow_bounce(
        &mut self,
        mut from: P,
        mut dir: P,
        mut travelled: f64,
        max: f64,
        bounces: usize,
    ) -> Option<f64> {
        for _ in 0..bounces {
            // Start a hair off the surface so the ray does not hit it again.
            let o = from + dir * 1e-9;
            let hit = self.scene.cast(o, dir, max - travelled)?;
            travelled += hit.distance;
            if -dir.dot(hit.normal) >= self.rays.cos_specular {
                return Some(travelled);
            }
            from = o + dir * hit.distance;
            dir = dir - hit.normal * (2.0 * dir.dot(hit.normal));
        }
        None
    }

    /// Infrared presence for pod `i`; `prepared`: the box of the candidates
    /// now gathered (the sonar cone's), reused if it holds the whole beam.
    fn infrared(&mut self, i: usize, f: Frame, prepared: Aabb) -> bool {
        let range = self.config.robot.pods[i].infrared_range;
        if range <= 0.0 {
            return false;
        }
        let mut bb = Aabb::around(f.origin, 0.0);
        for d in &self.rays.infrared {
            bb.grow_to(f.origin + rot(*d, f.cos, f.sin) * range);
        }
        if !prepared.contains(&bb) {
            self.scene.prepare_rays(&bb);
        }
        self.rays.infrared.iter().any(|&d| {
            let d = rot(d, f.cos, f.sin);
            self.scene.cast_prepared(f.origin, d, range).is_some()
        })
    }

    /// Read pod `i` (index checked by the caller).
    pub(crate) fn sense_pod(&mut self, i: usize) -> PodReading {
        let f = self.pod_frame(i);
        let mount = self.config.robot.pods[i].mount;
        let cone = self.prepare_cone(i, f);
        let mut queue = std::mem::take(&mut self.bounce_queue);
        queue.clear();
        let mut range = self.direct_echo(i, f, Some(&mut queue)).map(|e| e.range);
        let infrared = self.infrared(i, f, cone);
        let (max, bounces, min_range) = (
            mount.max_range,
            self.config.sonar.max_bounces,
            self.config.sonar.min_range,
        );
        for &(from, dir, travelled) in &queue {
            if let Some(r) = self.follow_bounce(from, dir, travelled, max, bounces) {
                if r >= min_range && range.is_none_or(|own| r < own) {
                    range = Some(r);
                }
            }
        }
        self.bounce_queue = queue;
        let n = self.config.robot.pods.len();
        let crosstalk = self.config.sonar.crosstalk;
        if crosstalk > 0.0 && n > 1 {
            let hears: f64 = self.sensor_rng.gen();
            let left: bool = self.sensor_rng.gen();
            if hears < crosstalk {
                let j = if left { (i + n - 1) % n } else { (i + 1) % n };
                let fj = self.pod_frame(j);
                self.prepare_cone(j, fj);
                if let Some(echo) = self.direct_echo(j, fj, None) {
                    let to = echo.point - f.origin;
                    let dist = to.length();
                    let on_axis = to.dot(Vec2::new(f.cos, f.sin)) / dist.max(1e-12);
                    let r = 0.5 * (echo.range + dist);
                    if on_axis >= self.rays.cos_half_beam[i]
                        && r >= min_range
                        && r <= max
                        && range.is_none_or(|own| r < own)
                    {
                        range = Some(r);
                    }
                }
            }
        }
        let sonar = match range {
            Some(r) => {
                let spread = self.config.sonar.spread;
                let u = if spread > 0.0 {
                    self.sensor_rng.gen::<f64>()
                } else {
                    0.5
                };
                reading_for_range(r, u, spread)
            }
            None => NO_ECHO_READING,
        };
        PodReading {
            sonar,
            infrared,
            tactile: self.tactile(i),
        }
    }
}
