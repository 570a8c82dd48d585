//! Several seeds of one setting, natively: `a2c --seeds 0-9` trains each to
//! the same env steps, in parallel threads, and prints the summary the page
//! shows under its bands over seeds; with `--csv` every update of every seed
//! goes to one file, a `seed` column first.
use crate::a2c::csv;
use crate::a2c::trainer::Trainer;
use crate::bench::{median_solve, seeds_text, solved_at, thousands, Runs, SOLVE_REWARD, SOLVE_WINDOW};
use serde_json::{Map, Value};
use std::io::Write;

/// One seed's outcome: when it first solved, and its CSV lines if asked for.
struct SeedRun {
    solved_at: Option<u64>,
    lines: Vec<String>,
}

/// Trains `seeds` of the config `keys` give (config keys by name, `preset`
/// among them) to `total_timesteps` env steps each, over as many threads as
/// the machine has cores; writes the CSV to `csv_path` if given. Returns the summary.
pub fn run(keys: &Map<String, Value>, seeds: Vec<u64>, total_timesteps: u64, csv_path: Option<&str>) -> Result<String, String> {
    let mut overrides = keys.clone();
    let preset = overrides.remove("preset").map_or(Ok("fast".to_string()), |p| match p {
        Value::String(name) => Ok(name),
        other => Err(format!("--preset must be a preset's name, got {other}")),
    })?;
    overrides.remove("seed");
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(seeds.len().max(1));
    let runs = Runs { presets: vec![preset], seeds, threads, out: None, overrides };
    runs.check()?;
    let mut file = match csv_path {
        Some(path) => Some(std::fs::File::create(path).map_err(|e| format!("--csv {path}: {e}"))?),
        None => None,
    };
    let want_lines = file.is_some();
    let results = runs.run_all(|_, config| {
        let seed = config.network.seed;
        let mut trainer = Trainer::new(config).map_err(|e| e.to_string())?;
        let mut lines = Vec::new();
        while trainer.metrics().global_step < total_timesteps {
            let m = trainer.update().map_err(|e| e.to_string())?;
            if want_lines {
                lines.push(format!("{seed},{}", csv::row(m, 0)));
            }
        }
        Ok(SeedRun { solved_at: solved_at(&trainer), lines })
    })?;
    let seed_runs = results.into_iter().next().unwrap_or_default();
    if let (Some(f), Some(path)) = (file.as_mut(), csv_path) {
        let mut out = std::io::BufWriter::new(f);
        let lines = std::iter::once(format!("seed,{}", csv::header(&[]))).chain(seed_runs.iter().flat_map(|r| r.lines.iter().cloned()));
        for line in lines {
            writeln!(out, "{line}").map_err(|e| format!("--csv {path}: {e}"))?;
        }
    }
    Ok(summary(&seed_runs.iter().map(|r| r.solved_at).collect::<Vec<_>>(), &runs.seeds, total_timesteps))
}

/// The page's summary under its bands, in the same words.
pub fn summary(solved_at: &[Option<u64>], seeds: &[u64], budget: u64) -> String {
    let solved: Vec<u64> = solved_at.iter().flatten().copied().collect();
    let rule = format!("a {SOLVE_WINDOW}-episode mean of {SOLVE_REWARD}");
    let which = format!("seeds {}", seeds_text(seeds));
    let (Some(min), Some(max)) = (solved.iter().min(), solved.iter().max()) else {
        return format!("No seed of {} reached {rule} within {} env steps ({which}).", seeds.len(), thousands(budget as f64));
    };
    let mid = median_solve(solved_at.iter().copied()).map_or(
        format!("the median seed did not reach it within {}", thousands(budget as f64)),
        |m| format!("median {} env steps to reach it", thousands(m)),
    );
    format!(
        "{} of {} seeds reached {rule}; {mid}; the solved ones took {} to {} env steps ({which}).",
        solved.len(),
        seeds.len(),
        thousands(*min as f64),
        thousands(*max as f64)
    )
}
