//! A session as the page's worker drives it: its frames against the run's
//! own metrics, the companion catching up in env steps, the pacing, the
//! speed measured on the clock passed in, and undrawn training.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::{Config, MAX_A3C_WORKERS};
use a2c_playground::a2c::feed::PAGE_TRACE_WIDTH;
use a2c_playground::a2c::downsample::MinMaxSeries;
use a2c_playground::a2c::frame::{CHART_COLUMNS, PAGE_BOUNDS, SPS};
use a2c_playground::a2c::metrics::Metrics;
use a2c_playground::a2c::run::Run;
use a2c_playground::a2c::session::{companion_config, companion_settings, Session, SPS_WINDOW_MS};
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::error::{Error, Result};
use serde_json::{json, Value};

fn config(v: Value) -> Config {
    Config::from_json_value(&v).unwrap()
}

fn session(v: Value, compare: Option<usize>) -> Session {
    Session::new(config(v), compare).unwrap()
}

/// A clock that reads `step` ms later at every reading.
fn ticking(step: f64) -> impl FnMut() -> Result<f64> {
    let mut t = 0.0;
    move || {
        t += step;
        Ok(t)
    }
}

/// Numbers compared bit for bit, so that NaN equals NaN.
fn bits(xs: &[f64]) -> Vec<u64> {
    xs.iter().map(|x| x.to_bits()).collect()
}

fn global_step(run: &Run) -> u64 {
    run.trainer().metrics().global_step
}

#[test]
fn the_frame_charts_the_runs_own_metrics_update_for_update() {
    let cfg = json!({"preset": "fast", "seed": 5});
    let mut s = session(cfg.clone(), None);
    let mut alone = Run::new(Trainer::new(config(cfg)).unwrap());
    let (mut rows, mut trace) = (Vec::new(), Vec::new());
    for _ in 0..12 {
        s.step().unwrap();
        alone.update().unwrap();
        rows.push(alone.metrics_row());
        trace.extend_from_slice(alone.page_trace());
    }
    let frame = s.frame().unwrap();
    // The run's own rows, charted: sps is NaN for single steps.
    let index = |name: &str| Metrics::NAMES.iter().position(|&n| n == name).unwrap();
    let mut want = MinMaxSeries::new(CHART_COLUMNS.len(), PAGE_BOUNDS.series).unwrap();
    for row in &rows {
        let chart: Vec<f64> = CHART_COLUMNS.iter().map(|&c| if c == SPS { f64::NAN } else { row[index(c)] }).collect();
        want.push(row[index("global_step")], &chart);
    }
    assert_eq!(bits(&frame.metrics.unwrap().concat()), bits(&want.columns().concat()));
    // The last row whole, but for fps, which measures the machine.
    let mut latest = frame.latest.unwrap();
    let mut last = rows.pop().unwrap();
    latest[index("fps")] = 0.0;
    last[index("fps")] = 0.0;
    assert_eq!(bits(&latest), bits(&last));
    assert_eq!(frame.trace, trace, "env 0's every step since the last frame");
}

#[test]
fn the_companion_is_a3c_beside_a2c_and_a2c_beside_a3c() {
    let a2c = config(json!({"preset": "fast"}));
    assert_eq!(companion_config(&a2c, 3).unwrap().a3c_workers, 3);
    let a3c = config(json!({"preset": "fast", "a3c_workers": 2}));
    assert_eq!(companion_config(&a3c, 3).unwrap().a3c_workers, 0);
    let mut same = companion_config(&a2c, 3).unwrap();
    same.a3c_workers = 0;
    assert_eq!(same, a2c, "nothing else changes");
    // Settings with no A3C form are refused as the validator words it, under compare.
    let critic = config(json!({"preset": "fast", "critic_updates": 2}));
    let refused = companion_config(&critic, 2).unwrap_err().0;
    assert!(refused.starts_with("compare: the companion (A3C with 2 workers) cannot run with these settings: critic_updates must be 1 when a3c_workers > 0"), "{refused}");
    // The page says which comparison it is about: it asks for the validator's words alone.
    let alone = companion_settings(&critic, 2).unwrap_err().0;
    assert!(alone.starts_with("critic_updates must be 1 when a3c_workers > 0"), "{alone}");
    assert!(Session::new(critic, Some(2)).is_err());
}

#[test]
fn a_companions_workers_are_checked_whichever_run_is_a3c() {
    // 65 was refused as a3c_workers, a key the caller never gave; 0 made a
    // second plain A2C run; beside an A3C run any number was ignored.
    let a2c = config(json!({"preset": "fast"}));
    let a3c = config(json!({"preset": "fast", "a3c_workers": 2}));
    for workers in [0, MAX_A3C_WORKERS + 1, usize::MAX] {
        for cfg in [&a2c, &a3c] {
            let refused = companion_config(cfg, workers).unwrap_err().0;
            assert_eq!(refused, format!("compare: expected a whole number of A3C workers from 1 to {MAX_A3C_WORKERS}, got {workers}"));
        }
    }
    assert_eq!(companion_config(&a2c, MAX_A3C_WORKERS).unwrap().a3c_workers, MAX_A3C_WORKERS);
}

#[test]
fn the_companion_catches_up_in_env_steps_after_every_update() {
    // Whole episodes per update, so the two runs' steps do not line up.
    let cfg = config(json!({"preset": "fast", "advantage": "mc_baseline", "n_envs": 2, "seed": 2}));
    let mut s = Session::new(cfg.clone(), Some(2)).unwrap();
    let mut replica = Run::new(Trainer::new(companion_config(&cfg, 2).unwrap()).unwrap());
    let mut episodes = 0;
    let mut behind = 0;
    for _ in 0..40 {
        s.step().unwrap();
        let main = global_step(s.main());
        behind += (global_step(&replica) < main) as u32;
        while global_step(&replica) < main {
            replica.update().unwrap();
        }
        let companion = s.companion().unwrap();
        assert_eq!(global_step(companion), global_step(&replica), "updated while behind, no more");
        assert_eq!(companion.metrics_row()[..4], replica.metrics_row()[..4]);
        let frame = s.frame().unwrap();
        if let Some(compare) = frame.compare {
            episodes = compare[0].len();
        }
    }
    assert!(behind > 5 && behind < 40, "the companion is sometimes ahead already: {behind} of 40 behind");
    let finished = s.companion().unwrap().trainer().metrics().episodes as usize;
    assert!(episodes > 0 && episodes == finished, "every companion episode is charted: {episodes} of {finished}");
}

#[test]
fn advance_runs_what_is_due_within_the_budget() {
    let mut s = session(json!({"preset": "fast", "n_steps": 5}), None);
    assert_eq!(s.env0_steps_per_update(), 5);
    // Three due, time enough: three updates of env 0's 5 steps.
    assert_eq!(s.advance(3, 1e9, &mut ticking(1.0)).unwrap(), 15);
    assert_eq!(s.main().trainer().metrics().updates, 3);
    // Any number due, 1 ms per reading (one before the loop, two per
    // update) and a 7 ms budget: updates begin at 1, 3 and 5 ms past the start.
    assert_eq!(s.advance(u64::MAX, 7.0, &mut ticking(1.0)).unwrap(), 15);
    assert_eq!(s.main().trainer().metrics().updates, 6);
    assert_eq!(s.advance(0, 1e9, &mut ticking(1.0)).unwrap(), 0);
    // A clock that fails stops the slice with its error.
    let mut broken = || Err(Error::new("no clock"));
    assert_eq!(s.advance(1, 1e9, &mut broken).unwrap_err().0, "no clock");
}

#[test]
fn a_clock_that_fails_after_the_run_updated_leaves_the_update_whole() {
    // Readings: the start, the budget check, then the update's own for its
    // speed, which fails. The update was left undrawn, the companion behind.
    let mut s = session(json!({"preset": "fast", "seed": 3}), Some(2));
    let mut readings = 0;
    let mut clock = || {
        readings += 1;
        if readings < 3 { Ok(readings as f64) } else { Err(Error::new("no clock")) }
    };
    assert_eq!(s.advance(5, 1e9, &mut clock).unwrap_err().0, "no clock");
    assert_eq!(s.main().trainer().metrics().updates, 1, "the slice stopped at the failure");
    assert_eq!(global_step(s.companion().unwrap()), global_step(s.main()), "the companion caught up");
    let frame = s.frame().unwrap();
    assert_eq!(bits(&frame.latest.unwrap()), bits(&s.main().metrics_row()), "the update is drawn");
    assert_eq!(frame.metrics.unwrap()[0], [global_step(s.main()) as f64]);
    assert!(frame.compare_latest.is_some() && frame.sps.is_nan(), "drawn, with no speed measured");
}

#[test]
fn in_the_mc_modes_env_0_paces_by_its_last_episode() {
    let mut s = session(json!({"preset": "fast", "advantage": "mc", "n_envs": 2, "n_steps": 5, "seed": 1}), None);
    assert_eq!(s.env0_steps_per_update(), 5, "n_steps before the first update");
    let steps = s.advance(1, 1e9, &mut ticking(1.0)).unwrap();
    let episode = (s.main().page_trace().len() / PAGE_TRACE_WIDTH) as u64;
    assert!(episode > 5);
    assert_eq!((steps, s.env0_steps_per_update()), (episode, episode));
}

#[test]
fn sps_is_env_steps_per_wall_clock_second_over_whole_windows() {
    let mut s = session(json!({"preset": "fast", "n_envs": 4, "n_steps": 5}), None);
    // 50 ms per reading, three per advance (its start, its check, the
    // speed's): the speed is read at 150, 300, 450, 600 ms.
    s.restart_speed(0.0);
    let mut clock = ticking(50.0);
    let mut sps = Vec::new();
    for _ in 0..4 {
        s.advance(1, 1e9, &mut clock).unwrap();
        sps.push(s.frame().unwrap().sps);
    }
    assert!(sps[0].is_nan(), "no whole window yet: {sps:?}");
    // Two updates of 20 env steps in the 300 ms since the restart.
    assert_eq!(sps[1], 40.0 * 1000.0 / 300.0);
    assert_eq!(sps[2], sps[1], "held until the next window ends");
    assert_eq!(sps[3], 40.0 * 1000.0 / 300.0);
    // A single step is untimed; a restart forgets the old window.
    s.step().unwrap();
    assert!(s.frame().unwrap().sps.is_nan());
    s.restart_speed(0.0);
    s.advance(1, 1e9, &mut ticking(SPS_WINDOW_MS / 4.0)).unwrap();
    assert!(s.frame().unwrap().sps.is_nan());
}

#[test]
fn training_undrawn_reaches_its_target_and_leaves_the_frame_alone() {
    let cfg = json!({"preset": "fast", "seed": 9});
    let mut s = session(cfg.clone(), Some(2));
    let trained = s.train(3000, 1e9, &mut ticking(1.0)).unwrap();
    assert!(global_step(s.main()) >= 3000);
    assert_eq!(global_step(s.companion().unwrap()), 0, "the companion waits");
    assert_eq!(s.frame(), None, "nothing to draw");
    assert_eq!(bits(&trained.latest), bits(&s.main().metrics_row()));
    let run = Trainer::new(config(cfg)).unwrap();
    let mut run = Run::new(run);
    run.train(3000).unwrap();
    let rewards: Vec<f64> = run.trainer().episode_rewards().iter().map(|&r| r as f64).collect();
    assert_eq!(trained.rewards, rewards);
    assert_eq!(trained.steps.len(), rewards.len());
    let end = global_step(s.main()) as f64;
    assert!(trained.steps.windows(2).all(|w| w[0] <= w[1]) && trained.steps.iter().all(|&x| x <= end));
    // pg_variance as each diagnostics update measured it, with that update's step.
    let mut straight = Run::new(Trainer::new(config(json!({"preset": "fast", "seed": 9}))).unwrap());
    let (mut pg_steps, mut pg_variance) = (Vec::new(), Vec::new());
    while global_step(&straight) < 3000 {
        if let Some(v) = straight.update().unwrap().pg_variance {
            pg_steps.push(global_step(&straight) as f64);
            pg_variance.push(v);
        }
    }
    assert!(pg_steps.len() >= 5, "fast measures pg_variance every 10th update");
    assert_eq!((&trained.pg_steps, bits(&trained.pg_variance)), (&pg_steps, bits(&pg_variance)));
    // The budget ends it early: a reading of 1 ms before each update, 4 ms allowed.
    let mut s = session(json!({"preset": "fast"}), None);
    s.train(1_000_000, 4.0, &mut ticking(1.0)).unwrap();
    assert_eq!(s.main().trainer().metrics().updates, 3);
}

#[test]
fn the_policys_own_trace_rows_make_a_frame() {
    let mut s = session(json!({"preset": "fast"}), None);
    assert_eq!(s.frame(), None);
    let row = [0.5f32; PAGE_TRACE_WIDTH];
    s.add_trace(&row).unwrap();
    let frame = s.frame().unwrap();
    assert_eq!((frame.trace, frame.latest, frame.metrics), (row.to_vec(), None, None));
}

#[test]
fn trace_rows_cut_short_are_refused_and_none_added() {
    // The whole rows were added and the rest dropped, unsaid.
    let mut s = session(json!({"preset": "fast"}), None);
    let refused = s.add_trace(&[0.5; 2 * PAGE_TRACE_WIDTH + 3]).unwrap_err().0;
    assert_eq!(refused, format!("rows: expected whole rows of {PAGE_TRACE_WIDTH} numbers (the trace's columns), got {} numbers", 2 * PAGE_TRACE_WIDTH + 3));
    assert_eq!(s.frame(), None);
}

/// Columns compared bit for bit.
fn column_bits(columns: &[Vec<f64>]) -> Vec<Vec<u64>> {
    columns.iter().map(|c| bits(c)).collect()
}

#[test]
fn a_saved_session_loads_with_its_charts_and_shows_env_0_from_the_loaded_network_at_once() {
    // More updates than the metric series keeps points, so it has compacted, and an open bucket.
    let mut saved = session(json!({"preset": "fast", "seed": 3, "n_envs": 1, "n_steps": 2}), None);
    saved.advance(2 * PAGE_BOUNDS.series as u64 + 3, f64::INFINITY, &mut ticking(1.0)).unwrap();
    let drawn = saved.frame().unwrap();
    let mut loaded = Session::from_checkpoint_json(&saved.checkpoint_json()).unwrap();
    let first = loaded.frame().expect("a loaded run has a frame to show at once");
    assert_eq!(column_bits(first.metrics.as_ref().unwrap()), column_bits(drawn.metrics.as_ref().unwrap()));
    assert_eq!(column_bits(first.episodes.as_ref().unwrap()), column_bits(drawn.episodes.as_ref().unwrap()));
    assert_eq!(first.scatter, drawn.scatter);
    assert_eq!(first.scatter_ev.map(f64::to_bits), drawn.scatter_ev.map(f64::to_bits));
    assert_eq!(bits(first.latest.as_ref().unwrap()), bits(&saved.main().metrics_row()));
    // Env 0 now, with π and V from the network just loaded.
    assert_eq!(first.trace.len(), PAGE_TRACE_WIDTH);
    let trainer = loaded.main().trainer();
    let obs = trainer.env0_observation().to_vec();
    let (probs, values) = trainer.network().forward(&mut Default::default(), &obs).unwrap();
    assert_eq!(first.trace[..7], [obs[0], obs[1], obs[2], obs[3], probs[0], probs[1], values[0]]);
    // And the charts go on as the saved session's do.
    for s in [&mut saved, &mut loaded] {
        s.advance(50, f64::INFINITY, &mut ticking(1.0)).unwrap();
    }
    let (a, b) = (saved.frame().unwrap(), loaded.frame().unwrap());
    assert_eq!(column_bits(&a.episodes.unwrap()), column_bits(&b.episodes.unwrap()));
    let (a, b) = (a.metrics.unwrap(), b.metrics.unwrap());
    // The clock's speed column aside, which each session measures for itself.
    let sps = 1 + CHART_COLUMNS.iter().position(|&c| c == SPS).unwrap();
    let without_sps = |m: Vec<Vec<f64>>| m.into_iter().enumerate().filter(|&(i, _)| i != sps).map(|(_, c)| c).collect::<Vec<_>>();
    assert_eq!(column_bits(&without_sps(a)), column_bits(&without_sps(b)));
}

#[test]
fn a_trainers_checkpoint_loads_as_a_session_with_empty_charts_and_damaged_charts_are_refused() {
    let mut trainer = Trainer::new(config(json!({"preset": "fast", "seed": 1}))).unwrap();
    trainer.train(2_000).unwrap();
    let mut loaded = Session::from_checkpoint_json(&trainer.checkpoint_json()).unwrap();
    let first = loaded.frame().unwrap();
    assert!(first.metrics.is_none() && first.episodes.is_none() && first.scatter.is_none());
    assert_eq!(first.trace.len(), PAGE_TRACE_WIDTH);
    let mut saved: Value = serde_json::from_str(&loaded.checkpoint_json()).unwrap();
    saved["charts"] = json!(12);
    let error = Session::from_checkpoint_json(&saved.to_string()).unwrap_err();
    assert_eq!(error.0, "checkpoint: \"charts\" must be a string");
    saved["charts"] = json!("AAAA");
    assert!(Session::from_checkpoint_json(&saved.to_string()).unwrap_err().0.starts_with("checkpoint:"));
    // A layout this build does not know: the version, a u64 of 2, then nothing.
    saved["charts"] = json!("AgAAAAAAAAA=");
    assert_eq!(Session::from_checkpoint_json(&saved.to_string()).unwrap_err().0, "checkpoint: charts: version 2 is not one this build reads (1)");
}
