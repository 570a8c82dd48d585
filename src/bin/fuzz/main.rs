//! Deterministic fuzzing of every entry point that takes data, natively:
//! `fuzz --cases 200000 [--seed 0] [--only checkpoint]`.
//!
//! Each case draws its input from its own seeded stream (the same cases on
//! every run), starting from a valid input and breaking it, or from nothing.
//! A panic, or a broken property (an error that names no field, a rejected
//! call that changed the object, an accepted input that does not read back),
//! is reported with its entry point and case number and fails the run.
mod gen;
mod targets;

use a2c_playground::bench::{main_with, number_flag, read_flags};
use gen::Gen;
use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;
use targets::{Case, Fixtures, Outcome};

const USAGE: &str = "usage: fuzz [--cases N] [--seed S] [--only ENTRY_POINT]";

/// One case of an entry point, on the input its generator draws.
type Target = fn(&mut Gen, &Fixtures) -> Case;

/// Each entry point with its share of the cases.
const TARGETS: &[(&str, u64, Target)] = &[
    ("Config::from_json_value", 25, targets::config),
    ("Config::from_json_str", 10, targets::config_text),
    ("NetworkConfig::from_json_value", 10, targets::network_config),
    ("check_config (the form)", 5, targets::form_check),
    ("ActorCritic::load_weights_json", 10, targets::network_weights),
    ("Run::load_weights_json", 8, targets::trainer_weights),
    ("Trainer::from_checkpoint_json", 8, targets::checkpoint),
    ("Run::update_from_batch", 8, targets::update_from_batch),
    ("ActorCritic::forward", 4, targets::forward),
    ("CartPole::set_state / step", 12, targets::cartpole),
    ("Session::new (compare)", 4, targets::session_new),
    ("Session::add_trace", 4, targets::session_trace),
    ("Session::advance (clock)", 5, targets::session_advance),
];

/// Failures printed per entry point; the rest are only counted.
const SHOWN_FAILURES: usize = 5;

thread_local! {
    static PANIC: RefCell<String> = const { RefCell::new(String::new()) };
}

#[derive(Default)]
struct Tally {
    cases: u64,
    accepted: u64,
    rejected: u64,
    panics: u64,
    broken: u64,
}

fn main() -> std::process::ExitCode {
    main_with(USAGE, |args| {
        let (mut cases, mut seed, mut only) = (200_000u64, 0u64, None);
        read_flags(args, USAGE, &[], |flag, value| {
            let value = value.unwrap_or_default();
            match flag {
                "cases" => cases = number_flag(flag, value, "a whole number ≥ 1", |&n| n > 0)?,
                "seed" => seed = number_flag(flag, value, "a whole number", |_| true)?,
                "only" => only = Some(value.to_string()),
                _ => return Err(format!("unknown flag --{flag}\n{USAGE}")),
            }
            Ok(())
        })?;
        if let Some(name) = &only {
            if !TARGETS.iter().any(|t| t.0.starts_with(name.as_str())) {
                return Err(format!("--only: no entry point starts with \"{name}\"; they are: {}", names()));
            }
        }
        fuzz(cases, seed, only.as_deref())
    })
}

fn names() -> String {
    TARGETS.iter().map(|t| t.0).collect::<Vec<_>>().join(", ")
}

fn fuzz(cases: u64, seed: u64, only: Option<&str>) -> Result<(), String> {
    // A panic is caught and counted; its message is kept for the report.
    std::panic::set_hook(Box::new(|info| PANIC.with(|p| *p.borrow_mut() = info.to_string())));
    let fixtures = Fixtures::new();
    let chosen: Vec<_> = TARGETS.iter().enumerate().filter(|(_, t)| only.is_none_or(|o| t.0.starts_with(o))).collect();
    let shares: u64 = chosen.iter().map(|(_, t)| t.1).sum();
    println!("{:<32} {:>8} {:>8} {:>8} {:>6} {:>6} {:>7}", "entry point", "cases", "accepted", "rejected", "panics", "broken", "seconds");
    let (mut total, mut failed) = (Tally::default(), false);
    let start = Instant::now();
    for &(index, &(name, share, target)) in &chosen {
        let n = (cases * share).div_ceil(shares);
        let mut tally = Tally::default();
        let begun = Instant::now();
        let mut shown = 0;
        for case in 0..n {
            // Each entry point draws from its own streams.
            let mut g = Gen::new(seed.wrapping_add((index as u64) << 40), case);
            let found = match catch_unwind(AssertUnwindSafe(|| target(&mut g, &fixtures))) {
                Ok(found) => found,
                Err(_) => {
                    tally.panics += 1;
                    Err(format!("panicked: {}", PANIC.with(|p| p.borrow().clone())))
                }
            };
            tally.cases += 1;
            match found {
                Ok(Outcome::Accepted) => tally.accepted += 1,
                Ok(Outcome::Rejected) => tally.rejected += 1,
                Err(problem) => {
                    tally.broken += u64::from(!problem.starts_with("panicked"));
                    if shown < SHOWN_FAILURES {
                        eprintln!("{name}, case {case} (--seed {seed}): {problem}");
                        shown += 1;
                    }
                }
            }
        }
        print_row(name, &tally, begun.elapsed().as_secs_f64());
        failed |= tally.panics + tally.broken > 0;
        total.cases += tally.cases;
        total.accepted += tally.accepted;
        total.rejected += tally.rejected;
        total.panics += tally.panics;
        total.broken += tally.broken;
    }
    print_row("total", &total, start.elapsed().as_secs_f64());
    if failed {
        return Err(format!("fuzz: {} panics and {} broken properties (cases above)", total.panics, total.broken));
    }
    Ok(())
}

fn print_row(name: &str, t: &Tally, seconds: f64) {
    println!(
        "{name:<32} {:>8} {:>8} {:>8} {:>6} {:>6} {seconds:>7.1}",
        t.cases, t.accepted, t.rejected, t.panics, t.broken
    );
}
