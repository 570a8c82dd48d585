//! What the page reads of a run after each update: env 0's trace with its
//! episode and return, finished episodes with returns, running mean and
//! scatter rows, the metrics as a row, the CSV log, and the form's check.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::check::check_config;
use a2c_playground::a2c::completion::completed_returns;
use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::csv::{self, MetricsLog, LOG_CAPACITY};
use a2c_playground::a2c::feed::page_trace_columns;
use a2c_playground::a2c::metrics::Metrics;
use a2c_playground::a2c::rollout::{FinishedEpisode, TRACE_WIDTH};
use a2c_playground::a2c::run::Run;
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::autodiff::Tape;
use serde_json::{json, Value};

fn run(config: Value) -> Run {
    Run::new(Trainer::new(Config::from_json_value(&config).unwrap()).unwrap())
}

fn column(name: &str) -> usize {
    page_trace_columns().iter().position(|&c| c == name).unwrap()
}

#[test]
fn the_page_trace_numbers_env_0s_episodes_and_counts_their_return() {
    // One env, so env 0's episodes are all the run's episodes.
    let mut r = run(json!({"preset": "sb3", "n_envs": 1, "n_steps": 16, "seed": 3}));
    let width = page_trace_columns().len();
    let (episode, ret, flag) = (column("episode"), column("ret"), column("flag"));
    assert_eq!(width, TRACE_WIDTH + 2);
    let mut rows = Vec::new();
    for _ in 0..40 {
        r.update().unwrap();
        let trace = r.page_trace();
        assert_eq!(trace.len(), 16 * width);
        for (row, env0) in trace.chunks(width).zip(r.trainer().env0_trace().chunks(TRACE_WIDTH)) {
            assert_eq!(&row[..TRACE_WIDTH], env0);
        }
        rows.extend(trace.chunks(width).map(|row| row.to_vec()));
    }
    let rewards = r.trainer().episode_rewards();
    assert!(rewards.len() >= 10);
    let mut ended = 0;
    for (t, row) in rows.iter().enumerate() {
        let first_of_episode = t == 0 || rows[t - 1][flag] != 0.0;
        if first_of_episode {
            assert_eq!(row[ret], 1.0, "step {t}");
            assert_eq!(row[episode] as usize, ended + 1, "step {t}");
        } else {
            assert_eq!(row[ret], rows[t - 1][ret] + 1.0, "step {t}");
            assert_eq!(row[episode], rows[t - 1][episode], "step {t}");
        }
        if row[flag] != 0.0 {
            // The return at the last step is the episode's reward.
            assert_eq!(row[ret], rewards[ended], "episode {}", ended + 1);
            ended += 1;
        }
    }
    assert_eq!(ended, rewards.len());
}

#[test]
fn the_page_trace_is_empty_when_env_0_took_no_step() {
    // A3C: the two simulated workers collect in turn; env 0 is worker 0's.
    let mut r = run(json!({"preset": "sb3", "a3c_workers": 2, "n_envs": 2, "seed": 1}));
    for update in 0..6 {
        let trace_before = r.trainer().env0_trace().to_vec();
        r.update().unwrap();
        if update % 2 == 0 {
            assert_eq!(r.page_trace().len(), 5 * (TRACE_WIDTH + 2));
        } else {
            assert!(r.page_trace().is_empty());
            assert_eq!(r.trainer().env0_trace(), &trace_before[..], "worker 1 leaves env 0 alone");
        }
    }
    let batch = a2c_playground::a2c::trainer::Batch { obs: &[0.0; 4], actions: &[1], advantages: &[1.0], returns: &[1.0] };
    r.update().unwrap();
    assert!(!r.page_trace().is_empty());
    r.update_from_batch(&batch).unwrap();
    assert!(r.page_trace().is_empty());
}

/// The rows scatter_rows should give, computed the way a reader would by
/// hand, an episode the time limit cut continued on its own from the state it ended in.
fn scatter_by_hand(r: &Run, episodes: &[FinishedEpisode], first: u64) -> Vec<f32> {
    let (gamma, seed) = (r.trainer().config().gamma, r.trainer().config().network.seed);
    let mut rows = Vec::new();
    for (k, ep) in episodes.iter().enumerate() {
        let number = first + k as u64;
        let tail = ep.final_state.map(|s| completed_returns(r.trainer().network(), &mut Tape::new(), seed, gamma, &[(s, number)])[0]);
        assert_eq!(tail.is_some(), ep.truncated);
        let len = ep.rewards.len();
        let mut g = vec![tail.unwrap_or(0.0); len + 1];
        for t in (0..len).rev() {
            g[t] = ep.rewards[t] as f64 + gamma * g[t + 1];
        }
        let stride = (len as f64 / 100.0).ceil() as usize;
        let mut kept: Vec<usize> = (0..).map(|i| len as isize - 1 - (i * stride) as isize).take_while(|&t| t >= 0).map(|t| t as usize).collect();
        kept.reverse();
        assert!(kept.len() <= 100 && kept.last() == Some(&(len - 1)));
        for t in kept {
            rows.extend([g[t] as f32, ep.values[t], ep.truncated as u8 as f32, number as f32]);
        }
    }
    rows
}

#[test]
fn finished_episodes_come_with_their_mean_and_scatter() {
    let mut r = run(json!({"preset": "fast", "seed": 5}));
    let (mut next, mut rewards, mut long, mut completed) = (1, Vec::new(), false, false);
    for _ in 0..1000 {
        r.update().unwrap();
        let episodes = r.take_episodes();
        let f = r.take_finished();
        let m = r.trainer().metrics();
        assert_eq!(f.first_episode, next);
        assert_eq!(f.global_step, m.global_step);
        assert_eq!(f.rewards.len(), episodes.len(), "fewer than 64 episodes end in one update here");
        assert_eq!(f.mean100.len(), f.rewards.len());
        next += f.rewards.len() as u64;
        rewards.extend(f.rewards.iter().copied());
        if let Some(&last) = f.mean100.last() {
            assert_eq!(Some(last), m.mean_reward, "the same bits as the metric");
        }
        for (k, &mean) in f.mean100.iter().enumerate() {
            let upto = (f.first_episode - 1) as usize + k + 1;
            let window = &rewards[upto.saturating_sub(100)..upto];
            assert_eq!(mean, window.iter().sum::<f64>() / window.len() as f64);
        }
        assert_eq!(f.scatter, scatter_by_hand(&r, &episodes, f.first_episode));
        long |= episodes.iter().any(|e| e.rewards.len() > 100);
        completed |= episodes.iter().any(|e| e.truncated);
    }
    assert!(long, "some episode is long enough to be thinned to 100 points");
    assert!(completed, "some episode reaches the time limit and is completed");
    let all: Vec<f64> = r.trainer().episode_rewards().iter().map(|&x| x as f64).collect();
    assert_eq!(rewards, all);
    assert_eq!(next - 1, r.trainer().metrics().episodes);
}

#[test]
fn no_episode_is_lost_however_many_end_between_two_calls() {
    // 128 envs end far more than 64 episodes in one update, and takeFinished
    // is called only once, after many.
    let mut r = run(json!({"preset": "sb3", "n_envs": 128, "n_steps": 40, "seed": 2}));
    r.update().unwrap();
    let first = r.trainer().metrics().episodes;
    assert!(first > 64, "{first} episodes in the first update");
    let f = r.take_finished();
    assert_eq!((f.first_episode, f.rewards.len() as u64), (1, first));
    // The scatter holds the last episodes the trainer kept, numbered as counted.
    let numbers: Vec<f32> = f.scatter.chunks(4).map(|row| row[3]).collect();
    assert_eq!(numbers.last().copied(), Some(first as f32));
    assert!(numbers.first().copied() > Some(1.0));
    r.train(60_000).unwrap();
    let f = r.take_finished();
    let m = r.trainer().metrics().clone();
    assert_eq!(f.first_episode, first + 1);
    assert_eq!(f.rewards.len() as u64, m.episodes - first);
    assert_eq!(f.mean100.last().copied(), m.mean_reward);
    // Unread scatter rows are bounded: the 256 most recent episodes at most.
    let mut numbers: Vec<f32> = f.scatter.chunks(4).map(|row| row[3]).collect();
    numbers.dedup();
    assert_eq!(numbers.len(), 256);
    assert_eq!(numbers.last().copied(), Some(m.episodes as f32));
    let again = r.take_finished();
    assert!(again.rewards.is_empty() && again.scatter.is_empty());
    assert_eq!(again.first_episode, m.episodes + 1);
}

#[test]
fn a_resumed_run_counts_on_from_its_checkpoint() {
    let mut r = run(json!({"preset": "sb3", "seed": 4}));
    r.train(3_000).unwrap();
    let done = r.trainer().metrics().episodes;
    let mut resumed = Run::new(Trainer::from_checkpoint_json(&r.trainer().checkpoint_json()).unwrap());
    assert!(resumed.page_trace().is_empty());
    let f = resumed.take_finished();
    assert_eq!((f.first_episode, f.rewards.len()), (done + 1, 0));
    resumed.train(3_000).unwrap();
    let f = resumed.take_finished();
    assert_eq!(f.first_episode, done + 1);
    assert_eq!(f.mean100.last().copied(), resumed.trainer().metrics().mean_reward);
    r.reset().unwrap();
    assert_eq!(r.take_finished().first_episode, 1);
    assert_eq!(r.metrics_csv().lines().count(), 1, "the header only");
}

#[test]
fn the_metrics_row_is_metrics_in_metric_names_order() {
    let mut r = run(json!({"architecture": "hybrid", "seed": 6}));
    let names = r.metric_names();
    assert_eq!(&names[..Metrics::NAMES.len()], &Metrics::NAMES.map(String::from)[..]);
    // Each layer's column, then each layer's of the last value step, in the same order.
    let per_layer = &names[Metrics::NAMES.len()..];
    let (own, value) = per_layer.split_at(per_layer.len() / 2);
    let layers: Vec<&str> = own.iter().map(|n| n.strip_prefix("layer_grad_norms.").unwrap()).collect();
    let value_layers: Vec<&str> = value.iter().map(|n| n.strip_prefix("value_layer_grad_norms.").unwrap()).collect();
    assert_eq!(layers, value_layers);
    assert!(layers.len() >= 3, "{layers:?}");
    // Before the first update the layers have no norm yet, nor the means a value.
    let before = r.metrics_row();
    assert_eq!(before.len(), names.len());
    assert!(before[Metrics::NAMES.len()..].iter().all(|x| x.is_nan()));
    r.update().unwrap();
    let row = r.metrics_row();
    let json = r.trainer().metrics().to_json();
    for (name, &x) in names.iter().zip(&row) {
        let want = match name.split_once('.') {
            Some((key, layer)) => &json[key][layer],
            None => &json[name.as_str()],
        };
        match want.as_f64() {
            Some(w) => assert_eq!(x, w, "{name}"),
            None => assert!(want.is_null() && x.is_nan(), "{name}: {want} vs {x}"),
        }
    }
    assert!(row[3].is_nan(), "no episode has ended yet: mean_reward is missing");
    assert_eq!(json["layer_grad_norms"].as_object().unwrap().len(), layers.len());
    assert!(json["value_layer_grad_norms"].as_object().unwrap().is_empty(), "one step per update: no value step");
    assert!(row[names.len() - 1].is_nan());
}

fn metrics_of_update(i: u64) -> Metrics {
    Metrics {
        updates: i,
        global_step: 5 * i,
        policy_loss: 0.1,
        mean_reward: (i > 2).then_some(i as f64 / 3.0),
        grad_clip_fraction: Some(0.5),
        layer_grad_norms: vec![("actor.0".into(), 0.25), ("critic.0".into(), 1e-8)],
        value_layer_grad_norms: vec![("actor.0".into(), 0.0), ("critic.0".into(), 2.0)],
        ..Metrics::default()
    }
}

#[test]
fn the_csv_log_keeps_every_update_then_thins_evenly() {
    let layers = vec!["actor.0".to_string(), "critic.0".to_string()];
    let mut log = MetricsLog::new(layers.clone());
    for i in 1..=5 {
        log.push(&metrics_of_update(i));
    }
    let csv_text = log.to_csv();
    let lines: Vec<&str> = csv_text.lines().collect();
    assert_eq!(
        lines[0],
        format!(
            "{},layer_grad_norms.actor.0,layer_grad_norms.critic.0,value_layer_grad_norms.actor.0,value_layer_grad_norms.critic.0",
            Metrics::NAMES.join(",")
        )
    );
    assert_eq!(lines[0], csv::header(&layers));
    // The shortest decimal of each value as an f64 (an f32 loss as the f64 the
    // JS API reports for it); a missing mean, solved_at or approx_kl is empty.
    assert_eq!(lines[1], "5,1,0,,,,0.10000000149011612,0,0,0,0,0,0,,,,0.5,,0.25,0.00000000999999993922529,0,2");
    assert_eq!(lines[5].split(',').nth(3), Some("1.6666666666666667"));
    assert!(csv_text.ends_with('\n'));
    // Past the capacity every 2nd row goes, then every 4th update is recorded…
    for i in 6..=45_000 {
        log.push(&metrics_of_update(i));
    }
    let csv_text = log.to_csv();
    let updates: Vec<u64> = csv_text.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    assert_eq!(updates.len(), 11_250);
    assert!(updates.len() < LOG_CAPACITY);
    assert!(updates.iter().enumerate().all(|(k, &u)| u == 1 + 4 * k as u64), "evenly spaced from the first update");
}

#[test]
fn the_command_line_rows_are_the_logs_without_layers() {
    let m = metrics_of_update(7);
    assert_eq!(csv::header(&[]), Metrics::NAMES.join(","));
    assert_eq!(csv::row(&m, 0), "35,7,0,2.3333333333333335,,,0.10000000149011612,0,0,0,0,0,0,,,,0.5,");
    assert_eq!(csv::row(&m, 2), format!("{},0.25,0.00000000999999993922529,0,2", csv::row(&m, 0)));
}

#[test]
fn the_run_logs_every_update_train_included() {
    let mut r = run(json!({"preset": "sb3", "seed": 8}));
    r.update().unwrap();
    r.train(400).unwrap();
    let batch = a2c_playground::a2c::trainer::Batch { obs: &[0.0; 4], actions: &[0], advantages: &[1.0], returns: &[0.5] };
    r.update_from_batch(&batch).unwrap();
    let csv_text = r.metrics_csv();
    let mut lines = csv_text.lines();
    assert_eq!(lines.next(), Some(r.metric_names().join(",").as_str()));
    let updates: Vec<u64> = lines.map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    let n = r.trainer().metrics().updates;
    assert!(n > 10);
    assert_eq!(updates, (1..=n).collect::<Vec<_>>());
}

fn errors(given: Value) -> Vec<(String, String)> {
    let checked = check_config(&given);
    assert_eq!(checked.config.is_none(), !checked.errors.is_empty());
    checked.errors
}

fn fields(errors: &[(String, String)]) -> Vec<&str> {
    errors.iter().map(|(f, _)| f.as_str()).collect()
}

#[test]
fn check_config_reports_every_wrong_field_at_once() {
    let e = errors(json!({"gamma": 2, "n_envs": 0, "lr": 0.001, "optimizer": "sgd"}));
    assert_eq!(fields(&e), ["gamma", "n_envs", "optimizer"]);
    assert!(e[0].1.contains("gamma") && e[2].1.contains("adam"));
    // Each field on the given preset; a bad preset is its own error and the
    // fields are checked on the defaults.
    assert_eq!(fields(&errors(json!({"preset": "slow", "gae_lamda": 0.9, "lr": 0.1}))), ["preset", "gae_lamda"]);
    let good = check_config(&json!({"preset": "sb3", "lr": 0.001}));
    assert!(good.errors.is_empty());
    assert_eq!(good.config, Some(Config::from_json_value(&json!({"preset": "sb3", "lr": 0.001})).unwrap()));
    for not_an_object in [json!([1]), json!("fast"), json!(3), Value::Null] {
        let e = errors(not_an_object);
        assert_eq!(fields(&e), [""]);
    }
}

#[test]
fn check_config_keys_a_rule_by_the_field_that_breaks_it() {
    // critic-too-slow-fixed takes 5 critic steps, which A3C's workers cannot.
    let e = errors(json!({"preset": "critic-too-slow-fixed", "a3c_workers": 2}));
    assert_eq!(fields(&e), ["a3c_workers"]);
    assert!(e[0].1.contains("critic_updates must be 1 when a3c_workers > 0"));
    // Each is fine alone on the defaults; together they break the rule, and
    // setting either back mends it: the first in field order gets the error.
    let e = errors(json!({"a3c_workers": 2, "critic_updates": 3}));
    assert_eq!(fields(&e), ["critic_updates"]);
    let e = errors(json!({"n_envs": 256, "n_steps": 100}));
    assert_eq!(fields(&e), ["n_envs"]);
    assert!(e[0].1.contains("n_envs × n_steps"));
    // Setting n_envs back mends nothing here, so the error is not its.
    assert_eq!(fields(&errors(json!({"n_envs": 200, "a3c_workers": 2, "critic_updates": 3}))), ["critic_updates"]);
    // A field given at its preset's value is never the cause.
    let e = errors(json!({"preset": "seed", "n_envs": 8, "a3c_workers": 2, "critic_updates": 3}));
    assert_eq!(fields(&e), ["critic_updates"]);
    // A rule the given fields meet together is no field's error, whatever
    // the preset's values: 8 × 1966 fits the batch, fast's 12 × 1966 not.
    let given = json!({"preset": "fast", "n_envs": 8, "n_steps": 1966});
    assert_eq!(errors(given.clone()), []);
    assert_eq!(check_config(&given).config, Some(Config::from_json_value(&given).unwrap()));
    // Two rules broken: no single field mends both.
    let e = errors(json!({"a3c_workers": 2, "critic_updates": 3, "n_envs": 256, "n_steps": 100}));
    assert_eq!(fields(&e), [""]);
    assert!(e[0].1.contains("critic_updates must be 1"));
}
