//! libFuzzer entry point of [`arkad_fuzz::collision_batch`]; see `fuzz/README.md`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| arkad_fuzz::collision_batch(data));
