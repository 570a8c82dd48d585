//! Each entry point that takes data, called on one generated input with what
//! must hold of its answer: an accepted input gives a result that reads back
//! (a config parses to itself, a loaded checkpoint checkpoints and loads
//! again); a rejected one gives an error that names the field and leaves the
//! object exactly as it was.
use crate::gen::Gen;
use a2c_playground::a2c::check::check_config;
use a2c_playground::a2c::config::{fields, Config, NetworkConfig, MAX_A3C_WORKERS, PRESET_KEY};
use a2c_playground::a2c::feed::PAGE_TRACE_WIDTH;
use a2c_playground::a2c::frame::PAGE_BOUNDS;
use a2c_playground::a2c::run::Run;
use a2c_playground::a2c::session::Session;
use a2c_playground::a2c::trainer::{Batch, Trainer};
use a2c_playground::autodiff::Tape;
use a2c_playground::env::{CartPole, OBS_DIM};
use a2c_playground::nn::ActorCritic;
use serde_json::{json, Map, Value};

pub enum Outcome {
    Accepted,
    Rejected,
}

/// What one case found: its outcome, or the property it broke.
pub type Case = Result<Outcome, String>;

/// The valid inputs the cases start from: small runs of each architecture
/// and option (so a case costs microseconds), trained a few updates, with
/// their weights and checkpoints (and one of each older checkpoint version),
/// and sessions of some, with a companion or none.
pub struct Fixtures {
    configs: Vec<Value>,
    runs: Vec<Run>,
    weights: Vec<Value>,
    checkpoints: Vec<String>,
    sessions: Vec<Session>,
}

/// A checkpoint of each older version, as tests/all/checkpoint.rs has them.
const OLDER_CHECKPOINTS: [&str; 4] = [
    include_str!("../../../tests/fixtures/checkpoint_v1.json"),
    include_str!("../../../tests/fixtures/checkpoint_v1_solved.json"),
    include_str!("../../../tests/fixtures/checkpoint_v2.json"),
    include_str!("../../../tests/fixtures/checkpoint_v3.json"),
];

impl Fixtures {
    pub fn new() -> Fixtures {
        let small = [
            json!({"preset": "sb3", "hidden_dim": 8, "n_envs": 2, "n_steps": 4}),
            json!({"architecture": "shared", "hidden_dim": 8, "n_envs": 3, "n_steps": 3, "seed": 5}),
            json!({"architecture": "hybrid", "shared_dim": 6, "separate_dim": 5, "n_envs": 2, "n_steps": 4,
                   "a3c_workers": 2, "target_tau": 0.1, "optimizer": "rmsprop"}),
            json!({"preset": "critic-too-slow-fixed", "hidden_dim": 8, "separate_dim": 4, "shared_dim": 4, "n_envs": 2,
                   "entropy_coef_final": 0.0, "entropy_decay_steps": 100}),
            json!({"preset": "reinforce-baseline", "hidden_dim": 8, "n_envs": 2}),
        ];
        let runs: Vec<Run> = small
            .iter()
            .map(|c| {
                let mut run = Run::new(Trainer::new(Config::from_json_value(c).expect("a valid config")).expect("a trainer"));
                for _ in 0..3 {
                    run.update().expect("a small run updates");
                }
                run
            })
            .collect();
        let sessions = [(0, Some(2)), (1, None), (2, Some(3)), (4, None)]
            .into_iter()
            .map(|(k, compare)| {
                let config = Config::from_json_value(&small[k]).expect("a valid config");
                let mut session = Session::new(config, compare).expect("a session of a small run");
                for _ in 0..2 {
                    session.step().expect("a small run updates");
                }
                session
            })
            .collect();
        let mut configs: Vec<Value> = a2c_playground::a2c::config::preset_names()
            .iter()
            .map(|&name| Config::preset(name).expect("a preset").to_json_value())
            .collect();
        configs.extend(small);
        Fixtures {
            configs,
            weights: runs.iter().map(|r| parse(&r.trainer().network().weights_json())).collect(),
            checkpoints: runs.iter().map(|r| r.trainer().checkpoint_json()).chain(OLDER_CHECKPOINTS.map(String::from)).collect(),
            runs,
            sessions,
        }
    }
}

fn parse(text: &str) -> Value {
    serde_json::from_str(text).expect("our own JSON parses")
}

/// Rejected, if the message names one of `names`.
fn names_one_of(message: &str, names: &[&str]) -> Case {
    if names.iter().any(|n| message.contains(n)) {
        Ok(Outcome::Rejected)
    } else {
        Err(format!("the error names none of {names:?}: {}", clip(message)))
    }
}

fn clip(message: &str) -> String {
    message.chars().take(300).collect()
}

/// Rejected, if the message names the key that was changed (when one was),
/// else one of the input's keys; an input that is no object is called `what`.
fn names_a_key(message: &str, input: &Value, changed: &[String], what: &str) -> Case {
    let named = |k: &str| message.contains(k) || message.contains(&Value::from(k).to_string());
    let Some(obj) = input.as_object() else {
        return names_one_of(message, &[what]);
    };
    let ok = match changed {
        [k] if k != PRESET_KEY && obj.contains_key(k) => named(k),
        _ => obj.keys().any(|k| named(k)),
    };
    if ok {
        Ok(Outcome::Rejected)
    } else {
        Err(format!("the error names no key of the input (changed: {changed:?}): {}", clip(message)))
    }
}

fn field_names(network_only: bool) -> Vec<&'static str> {
    let fields = fields().iter().filter(|f| f.network || !network_only).map(|f| f.name);
    fields.chain((!network_only).then_some(PRESET_KEY)).collect()
}

/// A settings object: any value (now and then), or a valid config, its
/// preset alone or nothing, changed in one to three keys; with the keys changed.
fn settings_input(g: &mut Gen, f: &Fixtures, names: &[&str]) -> (Value, Vec<String>) {
    if g.chance(0.15) {
        let v = if g.chance(0.5) { Value::Object(g.object(names)) } else { g.value(2) };
        return (v, Vec::new());
    }
    let full = g.pick(&f.configs).as_object().expect("configs are objects").clone();
    let mut obj: Map<String, Value> = match g.below(4) {
        0 => Map::new(),
        _ => full.iter().filter(|(k, _)| names.contains(&k.as_str())).map(|(k, v)| (k.clone(), v.clone())).collect(),
    };
    let mut changed = Vec::new();
    if names.contains(&PRESET_KEY) && g.chance(0.3) {
        let preset = *g.pick(a2c_playground::a2c::config::preset_names());
        obj.insert(PRESET_KEY.into(), preset.into());
        changed.push(PRESET_KEY.to_string());
    }
    for _ in 0..1 + g.below(3) {
        let key = match g.below(4) {
            0 if !obj.is_empty() => {
                let key = g.pick(&obj.keys().cloned().collect::<Vec<_>>()).clone();
                obj.remove(&key);
                key
            }
            1 => {
                let key = g.key(names);
                obj.insert(key.clone(), g.value(2));
                key
            }
            _ => {
                let key = g.pick(names).to_string();
                let like = full.get(&key).cloned().unwrap_or(Value::from("fast"));
                obj.insert(key.clone(), g.value_like(&like));
                key
            }
        };
        changed.push(key);
    }
    (Value::Object(obj), changed)
}

/// A struct of settings that parses from JSON and writes itself back.
trait Settings: PartialEq + Sized {
    fn parse(v: &Value) -> Result<Self, a2c_playground::error::Error>;
    fn json(&self) -> Value;
}

impl Settings for Config {
    fn parse(v: &Value) -> Result<Self, a2c_playground::error::Error> {
        Config::from_json_value(v)
    }
    fn json(&self) -> Value {
        self.to_json_value()
    }
}

impl Settings for NetworkConfig {
    fn parse(v: &Value) -> Result<Self, a2c_playground::error::Error> {
        NetworkConfig::from_json_value(v)
    }
    fn json(&self) -> Value {
        self.to_json_value()
    }
}

/// Settings that parse give settings that parse to themselves.
fn round_trip<T: Settings>(parsed: &T) -> Case {
    match T::parse(&parsed.json()) {
        Ok(ref again) if again == parsed => Ok(Outcome::Accepted),
        _ => Err("accepted settings do not parse back to themselves".into()),
    }
}

fn settings<T: Settings>(g: &mut Gen, f: &Fixtures, network_only: bool, what: &str) -> Case {
    let (input, changed) = settings_input(g, f, &field_names(network_only));
    match T::parse(&input) {
        Ok(parsed) => round_trip(&parsed),
        Err(e) => names_a_key(&e.0, &input, &changed, what),
    }
}

pub fn config(g: &mut Gen, f: &Fixtures) -> Case {
    settings::<Config>(g, f, false, "config")
}

pub fn network_config(g: &mut Gen, f: &Fixtures) -> Case {
    settings::<NetworkConfig>(g, f, true, "network config")
}

pub fn config_text(g: &mut Gen, f: &Fixtures) -> Case {
    let (input, _) = settings_input(g, f, &field_names(false));
    let text = g.mutate_text(&input.to_string());
    match Config::from_json_str(&text) {
        Ok(c) => round_trip(&c),
        Err(e) => match serde_json::from_str::<Value>(&text) {
            Ok(v) => names_a_key(&e.0, &v, &[], "config"),
            Err(_) => names_one_of(&e.0, &["config"]),
        },
    }
}

/// The form's check agrees with the parser, and keys each error by a given field.
pub fn form_check(g: &mut Gen, f: &Fixtures) -> Case {
    let (input, _) = settings_input(g, f, &field_names(false));
    let checked = check_config(&input);
    let verdict = Config::from_json_value(&input);
    let parsed = verdict.as_ref().ok().cloned();
    if checked.config != parsed || checked.config.is_some() != checked.errors.is_empty() {
        let validated = verdict.map_or_else(|e| e.0, |_| "accepted".into());
        return Err(format!("checkConfig ({:?}) and validateConfig ({validated}) disagree on {input}", checked.errors));
    }
    let given = |field: &str| field.is_empty() || input.get(field).is_some();
    if let Some((field, _)) = checked.errors.iter().find(|(field, m)| !given(field) || m.is_empty()) {
        return Err(format!("an error under \"{field}\", which is not a given field, or with no message"));
    }
    Ok(if parsed.is_some() { Outcome::Accepted } else { Outcome::Rejected })
}

/// Valid weights with one or two parts broken, sometimes as broken text.
fn weights_input(g: &mut Gen, valid: &Value) -> String {
    let mut w = valid.clone();
    for _ in 0..1 + g.below(2) {
        if g.chance(0.05) {
            w = g.value(2);
        }
        let Some(obj) = w.as_object_mut() else { break };
        let names: Vec<String> = obj.keys().cloned().collect();
        if names.is_empty() {
            break;
        }
        let name = g.pick(&names).clone();
        let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
        match g.below(7) {
            0 => drop(obj.remove(&name)),
            1 => {
                let entry = obj[&name].clone();
                obj.insert(g.key(&name_refs), entry);
            }
            2 => drop(obj.insert(name, g.value(2))),
            _ => {
                let Some(entry) = obj.get_mut(&name).and_then(Value::as_object_mut) else { continue };
                let part = if g.chance(0.4) { "shape" } else { "data" };
                let Some(list) = entry.get_mut(part).and_then(Value::as_array_mut) else { continue };
                let i = g.below(list.len());
                match g.below(5) {
                    0 => list.truncate(i),
                    1 => list.push(g.json_number()),
                    2 if i < list.len() => list[i] = g.json_number(),
                    3 if i < list.len() => list[i] = g.value(1),
                    _ => drop(entry.insert(part.into(), g.value(1))),
                }
            }
        }
    }
    let text = w.to_string();
    if g.chance(0.15) {
        g.mutate_text(&text)
    } else {
        text
    }
}

pub fn network_weights(g: &mut Gen, f: &Fixtures) -> Case {
    let k = g.below(f.runs.len());
    let mut net = f.runs[k].trainer().network().clone();
    let text = weights_input(g, &f.weights[k]);
    let before = net.weights_json();
    match net.load_weights_json(&text) {
        Ok(()) => forward_answers(&net, &[0.0; OBS_DIM]),
        Err(e) if net.weights_json() != before => Err(format!("a rejected load changed the weights: {}", clip(&e.0))),
        Err(e) => names_one_of(&e.0, &["weights"]),
    }
}

pub fn trainer_weights(g: &mut Gen, f: &Fixtures) -> Case {
    let k = g.below(f.runs.len());
    let mut run = f.runs[k].clone();
    let text = weights_input(g, &f.weights[k]);
    let before = run.trainer().checkpoint_json();
    match run.load_weights_json(&text) {
        Ok(()) => {
            // Whatever weights were loaded, an update ends in metrics or an error.
            let _ = run.update();
            Ok(Outcome::Accepted)
        }
        Err(e) if run.trainer().checkpoint_json() != before => {
            Err(format!("a rejected load changed the trainer: {}", clip(&e.0)))
        }
        Err(e) => names_one_of(&e.0, &["weights"]),
    }
}

fn forward_answers(net: &ActorCritic, obs: &[f32]) -> Case {
    let (probs, values) = net.forward(&mut Tape::new(), obs).map_err(|e| format!("forward failed: {e}"))?;
    let n = obs.len() / OBS_DIM;
    if probs.len() != 2 * n || values.len() != n {
        return Err(format!("forward gave {} probs and {} values for {n} observations", probs.len(), values.len()));
    }
    Ok(Outcome::Accepted)
}

/// A value near `v`: a number one off, doubled or turned into text, else any.
fn nearby(g: &mut Gen, v: &Value) -> Value {
    match v.as_f64() {
        Some(x) => match g.below(6) {
            0 => Value::from(x + 1.0),
            1 => Value::from(x - 1.0),
            2 => Value::from(x * 2.0),
            3 => Value::from(x + 0.5),
            4 => Value::from(x.to_string()),
            _ => Value::Null,
        },
        None => g.value_like(v),
    }
}

/// A checkpoint with one or two parts changed: its identity, counts,
/// config, or state (characters changed, cut, added, or another run's).
fn checkpoint_input(g: &mut Gen, f: &Fixtures) -> String {
    let text: &String = g.pick(&f.checkpoints);
    let mut c = parse(text);
    let obj = c.as_object_mut().expect("a checkpoint is an object");
    for _ in 0..1 + g.below(2) {
        match g.below(9) {
            0 => drop(obj.insert("format".into(), g.value_like(&Value::from("")))),
            1 => drop(obj.insert("version".into(), g.pick(&[json!(1), json!(1.0), json!(2), json!(0), json!("1"), json!(null)]).clone())),
            2 => {
                let key = *g.pick(&["global_step", "updates", "episodes"]);
                let value = nearby(g, obj.get(key).unwrap_or(&Value::Null));
                obj.insert(key.into(), value);
            }
            3 => {
                let Some(config) = obj.get_mut("config").and_then(Value::as_object_mut) else { continue };
                let key = g.pick(&field_names(false)).to_string();
                let value = match config.get(&key) {
                    Some(v) => nearby(g, v),
                    None => g.value(1),
                };
                config.insert(key, value);
            }
            4..=6 => {
                let Some(state) = obj.get("state").and_then(Value::as_str) else { continue };
                let mut chars: Vec<char> = state.chars().collect();
                let i = g.below(chars.len());
                const BASE64: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/=";
                match g.below(4) {
                    0 if i < chars.len() => chars[i] = *g.pick(BASE64) as char,
                    1 => chars.truncate(i - i % 4),
                    2 => chars.extend(std::iter::repeat_n('A', 4 * (1 + g.below(3)))),
                    _ => chars.insert(i, *g.pick(BASE64) as char),
                }
                obj.insert("state".into(), Value::String(chars.into_iter().collect()));
            }
            7 => {
                let other: &String = g.pick(&f.checkpoints);
                let other = parse(other);
                obj.insert("state".into(), other["state"].clone());
            }
            _ => {
                let key = g.pick(&["format", "version", "config", "global_step", "state", "extra"]).to_string();
                if g.chance(0.5) {
                    obj.remove(&key);
                } else {
                    obj.insert(key, g.value(2));
                }
            }
        }
    }
    let text = c.to_string();
    if g.chance(0.1) {
        g.mutate_text(&text)
    } else {
        text
    }
}

/// A loaded checkpoint trains on, and its own checkpoint loads again.
pub fn checkpoint(g: &mut Gen, f: &Fixtures) -> Case {
    let text = checkpoint_input(g, f);
    match Trainer::from_checkpoint_json(&text) {
        Ok(trainer) => {
            let mut run = Run::new(trainer);
            let _ = run.update();
            match Trainer::from_checkpoint_json(&run.trainer().checkpoint_json()) {
                Ok(_) => Ok(Outcome::Accepted),
                Err(e) => Err(format!("the checkpoint of a loaded checkpoint does not load: {}", clip(&e.0))),
            }
        }
        Err(e) => names_one_of(&e.0, &["checkpoint"]),
    }
}

/// A number for a batch or a state: mostly ordinary, now and then an edge.
fn entry(g: &mut Gen, edge_chance: f64, scale: f64) -> f64 {
    if g.chance(edge_chance) {
        g.number()
    } else {
        (g.below(2001) as f64 / 1000.0 - 1.0) * scale
    }
}

/// `n` entries, or now and then a few more or fewer.
fn length(g: &mut Gen, n: usize) -> usize {
    if g.chance(0.05) {
        (n + g.below(3)).saturating_sub(1 + g.below(2))
    } else {
        n
    }
}

pub fn update_from_batch(g: &mut Gen, f: &Fixtures) -> Case {
    let mut run = g.pick(&f.runs).clone();
    let b = if g.chance(0.03) { 0 } else { 1 + g.below(8) };
    let floats = |g: &mut Gen, n: usize, scale: f64| -> Vec<f32> {
        (0..length(g, n)).map(|_| entry(g, 0.02, scale) as f32).collect()
    };
    let obs = floats(g, b * OBS_DIM, 0.2);
    let actions: Vec<usize> = (0..length(g, b))
        .map(|_| if g.chance(0.02) { *g.pick(&[2, 3, usize::MAX]) } else { g.below(2) })
        .collect();
    let advantages = floats(g, b, 2.0);
    let returns = floats(g, b, 50.0);
    let before = run.trainer().checkpoint_json();
    let batch = Batch { obs: &obs, actions: &actions, advantages: &advantages, returns: &returns };
    match run.update_from_batch(&batch).map(drop) {
        Ok(()) => Ok(Outcome::Accepted),
        Err(e) if run.trainer().checkpoint_json() != before => {
            Err(format!("a rejected batch changed the trainer: {}", clip(&e.0)))
        }
        Err(e) => names_one_of(&e.0, &["obs", "actions", "advantages", "returns", "batch"]),
    }
}

pub fn forward(g: &mut Gen, f: &Fixtures) -> Case {
    let net = g.pick(&f.runs).trainer().network();
    let n = g.below(5);
    let obs: Vec<f32> = (0..length(g, n * OBS_DIM)).map(|_| entry(g, 0.02, 3.0) as f32).collect();
    match net.forward(&mut Tape::new(), &obs) {
        Ok(_) => forward_answers(net, &obs),
        Err(e) => names_one_of(&e.0, &["obs"]),
    }
}

/// `setState` or `step` on an env that has not started, is mid-episode
/// from a reset or a set state, or has ended.
pub fn cartpole(g: &mut Gen, _: &Fixtures) -> Case {
    let mut env = CartPole::new(g.below(1000) as u64);
    let state = |g: &mut Gen, edge: f64| -> Vec<f64> { (0..length(g, OBS_DIM)).map(|_| entry(g, edge, 3.0)).collect() };
    match g.below(3) {
        0 => {}
        1 => drop(env.reset()),
        _ => {
            let s = state(g, 0.0);
            let _ = env.set_state(&s);
        }
    }
    for _ in 0..g.below(40) {
        let _ = env.step(g.below(2) as u32);
    }
    let before = (env.state(), env.elapsed_steps());
    let result = if g.chance(0.5) {
        let s = state(g, 0.1);
        env.set_state(&s).map(drop)
    } else {
        let action = if g.chance(0.8) { g.below(2) as u32 } else { *g.pick(&[2, 3, 7, u32::MAX]) };
        env.step(action).map(drop)
    };
    let after = (env.state(), env.elapsed_steps());
    match result {
        Ok(()) => Ok(Outcome::Accepted),
        // Bits, not values: a NaN state must stay the same NaN.
        Err(e) if after.0.map(f64::to_bits) != before.0.map(f64::to_bits) || after.1 != before.1 => {
            Err(format!("a rejected call changed the env: {}", clip(&e.0)))
        }
        Err(e) => names_one_of(&e.0, &["state", "action", "step"]),
    }
}

/// A small run's config (now and then made A3C, or given several critic
/// steps, which A3C cannot take) with a companion of any number of A3C workers.
/// Accepted: the number is in range and the companion has it (none beside
/// an A3C run), and all else is the run's. Refused: exactly when the number
/// is out of range or the companion's settings are invalid, naming compare.
pub fn session_new(g: &mut Gen, f: &Fixtures) -> Case {
    let base = g.pick(&f.runs).trainer().config();
    let mut json = base.to_json_value();
    if g.chance(0.3) {
        json["a3c_workers"] = g.below(4).into();
    }
    if g.chance(0.3) {
        json["critic_updates"] = (1 + g.below(3)).into();
    }
    let config = Config::from_json_value(&json).unwrap_or_else(|_| base.clone());
    let compare = match g.below(6) {
        0 => None,
        1 => Some(*g.pick(&[0, 1, MAX_A3C_WORKERS, MAX_A3C_WORKERS + 1, usize::MAX])),
        _ => Some(g.below(MAX_A3C_WORKERS + 8)),
    };
    let companion = compare.map(|workers| {
        let mut json = config.to_json_value();
        json["a3c_workers"] = (if config.a3c_workers > 0 { 0 } else { workers }).into();
        (workers, Config::from_json_value(&json))
    });
    let refusable = matches!(companion, Some((w, ref c)) if !(1..=MAX_A3C_WORKERS).contains(&w) || c.is_err());
    match Session::new(config.clone(), compare) {
        Err(e) if refusable => names_one_of(&e.0, &["compare"]),
        Err(e) => Err(format!("refused a companion that could run: {}", clip(&e.0))),
        Ok(_) if refusable => Err(format!("accepted a companion of {compare:?} workers, which cannot run")),
        Ok(s) => {
            let main = s.main().trainer().config();
            let made = s.companion().map(|c| c.trainer().config().clone());
            if main != &config || made != companion.and_then(|(_, c)| c.ok()) {
                return Err("the session's runs are not the configs asked for".into());
            }
            Ok(Outcome::Accepted)
        }
    }
}

/// What a session will draw and what its runs are: its next frame (Debug,
/// so NaN matches NaN) and both runs' checkpoints.
fn session_state(s: &Session) -> (String, String, Option<String>) {
    let frame = format!("{:?}", s.clone().frame());
    (frame, s.main().trainer().checkpoint_json(), s.companion().map(|c| c.trainer().checkpoint_json()))
}

/// Trace rows, whole or cut short, from none to past the frame's bound:
/// accepted, the next frame ends with them; refused, naming rows, nothing added.
pub fn session_trace(g: &mut Gen, f: &Fixtures) -> Case {
    let mut s = g.pick(&f.sessions).clone();
    let mut n = *g.pick(&[0, 1, 2, 5, PAGE_BOUNDS.trace + 3]) * PAGE_TRACE_WIDTH;
    if g.chance(0.3) {
        n = (n + g.below(PAGE_TRACE_WIDTH)).saturating_sub(PAGE_TRACE_WIDTH / 2);
    }
    let rows: Vec<f32> = (0..n).map(|_| entry(g, 0.02, 3.0) as f32).collect();
    let before = session_state(&s);
    match s.add_trace(&rows) {
        Err(e) if session_state(&s) != before => Err(format!("a refused add_trace changed the session: {}", clip(&e.0))),
        Err(e) => names_one_of(&e.0, &["rows"]),
        Ok(()) if rows.len() % PAGE_TRACE_WIDTH != 0 => Err(format!("accepted {} numbers, no whole rows", rows.len())),
        Ok(()) => {
            let trace = s.frame().map(|frame| frame.trace).unwrap_or_default();
            let kept = rows.len().min(PAGE_BOUNDS.trace * PAGE_TRACE_WIDTH);
            let bits = |xs: &[f32]| xs.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            if bits(&trace[trace.len() - kept..]) != bits(&rows[rows.len() - kept..]) {
                return Err("the next frame does not end with the rows added".into());
            }
            Ok(Outcome::Accepted)
        }
    }
}

/// advance with a clock that ticks, and now and then fails from one of its
/// readings on. Accepted: no more updates than due, each drawn. A failure
/// is the clock's error; before the first update (the start and the first
/// budget check) it changed nothing, and after one it stopped at a whole update:
/// drawn, the companion caught up.
pub fn session_advance(g: &mut Gen, f: &Fixtures) -> Case {
    let mut s = g.pick(&f.sessions).clone();
    let due = *g.pick(&[0, 1, 2, 3, u64::MAX]);
    let mut budget = *g.pick(&[0.0, 1.0, 5.0, 30.0, f64::INFINITY]);
    if due == u64::MAX {
        budget = budget.min(30.0);
    }
    let step = *g.pick(&[0.5, 1.0, 4.0, 100.0, 300.0]);
    let fails_at = if g.chance(0.3) { 1 + g.below(6) } else { usize::MAX };
    let (mut t, mut readings) = (g.below(1000) as f64, 0);
    let mut clock = || {
        readings += 1;
        t += step;
        if readings < fails_at { Ok(t) } else { Err(a2c_playground::error::Error::new("the clock is gone")) }
    };
    let updates = |s: &Session| s.main().trainer().metrics().updates;
    let (before, updates_before) = (session_state(&s), updates(&s));
    let result = s.advance(due, budget, &mut clock);
    let done = updates(&s) - updates_before;
    match result {
        Err(e) if e.0 != "the clock is gone" => Err(format!("advance failed otherwise than its clock: {}", clip(&e.0))),
        Err(e) if fails_at <= 2 && session_state(&s) != before => Err(format!("a failed advance changed the session: {}", clip(&e.0))),
        Ok(_) if done > due => Err(format!("{done} updates, when {due} were due")),
        Err(_) if fails_at <= 2 => Ok(Outcome::Rejected),
        result => {
            let caught_up = s.companion().is_none_or(|c| c.trainer().metrics().global_step >= s.main().trainer().metrics().global_step);
            let latest = s.frame().and_then(|frame| frame.latest);
            if !caught_up || (done > 0 && latest.map(|row| format!("{row:?}")) != Some(format!("{:?}", s.main().metrics_row()))) {
                return Err(format!("after {done} updates the session is not whole: the companion behind or the last update undrawn"));
            }
            Ok(if result.is_ok() { Outcome::Accepted } else { Outcome::Rejected })
        }
    }
}
