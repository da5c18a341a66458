//! The oracle on arbitrary small lattices, arbitrary points and stable closed loops. Never
//! panics; an accepted target lies in a free cell (and so does the parent); on a diagonal loop
//! the exact walk accepts wherever the conservative method accepts.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use qrrt_kernel::grid::{Grid, Lattice32};
use qrrt_kernel::oracle::{ClosedLoop, Method};
use qrrt_kernel::Point;

#[derive(Debug, Arbitrary)]
struct Input {
    width: u8,
    height: u8,
    bits: [u32; 32],
    p: (f32, f32),
    t: (f32, f32),
    /// Rates and couplings of the closed loop [[-a, b], [-c, -d]] (a, d > 0, b c >= 0: stable).
    a: f32,
    b: f32,
    c: f32,
    d: f32,
    diagonal: bool,
    /// Put the points inside the lattice (most inputs), or keep them raw.
    inside: bool,
}

fn unit(v: f32) -> f32 {
    if v.is_finite() {
        v.abs().fract()
    } else {
        0.5
    }
}

fn rate(v: f32) -> f32 {
    if v.is_finite() {
        0.01 + v.abs() % 100.0
    } else {
        1.0
    }
}

fuzz_target!(|input: Input| {
    let (w, h) = (u32::from(input.width % 32) + 1, u32::from(input.height % 32) + 1);
    let Ok(mut lattice) = Lattice32::new(w, h) else { return };
    for i in 0..lattice.cells() {
        let bit = input.bits[i / 32] >> (i % 32) & 1 == 1;
        lattice.set_blocked_index(i, bit).unwrap();
    }
    let point = |(x, y): (f32, f32)| {
        if input.inside {
            Point::new(unit(x) * w as f32, unit(y) * h as f32)
        } else {
            Point::new(x, y)
        }
    };
    let (p, t) = (point(input.p), point(input.t));
    let (a, d) = (rate(input.a), rate(input.d));
    let diag = [[-a, 0.0], [0.0, -d]];
    let exact = ClosedLoop::from_matrix(diag, Method::Exact).unwrap();
    let cons = ClosedLoop::from_matrix(diag, Method::Conservative).unwrap();
    let e = exact.reachable(&lattice, p, t);
    let c = cons.reachable(&lattice, p, t);
    if let Ok(true) = e {
        assert!(lattice.point_is_free(p) && lattice.point_is_free(t), "exact accepted a blocked end");
    }
    if let Ok(true) = c {
        assert!(lattice.point_is_free(t), "conservative accepted a blocked target");
        assert_eq!(e, Ok(true), "the conservative method accepted what the exact walk rejects");
    }
    if !input.diagonal {
        let (b, cc) = (rate(input.b) - 0.01, rate(input.c) - 0.01);
        if let Ok(general) = ClosedLoop::from_matrix([[-a, b], [-cc, -d]], Method::Conservative) {
            if let Ok(true) = general.reachable(&lattice, p, t) {
                assert!(lattice.point_is_free(p) && lattice.point_is_free(t));
            }
        }
    }
});
