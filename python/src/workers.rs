//! A pool of plan threads that outlive one call: a plan runs off the interpreter's thread
//! (so the GIL is free and Ctrl-C can be polled) on a thread whose stack and allocator arena
//! are already warm. A fresh thread per plan cost about 0.5 ms, a quarter of a short
//! RRT-Connect plan on den520d (`bench/python/overhead.py`).

use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::Mutex;

/// A job for a pooled thread.
type Job = Box<dyn FnOnce() + Send + 'static>;

/// Threads waiting for work (each is its job queue's sender).
static IDLE: Mutex<Vec<Sender<Job>>> = Mutex::new(Vec::new());

fn spawn() -> Option<Sender<Job>> {
    let (tx, rx) = mpsc::channel::<Job>();
    std::thread::Builder::new()
        .name("qrrt-plan".into())
        .spawn(move || {
            for job in rx {
                job();
            }
        })
        .ok()?;
    Some(tx)
}

/// A pooled thread, idle or new, as its job queue.
fn take() -> Option<Sender<Job>> {
    let idle = IDLE.lock().ok().and_then(|mut v| v.pop());
    idle.or_else(spawn)
}

/// Run `f` on a pooled thread; its value arrives on the receiver. The thread returns to the
/// pool when the value has been sent. `None` when no thread can be had.
pub fn run<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> Option<Receiver<T>> {
    let (out_tx, out_rx) = mpsc::channel::<T>();
    let queue = take()?;
    let back = queue.clone();
    let mut job: Job = Box::new(move || {
        let value = f();
        if let Ok(mut idle) = IDLE.lock() {
            idle.push(back);
        }
        let _ = out_tx.send(value);
    });
    // A pooled thread that is gone (jobs catch their panics, so none should be) gives its
    // job to a new one; the stale queue it would put back fails the same way next time.
    let mut target = queue;
    for _ in 0..2 {
        match target.send(job) {
            Ok(()) => return Some(out_rx),
            Err(mpsc::SendError(lost)) => {
                job = lost;
                target = spawn()?;
            }
        }
    }
    None
}
