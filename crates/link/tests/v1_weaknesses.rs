//! The thesis protocol's three weaknesses (DESIGN.md, "Link"), each shown
//! happening in v1 and not in v2.

use fuzzynav_link::{v1, v2, Decoder, Event, Message, Responder, Version, WirePoint};

fn events(version: Version, bytes: &[u8]) -> Vec<Event> {
    let mut d = Decoder::new(version);
    let mut ev = Vec::new();
    d.push(bytes, &mut ev);
    ev
}

/// A path whose data bytes hold `DLE STX F3 04 00 00 00 00 00 00 00`: a
/// complete, correctly summed v1 stop frame.
fn path_hiding_a_stop() -> Message {
    Message::DownloadPath(vec![
        WirePoint::new(0x0210, 0x04F3), // 10 02 F3 04
        WirePoint::new(0, 0),           // 00 00 00 00
        WirePoint::new(0, 0x0500),      // 00 00 00 05
    ])
}

#[test]
fn v1_dle_stx_in_data_breaks_framing() {
    let msg = path_hiding_a_stop();
    let mut f = Vec::new();
    v1::encode_frame(msg.type_byte(), &msg.payload(Version::V1).unwrap(), &mut f).unwrap();
    // In sync, v1 reads the frame correctly...
    assert!(matches!(&events(Version::V1, &f)[..], [Event::Frame(fr)] if fr.kind == 0xF1));
    // ...but lose the first byte (the DLE) and the receiver, hunting for
    // DLE STX, finds one inside the data: it accepts a stop command the PC
    // never sent, with a valid checksum.
    let ev = events(Version::V1, &f[1..]);
    let phantom = ev.iter().find_map(|e| match e {
        Event::Frame(fr) => Some(Message::decode(Version::V1, fr.kind, &fr.payload).unwrap()),
        Event::Corrupt => None,
    });
    assert_eq!(phantom, Some(Message::stop()));
}

#[test]
fn v2_stuffing_keeps_data_from_faking_a_frame() {
    let msg = path_hiding_a_stop();
    let mut f = Vec::new();
    v2::encode_frame(
        msg.type_byte(),
        v2::flags::FIRST,
        0,
        &msg.payload(Version::V2).unwrap(),
        &mut f,
    )
    .unwrap();
    // Every way of losing the frame's start yields no frame at all.
    for cut in 1..f.len() {
        for e in events(Version::V2, &f[cut..]) {
            assert!(!matches!(e, Event::Frame(_)), "cut {cut} gave a frame");
        }
    }
}

#[test]
fn v1_sum_passes_reordered_bytes_v2_crc_does_not() {
    let msg = Message::DownloadPath(vec![WirePoint::new(10, 25), WirePoint::new(32, 7)]);
    let payload = msg.payload(Version::V1).unwrap();

    let mut f1 = Vec::new();
    v1::encode_frame(msg.type_byte(), &payload, &mut f1).unwrap();
    // Swap the x bytes of the first point (0x0A 0x00 → 0x00 0x0A): x
    // becomes 2560 dm. Same sum.
    f1.swap(5, 6);
    let ev = events(Version::V1, &f1);
    let [Event::Frame(fr)] = &ev[..] else {
        panic!("{ev:?}")
    };
    let got = Message::decode(Version::V1, fr.kind, &fr.payload).unwrap();
    assert_eq!(
        got,
        Message::DownloadPath(vec![WirePoint::new(2560, 25), WirePoint::new(32, 7)])
    );

    let mut f2 = Vec::new();
    v2::encode_frame(msg.type_byte(), v2::flags::FIRST, 0, &payload, &mut f2).unwrap();
    f2.swap(7, 8); // the same two payload bytes
    assert_eq!(events(Version::V2, &f2), vec![Event::Corrupt]);
}

fn execute_twice(version: Version) -> (u32, Vec<u8>, Vec<u8>) {
    // The PC sends a path; the robot executes it and ACKs; the ACK is lost
    // on the radio, so the PC sends the same frame again.
    let msg = Message::DownloadPath(vec![WirePoint::new(10, 25), WirePoint::new(32, 7)]);
    let payload = msg.payload(version).unwrap();
    let mut frame = Vec::new();
    match version {
        Version::V1 => v1::encode_frame(msg.type_byte(), &payload, &mut frame).unwrap(),
        Version::V2 => {
            v2::encode_frame(msg.type_byte(), v2::flags::FIRST, 3, &payload, &mut frame).unwrap()
        }
    }
    let mut robot = Responder::new(version, 8192);
    let mut executed = 0;
    let mut handler = |_m: Message| {
        executed += 1;
        Message::Ack
    };
    let mut first = Vec::new();
    robot.handle(&frame, &mut first, &mut handler); // reply lost
    let mut second = Vec::new();
    robot.handle(&frame, &mut second, &mut handler); // retransmission
    (executed, first, second)
}

#[test]
fn v1_lost_ack_duplicates_the_command() {
    let (executed, _, _) = execute_twice(Version::V1);
    assert_eq!(
        executed, 2,
        "v1 cannot tell a retransmission from a new path"
    );
}

#[test]
fn v2_lost_ack_is_answered_from_the_cache() {
    let (executed, first, second) = execute_twice(Version::V2);
    assert_eq!(executed, 1);
    assert_eq!(first, second, "the retransmission gets the very same ACK");
}
