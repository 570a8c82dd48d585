//! Every `#[wasm_bindgen]` export: the JS API.
//!
//! Long-lived state stays in Rust behind opaque classes; JS calls coarse
//! methods (one per update or per frame). Every error crosses as a JS `Error`
//! whose message names the argument or key and what is accepted. Inputs are
//! taken as `JsValue` and checked here, so no JS value can reach a panic.
use crate::a2c::check::{self, Checked};
use crate::a2c::config::{self, Config, NetworkConfig, MAX_A3C_WORKERS, MAX_SAFE_INTEGER};
use crate::a2c::feed::{page_trace_columns, Finished};
use crate::a2c::frame::{Bounds, CHART_COLUMNS, EPISODE_COLUMNS, PAGE_BOUNDS};
use crate::a2c::metrics::{self, Metrics};
use crate::a2c::run::Run;
use crate::a2c::session::{self, companion_workers, Session as RustSession};
use crate::a2c::state_map::{state_map, MapSpec};
use crate::a2c::trainer::{Batch, Trainer as RustTrainer, LOSS_TERMS};
use crate::autodiff::Tape;
use crate::env::{CartPole as RustCartPole, MAX_EPISODE_STEPS};
use crate::error::Error;
use crate::nn::ActorCritic;
use crate::rng;
use js_sys::{Array, Float32Array, Float64Array, Function, Object, Reflect, Uint32Array, Uint8Array};
use serde_json::Value;
use wasm_bindgen::prelude::*;

type JsResult<T> = Result<T, JsValue>;

fn js_error(e: Error) -> JsValue {
    js_sys::Error::new(&e.0).into()
}

fn err(msg: String) -> JsValue {
    js_error(Error::new(msg))
}

/// A JS value as JSON (`undefined` counts as an empty object, so every key takes its default).
fn to_json(v: &JsValue, what: &str) -> JsResult<Value> {
    settings_json(v, what).map_err(|(_, e)| js_error(e))
}

/// An object of settings as JSON; an error comes with the key it is about
/// (`""` when it is about the whole object).
fn settings_json(v: &JsValue, what: &str) -> Result<Value, (String, Error)> {
    if v.is_undefined() || v.is_null() {
        return Ok(Value::Object(Default::default()));
    }
    if !v.is_object() || Array::is_array(v) || v.is_function() {
        let e = Error::new(format!("{what}: expected an object of settings, got {}", describe(v)));
        return Err((String::new(), e));
    }
    let mut map = serde_json::Map::new();
    for (key, value) in entries(v, None).map_err(|e| (String::new(), e))? {
        if !value.is_undefined() {
            let value = json_of(&value, &key, 1).map_err(|e| (key.clone(), e))?;
            map.insert(key, value);
        }
    }
    Ok(Value::Object(map))
}

/// An object's own enumerable keys with their values; errors name a key
/// after `path`, the object's own name (none for the settings themselves).
fn entries(v: &JsValue, path: Option<&str>) -> Result<Vec<(String, JsValue)>, Error> {
    let named = |name: &str| path.map_or_else(|| name.to_string(), |p| format!("{p}.{name}"));
    let obj: &Object = v.unchecked_ref();
    let keys = Object::keys(obj);
    keys.iter()
        .map(|key| {
            let text: &js_sys::JsString = key.unchecked_ref();
            // A key with a lone surrogate has no Rust text: it would read as
            // another key, U+FFFD in its place. It is named as JSON escapes it.
            if !text.is_valid_utf16() {
                let json = js_sys::JSON::stringify(&key).ok().and_then(|s| s.as_string()).unwrap_or_default();
                return Err(Error::new(format!("{}: a key must be Unicode text, and this one holds a lone surrogate", named(&json))));
            }
            let name = String::from(text);
            let value = Reflect::get(v, &key).map_err(|_| Error::new(format!("{}: could not be read", named(&name))))?;
            Ok((name, value))
        })
        .collect()
}

/// Objects nested deeper than this are refused (one that contains itself would never end).
const MAX_DEPTH: usize = 32;

/// A JS value as JSON, key by key, so that what `JSON.stringify` would turn
/// into `null` (NaN, ±∞) or leave out (a function, a symbol) is refused under
/// its key, not taken as "off" or as the default. A key whose value is
/// `undefined` is left out, as an absent key is. `path` names the value.
fn json_of(v: &JsValue, path: &str, depth: usize) -> Result<Value, Error> {
    if let Some(x) = v.as_f64() {
        if x.is_finite() {
            // Whole numbers stay integers, as JSON text gives them (and error messages show them).
            let whole = x.fract() == 0.0 && x.abs() < 2f64.powi(63);
            return Ok(if whole { Value::from(x as i64) } else { Value::from(x) });
        }
    } else if let Some(b) = v.as_bool() {
        return Ok(Value::Bool(b));
    } else if let Some(s) = v.as_string() {
        return Ok(Value::String(s));
    } else if v.is_null() {
        return Ok(Value::Null);
    } else if v.is_object() && !v.is_function() {
        if depth == MAX_DEPTH {
            return Err(Error::new(format!("{path}: nested more than {MAX_DEPTH} deep, or contains itself")));
        }
        if Array::is_array(v) {
            let items = Array::from(v);
            return items.iter().enumerate().map(|(i, x)| json_of(&x, &format!("{path}[{i}]"), depth + 1)).collect::<Result<_, _>>().map(Value::Array);
        }
        let mut map = serde_json::Map::new();
        for (key, value) in entries(v, Some(path))? {
            if !value.is_undefined() {
                let child = json_of(&value, &format!("{path}.{key}"), depth + 1)?;
                map.insert(key, child);
            }
        }
        return Ok(Value::Object(map));
    }
    Err(Error::new(format!(
        "{path} must be a finite number, a string, true or false, null, an array or an object, got {}",
        describe(v)
    )))
}

fn from_json(v: &Value) -> JsValue {
    js_sys::JSON::parse(&v.to_string()).expect("serde_json writes valid JSON")
}

/// A value as an error message shows it: JSON where it has one, else its kind.
fn describe(v: &JsValue) -> String {
    if v.is_undefined() {
        "undefined".into()
    } else if let Some(s) = v.as_string() {
        format!("the string {s:?}")
    } else if let Some(x) = v.as_f64().filter(|x| !x.is_finite()) {
        (if x.is_nan() { "NaN" } else if x > 0.0 { "Infinity" } else { "-Infinity" }).into()
    } else if let Some(e) = v.dyn_ref::<js_sys::Error>() {
        // As JSON an Error is {}: its name and message say what went wrong.
        e.to_string().into()
    } else {
        let json = js_sys::JSON::stringify(v).ok().and_then(|s| s.as_string());
        json.unwrap_or_else(|| format!("a {}", v.js_typeof().as_string().unwrap_or_default()))
    }
}

fn seed_of(v: &JsValue, name: &str) -> JsResult<u64> {
    match v.as_f64() {
        Some(x) if x.fract() == 0.0 && (0.0..=MAX_SAFE_INTEGER as f64).contains(&x) => Ok(x as u64),
        _ => Err(err(format!("{name}: expected an integer from 0 to 2^53 − 1, got {}", describe(v)))),
    }
}

/// Numbers from any typed array, an array of numbers, or an array of arrays
/// of numbers (one level, as `[[x, x_dot, theta, theta_dot], …]`).
fn numbers(v: &JsValue, name: &str) -> JsResult<Vec<f64>> {
    if let Some(a) = v.dyn_ref::<Float32Array>() {
        return Ok(a.to_vec().into_iter().map(f64::from).collect());
    }
    if let Some(a) = v.dyn_ref::<Float64Array>() {
        return Ok(a.to_vec());
    }
    if !(Array::is_array(v) || js_sys::ArrayBuffer::is_view(v)) {
        return Err(err(format!(
            "{name}: expected a typed array (Float32Array, Int32Array, …) or an array of numbers, got {}",
            describe(v)
        )));
    }
    let mut out = Vec::new();
    for (i, x) in Array::from(v).iter().enumerate() {
        if let Some(n) = x.as_f64() {
            out.push(n);
        } else if Array::is_array(&x) {
            for (j, y) in Array::from(&x).iter().enumerate() {
                out.push(y.as_f64().ok_or_else(|| err(format!("{name}[{i}][{j}]: expected a number, got {}", describe(&y))))?);
            }
        } else {
            return Err(err(format!("{name}[{i}]: expected a number, got {}", describe(&x))));
        }
    }
    Ok(out)
}

fn f32s(v: &JsValue, name: &str) -> JsResult<Vec<f32>> {
    Ok(numbers(v, name)?.into_iter().map(|x| x as f32).collect())
}

fn set(obj: &Object, key: &str, value: &JsValue) {
    Reflect::set(obj, &JsValue::from_str(key), value).expect("setting a key on a fresh object");
}

/// `obj[key] = value` for a key a user chose: defined, not assigned, since
/// assigning `"__proto__"` would set the prototype and lose the value.
fn define(obj: &Object, key: &str, value: &JsValue) {
    let descriptor = Object::new();
    for (name, v) in [("value", value), ("enumerable", &JsValue::TRUE), ("writable", &JsValue::TRUE), ("configurable", &JsValue::TRUE)] {
        set(&descriptor, name, v);
    }
    Object::define_property(obj, &JsValue::from_str(key), &descriptor);
}

fn forward_object(probs: &[f32], values: &[f32]) -> JsValue {
    let obj = Object::new();
    set(&obj, "probs", &Float32Array::from(probs).into());
    set(&obj, "values", &Float32Array::from(values).into());
    obj.into()
}

/// One Gymnasium-exact CartPole-v1.
#[wasm_bindgen]
pub struct CartPole {
    env: RustCartPole,
}

#[wasm_bindgen]
impl CartPole {
    #[wasm_bindgen(constructor)]
    pub fn new(seed: JsValue) -> JsResult<CartPole> {
        Ok(CartPole { env: RustCartPole::new(seed_of(&seed, "seed")?) })
    }

    /// Starts an episode; the observation as a Float32Array(4).
    pub fn reset(&mut self) -> Float32Array {
        Float32Array::from(&self.env.reset()[..])
    }

    /// `{obs: Float32Array(4), reward, terminated, truncated}`.
    pub fn step(&mut self, action: JsValue) -> JsResult<JsValue> {
        let a = match action.as_f64() {
            Some(x) if x == 0.0 || x == 1.0 => x as u32,
            _ => return Err(err(format!("action: expected 0 (push left) or 1 (push right), got {}", describe(&action)))),
        };
        let step = self.env.step(a).map_err(js_error)?;
        let obj = Object::new();
        set(&obj, "obs", &Float32Array::from(&step.obs[..]).into());
        set(&obj, "reward", &JsValue::from(step.reward));
        set(&obj, "terminated", &JsValue::from(step.terminated));
        set(&obj, "truncated", &JsValue::from(step.truncated));
        Ok(obj.into())
    }

    /// The float64 state [x, x_dot, theta, theta_dot].
    pub fn state(&self) -> Float64Array {
        Float64Array::from(&self.env.state()[..])
    }

    /// Sets the float64 state and starts a new episode at step 0.
    #[wasm_bindgen(js_name = setState)]
    pub fn set_state(&mut self, state: JsValue) -> JsResult<()> {
        self.env.set_state(&numbers(&state, "state")?).map_err(js_error)
    }
}

/// One of the tutorial's actor-critic networks, on its own.
#[wasm_bindgen]
pub struct Network {
    net: ActorCritic,
    tape: Tape,
}

#[wasm_bindgen]
impl Network {
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> JsResult<Network> {
        let cfg = NetworkConfig::from_json_value(&to_json(&config, "config")?).map_err(js_error)?;
        let net = ActorCritic::new(cfg.shape(), cfg.seed).map_err(js_error)?;
        Ok(Network { net, tape: Tape::new() })
    }

    /// `{probs: Float32Array(N×2), values: Float32Array(N)}` for N×4 observations.
    pub fn forward(&mut self, obs: JsValue) -> JsResult<JsValue> {
        let (probs, values) = self.net.forward(&mut self.tape, &f32s(&obs, "obs")?).map_err(js_error)?;
        Ok(forward_object(&probs, &values))
    }

    /// The weights as PyTorch-state_dict-shaped JSON.
    pub fn weights(&self) -> String {
        self.net.weights_json()
    }

    /// Loads weights JSON: all or nothing.
    #[wasm_bindgen(js_name = loadWeights)]
    pub fn load_weights(&mut self, json: JsValue) -> JsResult<()> {
        let text = json.as_string().ok_or_else(|| err(format!("weights: expected a JSON string, got {}", describe(&json))))?;
        self.net.load_weights_json(&text).map_err(js_error)
    }
}

fn metrics_object(m: &Metrics) -> JsValue {
    from_json(&m.to_json())
}

fn strings<'a>(names: impl IntoIterator<Item = &'a str>) -> JsValue {
    names.into_iter().map(JsValue::from_str).collect::<Array>().into()
}

/// The A2C learner: envs, network, optimiser, and what the page reads of each update.
#[wasm_bindgen]
pub struct Trainer {
    run: Run,
    tape: Tape,
}

#[wasm_bindgen]
impl Trainer {
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> JsResult<Trainer> {
        let cfg = Config::from_json_value(&to_json(&config, "config")?).map_err(js_error)?;
        Ok(Trainer::of(RustTrainer::new(cfg).map_err(js_error)?))
    }

    /// One rollout and one update; the metrics.
    pub fn update(&mut self) -> JsResult<JsValue> {
        Ok(metrics_object(self.run.update().map_err(js_error)?))
    }

    /// Whole updates until at least `env_steps` more env steps are done; the last metrics.
    pub fn train(&mut self, env_steps: JsValue) -> JsResult<JsValue> {
        let n = match env_steps.as_f64() {
            Some(x) if x.fract() == 0.0 && (0.0..=MAX_SAFE_INTEGER as f64).contains(&x) => x as u64,
            _ => return Err(err(format!("env_steps: expected a whole number ≥ 0, got {}", describe(&env_steps)))),
        };
        Ok(metrics_object(self.run.train(n).map_err(js_error)?))
    }

    pub fn metrics(&self) -> JsValue {
        metrics_object(self.run.trainer().metrics())
    }

    /// `metricNames()`, then `layer_grad_norms.<layer>` for each layer of this
    /// trainer's network, then `value_layer_grad_norms.<layer>` for each.
    #[wasm_bindgen(js_name = metricNames)]
    pub fn metric_names(&self) -> JsValue {
        strings(self.run.metric_names().iter().map(String::as_str))
    }

    /// One update, as update(), answering with metricsArray() rather than
    /// the metrics object: what the page's worker calls every update, so no
    /// object is built for it to throw away.
    #[wasm_bindgen(js_name = updateArray)]
    pub fn update_array(&mut self) -> JsResult<Float64Array> {
        self.run.update().map_err(js_error)?;
        Ok(self.metrics_array())
    }

    /// The last update's metrics in `trainer.metricNames()` order; a null metric is NaN.
    #[wasm_bindgen(js_name = metricsArray)]
    pub fn metrics_array(&self) -> Float64Array {
        Float64Array::from(&self.run.metrics_row()[..])
    }

    /// The full config in use (every key).
    pub fn config(&self) -> JsValue {
        from_json(&self.run.trainer().config().to_json_value())
    }

    /// Every finished episode's reward, in order.
    #[wasm_bindgen(js_name = episodeRewards)]
    pub fn episode_rewards(&self) -> Float32Array {
        Float32Array::from(self.run.trainer().episode_rewards())
    }

    /// A trainer that resumes a checkpoint exactly; a bad file throws and changes nothing.
    #[wasm_bindgen(js_name = fromCheckpoint)]
    pub fn from_checkpoint(json: JsValue) -> JsResult<Trainer> {
        Ok(Trainer::of(checkpoint_of(&json)?))
    }

    /// The whole run as JSON (config, seed, step count and every state needed
    /// to resume bit for bit), for `Trainer.fromCheckpoint`.
    pub fn checkpoint(&self) -> String {
        self.run().trainer().checkpoint_json()
    }

    /// For a run resumed from a checkpoint of an older version, the one
    /// line that says what of it starts afresh; null otherwise.
    #[wasm_bindgen(js_name = loadNote)]
    pub fn load_note(&self) -> JsValue {
        note_value(self.run().trainer().load_note())
    }

    /// Starts afresh with the same config.
    pub fn reset(&mut self) -> JsResult<()> {
        self.run.reset().map_err(js_error)
    }

    /// One optimiser step on `{obs, actions, advantages, returns}`; the metrics.
    #[wasm_bindgen(js_name = updateFromBatch)]
    pub fn update_from_batch(&mut self, batch: JsValue) -> JsResult<JsValue> {
        if !batch.is_object() {
            return Err(err(format!(
                "batch: expected an object {{obs, actions, advantages, returns}}, got {}",
                describe(&batch)
            )));
        }
        let field = |name: &str| Reflect::get(&batch, &JsValue::from_str(name)).unwrap_or(JsValue::UNDEFINED);
        let obs = f32s(&field("obs"), "obs")?;
        let actions: Vec<usize> = numbers(&field("actions"), "actions")?
            .into_iter()
            .enumerate()
            .map(|(i, a)| {
                if a == 0.0 || a == 1.0 {
                    Ok(a as usize)
                } else {
                    Err(err(format!("actions[{i}]: must be 0 or 1, got {a}")))
                }
            })
            .collect::<JsResult<_>>()?;
        let advantages = f32s(&field("advantages"), "advantages")?;
        let returns = f32s(&field("returns"), "returns")?;
        let batch = Batch { obs: &obs, actions: &actions, advantages: &advantages, returns: &returns };
        Ok(metrics_object(self.run.update_from_batch(&batch).map_err(js_error)?))
    }

    /// Env 0 over the last rollout: n_steps rows (in the mc modes, a row per
    /// step of its episode) of
    /// [x, x_dot, theta, theta_dot, p_left, p_right, value, flag] (see `rollout::TRACE_WIDTH`).
    #[wasm_bindgen(js_name = env0Trace)]
    pub fn env0_trace(&self) -> Float32Array {
        Float32Array::from(self.run.trainer().env0_trace())
    }

    /// Env 0 over the last update, a row of `traceColumns()` per step it took:
    /// env0Trace()'s columns, then its episode number (1-based, counted since
    /// the trainer was made, reset or loaded) and its return so far in that
    /// episode, this step's reward included. No rows for an update in which
    /// env 0 took no step (updateFromBatch, or another A3C worker's turn).
    #[wasm_bindgen(js_name = pageTrace)]
    pub fn page_trace(&self) -> Float32Array {
        Float32Array::from(self.run.page_trace())
    }

    /// Every episode finished since the last call, none dropped:
    /// `{first_episode, global_step, rewards: Float64Array, mean100:
    /// Float64Array, scatter: Float32Array}`. `first_episode` is the first
    /// one's number (as `metrics.episodes` counts); `rewards[k]` is episode
    /// k's return and `mean100[k]` the 100-episode `mean_reward` after it;
    /// `scatter` holds rows [G_t, V(s_t), truncated, episode] of the most
    /// recent ones, at most 100 evenly spaced steps each, always the last.
    #[wasm_bindgen(js_name = takeFinished)]
    pub fn take_finished(&mut self) -> JsValue {
        let Finished { first_episode, global_step, rewards, mean100, scatter } = self.run.take_finished();
        let obj = Object::new();
        set(&obj, "first_episode", &JsValue::from(first_episode as f64));
        set(&obj, "global_step", &JsValue::from(global_step as f64));
        set(&obj, "rewards", &Float64Array::from(&rewards[..]).into());
        set(&obj, "mean100", &Float64Array::from(&mean100[..]).into());
        set(&obj, "scatter", &Float32Array::from(&scatter[..]).into());
        obj.into()
    }

    /// The episodes finished since the last call (at most the last 64 per
    /// simulated worker), apart from takeFinished's:
    /// `{values, rewards, lengths, truncated}`, each episode's steps consecutive.
    #[wasm_bindgen(js_name = takeEpisodes)]
    pub fn take_episodes(&mut self) -> JsValue {
        let episodes = self.run.take_episodes();
        let values: Vec<f32> = episodes.iter().flat_map(|e| e.values.iter().copied()).collect();
        let rewards: Vec<f32> = episodes.iter().flat_map(|e| e.rewards.iter().copied()).collect();
        let lengths: Vec<u32> = episodes.iter().map(|e| e.values.len() as u32).collect();
        let truncated: Vec<u8> = episodes.iter().map(|e| e.truncated as u8).collect();
        let obj = Object::new();
        set(&obj, "values", &Float32Array::from(&values[..]).into());
        set(&obj, "rewards", &Float32Array::from(&rewards[..]).into());
        set(&obj, "lengths", &Uint32Array::from(&lengths[..]).into());
        set(&obj, "truncated", &Uint8Array::from(&truncated[..]).into());
        obj.into()
    }

    /// The float64 state of env `i` (0 is the one the page draws).
    #[wasm_bindgen(js_name = envState)]
    pub fn env_state(&self, i: JsValue) -> JsResult<Float64Array> {
        let i = match i.as_f64() {
            Some(x) if x.fract() == 0.0 && x >= 0.0 => x as usize,
            _ => return Err(err(format!("env index: expected a whole number ≥ 0, got {}", describe(&i)))),
        };
        Ok(Float64Array::from(&self.run.trainer().env_state(i).map_err(js_error)?[..]))
    }
}

impl Trainer {
    fn of(trainer: RustTrainer) -> Trainer {
        Trainer { run: Run::new(trainer), tape: Tape::new() }
    }

    fn run(&self) -> &Run {
        &self.run
    }

    fn run_mut(&mut self) -> &mut Run {
        &mut self.run
    }

    fn run_and_tape(&mut self) -> (&Run, &mut Tape) {
        (&self.run, &mut self.tape)
    }
}

/// One run as the page trains and draws it, with the companion compared
/// beside it: the worker advances it a slice at a time and takes one frame
/// of what is new per animation frame. Time comes from the clock passed in
/// (`now`: a function returning ms, as `() => performance.now()`).
#[wasm_bindgen]
pub struct Session {
    session: RustSession,
    tape: Tape,
}

#[wasm_bindgen]
impl Session {
    /// A fresh run of `config`; `compare` is null, or the A3C workers (1 to
    /// 64) of a companion with the same settings as A3C (as plain A2C when
    /// `config` is itself A3C).
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue, compare: JsValue) -> JsResult<Session> {
        let cfg = Config::from_json_value(&to_json(&config, "config")?).map_err(js_error)?;
        let workers = if compare.is_null() || compare.is_undefined() {
            None
        } else {
            Some(workers_of(&compare).ok_or_else(|| err(format!("compare: expected null or {}, got {}", companion_workers(), describe(&compare))))?)
        };
        Ok(Session::of(RustSession::new(cfg, workers).map_err(js_error)?))
    }

    /// A session that resumes a checkpoint (`checkpoint()` of a Session or a
    /// Trainer), with no companion; a Session's brings its charts back too.
    #[wasm_bindgen(js_name = fromCheckpoint)]
    pub fn from_checkpoint(json: JsValue) -> JsResult<Session> {
        Ok(Session::of(RustSession::from_checkpoint_json(&checkpoint_text(&json)?).map_err(js_error)?))
    }

    /// The whole run as JSON, as `Trainer.checkpoint()` gives it, with the
    /// charts the page draws (`charts`), so that `Session.fromCheckpoint`
    /// shows it as it was; `Trainer.fromCheckpoint` reads it too.
    pub fn checkpoint(&self) -> String {
        self.session.checkpoint_json()
    }

    /// For a run loaded from a file, the one line that says what of it
    /// starts afresh (an older version's missing parts, or charts the file
    /// does not hold); null otherwise.
    #[wasm_bindgen(js_name = loadNote)]
    pub fn load_note(&self) -> JsValue {
        note_value(self.session.load_note())
    }

    /// `{config, names, metrics, loadNote, compare: {config, names, metrics} | null}`:
    /// each run's full config, its `metricNames()` and its current
    /// `metricsArray()`, and the run's `loadNote()`.
    pub fn described(&self) -> JsValue {
        let describe_run = |run: &Run| {
            let obj = Object::new();
            set(&obj, "config", &from_json(&run.trainer().config().to_json_value()));
            set(&obj, "names", &strings(run.metric_names().iter().map(String::as_str)));
            set(&obj, "metrics", &Float64Array::from(&run.metrics_row()[..]).into());
            obj
        };
        let obj = describe_run(self.session.main());
        set(&obj, "loadNote", &self.load_note());
        set(&obj, "compare", &self.session.companion().map_or(JsValue::NULL, |c| describe_run(c).into()));
        obj.into()
    }

    /// Env 0's steps per update, which the worker's pacing counts in.
    #[wasm_bindgen(js_name = env0StepsPerUpdate)]
    pub fn env0_steps_per_update(&self) -> f64 {
        self.session.env0_steps_per_update() as f64
    }

    /// Whole updates, each with the companion's until it has caught up in
    /// env steps: at most `due` (a whole number; Infinity: no limit), none begun
    /// after `budget_ms` have passed on `now`. Returns env 0's steps in all.
    pub fn advance(&mut self, due: JsValue, budget_ms: JsValue, now: JsValue) -> JsResult<f64> {
        let due = match due.as_f64() {
            Some(x) if x == f64::INFINITY => u64::MAX,
            // `as` saturates: a count past u64's range is as good as no limit.
            Some(x) if x.fract() == 0.0 && x >= 0.0 => x as u64,
            _ => return Err(err(format!("due: expected a whole number of updates, at least 0, or Infinity (no limit), got {}", describe(&due)))),
        };
        let budget = budget_of(&budget_ms)?;
        let steps = self.session.advance(due, budget, &mut clock_of(&now)?).map_err(js_error)?;
        Ok(steps as f64)
    }

    /// One update (and the companion's), untimed: its `sps` is NaN.
    pub fn step(&mut self) -> JsResult<()> {
        self.session.step().map_err(js_error)
    }

    /// Steps per second are measured afresh from `now_ms`, a reading of the
    /// clock `advance` is given: paused time does not count.
    #[wasm_bindgen(js_name = restartSpeed)]
    pub fn restart_speed(&mut self, now_ms: JsValue) -> JsResult<()> {
        let t = now_ms.as_f64().filter(|t| t.is_finite());
        let t = t.ok_or_else(|| err(format!("now_ms: expected the time in ms as `now` gives it, a finite number, got {}", describe(&now_ms))))?;
        self.session.restart_speed(t);
        Ok(())
    }

    /// Env-0 rows from the policy run on its own, for the next frame: whole
    /// rows of `frameLayout().trace`, or an Error and none added.
    #[wasm_bindgen(js_name = addTrace)]
    pub fn add_trace(&mut self, rows: JsValue) -> JsResult<()> {
        self.session.add_trace(&f32s(&rows, "rows")?).map_err(js_error)
    }

    /// Everything new since the last frame, or null when there is nothing:
    /// `{metrics, episodes, compare, scatter, scatterEv, trace, latest,
    /// compareLatest, sps}`, every array fresh (transferable). `metrics`: the columns
    /// [x, ...frameLayout().metrics] over the whole run, downsampled, each a
    /// Float64Array; `episodes` and `compare`: [x, ...frameLayout().episodes]
    /// of the run's and the companion's episodes; `scatter`: the newest
    /// value-vs-return rows, a Float32Array, and `scatterEv` their explained
    /// variance (NaN when the returns do not vary); `trace`: env 0's rows since the
    /// last frame, a Float32Array; `latest` and `compareLatest`: each run's
    /// `metricsArray()` after its last update. Null where nothing changed
    /// (but `trace`, which is then empty). `sps`: env steps per second of
    /// wall-clock training at the last update, NaN before a whole window
    /// or for a single step.
    pub fn frame(&mut self) -> JsValue {
        let Some(frame) = self.session.frame() else {
            return JsValue::NULL;
        };
        let columns = |series: Option<Vec<Vec<f64>>>| {
            series.map_or(JsValue::NULL, |cols| cols.iter().map(|c| JsValue::from(Float64Array::from(&c[..]))).collect::<Array>().into())
        };
        let row = |xs: Option<Vec<f64>>| xs.map_or(JsValue::NULL, |xs| Float64Array::from(&xs[..]).into());
        let obj = Object::new();
        set(&obj, "metrics", &columns(frame.metrics));
        set(&obj, "episodes", &columns(frame.episodes));
        set(&obj, "compare", &columns(frame.compare));
        set(&obj, "scatter", &frame.scatter.map_or(JsValue::NULL, |s| Float32Array::from(&s[..]).into()));
        set(&obj, "scatterEv", &frame.scatter_ev.map_or(JsValue::NULL, JsValue::from));
        set(&obj, "trace", &Float32Array::from(&frame.trace[..]).into());
        set(&obj, "latest", &row(frame.latest));
        set(&obj, "compareLatest", &row(frame.compare_latest));
        set(&obj, "sps", &JsValue::from(frame.sps));
        obj.into()
    }

    /// Whole updates of the run alone, undrawn, until it has `env_steps`
    /// env steps or `budget_ms` have passed on `now`: `{latest:
    /// metricsArray(), steps, rewards, pg_steps, pg_variance}`, each episode
    /// finished on the way with the env step of its update, and each
    /// `pg_variance` measured on the way with its env step (Float64Arrays).
    /// One run of a page's several seeds.
    pub fn train(&mut self, env_steps: JsValue, budget_ms: JsValue, now: JsValue) -> JsResult<JsValue> {
        let target = match env_steps.as_f64() {
            Some(x) if x.fract() == 0.0 && (1.0..=MAX_SAFE_INTEGER as f64).contains(&x) => x as u64,
            _ => return Err(err(format!("env_steps: expected a whole number of env steps from 1 to 2^53 − 1, got {}", describe(&env_steps)))),
        };
        let budget = budget_of(&budget_ms)?;
        let trained = self.session.train(target, budget, &mut clock_of(&now)?).map_err(js_error)?;
        let obj = Object::new();
        let columns = [
            ("latest", &trained.latest),
            ("steps", &trained.steps),
            ("rewards", &trained.rewards),
            ("pg_steps", &trained.pg_steps),
            ("pg_variance", &trained.pg_variance),
        ];
        for (key, xs) in columns {
            set(&obj, key, &Float64Array::from(&xs[..]).into());
        }
        Ok(obj.into())
    }
}

impl Session {
    fn of(session: RustSession) -> Session {
        Session { session, tape: Tape::new() }
    }

    fn run(&self) -> &Run {
        self.session.main()
    }

    fn run_mut(&mut self) -> &mut Run {
        self.session.main_mut()
    }

    fn run_and_tape(&mut self) -> (&Run, &mut Tape) {
        (self.session.main(), &mut self.tape)
    }
}

/// A companion's number of A3C workers, as [`companion_workers`] says it.
fn workers_of(v: &JsValue) -> Option<usize> {
    v.as_f64().filter(|x| x.fract() == 0.0 && (1.0..=MAX_A3C_WORKERS as f64).contains(x)).map(|x| x as usize)
}

/// A load note as JS: the line, or null.
fn note_value(note: Option<&str>) -> JsValue {
    note.map_or(JsValue::NULL, JsValue::from_str)
}

/// The trainer a checkpoint's JSON text resumes.
fn checkpoint_of(json: &JsValue) -> JsResult<RustTrainer> {
    RustTrainer::from_checkpoint_json(&checkpoint_text(json)?).map_err(js_error)
}

/// A checkpoint's JSON text, which must be a string.
fn checkpoint_text(json: &JsValue) -> JsResult<String> {
    json.as_string().ok_or_else(|| err(format!("checkpoint: expected a JSON string, got {}", describe(json))))
}

/// A span of time in ms: a number ≥ 0 (Infinity: no limit).
fn budget_of(v: &JsValue) -> JsResult<f64> {
    match v.as_f64() {
        Some(x) if x >= 0.0 => Ok(x),
        _ => Err(err(format!("budget_ms: expected a number of ms, at least 0, got {}", describe(v)))),
    }
}

/// The clock a session reads: `now()`, which must return a finite number of ms.
fn clock_of(now: &JsValue) -> JsResult<impl FnMut() -> Result<f64, Error> + '_> {
    let now: &Function = now.dyn_ref().ok_or_else(|| err(format!("now: expected a function that returns the time in ms, got {}", describe(now))))?;
    Ok(move || match now.call0(&JsValue::UNDEFINED).map(|t| t.as_f64()) {
        Ok(Some(t)) if t.is_finite() => Ok(t),
        Ok(_) => Err(Error::new("now: expected a function that returns the time in ms as a finite number")),
        Err(e) => Err(Error::new(format!("now: threw {}", describe(&e)))),
    })
}

/// `lastUpdate()` of a run.
fn last_update_object(run: &Run) -> JsValue {
    let Some(u) = run.trainer().last_update() else {
        return JsValue::NULL;
    };
    let obj = Object::new();
    for (key, n) in [("n_envs", u.n_envs() as f64), ("gamma", u.gamma), ("gae_lambda", u.gae_lambda)] {
        set(&obj, key, &JsValue::from(n));
    }
    set(&obj, "n_steps", &u.n_steps().map_or(JsValue::NULL, |n| JsValue::from(n as f64)));
    let lengths = u.episode_lengths().map(|ls| ls.iter().map(|&l| l as u32).collect::<Vec<u32>>());
    set(&obj, "episode_lengths", &lengths.map_or(JsValue::NULL, |ls| Uint32Array::from(&ls[..]).into()));
    let columns: [(&str, &[f32]); 13] = [
        ("obs", u.obs()),
        ("actions", &u.actions()),
        ("rewards", u.rewards()),
        ("terminated", &u.terminated()),
        ("truncated", &u.truncated()),
        ("values", u.values()),
        ("next_values", &u.next_values()),
        ("deltas", u.deltas()),
        ("advantages", u.advantages()),
        ("normalized_advantages", u.normalized_advantages()),
        ("returns", u.returns()),
        ("log_probs", &u.log_probs()),
        ("entropies", &u.entropies()),
    ];
    for (key, xs) in columns {
        set(&obj, key, &Float32Array::from(xs).into());
    }
    let losses = Object::new();
    for (name, x) in LOSS_TERMS.iter().zip(u.losses()) {
        set(&losses, name, &JsValue::from(x as f64));
    }
    set(&obj, "losses", &losses.into());
    let steps: Array = u.value_step_losses().iter().map(|&x| JsValue::from(x as f64)).collect();
    set(&obj, "value_step_losses", &steps.into());
    obj.into()
}

/// `stateMap(spec)` of a run's network.
fn state_map_object(run: &Run, tape: &mut Tape, spec: &JsValue) -> JsResult<JsValue> {
    let spec = MapSpec::from_json(&to_json(spec, "spec")?).map_err(js_error)?;
    let map = state_map(run.trainer().network(), tape, &spec).map_err(js_error)?;
    let obj = Object::new();
    set(&obj, "plane", &JsValue::from_str(spec.plane.name()));
    set(&obj, "size", &JsValue::from(spec.size as f64));
    for (key, [lo, hi]) in [("x_range", spec.plane.x_range()), ("y_range", spec.plane.y_range())] {
        set(&obj, key, &[lo, hi].iter().map(|&x| JsValue::from(x)).collect::<Array>().into());
    }
    set(&obj, "value", &Float32Array::from(&map.value[..]).into());
    set(&obj, "p_right", &Float32Array::from(&map.p_right[..]).into());
    Ok(obj.into())
}

/// The methods of one run that both `Trainer` (a run on its own) and
/// `Session` (the page's run, with its companion) offer, written once: each
/// type gives them its run (`run`, `run_mut`) and its tape (`run_and_tape`).
/// The long ones call a function of the run, so their code is in the
/// module once rather than once per type.
macro_rules! run_methods {
    ($class:ident) => {
        #[wasm_bindgen]
        impl $class {
            /// The CSV of every update since the run was made, reset or loaded:
            /// a header of `trainer.metricNames()`, then one line per kept update
            /// (every update up to 20,000 lines, then evenly thinned).
            #[wasm_bindgen(js_name = metricsCsv)]
            pub fn metrics_csv(&self) -> String {
                self.run().metrics_csv()
            }

            pub fn forward(&mut self, obs: JsValue) -> JsResult<JsValue> {
                let obs = f32s(&obs, "obs")?;
                let (run, tape) = self.run_and_tape();
                let (probs, values) = run.trainer().network().forward(tape, &obs).map_err(js_error)?;
                Ok(forward_object(&probs, &values))
            }

            pub fn weights(&self) -> String {
                self.run().trainer().network().weights_json()
            }

            /// Loads weights JSON (all or nothing) and resets the optimiser's state.
            #[wasm_bindgen(js_name = loadWeights)]
            pub fn load_weights(&mut self, json: JsValue) -> JsResult<()> {
                let text = json.as_string().ok_or_else(|| err(format!("weights: expected a JSON string, got {}", describe(&json))))?;
                self.run_mut().load_weights_json(&text).map_err(js_error)
            }

            /// The last update's batch and losses, each per-sample column a
            /// Float32Array step-major (index t·n_envs + e), or in the mc modes
            /// episode after episode, with `episode_lengths` (a Uint32Array, one per
            /// env; null for a rollout) and `n_steps` null: `{n_envs, n_steps, episode_lengths, gamma,
            /// gae_lambda, obs, actions, rewards, terminated, truncated, values,
            /// next_values, deltas, advantages, normalized_advantages, returns,
            /// log_probs, entropies, losses: {policy_loss, value_loss, entropy,
            /// total_loss, value_term, entropy_term, grad_norm, clip_coef},
            /// value_step_losses}`. Null before the first update, after reset() and
            /// after updateFromBatch.
            #[wasm_bindgen(js_name = lastUpdate)]
            pub fn last_update(&self) -> JsValue {
                last_update_object(self.run())
            }

            /// V(s) and π(right | s) of the current network over a grid of states:
            /// `spec = {plane: "theta" | "x", fixed: [a, b], size}` (defaults
            /// "theta", [0, 0], 64) gives `{plane, size, x_range, y_range, value,
            /// p_right}`, row-major from the low ends of the ranges. Training is not touched.
            #[wasm_bindgen(js_name = stateMap)]
            pub fn state_map(&mut self, spec: JsValue) -> JsResult<JsValue> {
                let (run, tape) = self.run_and_tape();
                state_map_object(run, tape, &spec)
            }
        }
    };
}

run_methods!(Trainer);
run_methods!(Session);

/// The scalar metrics' names in a fixed order (the CLI's CSV columns).
#[wasm_bindgen(js_name = metricNames)]
pub fn metric_names() -> JsValue {
    strings(Metrics::NAMES)
}

/// Every scalar metric, in the order of `metricNames()`: `{name, unit,
/// chart, kept, doc}`, where `chart` names the page's chart that draws it
/// (null for none) and `kept` says whether a checkpoint keeps it.
#[wasm_bindgen(js_name = metricFields)]
pub fn metric_fields() -> JsValue {
    from_json(&metrics::fields_json())
}

/// The columns of `trainer.pageTrace()`.
#[wasm_bindgen(js_name = traceColumns)]
pub fn trace_columns() -> JsValue {
    strings(page_trace_columns())
}

/// What a `Session`'s frames hold: `{metrics, episodes, trace, bounds}`, the
/// names of the metric charts' columns after x, of the episode charts'
/// columns after x and of a trace row's columns, and `{series, scatter,
/// trace}`, the most points a series shows (besides its open bucket's two),
/// scatter rows and trace rows a frame holds.
#[wasm_bindgen(js_name = frameLayout)]
pub fn frame_layout() -> JsValue {
    let Bounds { series, scatter, trace } = PAGE_BOUNDS;
    let bounds = Object::new();
    for (key, n) in [("series", series), ("scatter", scatter), ("trace", trace)] {
        set(&bounds, key, &JsValue::from(n as f64));
    }
    let obj = Object::new();
    set(&obj, "metrics", &strings(CHART_COLUMNS));
    set(&obj, "episodes", &strings(EPISODE_COLUMNS));
    set(&obj, "trace", &strings(page_trace_columns()));
    set(&obj, "bounds", &bounds.into());
    obj.into()
}

/// CartPole-v1's time limit: an episode ends after at most this many steps.
#[wasm_bindgen(js_name = maxEpisodeSteps)]
pub fn max_episode_steps() -> u32 {
    MAX_EPISODE_STEPS
}

/// Every config field: `{name, type, default, min?, max?, choices?, doc,
/// moot_when?}` (see `config::fields_json`).
#[wasm_bindgen(js_name = configFields)]
pub fn config_fields() -> JsValue {
    from_json(&config::fields_json())
}

/// The full config of a preset ("fast", "seed", "sb3").
#[wasm_bindgen(js_name = presetConfig)]
pub fn preset_config(name: JsValue) -> JsResult<JsValue> {
    let name = name.as_string().ok_or_else(|| {
        err(format!("preset: expected one of {}, got {}", config::preset_names().join(", "), describe(&name)))
    })?;
    Ok(from_json(&Config::preset(&name).map_err(js_error)?.to_json_value()))
}

/// Every preset, in the page's order: `{name, title, summary, lesson, config}`,
/// where `lesson` is null or the failure mode it shows or cures:
/// `{symptom, cause, remedy, failure_preset, remedy_preset}`.
#[wasm_bindgen(js_name = presetNotes)]
pub fn preset_notes() -> JsResult<JsValue> {
    let mut notes = config::presets_json().map_err(js_error)?;
    crate::claims::fill_json(&mut notes);
    Ok(from_json(&notes))
}

/// Every preset name, in the page's order.
#[wasm_bindgen(js_name = presetNames)]
pub fn preset_names() -> JsValue {
    from_json(&Value::from(config::preset_names().to_vec()))
}

/// The version of the presets' values, raised whenever a preset's values
/// change: a run link that names only what differs from its preset replays
/// exactly only at the version it was made with, 1.
#[wasm_bindgen(js_name = presetsVersion)]
pub fn presets_version() -> u32 {
    config::PRESETS_VERSION
}

/// The solve test the benchmarks apply to a run's finished episodes:
/// `{window, reward}`, solved once the mean of the last `window` episodes
/// reaches `reward` (the page's seed summary applies the same test).
#[wasm_bindgen(js_name = solveTest)]
pub fn solve_test() -> JsValue {
    from_json(&serde_json::json!({ "window": crate::bench::SOLVE_WINDOW, "reward": crate::bench::SOLVE_REWARD }))
}

/// The full, normalised config for `obj`, or an Error naming the field.
#[wasm_bindgen(js_name = validateConfig)]
pub fn validate_config(obj: JsValue) -> JsResult<JsValue> {
    Ok(from_json(&Config::from_json_value(&to_json(&obj, "config")?).map_err(js_error)?.to_json_value()))
}

/// The full config of the companion `new Session(config, workers)` trains
/// beside a run of `config`: the same settings as A3C with `workers`
/// workers, or as plain A2C when `config` is itself A3C. The page asks for
/// it rather than deciding it, so the rule is written once. An Error names
/// `workers`, or the field of `config` or of the companion that is wrong
/// (some settings, such as several critic steps per update, have no A3C form).
#[wasm_bindgen(js_name = companionConfig)]
pub fn companion_config(config: JsValue, workers: JsValue) -> JsResult<JsValue> {
    let cfg = Config::from_json_value(&to_json(&config, "config")?).map_err(js_error)?;
    let workers = workers_of(&workers)
        .ok_or_else(|| err(format!("workers: expected {}, got {}", companion_workers(), describe(&workers))))?;
    Ok(from_json(&session::companion_settings(&cfg, workers).map_err(js_error)?.to_json_value()))
}

/// `{config, errors}` for a form: `config` is what validateConfig returns,
/// or null; `errors` is `{field: message}` with every wrong field at once,
/// a rule that ties fields together under the field it is about, and `""`
/// for an error about no single field. Never throws.
#[wasm_bindgen(js_name = checkConfig)]
pub fn check_config(obj: JsValue) -> JsValue {
    let checked = match settings_json(&obj, "config") {
        Ok(given) => check::check_config(&given),
        Err((field, e)) => Checked { config: None, errors: vec![(field, e.0)] },
    };
    let errors = Object::new();
    for (field, message) in &checked.errors {
        define(&errors, field, &JsValue::from_str(message));
    }
    let obj = Object::new();
    set(&obj, "config", &checked.config.map_or(JsValue::NULL, |c| from_json(&c.to_json_value())));
    set(&obj, "errors", &errors.into());
    obj.into()
}

/// A fresh random seed from the system's random source, below 2^53.
#[wasm_bindgen(js_name = randomSeed)]
pub fn random_seed() -> JsResult<f64> {
    Ok((rng::random_seed().map_err(js_error)? & MAX_SAFE_INTEGER) as f64)
}

/// A panic should never happen; if one does, say where before the trap.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&JsValue::from_str(&format!("a2c-playground panicked: {info}")));
    }));
}
