//! Protocol v2 golden bytes. The CRCs were computed by hand with an
//! independent bitwise CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no
//! reflection, xorout 0); see docs/protocol.md for the layout:
//! `DLE STX | type flags seq len_lo len_hi payload crc_lo crc_hi | DLE ETX`,
//! every DLE between the delimiters doubled.

mod common;

use common::Script;
use fuzzynav_link::{
    v2, ArqConfig, Client, Decoder, Event, Message, Responder, Version, WirePoint,
};

const ACK_SEQ5: [u8; 11] = [
    0x10, 0x02, 0x01, 0x00, 0x05, 0x00, 0x00, 0xAD, 0x50, 0x10, 0x03,
];
const STOP_SEQ0: [u8; 15] = [
    0x10, 0x02, 0xF3, 0x03, 0x00, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x8B, 0xEF, 0x10, 0x03,
];
// Path (16, 25), (32, 7) dm, seq 7: the x = 16 = 0x10 byte is stuffed.
const PATH_SEQ7: [u8; 20] = [
    0x10, 0x02, 0xF1, 0x02, 0x07, 0x08, 0x00, 0x10, 0x10, 0x00, 0x19, 0x00, 0x20, 0x00, 0x07, 0x00,
    0xD4, 0x1D, 0x10, 0x03,
];
const RQST_SEQ42: [u8; 11] = [
    0x10, 0x02, 0x03, 0x02, 0x2A, 0x00, 0x00, 0xB1, 0x53, 0x10, 0x03,
];
const SEND_AGAIN_NO_SEQ: [u8; 11] = [
    0x10, 0x02, 0x02, 0x80, 0x00, 0x00, 0x00, 0xB7, 0x88, 0x10, 0x03,
];

fn enc(kind: u8, flags: u8, seq: u8, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    v2::encode_frame(kind, flags, seq, payload, &mut out).unwrap();
    out
}

#[test]
fn encoder_matches_hand_built_frames() {
    assert_eq!(enc(0x01, 0, 5, &[]), ACK_SEQ5);
    assert_eq!(enc(0xF3, 0x03, 0, &[0, 0, 0, 0]), STOP_SEQ0);
    assert_eq!(
        enc(0xF1, 0x02, 7, &[0x10, 0, 0x19, 0, 0x20, 0, 0x07, 0]),
        PATH_SEQ7
    );
    assert_eq!(enc(0x03, 0x02, 42, &[]), RQST_SEQ42);
    assert_eq!(enc(0x02, 0x80, 0, &[]), SEND_AGAIN_NO_SEQ);
}

#[test]
fn decoder_reads_hand_built_frames() {
    let mut d = Decoder::new(Version::V2);
    let mut ev = Vec::new();
    d.push(&PATH_SEQ7, &mut ev);
    let [Event::Frame(f)] = &ev[..] else {
        panic!("{ev:?}")
    };
    assert_eq!((f.kind, f.flags, f.seq), (0xF1, 0x02, 7));
    assert_eq!(
        Message::decode(Version::V2, f.kind, &f.payload).unwrap(),
        Message::DownloadPath(vec![WirePoint::new(16, 25), WirePoint::new(32, 7)])
    );
}

#[test]
fn client_stop_is_two_copies_of_the_golden_frame() {
    let mut script = Script::default();
    let ack_urgent = enc(0x01, v2::flags::URGENT, 0, &[]);
    script.input.push_back(ack_urgent);
    let mut c = Client::new(script, ArqConfig::default());
    c.stop().unwrap();
    let t = c.into_transport();
    assert_eq!(t.sent, vec![STOP_SEQ0.to_vec(), STOP_SEQ0.to_vec()]);
}

#[test]
fn responder_answers_the_golden_request_with_the_golden_ack() {
    let mut r = Responder::new(Version::V2, 8192);
    let mut out = Vec::new();
    let mut got = Vec::new();
    let frame = enc(0xF1, 0x02, 5, &[0x10, 0, 0x19, 0, 0x20, 0, 0x07, 0]);
    r.handle(&frame, &mut out, &mut |m| {
        got.push(m);
        Message::Ack
    });
    assert_eq!(out, ACK_SEQ5);
    assert_eq!(got.len(), 1);
}

#[test]
fn a_damaged_frame_gets_send_again_without_seq() {
    let mut r = Responder::new(Version::V2, 8192);
    let mut out = Vec::new();
    let mut bad = PATH_SEQ7;
    bad[10] ^= 0x04; // one bit in the payload
    r.handle(&bad, &mut out, &mut |_| {
        panic!("a damaged frame reached the robot")
    });
    assert_eq!(out, SEND_AGAIN_NO_SEQ);
}

#[test]
fn client_fragments_and_reassembly_round_trip() {
    // A 300-byte path in 64-byte fragments: FIRST on the first, MORE on
    // all but the last, consecutive sequence numbers.
    let points: Vec<WirePoint> = (0..75).map(|i| WirePoint::new(i, -i)).collect();
    let mut script = Script::default();
    for seq in 0..5u8 {
        script.input.push_back(enc(0x01, 0, seq, &[]));
    }
    let mut c = Client::new(script, ArqConfig::default());
    c.download_path(&points).unwrap();
    let sent = c.into_transport().sent;
    assert_eq!(sent.len(), 5);
    let mut r = Responder::new(Version::V2, 8192);
    let mut got = Vec::new();
    for (i, f) in sent.iter().enumerate() {
        let flags = f[3];
        assert_eq!(f[4], i as u8);
        assert_eq!(flags & v2::flags::FIRST != 0, i == 0);
        assert_eq!(flags & v2::flags::MORE != 0, i < 4);
        let mut out = Vec::new();
        r.handle(f, &mut out, &mut |m| {
            got.push(m);
            Message::Ack
        });
    }
    assert_eq!(got, vec![Message::DownloadPath(points)]);
}
