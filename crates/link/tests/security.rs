//! The robot side under hostile or broken input: oversized frames are
//! dropped and counted, payloads that pass their CRC but do not decode are
//! refused with the reason (not SEND_AGAIN: resending the same bytes cannot
//! help), frames with reserved flag bits are refused, frames of a session
//! that is not the current one are refused, and a path or map that fails
//! validation is refused and never reaches the program.

mod common;

use common::Script;
use fuzzynav_link::message::kind;
use fuzzynav_link::{
    v2, ArqConfig, Client, Decoder, Event, LinkError, MapObject, Message, ObjectKind, Refusal,
    RefusalCode, Responder, Version, WirePoint,
};

fn enc(kind: u8, flags: u8, seq: u8, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    v2::encode_frame(kind, flags, seq, payload, &mut out).unwrap();
    out
}

fn replies(bytes: &[u8]) -> Vec<Message> {
    let mut d = Decoder::new(Version::V2);
    let mut ev = Vec::new();
    d.push(bytes, &mut ev);
    ev.into_iter()
        .filter_map(|e| match e {
            Event::Frame(f) => Message::decode(Version::V2, f.kind, &f.payload).ok(),
            Event::Corrupt => None,
        })
        .collect()
}

#[test]
fn oversized_frames_are_dropped_and_counted() {
    let mut r = Responder::new(Version::V2, 8192);
    let mut out = Vec::new();
    // A frame start followed by 5000 non-DLE bytes: more than any frame.
    let mut flood = vec![0x10, 0x02];
    flood.extend(std::iter::repeat_n(0x41, 5000));
    r.handle(&flood, &mut out, &mut |_| panic!("flood reached the robot"));
    assert_eq!(r.decoder_stats().oversized, 1);
    assert!(out.is_empty());
    // The robot still answers the next good frame.
    r.handle(
        &enc(kind::RQST_SENSOR_INF, 0x02, 0, &[]),
        &mut out,
        &mut |_| Message::Ack,
    );
    assert_eq!(replies(&out), vec![Message::Ack]);
}

fn refusal_reason(bytes: &[u8]) -> (RefusalCode, String) {
    match &replies(bytes)[..] {
        [Message::Refused(r)] => (r.code, r.reason.clone()),
        other => panic!("expected one refusal, got {other:?}"),
    }
}

#[test]
fn malformed_payload_is_refused_with_the_reason_and_not_executed() {
    let mut r = Responder::new(Version::V2, 8192);
    let mut out = Vec::new();
    // A path payload of 5 bytes (not a multiple of 4), CRC correct.
    r.handle(
        &enc(kind::DOWNLOAD_PATH, 0x02, 0, &[1, 2, 3, 4, 5]),
        &mut out,
        &mut |_| panic!("malformed path executed"),
    );
    let (code, why) = refusal_reason(&out);
    assert_eq!(code, RefusalCode::InvalidPath);
    assert!(why.contains("unexpected bytes"), "{why}");
    assert_eq!(r.stats().malformed, 1);
    assert_eq!(r.stats().send_again, 0);
    // A map whose object count promises more than there is.
    out.clear();
    r.handle(
        &enc(kind::DOWNLOAD_MAP, 0x02, 1, &[200, 0, 1, 0]),
        &mut out,
        &mut |_| panic!("malformed map executed"),
    );
    let (code, why) = refusal_reason(&out);
    assert_eq!(code, RefusalCode::InvalidMap);
    assert!(why.contains("truncated"), "{why}");
}

/// Issue 15, item 5: paths over the limit and absurd map counts were
/// answered SEND_AGAIN ("damaged"); they are refused, saying why.
#[test]
fn paths_over_the_limit_and_absurd_map_counts_are_refused_saying_why() {
    let path = |n: usize| -> Vec<u8> {
        (0..n)
            .flat_map(|i| {
                let x = (i % 100) as i16;
                [x.to_le_bytes(), (i as i16 / 100).to_le_bytes()].concat()
            })
            .collect()
    };
    for n in [1025usize, 2048] {
        let mut r = Responder::new(Version::V2, 8192);
        let mut out = Vec::new();
        let payload = path(n);
        // Fragments of at most 1024 bytes, as a PC sends them.
        let chunks: Vec<&[u8]> = payload.chunks(1024).collect();
        for (i, c) in chunks.iter().enumerate() {
            let mut flags = if i == 0 { v2::flags::FIRST } else { 0 };
            if i + 1 < chunks.len() {
                flags |= v2::flags::MORE;
            }
            out.clear();
            r.handle(
                &enc(kind::DOWNLOAD_PATH, flags, i as u8, c),
                &mut out,
                &mut |_| panic!("a path of {n} points executed"),
            );
        }
        let (code, why) = refusal_reason(&out);
        assert_eq!(code, RefusalCode::TooLarge, "{n} points");
        assert!(
            why.contains(&format!("{n} points")) && why.contains("1024"),
            "{why}"
        );
    }
    let mut r = Responder::new(Version::V2, 8192);
    let mut out = Vec::new();
    r.handle(
        &enc(kind::DOWNLOAD_MAP, v2::flags::FIRST, 0, &[0xFF, 0xFF]),
        &mut out,
        &mut |_| panic!("a map of 65535 objects executed"),
    );
    let (code, why) = refusal_reason(&out);
    assert_eq!(code, RefusalCode::TooLarge);
    assert!(
        why.contains("65535 objects") && why.contains("255"),
        "{why}"
    );
    assert_eq!(r.stats().send_again, 0);
}

/// Issue 15, item 5: v2 frames with reserved flag bits set were accepted
/// and acknowledged.
#[test]
fn frames_with_reserved_flag_bits_are_refused() {
    for bit in [0x10u8, 0x20, 0x40, 0x80] {
        let mut r = Responder::new(Version::V2, 8192);
        let mut out = Vec::new();
        r.handle(
            &enc(
                kind::DOWNLOAD_MOTORS,
                v2::flags::URGENT | v2::flags::FIRST | bit,
                3,
                &[0; 4],
            ),
            &mut out,
            &mut |_| panic!("a frame with flag 0x{bit:02X} executed"),
        );
        let (_, why) = refusal_reason(&out);
        assert!(why.contains(&format!("0x{bit:02X}")), "{why}");
        assert_eq!(r.stats().executed, 0);
    }
}

/// A frame carrying the session flag with the current id runs; the same
/// request under an old or made-up id, or (with sessions required) with
/// none, is refused and never reaches the program.
#[test]
fn only_frames_of_the_current_session_are_executed() {
    use fuzzynav_link::SessionPolicy;
    let mut r = Responder::new(Version::V2, 8192).with_sessions(SessionPolicy::Required);
    let mut out = Vec::new();
    let mut executed = 0;
    let poll = |seq: u8, session: Option<u32>| {
        let (flags, body) = match session {
            Some(id) => (
                v2::flags::FIRST | v2::flags::SESSION,
                id.to_le_bytes().to_vec(),
            ),
            None => (v2::flags::FIRST, Vec::new()),
        };
        enc(kind::RQST_SENSOR_INF, flags, seq, &body)
    };
    // No session yet: refused.
    r.handle(&poll(0, None), &mut out, &mut |_| {
        panic!("ran without a session")
    });
    assert!(refusal_reason(&out).1.contains("OPEN_SESSION"));
    // Open one; its id is in the SESSION reply.
    let open = |seq: u8| enc(kind::OPEN_SESSION, v2::flags::FIRST, seq, &[]);
    out.clear();
    r.handle(&open(1), &mut out, &mut |_| panic!());
    let [Message::Session(first)] = replies(&out)[..] else {
        panic!("{:?}", replies(&out))
    };
    assert_eq!(r.session(), Some(first));
    // A retransmitted OPEN_SESSION gets the same id, not a new session.
    out.clear();
    r.handle(&open(1), &mut out, &mut |_| panic!());
    assert_eq!(replies(&out), vec![Message::Session(first)]);
    out.clear();
    r.handle(&poll(2, Some(first)), &mut out, &mut |_| {
        executed += 1;
        Message::Ack
    });
    assert_eq!((replies(&out), executed), (vec![Message::Ack], 1));
    // A second PC takes over the line: the first one's frames are refused.
    out.clear();
    r.handle(&open(3), &mut out, &mut |_| panic!());
    let [Message::Session(second)] = replies(&out)[..] else {
        panic!()
    };
    assert_ne!(first, second);
    for (seq, id) in [(4, Some(first)), (5, Some(first ^ 0x5A5A)), (6, None)] {
        out.clear();
        r.handle(&poll(seq, id), &mut out, &mut |_| {
            panic!("stale frame executed")
        });
        assert!(
            refusal_reason(&out).1.contains("session"),
            "{:?}",
            replies(&out)
        );
    }
}

#[test]
fn invalid_path_is_refused_before_the_program_sees_it() {
    let mut r = Responder::new(Version::V2, 8192);
    let mut out = Vec::new();
    let one_point = Message::DownloadPath(vec![WirePoint::new(3, 3)]);
    let payload = one_point.payload(Version::V2).unwrap();
    r.handle(
        &enc(kind::DOWNLOAD_PATH, 0x02, 0, &payload),
        &mut out,
        &mut |_| panic!("invalid path executed"),
    );
    let got = replies(&out);
    assert!(matches!(
        &got[..],
        [Message::Refused(Refusal {
            code: RefusalCode::InvalidPath,
            ..
        })]
    ));
    assert_eq!(r.stats().refused, 1);
}

#[test]
fn a_refusal_from_the_program_reaches_the_pc_as_an_error() {
    // The program refuses a map (say, outside its arena): the client
    // reports it as LinkError::Refused with the reason.
    let mut script = Script::default();
    let refusal = Message::Refused(Refusal::new(
        RefusalCode::InvalidMap,
        "object 0 outside the arena",
    ));
    script.input.push_back(enc(
        kind::REFUSED,
        0,
        0,
        &refusal.payload(Version::V2).unwrap(),
    ));
    let mut c = Client::new(script, ArqConfig::default());
    let map = [MapObject {
        kind: ObjectKind::Polygon,
        points: vec![
            WirePoint::new(0, 0),
            WirePoint::new(9, 0),
            WirePoint::new(0, 9),
        ],
    }];
    match c.download_map(&map) {
        Err(LinkError::Refused { what, reason }) => {
            assert_eq!(what, "DOWNLOAD_MAP");
            assert!(reason.contains("outside the arena"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_message_too_large_for_the_robot_is_refused() {
    let mut r = Responder::new(Version::V2, 100);
    let mut out = Vec::new();
    r.handle(
        &enc(kind::DOWNLOAD_PATH, 0x02 | 0x04, 0, &[0; 64]),
        &mut out,
        &mut |_| panic!(),
    );
    r.handle(
        &enc(kind::DOWNLOAD_PATH, 0x04, 1, &[0; 64]),
        &mut out,
        &mut |_| panic!(),
    );
    let got = replies(&out);
    assert_eq!(got[0], Message::Ack);
    assert!(matches!(
        &got[1],
        Message::Refused(Refusal {
            code: RefusalCode::TooLarge,
            ..
        })
    ));
}

#[test]
fn client_gives_up_with_a_typed_error_when_nobody_answers() {
    let cfg = ArqConfig {
        max_attempts: 3,
        ..ArqConfig::default()
    };
    let mut c = Client::new(Script::default(), cfg);
    match c.stop() {
        Err(LinkError::NoReply { what, attempts }) => {
            assert_eq!((what, attempts), ("DOWNLOAD_MOTORS", 3));
        }
        other => panic!("{other:?}"),
    }
    // Three attempts of two copies each.
    assert_eq!(c.stats().frames_sent, 6);
}
