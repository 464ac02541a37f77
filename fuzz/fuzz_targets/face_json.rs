//! The face file reader on arbitrary bytes: a face or an error, never a panic; a face that
//! reads is then validated and, when valid and small, meshed (see `boximprint_fuzz`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| boximprint_fuzz::face_json(data));
