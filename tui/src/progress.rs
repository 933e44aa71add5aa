//! Progress on stderr for the long commands (`experiment`, `skill eval`, `train`).
//!
//! On a terminal an `indicatif` bar is redrawn in place, with log lines printed above it. When
//! stderr is not a terminal (a log file, CI) no bar is drawn: log lines go out as plain lines,
//! and a counting bar made with [`Progress::counting`] writes one line each time another 5 %
//! of the work is done, so a log still shows how far a run got.

use std::sync::Mutex;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// The width of the bar, in cells, in both the drawn bar and the logged lines.
const BAR_CELLS: usize = 30;

/// Logged lines per run when stderr is not a terminal (one every 5 %).
const LOGGED_STEPS: u64 = 20;

/// A progress bar on stderr, shared by the threads of one command (`&self` everywhere).
pub struct Progress {
    bar: ProgressBar,
    /// Prefix of the logged lines (`experiment: …`).
    label: &'static str,
    /// What is counted (`trials`).
    unit: &'static str,
    /// Log a line every 5 % when no bar is drawn.
    step_lines: bool,
    started: Instant,
    /// The last 5 % step logged.
    logged_step: Mutex<u64>,
}

impl Progress {
    /// A bar counting `total` items of `unit` (`[####----] 3/10 trials, 0m05s elapsed, ~0m12s
    /// left`); without a terminal, a line every 5 % prefixed `label: `.
    pub fn counting(label: &'static str, total: u64, unit: &'static str) -> Self {
        Self::with_target(label, total, unit, true, ProgressDrawTarget::stderr())
    }

    /// A bar counting `total` items whose own log lines ([`Progress::println`]) say how far the
    /// work is: without a terminal nothing but those lines is written.
    pub fn with_log_lines(label: &'static str, total: u64, unit: &'static str) -> Self {
        Self::with_target(label, total, unit, false, ProgressDrawTarget::stderr())
    }

    /// A bar whose length, position and message the caller sets ([`Progress::set`]); without a
    /// terminal only its log lines are written.
    pub fn stepping(label: &'static str) -> Self {
        let progress = Self::with_target(label, 0, "", false, ProgressDrawTarget::stderr());
        progress.bar.set_style(
            ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("#>-"),
        );
        progress
    }

    fn with_target(
        label: &'static str,
        total: u64,
        unit: &'static str,
        step_lines: bool,
        target: ProgressDrawTarget,
    ) -> Self {
        let bar = ProgressBar::with_draw_target(Some(total), target);
        // The template is a constant: a bad one is a bug caught by the tests, not a user error.
        let template = format!(
            "[{{bar:{BAR_CELLS}}}] {{pos}}/{{len}} {unit}, {{elapsed}} elapsed, ~{{eta}} left"
        );
        bar.set_style(
            ProgressStyle::with_template(&template)
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("#>-"),
        );
        Progress {
            bar,
            label,
            unit,
            step_lines,
            started: Instant::now(),
            logged_step: Mutex::new(0),
        }
    }

    /// Whether a bar is drawn (stderr is a terminal).
    pub fn is_drawn(&self) -> bool {
        !self.bar.is_hidden()
    }

    /// One more item done.
    pub fn inc(&self) {
        self.bar.inc(1);
        if !self.step_lines || self.is_drawn() {
            return;
        }
        let (done, total) = (self.bar.position(), self.bar.length().unwrap_or(0));
        let step = (done * LOGGED_STEPS)
            .checked_div(total)
            .unwrap_or(LOGGED_STEPS);
        // A poisoned lock only means another thread panicked while logging: log on.
        let mut last = self
            .logged_step
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if step > *last || done == total {
            *last = step;
            let elapsed = self.started.elapsed().as_secs_f64();
            eprintln!(
                "{}: {}",
                self.label,
                count_line(done, total, self.unit, elapsed)
            );
        }
    }

    /// Sets the bar's length, position and message (`stage 1 epoch 3 … loss 0.1`).
    pub fn set(&self, position: u64, length: u64, prefix: String, message: String) {
        self.bar.set_length(length);
        self.bar.set_position(position);
        self.bar.set_prefix(prefix);
        self.bar.set_message(message);
    }

    /// A log line: above the bar on a terminal, a plain line on stderr otherwise.
    pub fn println(&self, line: &str) {
        if self.is_drawn() {
            self.bar.println(line);
        } else {
            eprintln!("{line}");
        }
    }

    /// Ends the bar, leaving its last state on the terminal.
    pub fn finish(&self) {
        self.bar.finish();
    }

    /// Ends the bar and removes it from the terminal (its log lines stay).
    pub fn clear(&self) {
        self.bar.finish_and_clear();
    }
}

/// A logged counting line: `[#########---------------------] 3/10 trials, 0m05s elapsed, ~0m12s
/// left`.
fn count_line(done: u64, total: u64, unit: &str, elapsed_s: f64) -> String {
    let left = if done > 0 {
        elapsed_s / done as f64 * total.saturating_sub(done) as f64
    } else {
        0.0
    };
    let filled = match (done * BAR_CELLS as u64).checked_div(total) {
        Some(f) => usize::try_from(f).map_or(BAR_CELLS, |f| f.min(BAR_CELLS)),
        None => BAR_CELLS,
    };
    format!(
        "[{}{}] {done}/{total} {unit}, {} elapsed, ~{} left",
        "#".repeat(filled),
        "-".repeat(BAR_CELLS - filled),
        clock(elapsed_s),
        clock(left)
    )
}

/// `125.4` s → `2m05s`.
fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    format!("{}m{:02}s", s / 60, s % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn logged_lines_show_the_count_and_the_time_left() {
        assert_eq!(
            count_line(3, 10, "trials", 15.0),
            "[#########---------------------] 3/10 trials, 0m15s elapsed, ~0m35s left"
        );
        assert_eq!(
            count_line(10, 10, "trials", 125.4),
            "[##############################] 10/10 trials, 2m05s elapsed, ~0m00s left"
        );
        assert!(count_line(0, 0, "trials", 0.0).starts_with("[######"));
    }

    #[test]
    fn a_hidden_bar_counts_and_logs_without_drawing() {
        let p = Progress::with_target("test", 40, "items", true, ProgressDrawTarget::hidden());
        assert!(!p.is_drawn());
        for _ in 0..40 {
            p.inc();
        }
        assert_eq!(p.bar.position(), 40);
        // Every 5 % step was logged once, the last at 40 of 40.
        assert_eq!(*p.logged_step.lock().unwrap(), LOGGED_STEPS);
        p.set(3, 8, "stage 1".into(), "loss 0.1".into());
        assert_eq!((p.bar.position(), p.bar.length()), (3, Some(8)));
        p.finish();
    }
}
