//! SIGINT and SIGTERM for long-running commands. The first signal reaches the run loop as
//! [`Control::Signal`]: the tree is halted, the robot decelerates and is held, the trace and
//! the summary are flushed, and the command exits 130 or 143. A second signal during that
//! deceleration ends the settling at once ([`request_hurry`]) so the process flushes what it
//! can and exits the same way. Ctrl-C in the inspector (a key, not a signal, in raw mode) is
//! sent as the same control.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::mpsc::Sender;
use std::thread::JoinHandle;

use hoi_episode::run_loop::{Control, StopSignal, request_hurry};
use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::iterator::{Handle, Signals};

/// The first stop signal this process received: 0 none, 1 SIGINT, 2 SIGTERM.
static RECEIVED: AtomicU8 = AtomicU8::new(0);

/// The first stop signal received so far, if any (the inspector polls it to leave the
/// terminal when SIGTERM arrives).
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

/// Forwards SIGINT and SIGTERM to a run loop while it lives (dropping it stops listening).
#[derive(Debug)]
pub struct StopSignals {
    handle: Handle,
    thread: Option<JoinHandle<()>>,
}

impl StopSignals {
    /// Listens for SIGINT and SIGTERM and sends the first as [`Control::Signal`] on
    /// `controls`; a later one asks the settling to end now.
    pub fn forward_to(controls: Sender<Control>) -> std::io::Result<Self> {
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
                        // The loop may have ended already; then there is nothing to stop.
                        let _ = controls.send(Control::Signal(signal));
                    } else {
                        request_hurry();
                    }
                }
            })?;
        Ok(StopSignals {
            handle,
            thread: Some(thread),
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
