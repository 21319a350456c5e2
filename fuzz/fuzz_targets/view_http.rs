//! libFuzzer entry point of [`arkad_fuzz::view_http`]; see `fuzz/README.md`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| arkad_fuzz::view_http(data));
