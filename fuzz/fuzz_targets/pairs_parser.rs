//! The `qrrt reach` pairs parser on arbitrary bytes: never panics; an accepted file has one
//! entry per line, and every query is four finite numbers.
#![no_main]

use libfuzzer_sys::fuzz_target;
use qrrt_harness::io::pairs::{parse, PairLine};

fuzz_target!(|data: &[u8]| {
    if let Ok(lines) = parse(data, "fuzz") {
        let body = data.strip_suffix(b"\n").unwrap_or(data);
        let expected = if body.is_empty() { 0 } else { body.split(|&b| b == b'\n').count() };
        assert_eq!(lines.len(), expected);
        for l in lines {
            if let PairLine::Query(v) = l {
                assert!(v.iter().all(|x| x.is_finite()));
            }
        }
    }
});
