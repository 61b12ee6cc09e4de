//! The robot side under hostile or broken input: oversized frames are
//! dropped and counted, malformed payloads get SEND_AGAIN, a path or map
//! that fails validation is refused and never reaches the program.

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

#[test]
fn malformed_payload_gets_send_again_and_is_not_executed() {
    let mut r = Responder::new(Version::V2, 8192);
    let mut out = Vec::new();
    // A path payload of 5 bytes (not a multiple of 4), CRC correct.
    r.handle(
        &enc(kind::DOWNLOAD_PATH, 0x02, 0, &[1, 2, 3, 4, 5]),
        &mut out,
        &mut |_| panic!("malformed path executed"),
    );
    assert_eq!(replies(&out), vec![Message::SendAgain]);
    assert_eq!(r.stats().malformed, 1);
    // A map whose object count promises more than there is.
    out.clear();
    r.handle(
        &enc(kind::DOWNLOAD_MAP, 0x02, 1, &[200, 0, 1, 0]),
        &mut out,
        &mut |_| panic!("malformed map executed"),
    );
    assert_eq!(replies(&out), vec![Message::SendAgain]);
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
