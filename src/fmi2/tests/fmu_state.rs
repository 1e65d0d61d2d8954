//! FMU states: restore, serialization, and handles that are no live state of the instance
//! (refused without being read), states freed with their instance.

use super::harness::*;
use crate::fmi2::exports::*;
use crate::fmi2::state::State;
use crate::fmi2::types::*;
use crate::variables::{Params, GUID};
use std::ptr;

#[test]
fn restoring_a_state_repeats_steps_bit_for_bit() {
    let fmu = Fmu::new();
    fmu.init();
    drive(&fmu, 0, 250);
    let saved = fmu.get_state();
    let first = drive(&fmu, 250, 150);
    assert_eq!(fmu.set_state(saved), OK);
    let again = drive(&fmu, 250, 150);
    assert_eq!(bits(&first), bits(&again));

    // Overwriting a state in place, then restoring it.
    let mut slot = saved;
    // SAFETY: `slot` is a live state of this FMU.
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut slot) }, OK);
    assert_eq!(slot, saved, "an existing state is reused");
    let later = drive(&fmu, 400, 50);
    assert_eq!(fmu.set_state(saved), OK);
    assert_eq!(bits(&later), bits(&drive(&fmu, 400, 50)));

    // Another instance refuses the state; its serialized bytes restore there, and outputs
    // read back at once.
    let other = Fmu::new();
    assert_eq!(other.set_state(saved), ERROR);
    assert!(other
        .last_text()
        .contains("not a live FMU state of this instance"));
    assert_eq!(other.state(), State::Instantiated);
    let (status, copy) = other.deserialize(&fmu.serialize(saved));
    assert_eq!(status, OK, "{}", other.last_text());
    assert_eq!(other.set_state(copy), OK);
    assert_eq!(other.state(), State::StepComplete);
    fmu.free_state(saved);
    other.free_state(copy);
    let mut none: fmi2FMUstate = ptr::null_mut();
    // SAFETY: NULL state slot.
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut none) }, OK);
    assert_eq!(other.set_state(ptr::null_mut()), ERROR);
    assert!(other.last_text().contains("FMUstate is NULL"));
    assert_eq!(bits(&drive(&other, 400, 50)), bits(&later));
}

#[test]
fn serialized_states_round_trip_bit_for_bit_and_bad_bytes_are_refused() {
    let fmu = Fmu::new();
    fmu.init();
    drive(&fmu, 0, 300);
    let saved = fmu.get_state();
    let bytes = fmu.serialize(saved);
    assert_eq!(&bytes[..8], b"HTFMUST\0");
    let expected = drive(&fmu, 300, 200);

    let other = Fmu::new();
    let (status, restored) = other.deserialize(&bytes);
    assert_eq!(status, OK, "{}", other.last_text());
    assert_eq!(other.serialize(restored), bytes, "deterministic bytes");
    assert_eq!(other.set_state(restored), OK);
    // The simulation (integrator internals included) is identical.
    let a = &fmu.states().get(saved).unwrap().core;
    let b = &other.states().get(restored).unwrap().core;
    assert_eq!(a.simulation, b.simulation);
    assert_eq!(a.inputs, b.inputs);
    assert_eq!(bits(&drive(&other, 300, 200)), bits(&expected));

    // Corrupted, truncated, padded, wrong version, wrong GUID, garbage.
    let mut cases: Vec<(Vec<u8>, &str)> = Vec::new();
    let mut magic = bytes.clone();
    magic[0] ^= 0xff;
    cases.push((magic, "magic"));
    let mut version = bytes.clone();
    let next_version = crate::fmi2::fmu_state::FORMAT_VERSION + 1;
    version[8..12].copy_from_slice(&next_version.to_le_bytes());
    let version_text = format!("format version {}", next_version);
    cases.push((version, &version_text));
    cases.push((bytes[..bytes.len() - 1].to_vec(), "announces"));
    let mut padded = bytes.clone();
    padded.push(b' ');
    cases.push((padded, "announces"));
    cases.push((bytes[..10].to_vec(), "shorter than"));
    cases.push((Vec::new(), "shorter than"));
    let text = String::from_utf8(bytes[20..].to_vec()).unwrap();
    let with_payload = |json: String| {
        let mut b = bytes[..12].to_vec();
        b.extend_from_slice(&(json.len() as u64).to_le_bytes());
        b.extend_from_slice(json.as_bytes());
        b
    };
    cases.push((
        with_payload(text.replace(GUID, "{6b1f6f5e-0000-0000-0000-000000000000}")),
        "GUID",
    ));
    cases.push((with_payload(text.replacen('{', "[", 1)), "payload"));
    cases.push((
        with_payload(text.replace("\"stepComplete\"", "\"stepFailed\"")),
        "never saved",
    ));
    cases.push((
        with_payload(text.replace("\"stepComplete\"", "\"instantiated\"")),
        "before initialization",
    ));
    let h = Params::default().leakage_h;
    let h_text = format!("\"leakage_h\":{}", serde_json::to_string(&h).unwrap());
    assert!(text.contains(&h_text), "{}", h_text);
    cases.push((
        with_payload(text.replace(&h_text, "\"leakage_h\":1.0")),
        "leakage.h",
    ));
    for (case, why) in cases {
        let (status, s) = other.deserialize(&case);
        assert_eq!(status, ERROR, "{}", why);
        assert!(s.is_null());
        assert!(
            other.last_text().contains(why),
            "{}: {}",
            why,
            other.last_text()
        );
        assert!(other.last_text().starts_with("fmi2DeSerializeFMUstate: "));
    }

    // A buffer of the wrong size is refused.
    let mut small = vec![0u8; bytes.len() - 1];
    // SAFETY: valid buffer of the given length.
    let status = unsafe {
        fmi2SerializeFMUstate(
            fmu.c,
            saved,
            small.as_mut_ptr() as *mut fmi2Byte,
            small.len(),
        )
    };
    assert_eq!(status, ERROR);
    fmu.free_state(saved);
    other.free_state(restored);
}

#[test]
fn foreign_freed_and_wild_fmu_state_pointers_are_refused_without_being_read() {
    let fmu = Fmu::new();
    fmu.init();
    drive(&fmu, 0, 20);
    let other = Fmu::new();
    other.init();
    let theirs = other.get_state();
    // `live` first: the freed state's address must not be handed out again below.
    let live = fmu.get_state();
    let freed = fmu.get_state();
    fmu.free_state(freed);
    let mut garbage = [0xa5u8; 64];
    let pointers: [(fmi2FMUstate, &str); 5] = [
        (theirs, "another instance's"),
        (freed, "freed"),
        (garbage.as_mut_ptr() as fmi2FMUstate, "garbage"),
        (1 as fmi2FMUstate, "misaligned"),
        (usize::MAX as fmi2FMUstate, "unmapped"),
    ];
    let time = fmu.instance().core.time;
    for &(p, what) in &pointers {
        fmu.clear();
        let mut slot = p;
        let mut size = 7usize;
        let mut buffer = [0u8; 16];
        let out = buffer.as_mut_ptr() as *mut fmi2Byte;
        // SAFETY: valid out pointers and buffer; the state pointer is what the test is about.
        let statuses = unsafe {
            [
                fmi2SetFMUstate(fmu.c, p),
                fmi2GetFMUstate(fmu.c, &mut slot),
                fmi2FreeFMUstate(fmu.c, &mut slot),
                fmi2SerializedFMUstateSize(fmu.c, p, &mut size),
                fmi2SerializeFMUstate(fmu.c, p, out, buffer.len()),
            ]
        };
        assert_eq!(statuses, [ERROR; 5], "{}", what);
        assert_eq!((slot, size, buffer), (p, 7, [0; 16]), "{}", what);
        let messages = fmu.messages();
        assert_eq!(messages.len(), 5, "{}: {:?}", what, messages);
        for m in &messages {
            assert_eq!(m.status, ERROR);
            assert!(
                m.text.contains("is not a live FMU state of this instance"),
                "{}: {}",
                what,
                m.text
            );
        }
    }
    assert_eq!(
        garbage, [0xa5; 64],
        "nothing written through a foreign pointer"
    );
    // The instance and the other one go on as before.
    assert_eq!(fmu.state(), State::StepComplete);
    assert_eq!(fmu.instance().core.time, time);
    assert_eq!(fmu.states().len(), 1);
    assert_eq!(other.states().len(), 1);
    assert_eq!(fmu.set_state(live), OK);
    drive(&fmu, 20, 5);
    assert_eq!(other.set_state(theirs), OK);
    fmu.free_state(live);
    other.free_state(theirs);
}

#[test]
fn fmu_states_still_live_are_freed_with_the_instance() {
    let mut fmu = Fmu::with_logging("keeps", true);
    fmu.init();
    let saved = fmu.get_state();
    let (status, copy) = fmu.deserialize(&fmu.serialize(saved));
    assert_eq!(status, OK);
    assert_ne!(copy, saved);
    assert_eq!(fmu.states().len(), 2);
    let recorder = fmu.free();
    let last = recorder.last().unwrap();
    assert_eq!(last.text, "freed, with the 2 FMU states still live");
}
