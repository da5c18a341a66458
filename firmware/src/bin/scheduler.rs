//! A firmware with a real scheduler (issue 22): on Embassy's thread-mode executor, a control
//! task runs at a fixed rate while a background task plans the M4F profile's `reference` q-RRT
//! run through [`Incremental::step`], yielding after every step. The plan is run twice: once
//! blocking (one call to `drive`, as `qrrt::plan` does, inside the task) and once stepped; the
//! example counts the control task's deadline misses during each, and prints the stepped
//! plan's digest lines, which `firmware/check` compares with the host's blocking run.
//!
//! Time: SysTick on the processor clock (25 MHz on mps2-an386) interrupts every 100 us and
//! drives `embassy-time` at 1 MHz. Under QEMU's `-icount shift=0` one instruction is 1 ns of
//! virtual time, so the control period of [`PERIOD_US`] is 4,000,000 instructions.
//!
//! A control job's deadline is its next release: job `i` is released at `t0 + i P` and misses
//! when it completes after `t0 + (i + 1) P`.
#![no_std]
#![no_main]

use core::cell::{Cell, RefCell};
use core::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use core::task::Waker;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::{entry, exception};
use cortex_m_semihosting::{debug, hio};
use critical_section::Mutex;
use embassy_executor::{Executor, Spawner};
use embassy_time::{Duration, Instant, Ticker};
use panic_halt as _;
use qrrt_kernel::prelude::*;
use qrrt_workloads::{reference_config, tree_digest, Digest, Sink, M4F, MAP_72, REFERENCE_SEED};

/// The control period, in microseconds (250 Hz). A job released during a step runs once the
/// executor is back, which can be after that step and one more (the planner's own wake may be
/// served first), so the period must exceed two of the longest q-RRT steps on this board
/// (1.47 M instructions each, `firmware/check`'s worst-step table) plus the job; a blocking
/// plan (about 175 M instructions) misses dozens of deadlines.
const PERIOD_US: u64 = 4_000;
/// SysTick interrupts per second.
const SYSTICK_HZ: u32 = 10_000;
/// The processor clock of mps2-an386 (`firmware/check` calibrates 40 instructions per tick).
const CPU_HZ: u32 = 25_000_000;
const _: () = assert!(embassy_time::TICK_HZ == 1_000_000, "the driver counts microseconds");

/// SysTick interrupts so far.
static TICKS: AtomicU32 = AtomicU32::new(0);
/// The one timer the control task's ticker waits on (a later waker replaces it, waking the
/// earlier one: embassy-time allows spurious wakes).
static ALARM: Mutex<RefCell<Option<(u64, Waker)>>> = Mutex::new(RefCell::new(None));

/// The time driver: microseconds from SysTick's interrupt count and current value.
struct SysTickDriver;

impl embassy_time_driver::Driver for SysTickDriver {
    fn now(&self) -> u64 {
        let us_per_tick = u64::from(1_000_000 / SYSTICK_HZ);
        let reload = CPU_HZ / SYSTICK_HZ - 1;
        critical_section::with(|_| {
            let mut ticks = u64::from(TICKS.load(Ordering::Relaxed));
            let mut current = cortex_m::peripheral::SYST::get_current();
            // A wrap not yet serviced: count it here.
            if cortex_m::peripheral::SCB::is_pendst_pending() {
                ticks += 1;
                current = cortex_m::peripheral::SYST::get_current();
            }
            let into = u64::from(reload.saturating_sub(current)) * 1_000_000 / u64::from(CPU_HZ);
            ticks * us_per_tick + into
        })
    }

    fn schedule_wake(&self, at: u64, waker: &Waker) {
        critical_section::with(|cs| {
            let mut slot = ALARM.borrow_ref_mut(cs);
            if let Some((_, old)) = slot.take() {
                if !old.will_wake(waker) {
                    old.wake();
                }
            }
            *slot = Some((at, waker.clone()));
        });
    }
}

embassy_time_driver::time_driver_impl!(static DRIVER: SysTickDriver = SysTickDriver);

#[exception]
fn SysTick() {
    TICKS.store(TICKS.load(Ordering::Relaxed).wrapping_add(1), Ordering::Relaxed);
    let now = embassy_time_driver::now();
    critical_section::with(|cs| {
        let mut slot = ALARM.borrow_ref_mut(cs);
        if slot.as_ref().is_some_and(|(at, _)| *at <= now) {
            if let Some((_, waker)) = slot.take() {
                waker.wake();
            }
        }
    });
}

/// Semihosting stdout.
struct Out(Option<hio::HostStream>);

impl Sink for Out {
    fn put(&mut self, bytes: &[u8]) {
        if let Some(out) = self.0.as_mut() {
            let _ = out.write_all(bytes);
        }
    }
}

/// Which plan is running: 0 none, 1 blocking, 2 stepped; the control task counts misses per
/// phase.
static PHASE: AtomicU32 = AtomicU32::new(0);
/// Deadline misses per phase (index 1 blocking, 2 stepped).
static MISSES: Mutex<Cell<[u32; 3]>> = Mutex::new(Cell::new([0; 3]));
/// Control jobs per phase.
static JOBS: Mutex<Cell<[u32; 3]>> = Mutex::new(Cell::new([0; 3]));
/// Set by the planner when both plans are done.
static DONE: AtomicBool = AtomicBool::new(false);

/// The control task: a fixed-rate loop whose job is a little arithmetic (a stand-in for a
/// controller's update), checked against its deadline.
#[embassy_executor::task]
async fn control() {
    let period = Duration::from_micros(PERIOD_US);
    let mut ticker = Ticker::every(period);
    let mut release = Instant::now();
    let mut state = 1.0f32;
    while !DONE.load(Ordering::Relaxed) {
        ticker.next().await;
        release += period;
        for _ in 0..32 {
            state = core::hint::black_box(state * 0.999 + 0.001);
        }
        let late = Instant::now() > release + period;
        let phase = PHASE.load(Ordering::Relaxed) as usize;
        critical_section::with(|cs| {
            let mut jobs = JOBS.borrow(cs).get();
            let mut misses = MISSES.borrow(cs).get();
            if let (Some(j), Some(m)) = (jobs.get_mut(phase), misses.get_mut(phase)) {
                *j += 1;
                *m += u32::from(late);
            }
            JOBS.borrow(cs).set(jobs);
            MISSES.borrow(cs).set(misses);
        });
    }
}

/// The background task: the M4F profile's `reference` q-RRT plan, blocking then stepped.
#[embassy_executor::task]
async fn planner() {
    let ok = plan_twice().await.is_ok();
    let mut out = Out(hio::hstdout().ok());
    let mut d = Digest::new(&mut out);
    let (jobs, misses) = critical_section::with(|cs| (JOBS.borrow(cs).get(), MISSES.borrow(cs).get()));
    for (name, phase) in [("blocking", 1usize), ("stepped", 2)] {
        let j = jobs.get(phase).copied().unwrap_or(0);
        let m = misses.get(phase).copied().unwrap_or(0);
        d.s("fw scheduler ").s(name).s(" jobs").dec(u64::from(j)).s(" misses").dec(u64::from(m)).nl();
    }
    d.s("fw scheduler period_us").dec(PERIOD_US).nl();
    DONE.store(true, Ordering::Relaxed);
    debug::exit(if ok { debug::EXIT_SUCCESS } else { debug::EXIT_FAILURE });
}

async fn plan_twice() -> Result<(), qrrt_kernel::Error> {
    let mut lattice = Lattice72::new(1, 1)?;
    parse_map(MAP_72, &mut lattice)?;
    let cfg = reference_config(&M4F, &lattice);
    let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
    let mut buffers = QrrtBuffers512::new();
    // Give the control task its first release before the plan starts.
    embassy_time::Timer::after(Duration::from_micros(3 * PERIOD_US)).await;
    // Blocking: one call, as `qrrt::plan` makes it.
    PHASE.store(1, Ordering::Relaxed);
    let mut tree = Tree::<64>::new(M4F.start);
    let planner = Qrrt::new(&mut oracle, &cfg, buffers.workspace(), &mut tree)?;
    let blocking = drive(planner, &mut Rng::seed_from_u64(REFERENCE_SEED), |_| true)?;
    // Let the control task work off the jobs it missed, counted against the blocking plan.
    embassy_time::Timer::after(Duration::from_micros(3 * PERIOD_US)).await;
    // Stepped: one database round per poll, then back to the executor.
    PHASE.store(2, Ordering::Relaxed);
    let mut tree = Tree::<64>::new(M4F.start);
    let mut rng = Rng::seed_from_u64(REFERENCE_SEED);
    let mut planner = Qrrt::new(&mut oracle, &cfg, buffers.workspace(), &mut tree)?;
    let mut stats = None;
    for _ in 0..planner.max_steps() {
        if let Progress::Done(s) = planner.step(&mut rng)? {
            stats = Some(s);
            break;
        }
        embassy_futures::yield_now().await;
    }
    let stats = stats.unwrap_or_else(|| planner.stop());
    PHASE.store(0, Ordering::Relaxed);
    let mut out = Out(hio::hstdout().ok());
    let mut d = Digest::new(&mut out);
    tree_digest(&mut d, "qrrt", &tree, &stats);
    if blocking != stats {
        d.s("fw scheduler blocking and stepped plans differ").nl();
    }
    Ok(())
}

#[entry]
fn main() -> ! {
    if let Some(mut p) = cortex_m::Peripherals::take() {
        p.SYST.set_clock_source(SystClkSource::Core);
        p.SYST.set_reload(CPU_HZ / SYSTICK_HZ - 1);
        p.SYST.clear_current();
        p.SYST.enable_interrupt();
        p.SYST.enable_counter();
    }
    let Some(executor) = cortex_m::singleton!(: Executor = Executor::new()) else {
        debug::exit(debug::EXIT_FAILURE);
        loop {
            cortex_m::asm::wfi();
        }
    };
    executor.run(|spawner: Spawner| {
        spawner.spawn(control().expect("one control task"));
        spawner.spawn(planner().expect("one planner task"));
    })
}
