//! A progress counter on standard error, for work that can take a while
//! (monitoring a long trace, exploring states in a check or a synthesis).
//!
//! [`Progress`] counts units of work. It shows nothing unless standard error
//! is a terminal and the work has lasted longer than [`DELAY`]: short runs,
//! pipes and redirected output stay clean. Once shown, a spinner gives the
//! count and the rate, e.g. `⠙ 1,234,567 rows read (402,311 rows/s)`, and it
//! is cleared when the work ends, so that it never mixes with the output.
//! Counting is cheap (an addition and, until the counter shows, a look at the
//! clock), so it can be called once per unit of work. A long-running command
//! uses it so (a binary has no doctests; the unit test below makes the same
//! calls):
//!
//! ```ignore
//! let mut progress = Progress::new("states explored", "states/s");
//! for state in frontier {
//!     progress.inc(1);
//!     // …
//! }
//! progress.finish();
//! ```

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long work runs before its counter shows.
pub const DELAY: Duration = Duration::from_millis(500);

/// A counter of work done, drawn on standard error once the work lasts.
pub struct Progress {
    /// What is counted, e.g. "rows read".
    what: &'static str,
    /// The unit of the rate, e.g. "rows/s".
    rate: &'static str,
    /// Whether the counter may show at all (standard error is a terminal).
    terminal: bool,
    start: Instant,
    delay: Duration,
    count: u64,
    /// The spinner, once shown.
    bar: Option<ProgressBar>,
}

impl Progress {
    /// A counter of `what` (e.g. "states explored") with its rate in `rate`
    /// (e.g. "states/s"); it shows only if standard error is a terminal.
    pub fn new(what: &'static str, rate: &'static str) -> Progress {
        Progress::with(what, rate, std::io::stderr().is_terminal(), DELAY)
    }

    /// A counter that never shows.
    pub fn hidden() -> Progress {
        Progress::with("", "", false, DELAY)
    }

    fn with(what: &'static str, rate: &'static str, terminal: bool, delay: Duration) -> Progress {
        Progress { what, rate, terminal, start: Instant::now(), delay, count: 0, bar: None }
    }

    /// Counts `n` more units of work.
    pub fn inc(&mut self, n: u64) {
        self.count += n;
        match &self.bar {
            Some(bar) => bar.set_position(self.count),
            None if self.terminal && self.start.elapsed() >= self.delay => self.show(),
            None => {}
        }
    }

    /// Sets the count to `n` units of work done in all (for work that
    /// reports its total, such as the states stored by a check).
    pub fn set(&mut self, n: u64) {
        self.inc(n.saturating_sub(self.count));
    }

    fn show(&mut self) {
        let rate = self.rate;
        let style = ProgressStyle::with_template("{spinner} {human_pos} {msg} ({rate})")
            .unwrap_or_else(|_| ProgressStyle::default_spinner())
            .with_key("rate", move |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                // The mean rate since the work began: steadier than a
                // moving estimate, and right from the first draw.
                let seconds = state.elapsed().as_secs_f64();
                let per_second = if seconds > 0.0 { state.pos() as f64 / seconds } else { 0.0 };
                let _ = write!(w, "{} {rate}", indicatif::HumanCount(per_second as u64));
            });
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
            .with_style(style)
            .with_message(self.what)
            .with_elapsed(self.start.elapsed());
        bar.set_position(self.count);
        bar.enable_steady_tick(Duration::from_millis(100));
        self.bar = Some(bar);
    }

    /// Ends the work: the counter, if shown, is cleared.
    pub fn finish(self) {
        drop(self);
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shows_only_on_a_terminal_after_the_delay() {
        let mut off = Progress::with("rows read", "rows/s", false, Duration::ZERO);
        off.inc(3);
        assert_eq!((off.count, off.bar.is_some()), (3, false));

        let mut later = Progress::with("rows read", "rows/s", true, Duration::from_secs(3600));
        later.inc(5);
        assert_eq!((later.count, later.bar.is_some()), (5, false));

        let mut now = Progress::with("rows read", "rows/s", true, Duration::ZERO);
        now.inc(2);
        now.inc(4);
        assert!(now.bar.is_some());
        assert_eq!(now.bar.as_ref().map(ProgressBar::position), Some(6));
        now.finish();

        let mut total = Progress::with("states explored", "states/s", false, Duration::ZERO);
        total.set(4096);
        total.set(8192);
        total.set(100);
        assert_eq!(total.count, 8192, "a total never goes back");

        let mut hidden = Progress::hidden();
        hidden.inc(1);
        assert!(hidden.bar.is_none());
    }
}
