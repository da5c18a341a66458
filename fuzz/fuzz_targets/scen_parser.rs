//! The `.scen` parser on arbitrary bytes: never panics; an accepted scenario has the fields a
//! well-formed line has, and its map check never panics either.
#![no_main]

use libfuzzer_sys::fuzz_target;
use qrrt_kernel::grid::scen::scenarios;

fuzz_target!(|data: &[u8]| {
    let lines = data.split(|&b| b == b'\n').count() as u32;
    for s in scenarios(data).take(10_000) {
        match s {
            Ok(s) => {
                assert!(s.line >= 2 && s.line <= lines);
                assert!(s.optimal.is_finite() && s.optimal >= 0.0);
                let _ = s.check_map(s.map, s.width, s.height);
                let _ = (s.start_point(), s.goal_point(), s.map_name());
            }
            Err(e) => assert!(e.line >= 1 && e.line <= lines.max(1)),
        }
    }
});
