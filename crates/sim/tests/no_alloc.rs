//! A control cycle allocates nothing once the simulator has warmed up
//! (logging off): a counting global allocator checks it.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use fuzzynav_geom::{Circle, Pose, Rect, Shape, Vec2};
use fuzzynav_hal::{MotorCommand, RobotIo};
use fuzzynav_sim::{Mapping, RobotBody, SimConfig, Simulator, StaticObstacle};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Count only this test thread's allocations (the test harness has
    /// threads of its own).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn control_cycles_do_not_allocate() {
    let mut cfg = SimConfig::new(
        SimConfig::rectangle(6.0, 6.0),
        RobotBody::tag(Pose::new(1.0, 3.0, 0.0)).with_ring(16),
    );
    for i in 0..12 {
        let c = Vec2::new(2.0 + 0.35 * i as f64, if i % 2 == 0 { 2.4 } else { 3.6 });
        cfg.obstacles.push(StaticObstacle {
            shape: if i % 3 == 0 {
                Shape::Circle(Circle::new(c, 0.15).unwrap())
            } else {
                Shape::Rect(Rect::from_center_size(c, 0.3, 0.3).unwrap())
            },
            mapping: Mapping::Unmapped,
        });
    }
    // A wall across the way, to bump into.
    cfg.obstacles.push(StaticObstacle {
        shape: Shape::Rect(Rect::new(Vec2::new(5.5, 0.5), Vec2::new(5.7, 5.5)).unwrap()),
        mapping: Mapping::Known,
    });
    cfg.sonar.crosstalk = 0.3;
    cfg.drive.speed_noise = 0.02;
    cfg.drive.slip_noise = 0.01;
    let mut sim = Simulator::from_config(cfg, 3).unwrap();
    let cycle = |sim: &mut Simulator| {
        for i in 0..sim.pod_count() {
            sim.read_pod(i).unwrap();
        }
        sim.read_and_clear_encoders().unwrap();
        sim.wait(Duration::from_millis(200)).unwrap();
    };
    sim.write_motors(MotorCommand::forward(0x50, 0x50)).unwrap();
    for _ in 0..20 {
        cycle(&mut sim); // warm-up: scratch buffers reach their size
    }
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    for _ in 0..150 {
        cycle(&mut sim); // drives into the wall and pushes on
    }
    COUNTING.with(|c| c.set(false));
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert!(
        !sim.collisions().is_empty(),
        "the run must include a collision"
    );
    // Each new collision appends to the collision list (amortised growth).
    let collision_growth = sim.collisions().len();
    assert!(
        after - before <= collision_growth,
        "{} allocations in 150 cycles",
        after - before
    );
}
