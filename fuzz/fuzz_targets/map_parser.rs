//! The Moving AI map parser on arbitrary bytes: never panics; what it accepts writes back
//! and parses to the same lattice, in the kernel's fixed lattice and in the host's.
#![no_main]

use libfuzzer_sys::fuzz_target;
use qrrt_kernel::grid::map::{parse_map, write_map};
use qrrt_kernel::grid::Lattice256;

fuzz_target!(|data: &[u8]| {
    let Ok(mut fixed) = Lattice256::new(1, 1) else { return };
    let kernel = parse_map(data, &mut fixed);
    let host = qrrt_harness::io::maps::parse(data);
    if let Ok(header) = kernel {
        assert_eq!((fixed.width(), fixed.height()), (header.width, header.height));
        let mut text = String::new();
        write_map(&fixed, &mut text).unwrap();
        let mut again = Lattice256::new(1, 1).unwrap();
        parse_map(text.as_bytes(), &mut again).unwrap();
        assert_eq!(again, fixed, "write/parse round trip changed the lattice");
        // What fits the kernel's lattice, the host parses identically.
        let host = host.expect("the host refuses a map the kernel accepts");
        assert_eq!(qrrt_harness::io::maps::to_text(&host), text);
    }
});
