//! Property tests on both decoders: no panic on arbitrary bytes, and v2
//! finds the next good frame after any garbage.

use fuzzynav_link::{v1, v2, Decoder, Event, Frame, Message, Responder, Version};
use proptest::prelude::*;

fn v2_frame(kind: u8, flags: u8, seq: u8, payload: &[u8]) -> Vec<u8> {
    let mut f = Vec::new();
    v2::encode_frame(kind, flags, seq, payload, &mut f).unwrap();
    f
}

fn frames(bytes: &[u8], version: Version) -> Vec<Frame> {
    let mut d = Decoder::new(version);
    let mut ev = Vec::new();
    d.push(bytes, &mut ev);
    ev.into_iter()
        .filter_map(|e| match e {
            Event::Frame(f) => Some(f),
            Event::Corrupt => None,
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..3000)) {
        for version in [Version::V1, Version::V2] {
            let mut d = Decoder::new(version);
            let mut ev = Vec::new();
            d.push(&bytes, &mut ev);
            for e in &ev {
                if let Event::Frame(f) = e {
                    let _ = Message::decode(version, f.kind, &f.payload);
                }
            }
            // The robot side too: never a panic, whatever arrives.
            let mut r = Responder::new(version, 8192);
            let mut out = Vec::new();
            r.handle(&bytes, &mut out, &mut |_| Message::Ack);
        }
    }

    #[test]
    fn v2_resynchronises_after_any_garbage(
        garbage in proptest::collection::vec(any::<u8>(), 0..2000),
        a in proptest::collection::vec(any::<u8>(), 0..200),
        b in proptest::collection::vec(any::<u8>(), 0..200),
        seq in any::<u8>(),
    ) {
        // Garbage can leave the decoder inside a false frame and cost at
        // most the frame after it; the one after that always arrives.
        let fa = v2_frame(0xF1, 0x02, seq, &a);
        let fb = v2_frame(0xF2, 0x02, seq.wrapping_add(1), &b);
        let mut stream = garbage.clone();
        stream.extend_from_slice(&fa);
        stream.extend_from_slice(&fb);
        let got = frames(&stream, Version::V2);
        let last = got.last().expect("no frame decoded");
        prop_assert_eq!(last.kind, 0xF2);
        prop_assert_eq!(&last.payload, &b);
    }

    #[test]
    fn v2_garbage_without_dle_costs_nothing(
        garbage in proptest::collection::vec(any::<u8>().prop_filter("no DLE", |b| *b != 0x10), 0..500),
        a in proptest::collection::vec(any::<u8>(), 0..300),
    ) {
        let mut stream = garbage;
        stream.extend_from_slice(&v2_frame(0xF1, 0x02, 9, &a));
        let got = frames(&stream, Version::V2);
        prop_assert_eq!(got.len(), 1);
        prop_assert_eq!(&got[0].payload, &a);
    }

    #[test]
    fn v2_chunking_does_not_matter(
        a in proptest::collection::vec(any::<u8>(), 0..300),
        cuts in proptest::collection::vec(0usize..400, 0..8),
    ) {
        let f = v2_frame(0xF1, 0x02, 1, &a);
        let mut d = Decoder::new(Version::V2);
        let mut ev = Vec::new();
        let mut cuts: Vec<usize> = cuts.into_iter().map(|c| c.min(f.len())).collect();
        cuts.sort_unstable();
        let mut start = 0;
        for c in cuts.into_iter().chain([f.len()]) {
            d.push(&f[start..c], &mut ev);
            start = c;
        }
        prop_assert_eq!(ev.len(), 1);
        prop_assert!(matches!(&ev[0], Event::Frame(fr) if fr.payload == a));
    }

    #[test]
    fn v2_single_bit_errors_are_always_caught(
        a in proptest::collection::vec(any::<u8>(), 1..200),
        bit in any::<usize>(),
    ) {
        let mut f = v2_frame(0xF1, 0x02, 1, &a);
        let bit = bit % (f.len() * 8);
        f[bit / 8] ^= 1 << (bit % 8);
        for fr in frames(&f, Version::V2) {
            // Whatever decodes must be the original (a flipped delimiter
            // can only lose the frame, never alter it).
            prop_assert_eq!(&fr.payload, &a);
        }
    }

    #[test]
    fn v1_resynchronises_when_garbage_has_no_dle(
        garbage in proptest::collection::vec(any::<u8>().prop_filter("no DLE", |b| *b != 0x10), 0..500),
        a in proptest::collection::vec(any::<u8>(), 0..300),
    ) {
        let mut stream = garbage;
        v1::encode_frame(0xF1, &a, &mut stream).unwrap();
        let got = frames(&stream, Version::V1);
        prop_assert_eq!(got.len(), 1);
        prop_assert_eq!(&got[0].payload, &a);
    }
}
