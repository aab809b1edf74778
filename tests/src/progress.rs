//! Progress of long runs (the benches, the stress suite): a bar (`indicatif`) when standard
//! error is a terminal, plain lines on standard output otherwise, so a CI log stays
//! readable: one line when a stage starts, one at each tenth, one when it ends, each with
//! the count and the seconds so far. `PROGRESS=plain` forces lines, `PROGRESS=off` silences
//! both (tables and results print as before either way).
//!
//! Bars of stages that run at once (tests on parallel threads) stack in one
//! `MultiProgress`.

use std::io::IsTerminal;
use std::sync::OnceLock;
use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

/// How progress is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// An updating bar on standard error.
    Bar,
    /// A line on standard output per tenth of the stage.
    Lines,
    /// Nothing.
    Off,
}

/// The style for this process: `PROGRESS` (`bar`, `plain`, `off`), else a bar on a terminal
/// outside CI, else lines.
pub fn style() -> Style {
    static STYLE: OnceLock<Style> = OnceLock::new();
    *STYLE.get_or_init(|| match std::env::var("PROGRESS").as_deref() {
        Ok("off") => Style::Off,
        Ok("plain") => Style::Lines,
        Ok("bar") => Style::Bar,
        _ if std::io::stderr().is_terminal() && std::env::var("CI").as_deref() != Ok("true") => {
            Style::Bar
        }
        _ => Style::Lines,
    })
}

fn bars() -> &'static MultiProgress {
    static BARS: OnceLock<MultiProgress> = OnceLock::new();
    BARS.get_or_init(MultiProgress::new)
}

/// One stage of a long run: `total` steps under a label.
pub struct Progress {
    label: String,
    total: u64,
    done: u64,
    /// The next tenth (1..=10) a line is printed at.
    next_tenth: u64,
    start: Instant,
    bar: Option<ProgressBar>,
    style: Style,
}

impl Progress {
    /// Starts a stage of `total` steps (at least 1 is assumed for the fractions).
    pub fn new(label: impl Into<String>, total: u64) -> Self {
        Self::with_style(label, total, style())
    }

    /// [`Progress::new`] with the style given.
    pub fn with_style(label: impl Into<String>, total: u64, style: Style) -> Self {
        let label = label.into();
        let bar = (style == Style::Bar).then(|| {
            let bar = bars().add(ProgressBar::new(total));
            let template = "{prefix:>28} [{bar:32}] {pos}/{len} {elapsed} (eta {eta})";
            if let Ok(s) = ProgressStyle::with_template(template) {
                bar.set_style(s.progress_chars("=> "));
            }
            bar.set_prefix(label.clone());
            bar
        });
        if style == Style::Lines {
            println!("{label}: 0/{total}");
        }
        Self {
            label,
            total,
            done: 0,
            next_tenth: 1,
            start: Instant::now(),
            bar,
            style,
        }
    }

    /// Steps done so far.
    pub fn done(&self) -> u64 {
        self.done
    }

    /// The line for the current count (what [`Style::Lines`] prints).
    pub fn line(&self) -> String {
        let pct = self.done * 100 / self.total.max(1);
        format!(
            "{}: {}/{} ({pct}%) {:.1} s",
            self.label,
            self.done,
            self.total,
            self.start.elapsed().as_secs_f64()
        )
    }

    /// Counts `n` more steps done.
    pub fn inc(&mut self, n: u64) {
        self.done = (self.done + n).min(self.total);
        if let Some(bar) = &self.bar {
            bar.set_position(self.done);
        }
        if self.style == Style::Lines {
            let total = self.total.max(1);
            let mut tenth_reached = false;
            while self.next_tenth <= 10 && self.done * 10 >= self.next_tenth * total {
                self.next_tenth += 1;
                tenth_reached = true;
            }
            if tenth_reached && self.done < self.total {
                println!("{}", self.line());
            }
        }
    }

    /// Ends the stage now (the last line or the finished bar), before the results print;
    /// dropping a `Progress` does the same.
    pub fn finish(self) {
        drop(self);
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish();
        }
        if self.style == Style::Lines {
            println!("{} done", self.line());
        }
    }
}

/// Runs `f` for each item of `items` under a [`Progress`] stage named `label`.
pub fn each<T>(label: &str, items: impl IntoIterator<Item = T>, mut f: impl FnMut(T)) {
    let items = items.into_iter();
    let (low, high) = items.size_hint();
    let mut p = Progress::new(label, high.unwrap_or(low) as u64);
    for item in items {
        f(item);
        p.inc(1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_count_to_the_total_and_never_past_it() {
        let mut p = Progress::with_style("stage", 7, Style::Off);
        for _ in 0..10 {
            p.inc(1);
        }
        assert_eq!(p.done(), 7);
        assert!(p.line().starts_with("stage: 7/7 (100%)"), "{}", p.line());
        let mut q = Progress::with_style("tenths", 100, Style::Lines);
        q.inc(35);
        assert_eq!(q.next_tenth, 4, "10, 20 and 30 % printed once each");
        q.inc(65);
        assert_eq!(q.next_tenth, 11);
        let empty = Progress::with_style("empty", 0, Style::Lines);
        assert!(empty.line().contains("0/0 (0%)"));
    }
}
