//! Timing work honestly: repeated runs after warm-ups, their median and spread, and the CPU time
//! the worker threads of a pool used (so a run that waited for a core shows it).
//!
//! Every time this project reports (`toolkit bench`, `toolkit tradeoff`, the benchmarks' peer
//! runs) comes through here, so the rules are the same everywhere: times are wall-clock medians
//! of several runs, each run's samples are kept, and nothing is averaged across warm-ups.

use std::time::Instant;

use serde::Serialize;

/// Median, extremes and every sample of repeated timed runs, in milliseconds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Timing {
    /// The median sample (the mean of the middle two for an even count).
    pub median_ms: f64,
    /// The fastest sample.
    pub min_ms: f64,
    /// The slowest sample.
    pub max_ms: f64,
    /// Every sample, in run order.
    pub samples_ms: Vec<f64>,
}

impl Timing {
    /// The summary of `samples_ms` (at least one sample).
    pub fn from_samples(samples_ms: Vec<f64>) -> Timing {
        assert!(!samples_ms.is_empty(), "a timing needs at least one sample");
        let mut sorted = samples_ms.clone();
        sorted.sort_by(f64::total_cmp);
        Timing {
            median_ms: median(&sorted),
            min_ms: sorted[0],
            max_ms: sorted[sorted.len() - 1],
            samples_ms,
        }
    }

    /// Runs `setup` (untimed) then `f` (timed) on `state`, `warmup + repeat` times (`repeat` at
    /// least 1), keeping the last `repeat` times and `f`'s last result.
    pub fn measure<S, T, E>(
        warmup: usize,
        repeat: usize,
        state: &mut S,
        mut setup: impl FnMut(&mut S),
        mut f: impl FnMut(&mut S) -> Result<T, E>,
    ) -> Result<(Timing, T), E> {
        let repeat = repeat.max(1);
        let mut samples_ms = Vec::with_capacity(repeat);
        let mut last = None;
        for run in 0..warmup + repeat {
            setup(state);
            let start = Instant::now();
            let out = f(state)?;
            let ms = start.elapsed().as_secs_f64() * 1e3;
            if run >= warmup {
                samples_ms.push(ms);
            }
            last = Some(out);
        }
        Ok((
            Timing::from_samples(samples_ms),
            last.expect("at least one run"),
        ))
    }
}

/// The median of `sorted` (ascending, not empty): the middle value, or the mean of the middle two.
pub fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0
    }
}

/// The wall time, in seconds, of `runs` calls of `f` (at least one): the upper median (the middle
/// one, or the higher of the middle two), and the last call's result.
pub fn median_seconds<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(runs.max(1));
    let mut last = None;
    for _ in 0..runs.max(1) {
        let start = Instant::now();
        let out = f();
        times.push(start.elapsed().as_secs_f64());
        last = Some(out);
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    (median, last.expect("at least one run"))
}

/// CPU seconds the worker threads have used, user and system: the process's (every thread,
/// exited ones too) less the calling thread's, which only waits for the pool. From Linux's
/// `/proc` in its fixed 100 Hz ticks; `None` where there is no such file.
pub fn worker_cpu_seconds() -> Option<f64> {
    Some(stat_cpu_seconds("/proc/self/stat")? - stat_cpu_seconds("/proc/thread-self/stat")?)
}

/// Worker CPU milliseconds since `before` (a reading of [`worker_cpu_seconds`]).
pub fn worker_cpu_ms_since(before: Option<f64>) -> Option<f64> {
    Some((worker_cpu_seconds()? - before?) * 1e3)
}

/// The median of per-run CPU times, when every run had one.
pub fn median_cpu_ms(runs: &[Option<f64>]) -> Option<f64> {
    let mut ms: Vec<f64> = runs.iter().copied().collect::<Option<_>>()?;
    ms.sort_by(f64::total_cmp);
    (!ms.is_empty()).then(|| median(&ms))
}

/// utime + stime of a `/proc` `stat` file, in seconds.
fn stat_cpu_seconds(path: &str) -> Option<f64> {
    parse_stat_cpu_seconds(&std::fs::read_to_string(path).ok()?)
}

/// utime + stime of the text of a `/proc/.../stat` file, in seconds (100 ticks a second).
fn parse_stat_cpu_seconds(stat: &str) -> Option<f64> {
    // After the parenthesised command name come field 3 (state) onward: utime is field 14,
    // stime field 15. The name may itself hold spaces and parentheses, hence the last `)`.
    let fields: Vec<&str> = stat
        .get(stat.rfind(')')? + 1..)?
        .split_whitespace()
        .collect();
    let ticks = |i: usize| fields.get(i)?.parse::<u64>().ok();
    Some((ticks(11)? + ticks(12)?) as f64 / 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&[1.0, 2.0, 9.0]), 2.0);
        assert_eq!(median(&[1.0, 2.0, 4.0, 9.0]), 3.0);
    }

    #[test]
    fn timing_keeps_samples_in_run_order() {
        let t = Timing::from_samples(vec![3.0, 1.0, 2.0, 10.0]);
        assert_eq!((t.median_ms, t.min_ms, t.max_ms), (2.5, 1.0, 10.0));
        assert_eq!(t.samples_ms, [3.0, 1.0, 2.0, 10.0]);
    }

    #[test]
    fn measure_skips_warmups_and_returns_the_last_result() {
        let mut calls = 0;
        let (t, last) = Timing::measure(
            2,
            3,
            &mut calls,
            |_| {},
            |c| {
                *c += 1;
                Ok::<_, ()>(*c)
            },
        )
        .unwrap();
        assert_eq!((t.samples_ms.len(), last, calls), (3, 5, 5));
    }

    #[test]
    fn stat_fields_after_a_name_with_spaces_and_parentheses() {
        // pid (comm) state ppid pgrp session tty tpgid flags minflt cminflt majflt cmajflt utime
        // stime: utime 250 and stime 130 ticks are 3.8 s.
        let stat = "42 (a (b) c) S 1 1 1 0 -1 4194560 10 0 0 0 250 130 0 0 20 0 3 0";
        assert_eq!(parse_stat_cpu_seconds(stat), Some(3.8));
        assert_eq!(parse_stat_cpu_seconds("42 (x) S 1"), None);
    }
}
