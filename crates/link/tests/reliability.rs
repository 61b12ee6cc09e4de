//! Reliability over the simulated 1200 bit/s radio at a bit-error rate of
//! 1e-3 with 10 % frame loss: 1000 path and 1000 map downloads complete,
//! every delivered message is byte-identical to what was sent, no command
//! is executed twice, and every stop reaches the robot within 2 s of
//! simulated time.

use fuzzynav_link::transport::{RadioConfig, SimRadio};
use fuzzynav_link::{
    ArqConfig, Client, MapObject, Message, ObjectKind, Responder, Transport, Version, WirePoint,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::thread;
use std::time::Duration;

fn random_path(rng: &mut ChaCha8Rng) -> Vec<WirePoint> {
    let n = rng.gen_range(2..=12);
    let mut pts = Vec::with_capacity(n);
    let mut p = WirePoint::new(rng.gen_range(0..100), rng.gen_range(0..100));
    for _ in 0..n {
        pts.push(p);
        p = WirePoint::new(p.x + rng.gen_range(1..40), p.y + rng.gen_range(-30..30));
    }
    pts
}

fn random_map(rng: &mut ChaCha8Rng) -> Vec<MapObject> {
    (0..rng.gen_range(1..=6))
        .map(|_| {
            let c = WirePoint::new(rng.gen_range(0..400), rng.gen_range(0..400));
            if rng.gen_bool(0.3) {
                MapObject::circle(c, rng.gen_range(2..20))
            } else {
                MapObject {
                    kind: ObjectKind::Polygon,
                    points: (0..rng.gen_range(3..=8))
                        .map(|_| {
                            WirePoint::new(
                                c.x + rng.gen_range(-20..20),
                                c.y + rng.gen_range(-20..20),
                            )
                        })
                        .collect(),
                }
            }
        })
        .collect()
}

#[test]
fn thousand_downloads_over_a_noisy_radio() {
    const DOWNLOADS: usize = 1000;
    let radio = RadioConfig {
        bit_error_rate: 1e-3,
        frame_loss: 0.10,
        ..RadioConfig::default()
    };
    let (mut pc_end, mut robot_end) = SimRadio::pair(radio, 0x5EED);

    // What the PC will send, in order, decided up front.
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut plan = Vec::new();
    for i in 0..DOWNLOADS {
        plan.push(Message::DownloadPath(random_path(&mut rng)));
        plan.push(Message::DownloadMap(random_map(&mut rng)));
        if i % 10 == 9 {
            plan.push(Message::stop());
        }
    }
    let expected = plan.clone();

    // The robot: record each executed request with the time it arrived.
    let robot = thread::spawn(move || {
        let mut responder = Responder::new(Version::V2, 8192);
        let mut executed: Vec<(Message, Duration)> = Vec::new();
        let mut buf = vec![0u8; 2048];
        let mut out = Vec::new();
        // An error means the PC is done and gone.
        while let Ok(n) = robot_end.recv(&mut buf, Duration::from_secs(60)) {
            let now = robot_end.now();
            responder.handle(&buf[..n], &mut out, &mut |m| {
                executed.push((m, now));
                Message::Ack
            });
            if !out.is_empty() {
                robot_end.send(&out).unwrap();
                out.clear();
            }
        }
        (executed, responder.stats(), responder.decoder_stats())
    });

    // The PC: every request must complete; note when each stop was issued.
    let pc = thread::spawn(move || {
        let mut client = Client::new(&mut pc_end, ArqConfig::default());
        let mut stop_issued = Vec::new();
        for msg in &plan {
            if *msg == Message::stop() {
                stop_issued.push(client.now());
            }
            let reply = client.request(msg).expect("request failed");
            assert_eq!(reply, Message::Ack);
        }
        let stats = client.stats();
        drop(client);
        let radio = pc_end.stats();
        (stop_issued, stats, radio)
    });

    let (stop_issued, client_stats, radio_stats) = pc.join().unwrap();
    let (executed, robot_stats, robot_decoder) = robot.join().unwrap();

    // The channel really was noisy, both ways.
    assert!(radio_stats[0].corrupted > 500, "{radio_stats:?}");
    assert!(radio_stats[0].lost > 500, "{radio_stats:?}");
    assert!(radio_stats[1].corrupted > 100 && radio_stats[1].lost > 100);
    assert!(robot_decoder.corrupt > 500, "{robot_decoder:?}");
    assert!(client_stats.retransmissions > 1000, "{client_stats:?}");

    // Exactly the planned commands, once each, in order, byte-identical:
    // zero damaged frames accepted, zero duplicates executed.
    let corrupt_accepted = executed
        .iter()
        .zip(&expected)
        .filter(|((got, _), want)| got != *want)
        .count();
    assert_eq!(corrupt_accepted, 0);
    assert_eq!(executed.len(), expected.len());
    assert!(
        robot_stats.duplicates > 0,
        "retransmissions did reach the robot"
    );

    // Every stop reached the robot within 2 s of being issued.
    let arrivals: Vec<Duration> = executed
        .iter()
        .filter(|(m, _)| *m == Message::stop())
        .map(|(_, t)| *t)
        .collect();
    assert_eq!(arrivals.len(), stop_issued.len());
    let worst = arrivals
        .iter()
        .zip(&stop_issued)
        .map(|(a, s)| *a - *s)
        .max()
        .unwrap();
    assert!(
        worst < Duration::from_secs(2),
        "worst stop latency {worst:?}"
    );
    eprintln!(
        "downloads {DOWNLOADS}, requests {}, frames sent {}, retransmissions {}, \
         corrupt frames rejected by the robot {}, duplicates suppressed {}, \
         worst stop latency {worst:?}",
        client_stats.requests,
        client_stats.frames_sent,
        client_stats.retransmissions,
        robot_decoder.corrupt,
        robot_stats.duplicates
    );
}
