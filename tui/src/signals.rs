//! SIGINT and SIGTERM for long-running commands. The first signal reaches every run loop that
//! [`subscribe`]d as [`Control::Signal`]: its tree is halted, the robot decelerates and is
//! held, the trace and the summary are flushed, and the command exits 130 or 143. A command
//! without a run loop (a recording, a training) polls [`received`] between steps and stops
//! there, flushing what it wrote. A second signal ends the robots' settling at once
//! ([`request_hurry`]) so the process flushes what it can and exits the same way; a command
//! that listens with [`SecondSignal::Exit`] (its steps are long and it has nothing
//! half-written to flush) exits at once. Ctrl-C in the inspector (a key, not a signal, in raw
//! mode) is sent as the same control.

use std::sync::Mutex;
use std::sync::atomic::{AtomicU8, AtomicU64, Ordering};
use std::sync::mpsc::Sender;
use std::thread::JoinHandle;

use hoi_episode::run_loop::{Control, StopSignal, request_hurry};
use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::iterator::{Handle, Signals};

/// The first stop signal this process received: 0 none, 1 SIGINT, 2 SIGTERM.
static RECEIVED: AtomicU8 = AtomicU8::new(0);

/// The run loops to stop at the first signal, by subscription id.
static SUBSCRIBERS: Mutex<Vec<(u64, Sender<Control>)>> = Mutex::new(Vec::new());

/// The next subscription id.
static NEXT_ID: AtomicU64 = AtomicU64::new(0);

/// The first stop signal received so far, if any (the inspector and the commands without a
/// run loop poll it).
pub fn received() -> Option<StopSignal> {
    match RECEIVED.load(Ordering::SeqCst) {
        1 => Some(StopSignal::Interrupt),
        2 => Some(StopSignal::Terminate),
        _ => None,
    }
}

/// Records `signal` as received; `true` when it is the first.
pub fn note(signal: StopSignal) -> bool {
    let code = match signal {
        StopSignal::Interrupt => 1,
        StopSignal::Terminate => 2,
    };
    RECEIVED
        .compare_exchange(0, code, Ordering::SeqCst, Ordering::SeqCst)
        .is_ok()
}

/// A run loop that gets [`Control::Signal`] at the first stop signal, until dropped.
#[derive(Debug)]
#[must_use = "the run loop is unsubscribed when this is dropped"]
pub struct Subscription(u64);

/// Subscribes the run loop behind `controls` to the first stop signal; when one already
/// arrived, it is sent at once (a run loop that starts after the signal stops at once too).
pub fn subscribe(controls: Sender<Control>) -> Subscription {
    let id = NEXT_ID.fetch_add(1, Ordering::SeqCst);
    let mut subscribers = SUBSCRIBERS.lock().unwrap_or_else(|e| e.into_inner());
    // Under the lock: the signal thread notes the signal before it takes the lock, so either
    // it sees this subscriber or this sees the signal.
    if let Some(signal) = received() {
        let _ = controls.send(Control::Signal(signal));
    }
    subscribers.push((id, controls));
    Subscription(id)
}

impl Drop for Subscription {
    fn drop(&mut self) {
        let mut subscribers = SUBSCRIBERS.lock().unwrap_or_else(|e| e.into_inner());
        subscribers.retain(|(id, _)| *id != self.0);
    }
}

/// Sends the first signal to every subscribed run loop.
fn broadcast(signal: StopSignal) {
    let subscribers = SUBSCRIBERS.lock().unwrap_or_else(|e| e.into_inner());
    for (_, controls) in subscribers.iter() {
        // A loop may have ended already; then there is nothing to stop.
        let _ = controls.send(Control::Signal(signal));
    }
}

/// What a second stop signal does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SecondSignal {
    /// End the robots' settling now ([`request_hurry`]); the command flushes and exits.
    Hurry,
    /// Exit the process at once with the first signal's status (for commands whose steps are
    /// long and write nothing until they finish, like training).
    Exit,
}

/// Listens for SIGINT and SIGTERM while it lives (dropping it stops listening: the default
/// action, death by the signal, is back).
#[derive(Debug)]
pub struct StopSignals {
    handle: Handle,
    thread: Option<JoinHandle<()>>,
    /// The run loop of [`StopSignals::forward_to`].
    _subscription: Option<Subscription>,
}

impl StopSignals {
    /// Listens for SIGINT and SIGTERM and sends the first as [`Control::Signal`] on
    /// `controls`; a later one asks the settling to end now.
    pub fn forward_to(controls: Sender<Control>) -> std::io::Result<Self> {
        let mut signals = Self::listen(SecondSignal::Hurry)?;
        signals._subscription = Some(subscribe(controls));
        Ok(signals)
    }

    /// Listens for SIGINT and SIGTERM: the first is noted ([`received`]) and sent to every
    /// [`subscribe`]d run loop; a later one does what `second` says.
    pub fn listen(second: SecondSignal) -> std::io::Result<Self> {
        let mut signals = Signals::new([SIGINT, SIGTERM])?;
        let handle = signals.handle();
        let thread = std::thread::Builder::new()
            .name("hoi-bt-signals".into())
            .spawn(move || {
                for raw in signals.forever() {
                    let signal = if raw == SIGINT {
                        StopSignal::Interrupt
                    } else {
                        StopSignal::Terminate
                    };
                    if note(signal) {
                        broadcast(signal);
                    } else {
                        request_hurry();
                        if second == SecondSignal::Exit {
                            let first = received().unwrap_or(signal);
                            eprintln!("hoi-bt: {} again: exiting now", signal.name());
                            std::process::exit(i32::from(first.exit_code()));
                        }
                    }
                }
            })?;
        Ok(StopSignals {
            handle,
            thread: Some(thread),
            _subscription: None,
        })
    }
}

impl Drop for StopSignals {
    fn drop(&mut self) {
        self.handle.close();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The line a command prints on stderr when a stop signal ended it early:
/// `hoi-bt: stopped by SIGINT: WHAT`.
pub fn eprint_stopped(signal: StopSignal, what: &str) {
    eprintln!("hoi-bt: stopped by {}: {what}", signal.name());
}
