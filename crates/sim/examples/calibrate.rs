//! Repeat the thesis's calibration experiments on the simulator and print
//! them next to the thesis's tables (ch. 5 §2.3):
//!
//! ```text
//! cargo run --release -p fuzzynav-sim --example calibrate
//! cargo run --release -p fuzzynav-sim --example calibrate -- --svg docs/img   # also draw both graphs
//! ```
//!
//! With `--svg DIR` it also draws the thesis's two lost graphs — sonar
//! readings versus distance, speed versus motor voltage — with the
//! simulator's measurements on them (`sim-table1.svg`, `sim-table2.svg`).

use std::time::Duration;

use fuzzynav_geom::{Pose, Rect, Shape, Vec2};
use fuzzynav_hal::RobotIo;
use fuzzynav_sim::motor::TABLE_2;
use fuzzynav_sim::sonar::TABLE_1;
use fuzzynav_sim::{Mapping, RobotBody, SimConfig, Simulator, StaticObstacle};

/// Time a 5 m stretch after a 1 m run-up at `volts` on both tracks.
fn timed_speed(volts: f64) -> Option<f64> {
    let cfg = SimConfig::new(
        SimConfig::rectangle(9.0, 3.0),
        RobotBody::tag(Pose::new(0.5, 1.5, 0.0)),
    );
    let mut sim = Simulator::from_config(cfg, 1).expect("valid lab");
    sim.drive_voltages(volts, volts);
    let (start, end) = (1.5, 6.5);
    let (mut t0, mut x0, mut t_start) = (0.0, sim.true_pose().x, None);
    while sim.time() < 300.0 {
        sim.wait(Duration::from_millis(10)).unwrap();
        let (t1, x1) = (sim.time(), sim.true_pose().x);
        let at = |mark: f64| t0 + (mark - x0) / (x1 - x0) * (t1 - t0);
        if t_start.is_none() && x0 < start && x1 >= start {
            t_start = Some(at(start));
        }
        if x0 < end && x1 >= end {
            return Some(5.0 / (at(end) - t_start?));
        }
        (t0, x0) = (t1, x1);
    }
    None
}

/// 500 front-sonar readings of a box whose face is `range` m away.
fn readings(range: f64) -> Vec<u8> {
    let mut cfg = SimConfig::new(
        SimConfig::rectangle(10.0, 10.0),
        RobotBody::tag(Pose::new(3.0, 5.0, 0.0)),
    );
    let face = 3.0 + cfg.robot.pods[1].mount.x + range;
    cfg.obstacles.push(StaticObstacle {
        shape: Shape::Rect(Rect::new(Vec2::new(face, 4.7), Vec2::new(face + 0.4, 5.3)).unwrap()),
        mapping: Mapping::Unmapped,
    });
    let mut sim = Simulator::from_config(cfg, 7).expect("valid room");
    (0..500).map(|_| sim.read_pod(1).unwrap().sonar).collect()
}

/// A minimal SVG line-and-point plot.
struct Plot {
    body: String,
    x: (f64, f64),
    y: (f64, f64),
}

const W: f64 = 640.0;
const H: f64 = 400.0;
const M: f64 = 60.0;

impl Plot {
    fn new(
        title: &str,
        xlabel: &str,
        ylabel: &str,
        x: (f64, f64),
        y: (f64, f64),
        ticks: (f64, f64),
    ) -> Plot {
        let mut p = Plot {
            body: String::new(),
            x,
            y,
        };
        p.body += &format!(
            "<text x='{}' y='24' text-anchor='middle' font-size='16'>{title}</text>\n",
            W / 2.0
        );
        let (x0, y0) = (p.px(x.0), p.py(y.0));
        p.body += &format!(
            "<path d='M{x0} {} V{y0} H{}' stroke='black' fill='none'/>\n",
            p.py(y.1),
            p.px(x.1)
        );
        let mut t = x.0;
        while t <= x.1 + 1e-9 {
            p.body += &format!(
                "<text x='{}' y='{}' text-anchor='middle' font-size='11'>{}</text>\n",
                p.px(t),
                y0 + 16.0,
                (t * 100.0).round() / 100.0
            );
            t += ticks.0;
        }
        let mut t = y.0;
        while t <= y.1 + 1e-9 {
            p.body += &format!(
                "<text x='{}' y='{}' text-anchor='end' font-size='11'>{}</text>\n",
                x0 - 6.0,
                p.py(t) + 4.0,
                (t * 1000.0).round() / 1000.0
            );
            t += ticks.1;
        }
        p.body += &format!(
            "<text x='{}' y='{}' text-anchor='middle' font-size='13'>{xlabel}</text>\n",
            W / 2.0,
            H - 12.0
        );
        p.body += &format!(
            "<text x='16' y='{}' text-anchor='middle' font-size='13' transform='rotate(-90 16 {})'>{ylabel}</text>\n",
            H / 2.0,
            H / 2.0
        );
        p
    }
    fn px(&self, x: f64) -> f64 {
        M + (x - self.x.0) / (self.x.1 - self.x.0) * (W - 2.0 * M)
    }
    fn py(&self, y: f64) -> f64 {
        H - M - (y - self.y.0) / (self.y.1 - self.y.0) * (H - 2.0 * M)
    }
    fn line(&mut self, pts: &[(f64, f64)], colour: &str, dash: bool) {
        let d: Vec<String> = pts
            .iter()
            .map(|&(x, y)| format!("{:.1},{:.1}", self.px(x), self.py(y)))
            .collect();
        self.body += &format!(
            "<polyline points='{}' stroke='{colour}' fill='none' stroke-width='1.5'{}/>\n",
            d.join(" "),
            if dash { " stroke-dasharray='5 3'" } else { "" }
        );
    }
    fn dots(&mut self, pts: &[(f64, f64)], colour: &str, r: f64) {
        for &(x, y) in pts {
            self.body += &format!(
                "<circle cx='{:.1}' cy='{:.1}' r='{r}' fill='{colour}' fill-opacity='0.5'/>\n",
                self.px(x),
                self.py(y)
            );
        }
    }
    fn legend(&mut self, row: usize, text: &str, colour: &str) {
        let y = M + 14.0 * row as f64;
        self.body += &format!(
            "<rect x='{}' y='{}' width='12' height='3' fill='{colour}'/><text x='{}' y='{}' font-size='11'>{text}</text>\n",
            W - M - 190.0,
            y - 4.0,
            W - M - 172.0,
            y
        );
    }
    fn save(&self, path: &std::path::Path) {
        let svg = format!(
            "<svg xmlns='http://www.w3.org/2000/svg' width='{W}' height='{H}' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n{}</svg>\n",
            self.body
        );
        std::fs::write(path, svg)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        println!("wrote {}", path.display());
    }
}

fn draw(dir: &std::path::Path) {
    std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("cannot create {}: {e}", dir.display()));
    // Table 1: the band, and simulated readings every 2 cm.
    let mut p = Plot::new(
        "Sonar reading versus distance (thesis table 1, simulated)",
        "range to the box, m",
        "sonar reading",
        (0.0, 2.1),
        (0.0, 260.0),
        (0.3, 50.0),
    );
    let lo: Vec<(f64, f64)> = TABLE_1.iter().map(|&(r, l, _)| (r, f64::from(l))).collect();
    let hi: Vec<(f64, f64)> = TABLE_1.iter().map(|&(r, _, h)| (r, f64::from(h))).collect();
    let mut samples = Vec::new();
    let mut r = 0.10;
    while r <= 2.08 {
        samples.extend(readings(r).into_iter().take(8).map(|s| (r, f64::from(s))));
        r += 0.02;
    }
    p.dots(&samples, "#1f77b4", 1.5);
    p.line(&lo, "#d62728", false);
    p.line(&hi, "#d62728", true);
    p.legend(0, "thesis: lowest reading", "#d62728");
    p.legend(1, "thesis: highest (dashed)", "#d62728");
    p.legend(2, "simulator: 8 readings / 2 cm", "#1f77b4");
    p.save(&dir.join("sim-table1.svg"));
    // Table 2: the measurements, and timed simulated runs every 0.25 V.
    let mut p = Plot::new(
        "Speed versus motor voltage (thesis table 2, simulated)",
        "motor voltage, V",
        "speed over 5 m, m/s",
        (0.0, 13.0),
        (0.0, 0.3),
        (1.0, 0.05),
    );
    let table: Vec<(f64, f64)> = TABLE_2.to_vec();
    let mut sim = Vec::new();
    let mut v = 0.25;
    while v <= 13.0 {
        sim.push((v, timed_speed(v).unwrap_or(0.0)));
        v += 0.25;
    }
    p.line(&table, "#d62728", false);
    p.dots(&table, "#d62728", 3.5);
    p.dots(&sim, "#1f77b4", 2.0);
    p.legend(0, "thesis: average speed", "#d62728");
    p.legend(1, "simulator: timed 5 m runs", "#1f77b4");
    p.save(&dir.join("sim-table2.svg"));
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let [flag, dir] = &args[..] {
        if flag == "--svg" {
            draw(std::path::Path::new(dir));
        }
    } else if !args.is_empty() {
        eprintln!("usage: calibrate [--svg DIR]");
        std::process::exit(2);
    }
    println!("Table 2 — motor voltage vs speed (5 m stretch, timed)");
    println!(
        "{:>6} {:>12} {:>12} {:>8}",
        "volts", "thesis m/s", "sim m/s", "error"
    );
    for &(v, speed) in TABLE_2.iter().skip(1) {
        match timed_speed(v) {
            Some(s) => println!(
                "{v:>6.1} {speed:>12.4} {s:>12.4} {:>7.2}%",
                (s - speed) / speed * 100.0
            ),
            None => println!("{v:>6.1} {speed:>12.4} {:>12} {:>8}", "no motion", "-"),
        }
    }
    println!();
    println!("Table 1 — range vs sonar reading (box in front, 500 readings)");
    println!(
        "{:>7} {:>10} {:>10} {:>8}",
        "range", "thesis", "sim", "mean"
    );
    for &(r, lo, hi) in TABLE_1.iter() {
        let rs = readings(r);
        let (min, max) = (rs.iter().min().unwrap(), rs.iter().max().unwrap());
        let mean = rs.iter().map(|&x| f64::from(x)).sum::<f64>() / rs.len() as f64;
        println!(
            "{r:>7.2} {:>10} {:>10} {mean:>8.1}",
            format!("{lo}-{hi}"),
            format!("{min}-{max}")
        );
    }
}
