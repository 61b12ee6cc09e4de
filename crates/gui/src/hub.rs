//! The one robot every page sees: shared scene, plan and run state, the run
//! thread, and the broadcast channel that fans telemetry out to the pages.
//!
//! **Design decision:** the run thread never waits on a page. Each message
//! is serialised once and put on a bounded `tokio::sync::broadcast`
//! channel, whose `send` never blocks; a page that falls behind loses the
//! oldest messages (`Lagged`) and is sent a fresh snapshot instead, and a
//! page that vanishes simply drops its receiver. The run's frames are also
//! kept here, so a page that joins mid-run (a second tab) draws the whole
//! trail so far; it is sent to the page in pieces ([`Hub::snapshot_head`],
//! [`Hub::frames_after`]), each serialised only when the page has taken
//! the last, so what a page that does not read costs is bounded.

use super::backend::{Backend, Drive, Step};
use super::protocol::{frames_json, PlanMsg, RunState, Scene, ServerMsg, FRAMES_PER_MESSAGE};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};
use tokio::sync::broadcast;

/// Messages buffered per page before the slowest page starts lagging.
pub const CHANNEL_CAPACITY: usize = 1024;
/// Frames kept for late joiners (at 5 Hz, over an hour of driving).
pub const MAX_FRAMES: usize = 20_000;

/// Shared state behind the lock.
struct Shared {
    scene: Scene,
    plan: Option<PlanMsg>,
    run: RunState,
    /// Counts runs started, so a page being sent a trail in pieces notices
    /// when a new run replaced it.
    run_id: u64,
    stop: Option<Arc<AtomicBool>>,
}

/// The shared robot and its subscribers.
pub struct Hub {
    backend: Arc<dyn Backend>,
    tx: broadcast::Sender<Arc<str>>,
    shared: Mutex<Shared>,
}

impl Hub {
    /// A hub showing `scene`, with nothing planned or running.
    pub fn new(backend: Arc<dyn Backend>, scene: Scene) -> Arc<Hub> {
        let (tx, _) = broadcast::channel(CHANNEL_CAPACITY);
        Arc::new(Hub {
            backend,
            tx,
            shared: Mutex::new(Shared {
                scene,
                plan: None,
                run: RunState {
                    running: false,
                    pods: Vec::new(),
                    track_width: 0.0,
                    frames: Vec::new(),
                    summary: None,
                },
                run_id: 0,
                stop: None,
            }),
        })
    }

    /// The backend (scenario conversion, planning, fuzzy viewer).
    pub fn backend(&self) -> &Arc<dyn Backend> {
        &self.backend
    }

    fn lock(&self) -> MutexGuard<'_, Shared> {
        // A panic while holding the lock leaves plain data behind; keep going.
        self.shared.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Subscribe to broadcasts. Subscribe before taking the snapshot, so
    /// nothing falls between the two (pages drop frames they already have).
    pub fn subscribe(&self) -> broadcast::Receiver<Arc<str>> {
        self.tx.subscribe()
    }

    /// Everything a newly connected (or lagging) page needs.
    pub fn snapshot(&self) -> ServerMsg {
        let s = self.lock();
        ServerMsg::Snapshot {
            scene: s.scene.clone(),
            planners: self.backend.planners(),
            controllers: self.backend.controllers(),
            plan: s.plan.clone(),
            run: s.run.clone(),
            robot: self.backend.robot_name(),
        }
    }

    /// What a page is sent first: the snapshot without the run's frames
    /// (`run.frames` empty), and the run it belongs to. The frames follow
    /// in pieces ([`Hub::frames_after`]), so no page ever holds a copy of
    /// the whole trail.
    pub fn snapshot_head(&self) -> (ServerMsg, u64) {
        let s = self.lock();
        let head = ServerMsg::Snapshot {
            scene: s.scene.clone(),
            planners: self.backend.planners(),
            controllers: self.backend.controllers(),
            plan: s.plan.clone(),
            run: RunState {
                running: s.run.running,
                pods: s.run.pods.clone(),
                track_width: s.run.track_width,
                frames: Vec::new(),
                summary: s.run.summary.clone(),
            },
            robot: self.backend.robot_name(),
        };
        (head, s.run_id)
    }

    /// The `frames` message with run `run`'s frames from index `from` on
    /// (at most [`FRAMES_PER_MESSAGE`]) and how many it holds; `None` when
    /// there are no more, or another run has started since.
    pub fn frames_after(&self, run: u64, from: usize) -> Option<(String, usize)> {
        let s = self.lock();
        if s.run_id != run || from >= s.run.frames.len() {
            return None;
        }
        let to = (from + FRAMES_PER_MESSAGE).min(s.run.frames.len());
        Some((frames_json(&s.run.frames[from..to]), to - from))
    }

    /// Send to every page. Never blocks; with no pages it is a no-op.
    pub fn broadcast(&self, msg: &ServerMsg) {
        let _ = self.tx.send(Arc::from(msg.to_json()));
    }

    /// Replace the shared scene and tell every page.
    pub fn set_scene(&self, scene: Scene) {
        self.lock().scene = scene.clone();
        self.broadcast(&ServerMsg::Scene { scene });
    }

    /// Plan on `scene`; on success the scene and plan become shared.
    pub fn plan(&self, scene: Scene) -> Result<PlanMsg, String> {
        let plan = self.backend.plan(&scene)?;
        {
            let mut s = self.lock();
            s.scene = scene.clone();
            s.plan = Some(plan.clone());
        }
        self.broadcast(&ServerMsg::Scene { scene });
        self.broadcast(&ServerMsg::Plan { plan: plan.clone() });
        Ok(plan)
    }

    /// Plan, then start driving on a background thread. Fails (changing
    /// nothing) when a run is already going or planning fails.
    pub fn start(self: &Arc<Self>, scene: Scene, speed: f64) -> Result<(), String> {
        self.start_as(scene, speed, None)
    }

    /// As [`Hub::start`], driven by `profile` (the page's profile select;
    /// `None`: the scene's own).
    pub fn start_as(
        self: &Arc<Self>,
        scene: Scene,
        speed: f64,
        profile: Option<fuzzynav_nav::Profile>,
    ) -> Result<(), String> {
        if self.lock().run.running {
            return Err("the robot is already running: stop it first".into());
        }
        let (plan, drive) = self.backend.start_as(&scene, profile)?;
        let speed = if drive.realtime() { 1.0 } else { speed };
        let stop = Arc::new(AtomicBool::new(false));
        {
            let mut s = self.lock();
            if s.run.running {
                return Err("the robot is already running: stop it first".into());
            }
            s.scene = scene.clone();
            s.plan = Some(plan.clone());
            self.broadcast(&ServerMsg::Scene { scene });
            self.broadcast(&ServerMsg::Plan { plan });
            s.run = RunState {
                running: true,
                pods: drive.pods(),
                track_width: drive.track_width(),
                frames: Vec::new(),
                summary: None,
            };
            s.run_id += 1;
            s.stop = Some(stop.clone());
            self.broadcast(&ServerMsg::RunStarted {
                pods: s.run.pods.clone(),
                track_width: s.run.track_width,
                speed,
            });
        }
        let hub = Arc::clone(self);
        std::thread::Builder::new()
            .name("fuzzynav-run".into())
            .spawn(move || hub.drive(drive, speed, stop))
            .map_err(|e| format!("cannot start the run thread: {e}"))?;
        Ok(())
    }

    /// Ask the run to stop; returns false when nothing was running.
    pub fn stop(&self) -> bool {
        match &self.lock().stop {
            Some(flag) => {
                flag.store(true, Ordering::SeqCst);
                true
            }
            None => false,
        }
    }

    /// The run loop: one `step` per control cycle, paced to `speed` times
    /// real time, until the drive reports an end or a stop is asked for.
    fn drive(&self, mut drive: Box<dyn Drive>, speed: f64, stop: Arc<AtomicBool>) {
        let cycle = drive.cycle_seconds();
        let began = Instant::now();
        let mut n: u64 = 0;
        let summary = loop {
            if stop.load(Ordering::SeqCst) {
                break drive.stop();
            }
            match drive.step() {
                Step::Frame(frame) => {
                    {
                        let mut s = self.lock();
                        if s.run.frames.len() < MAX_FRAMES {
                            s.run.frames.push(frame.clone());
                        }
                    }
                    self.broadcast(&ServerMsg::Telemetry { frame });
                }
                Step::Done(summary) => break summary,
            }
            n += 1;
            let due = began + Duration::from_secs_f64(n as f64 * cycle / speed);
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
        };
        {
            let mut s = self.lock();
            s.run.running = false;
            s.run.summary = Some(summary.clone());
            s.stop = None;
        }
        self.broadcast(&ServerMsg::RunFinished { summary });
    }

    /// Whether a run is in progress.
    pub fn running(&self) -> bool {
        self.lock().run.running
    }

    /// Summary of the last finished run.
    #[cfg(test)]
    pub fn last_summary(&self) -> Option<super::protocol::RunSummary> {
        self.lock().run.summary.clone()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::backend::tests::{scene, FakeBackend};

    fn wait_until(what: &str, f: impl Fn() -> bool) {
        let t0 = Instant::now();
        while !f() {
            assert!(t0.elapsed() < Duration::from_secs(10), "timed out: {what}");
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    #[test]
    fn a_run_streams_frames_to_every_subscriber_and_ends() {
        let hub = Hub::new(Arc::new(FakeBackend::new(20)), scene());
        let mut a = hub.subscribe();
        let mut b = hub.subscribe();
        hub.start(scene(), 100.0).unwrap();
        wait_until("run ends", || !hub.running());
        let count = |rx: &mut broadcast::Receiver<Arc<str>>| {
            let mut frames = 0;
            while let Ok(m) = rx.try_recv() {
                frames += m.contains(r#""type":"telemetry""#) as usize;
            }
            frames
        };
        assert_eq!(count(&mut a), 20);
        assert_eq!(count(&mut b), 20);
        assert_eq!(hub.last_summary().unwrap().outcome, "reached");
        // A page joining afterwards sees the whole trail.
        let ServerMsg::Snapshot { run, plan, .. } = hub.snapshot() else {
            panic!()
        };
        assert_eq!(run.frames.len(), 20);
        assert!(plan.is_some());
    }

    #[test]
    fn a_subscriber_that_never_reads_does_not_stall_the_run() {
        let hub = Hub::new(
            Arc::new(FakeBackend::fast(CHANNEL_CAPACITY as u64 * 3)),
            scene(),
        );
        let mut idle = hub.subscribe(); // never read until the end
        hub.start(scene(), 100.0).unwrap();
        wait_until("run ends", || !hub.running());
        assert!(matches!(
            idle.try_recv(),
            Err(broadcast::error::TryRecvError::Lagged(_))
        ));
        let ServerMsg::Snapshot { run, .. } = hub.snapshot() else {
            panic!()
        };
        assert_eq!(run.frames.len(), CHANNEL_CAPACITY * 3);
    }

    #[test]
    fn stop_ends_a_run_and_a_second_start_is_refused_meanwhile() {
        let hub = Hub::new(Arc::new(FakeBackend::new(1_000_000)), scene());
        hub.start(scene(), 1.0).unwrap();
        assert!(hub.start(scene(), 1.0).unwrap_err().contains("already"));
        assert!(hub.stop());
        wait_until("run stops", || !hub.running());
        assert_eq!(hub.last_summary().unwrap().outcome, "stopped");
        assert!(!hub.stop());
    }

    #[test]
    fn pacing_follows_the_speed_up() {
        // 10 cycles of 0.2 s at 10x: about 0.2 s of wall time.
        let hub = Hub::new(Arc::new(FakeBackend::new(10)), scene());
        let t0 = Instant::now();
        hub.start(scene(), 10.0).unwrap();
        wait_until("run ends", || !hub.running());
        assert!(
            t0.elapsed() >= Duration::from_millis(180),
            "{:?}",
            t0.elapsed()
        );
    }

    #[test]
    fn a_real_robot_runs_at_real_time_whatever_the_page_asks() {
        let mut backend = FakeBackend::new(4);
        backend.realtime = true;
        let hub = Hub::new(Arc::new(backend), scene());
        let mut rx = hub.subscribe();
        let t0 = Instant::now();
        hub.start(scene(), 100.0).unwrap();
        wait_until("run ends", || !hub.running());
        // 4 cycles of 0.2 s at 1x, not at 100x.
        assert!(
            t0.elapsed() >= Duration::from_millis(750),
            "{:?}",
            t0.elapsed()
        );
        let started = std::iter::from_fn(|| rx.try_recv().ok())
            .find(|m| m.contains(r#""type":"run_started""#))
            .unwrap();
        assert!(started.contains(r#""speed":1.0"#), "{started}");
    }

    #[test]
    fn a_failed_plan_changes_nothing() {
        let hub = Hub::new(Arc::new(FakeBackend::new(5)), scene());
        let mut bad = scene();
        bad.planner = "nope".into();
        assert!(hub.start(bad, 1.0).is_err());
        assert!(!hub.running());
        let ServerMsg::Snapshot { plan, scene: s, .. } = hub.snapshot() else {
            panic!()
        };
        assert!(plan.is_none());
        assert_eq!(s, scene());
    }
}
