//! Faces built from fuzzer bytes, validated first and then meshed: either a clean error or
//! a mesh that passes the invariant checker (see `boximprint_fuzz::mesh_bytes`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| boximprint_fuzz::mesh_bytes(data));
