//! Protocol v1 golden bytes: frames built by hand from the thesis's
//! appendix C code, compared with what this crate sends and decodes.
//!
//! The frame (`send`, robot `packet.c` and PC `packet.c`):
//! `transmit(DLE); transmit(STX);` — `transmit(tpkt.type)` ("1. transmit
//! the type") — count low byte then high byte ("2. transmit the count low
//! byte first") — the data ("3. transmit the data") — the checksum low byte
//! then high byte ("4. transmit the checksum low byte first"), where
//! `put_on_pkt` adds every data byte to `tpkt.checksum`.
//! `packet.h`: `DLE 0x10`, `STX 0x02`, `DOWNLOAD_PATH 0xF1`,
//! `DOWNLOAD_MAP 0xF2`, `DOWNLOAD_MOTORS 0xF3`, `RQST_SENSOR_INF 0x03`,
//! `ACKNOWLGE 0x01`, `SEND_AGAIN 0x02`.

mod common;

use common::Script;
use fuzzynav_link::{
    v1, ArqConfig, Client, Decoder, Event, MapObject, Message, ObjectKind, Pod, SensorReport,
    Sensors, Version, WirePoint,
};

fn frame(msg: &Message) -> Vec<u8> {
    let mut out = Vec::new();
    v1::encode_frame(
        msg.type_byte(),
        &msg.payload(Version::V1).unwrap(),
        &mut out,
    )
    .unwrap();
    out
}

fn decode(bytes: &[u8]) -> Message {
    let mut d = Decoder::new(Version::V1);
    let mut ev = Vec::new();
    d.push(bytes, &mut ev);
    match &ev[..] {
        [Event::Frame(f)] => Message::decode(Version::V1, f.kind, &f.payload).unwrap(),
        other => panic!("expected one frame, got {other:?}"),
    }
}

#[test]
fn acknowlge_is_seven_bytes() {
    // Robot `get_pkt`: `send(ACKNOWLGE)` with an empty tpkt (count 0, sum 0).
    let golden = [0x10, 0x02, 0x01, 0x00, 0x00, 0x00, 0x00];
    assert_eq!(frame(&Message::Ack), golden);
    assert_eq!(decode(&golden), Message::Ack);
}

#[test]
fn request_for_sensor_information() {
    // PC `upload_sens_struct`: `send(rqst)` with nothing put on the packet.
    let golden = [0x10, 0x02, 0x03, 0x00, 0x00, 0x00, 0x00];
    assert_eq!(frame(&Message::RequestSensors), golden);
}

#[test]
fn stop_motors() {
    // PC `stop_motors`: motor_vals.rff = rfr = lff = lfr = 0x0, then
    // `download_motors`: put_on_pkt(rff), (rfr), (lff), (lfr); send.
    let golden = [
        0x10, 0x02, 0xF3, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    ];
    assert_eq!(frame(&Message::stop()), golden);
    assert_eq!(decode(&golden), Message::stop());
}

#[test]
fn download_path_in_decimetres() {
    // PC `download_path`: `xval = x*10`, lo byte, hi byte of xval, then of
    // yval, per point. Points (1.0 m, 2.5 m) and (3.2 m, 0.7 m):
    // 10, 25, 32, 7 dm; sum 10+25+32+7 = 74 = 0x004A.
    let golden = [
        0x10, 0x02, 0xF1, 0x08, 0x00, 0x0A, 0x00, 0x19, 0x00, 0x20, 0x00, 0x07, 0x00, 0x4A, 0x00,
    ];
    let msg = Message::DownloadPath(vec![WirePoint::new(10, 25), WirePoint::new(32, 7)]);
    assert_eq!(frame(&msg), golden);
    assert_eq!(decode(&golden), msg);
}

#[test]
fn download_map_object_encoding() {
    // PC `download_map`: nextobj lo, hi; per object `put_poly_on_pkt`: type
    // lo, hi (POLY = 1), numpoints lo, hi, then x lo, hi, y lo, hi per
    // point. One triangle (0,0) (10,0) (0,10): 18 data bytes; sum
    // 1 + 1 + 3 + 10 + 10 = 25.
    let golden = [
        0x10, 0x02, 0xF2, 0x12, 0x00, // header, count 18
        0x01, 0x00, // nextobj = 1
        0x01, 0x00, 0x03, 0x00, // POLY, 3 points
        0x00, 0x00, 0x00, 0x00, 0x0A, 0x00, 0x00, 0x00, 0x00, 0x00, 0x0A, 0x00, // points
        0x19, 0x00, // checksum
    ];
    let msg = Message::DownloadMap(vec![MapObject {
        kind: ObjectKind::Polygon,
        points: vec![
            WirePoint::new(0, 0),
            WirePoint::new(10, 0),
            WirePoint::new(0, 10),
        ],
    }]);
    assert_eq!(frame(&msg), golden);
    assert_eq!(decode(&golden), msg);
}

#[test]
fn circle_goes_as_nine_points() {
    // `put_circle_on_pkt`: type (CIRCLE = 2), then `put_on_pkt(0x09);
    // put_on_pkt(0x00);` and 18 coordinates.
    let msg = Message::DownloadMap(vec![MapObject::circle(WirePoint::new(50, 50), 10)]);
    let f = frame(&msg);
    assert_eq!(&f[..5], &[0x10, 0x02, 0xF2, 2 + 4 + 36, 0x00]);
    assert_eq!(&f[5..11], &[0x01, 0x00, 0x02, 0x00, 0x09, 0x00]);
}

#[test]
fn sensor_reply_d() {
    // Robot `download_sensors`: Left ultra, infra, touch, Front..., Right...,
    // Xn lo, hi, Yn lo, hi; `send('d')`. Sum 200+1+6+255+1+1+12+34 = 510.
    let golden = [
        0x10, 0x02, b'd', 0x0D, 0x00, // header, count 13
        0xC8, 0x01, 0x00, 0x06, 0x00, 0x00, 0xFF, 0x01, 0x01, // pods
        0x0C, 0x00, 0x22, 0x00, // Xn = 12, Yn = 34
        0xFE, 0x01, // checksum 0x01FE
    ];
    let msg = Message::SensorReply(SensorReport {
        sensors: Sensors {
            left: Pod {
                ultra: 200,
                infra: 1,
                touch: 0,
            },
            front: Pod {
                ultra: 6,
                infra: 0,
                touch: 0,
            },
            right: Pod {
                ultra: 255,
                infra: 1,
                touch: 1,
            },
        },
        position: WirePoint::new(12, 34),
    });
    assert_eq!(frame(&msg), golden);
    assert_eq!(decode(&golden), msg);
}

#[test]
fn checksum_is_the_16_bit_sum_of_data_only() {
    // `pktinteg`: sum of rpkt.data[i] for i < count; type and count excluded.
    let data = [0xFFu8; 300];
    let mut f = Vec::new();
    v1::encode_frame(0xF1, &data, &mut f).unwrap();
    let sum = (0xFFu32 * 300) as u16;
    assert_eq!(&f[f.len() - 2..], &sum.to_le_bytes());
}

#[test]
fn client_sends_the_thesis_bytes_and_takes_the_ack() {
    // `download()`: `send_pkt(DOWNLOAD_PATH)` until it returns 1, i.e. an
    // ACKNOWLGE came back.
    let mut script = Script::default();
    script
        .input
        .push_back(vec![0x10, 0x02, 0x01, 0x00, 0x00, 0x00, 0x00]);
    let mut c = Client::new(script, ArqConfig::tcp(Version::V1));
    c.download_path(&[WirePoint::new(10, 25), WirePoint::new(32, 7)])
        .unwrap();
    let t = c.into_transport();
    assert_eq!(
        t.sent,
        vec![vec![
            0x10, 0x02, 0xF1, 0x08, 0x00, 0x0A, 0x00, 0x19, 0x00, 0x20, 0x00, 0x07, 0x00, 0x4A,
            0x00
        ]]
    );
}

#[test]
fn v1_paths_stay_within_the_thesis_robots_types_and_sizes() {
    use fuzzynav_link::{EncodeError, Version};
    let at = |i: usize| WirePoint::new(i as i16, 1);
    // MAXPATHLEN = 200 points of unsigned decimetres: 800 payload bytes.
    let full = Message::DownloadPath((0..200).map(at).collect());
    assert_eq!(full.payload(Version::V1).unwrap().len(), 800);
    let over = Message::DownloadPath((0..201).map(at).collect());
    let e = over.payload(Version::V1).unwrap_err();
    assert_eq!(
        e,
        EncodeError::Limit {
            what: "path point",
            count: 201,
            max: 200
        }
    );
    assert!(e.to_string().contains("200"), "{e}");
    // v2 fragments: it carries more, and signed coordinates.
    assert!(over.payload(Version::V2).is_ok());
    let negative = Message::DownloadPath(vec![WirePoint::new(5, 5), WirePoint::new(-1, 5)]);
    let e = negative.payload(Version::V1).unwrap_err();
    assert!(matches!(e, EncodeError::Negative { index: 1, .. }), "{e:?}");
    assert!(e.to_string().contains("unsigned"), "{e}");
    assert!(negative.payload(Version::V2).is_ok());
    // The sensor reply is 20 bytes on the wire: 167 ms at 1200 bit/s.
    let reply = Message::SensorReply(fuzzynav_link::SensorReport::default());
    assert_eq!(
        reply.payload(Version::V1).unwrap().len() + fuzzynav_link::v1::OVERHEAD,
        20
    );
    assert_eq!(
        reply.payload(Version::V1).unwrap().len(),
        fuzzynav_link::v1::SENSOR_REPLY_PAYLOAD
    );
    assert!((fuzzynav_link::v1::sensor_reply_time(1200) - 20.0 * 10.0 / 1200.0).abs() < 1e-12);
}
