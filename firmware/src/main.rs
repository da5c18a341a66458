//! qrrt kernel workloads on bare metal: parse the embedded fixture lattice, run the oracle on
//! fixed pairs, a Grover run, quantum counting, a q-RRT and a classical RRT plan with fixed
//! seeds, and print the digest over semihosting. Then report the measured stack high-water
//! mark (the stack is painted before the run and scanned after) and exit through semihosting.
//!
//! Release builds link `panic-never`: if any panicking branch survives optimisation, the
//! link fails. Lines starting with `fw ` are firmware-only facts, not part of the digest.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
// The defmt variant is a logging build: defmt's encoder keeps panic branches, so it links
// panic-halt like debug builds. The plain release build is the panic-never one.
#[cfg(any(debug_assertions, feature = "find-panics", feature = "defmt"))]
use panic_halt as _;
#[cfg(not(any(debug_assertions, feature = "find-panics", feature = "defmt")))]
use panic_never as _;
use qrrt_workloads::{Digest, Sink};

#[cfg(feature = "defmt")]
use defmt_semihosting as _;

/// Stack paint pattern.
const PAINT: u32 = 0xC0DE_5AFE;

extern "C" {
    /// End of `.bss`/`.uninit`: the lowest address the stack may grow to (cortex-m-rt).
    static __sheap: u32;
    /// Initial stack pointer, the top of RAM (cortex-m-rt).
    static _stack_start: u32;
}

fn stack_bounds() -> (usize, usize) {
    // Only the addresses of the linker symbols are taken, never their contents.
    (core::ptr::addr_of!(__sheap) as usize, core::ptr::addr_of!(_stack_start) as usize)
}

/// Fill the free stack below the current frame with `PAINT`.
#[inline(never)]
fn paint_stack() {
    let (bottom, _) = stack_bounds();
    let sp = cortex_m::register::msp::read() as usize;
    let top = sp.saturating_sub(256) & !3;
    let mut a = bottom;
    while a < top {
        // SAFETY: [bottom, sp - 256) is RAM between the end of .bss and the live stack frames;
        // nothing lives there yet.
        unsafe { core::ptr::write_volatile(a as *mut u32, PAINT) };
        a += 4;
    }
}

/// Bytes of stack ever used: from the top of RAM down to the lowest overwritten word.
#[inline(never)]
fn stack_high_water() -> usize {
    let (bottom, top) = stack_bounds();
    let mut a = bottom;
    while a < top {
        // SAFETY: reading RAM inside [bottom, top), which is all mapped.
        if unsafe { core::ptr::read_volatile(a as *const u32) } != PAINT {
            break;
        }
        a += 4;
    }
    top - a
}

/// The instruction clock (feature `icount`): SysTick on the processor clock, widened to 64 bits
/// by counting its wraps.
#[cfg(feature = "icount")]
mod clock {
    use core::sync::atomic::{AtomicU32, Ordering};
    use cortex_m::peripheral::{syst::SystClkSource, SYST};
    use cortex_m_rt::exception;

    /// SysTick wraps so far (the 24-bit counter reloads every 2^24 ticks). Only the SysTick
    /// handler writes it; load and store are single instructions on both boards.
    static WRAPS: AtomicU32 = AtomicU32::new(0);

    /// The SysTick reload: the full 24-bit range.
    const RELOAD: u32 = 0x00FF_FFFF;

    #[exception]
    fn SysTick() {
        WRAPS.store(WRAPS.load(Ordering::Relaxed).wrapping_add(1), Ordering::Relaxed);
    }

    /// Start SysTick on the processor clock, counting down over the full range, with the wrap
    /// interrupt on. Under QEMU's `-icount shift=0` the virtual clock advances 1 ns per
    /// instruction, so one tick is `1e9 / f_cpu` instructions (`firmware/check` calibrates it with
    /// [`calibration_loop`] rather than trusting that).
    pub fn start_clock(syst: &mut SYST) {
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(RELOAD);
        syst.clear_current();
        syst.enable_interrupt();
        syst.enable_counter();
    }

    /// Ticks since SysTick first loaded its reload value (within one tick): wraps x 2^24 plus
    /// the counted-down part. Rereads when a wrap
    /// lands between the two reads (at most 4 tries). Not inlined: the workloads read it 8 times.
    #[inline(never)]
    pub fn ticks() -> u64 {
        let mut last = 0;
        for _ in 0..4 {
            let before = WRAPS.load(Ordering::Relaxed);
            let current = SYST::get_current() & RELOAD;
            let after = WRAPS.load(Ordering::Relaxed);
            let periods = u64::from(after) * (u64::from(RELOAD) + 1);
            // The counter runs RELOAD, ..., 1, 0 (the wrap interrupt fires here), RELOAD, ...; at 0
            // the wrap is already counted. Before the first reload it also reads 0 (no wrap yet).
            last = match current {
                0 => periods.saturating_sub(1),
                c => periods + u64::from(RELOAD - c),
            };
            if before == after {
                break;
            }
        }
        last
    }

    /// Iterations of the calibration loop: 2 instructions each (`subs`, `bne`).
    pub const CALIBRATION_ITERATIONS: u32 = 1 << 20;

    /// A loop of exactly `2 * CALIBRATION_ITERATIONS` instructions, to turn ticks into
    /// instructions without assuming the board's clock frequency.
    #[inline(never)]
    pub fn calibration_loop() {
        // SAFETY: only r0 is touched (declared clobbered); no memory, no stack.
        unsafe {
            core::arch::asm!(
                "2:",
                "subs r0, r0, #1",
                "bne 2b",
                inout("r0") CALIBRATION_ITERATIONS => _,
                options(nomem, nostack),
            );
        }
    }
}

/// Semihosting stdout, buffered by line.
struct Semihosting {
    out: Option<hio::HostStream>,
    /// Whether SysTick runs (the `icount` feature, and the core peripherals were taken).
    #[cfg(feature = "icount")]
    clock: bool,
    line: [u8; 128],
    len: usize,
}

impl Semihosting {
    fn flush(&mut self) {
        if let (Some(out), Some(bytes)) = (self.out.as_mut(), self.line.get(..self.len)) {
            let _ = out.write_all(bytes);
        }
        self.len = 0;
    }
}

impl Sink for Semihosting {
    #[cfg(feature = "icount")]
    fn ticks(&mut self) -> Option<u64> {
        self.clock.then(clock::ticks)
    }

    fn put(&mut self, bytes: &[u8]) {
        for &b in bytes {
            if self.len == self.line.len() {
                self.flush();
            }
            if let Some(slot) = self.line.get_mut(self.len) {
                *slot = b;
                self.len += 1;
            }
            if b == b'\n' {
                self.flush();
            }
        }
    }
}

#[inline(never)]
fn workloads(out: &mut Semihosting) -> bool {
    #[cfg(feature = "board-m4f")]
    let r = qrrt_workloads::run_m4f(out);
    #[cfg(feature = "board-m0")]
    let r = qrrt_workloads::run_m0(out);
    // SPEC 6's goal workloads, in the variants firmware/check builds to measure their flash.
    #[cfg(any(
        feature = "goal-rrt",
        feature = "goal-connect",
        feature = "goal-star",
        feature = "goal-qconnect"
    ))]
    let r = r.and_then(|()| qrrt_workloads::goal::run_m4f_goal(out, qrrt_workloads::goal::Goals::BUILT));
    // The 3-D workload, in the measurement variant firmware/check builds.
    #[cfg(feature = "voxel")]
    let r = r.and_then(|()| qrrt_workloads::voxel::run_m4f_voxel(out));
    r.is_ok()
}

#[entry]
fn main() -> ! {
    #[cfg(feature = "panic-canary")]
    if core::hint::black_box(0u32) == 0 {
        panic!("canary");
    }
    paint_stack();
    // With defmt, stdout carries defmt's binary frames, so the digest goes to stderr.
    #[cfg(not(feature = "defmt"))]
    let stream = hio::hstdout().ok();
    #[cfg(feature = "defmt")]
    let stream = hio::hstderr().ok();
    #[cfg(feature = "icount")]
    let (clock, calibration) = {
        let clock = cortex_m::Peripherals::take().map(|mut p| clock::start_clock(&mut p.SYST)).is_some();
        let t0 = clock::ticks();
        clock::calibration_loop();
        (clock, clock::ticks().saturating_sub(t0))
    };
    let mut out = Semihosting {
        out: stream,
        #[cfg(feature = "icount")]
        clock,
        line: [0; 128],
        len: 0,
    };
    #[cfg(feature = "defmt")]
    defmt::info!("qrrt firmware: starting workloads");
    let ok = workloads(&mut out);
    #[cfg(feature = "defmt")]
    defmt::info!("qrrt firmware: workloads done, ok = {}", ok);
    let used = stack_high_water();
    let (bottom, top) = stack_bounds();
    let mut d = Digest::new(&mut out);
    d.s("fw stack_high_water").dec(used as u64).s(" stack_capacity").dec((top - bottom) as u64).nl();
    #[cfg(feature = "icount")]
    if clock {
        d.s("fw cost calibration instructions").dec(2 * u64::from(clock::CALIBRATION_ITERATIONS));
        d.s(" ticks").dec(calibration).nl();
    }
    out.flush();
    debug::exit(if ok { debug::EXIT_SUCCESS } else { debug::EXIT_FAILURE });
    loop {
        cortex_m::asm::wfi();
    }
}
