//! Any bytes into the link's decoders and the robot's responder: frames,
//! damage reports or nothing, never a panic; every accepted v2 frame
//! re-encodes to a frame that decodes to itself.
#![no_main]

use fuzzynav_link::{v2, Decoder, Event, Message, Responder, Version};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for version in [Version::V1, Version::V2] {
        let mut d = Decoder::new(version);
        let mut events = Vec::new();
        // Feed in two chunks split at a data-chosen point: chunking must
        // not matter.
        let cut = data.first().map_or(0, |&b| usize::from(b)).min(data.len());
        d.push(&data[..cut], &mut events);
        d.push(&data[cut..], &mut events);
        for e in &events {
            if let Event::Frame(f) = e {
                if let Ok(m) = Message::decode(version, f.kind, &f.payload) {
                    let _ = m.validate();
                }
                if version == Version::V2 {
                    let mut again = Vec::new();
                    v2::encode_frame(f.kind, f.flags, f.seq, &f.payload, &mut again).unwrap();
                    let mut d2 = Decoder::new(Version::V2);
                    let mut ev2 = Vec::new();
                    d2.push(&again, &mut ev2);
                    assert_eq!(ev2, vec![Event::Frame(f.clone())]);
                }
            }
        }
        let mut r = Responder::new(version, 8192);
        let mut out = Vec::new();
        r.handle(data, &mut out, &mut |_| Message::Ack);
    }
});
