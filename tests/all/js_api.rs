//! The JS API as JS sees it: return shapes, and every bad input thrown as a
//! JS `Error` naming the argument. Runs under `wasm-pack test --node` only.
#![cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::frame::{CHART_COLUMNS, EPISODE_COLUMNS, PAGE_BOUNDS};
use a2c_playground::wasm::{
    check_config, companion_config, config_fields, frame_layout, max_episode_steps, metric_names, preset_config, preset_names, preset_notes,
    random_seed, trace_columns, validate_config, CartPole, Network, Session, Trainer,
};
use js_sys::{Array, Float32Array, Float64Array, Object, Reflect};
use wasm_bindgen::{JsCast, JsValue};

fn obj(json: &str) -> JsValue {
    js_sys::JSON::parse(json).unwrap()
}

fn get(v: &JsValue, key: &str) -> JsValue {
    Reflect::get(v, &JsValue::from_str(key)).unwrap()
}

/// The thrown value is a JS Error whose message contains `want`.
fn assert_js_error<T>(r: Result<T, JsValue>, want: &str) {
    let e = r.err().unwrap_or_else(|| panic!("expected an Error containing «{want}»"));
    let e: js_sys::Error = e.dyn_into().expect("a JS Error object");
    let msg = String::from(e.message());
    assert!(msg.contains(want), "expected «{want}» in «{msg}»");
}

#[test]
fn cartpole_api() {
    let mut env = CartPole::new(JsValue::from(3)).unwrap();
    assert_js_error(env.step(JsValue::from(0)), "reset");
    let obs = env.reset();
    assert_eq!(obs.length(), 4);
    let step = env.step(JsValue::from(1)).unwrap();
    assert_eq!(get(&step, "obs").dyn_into::<Float32Array>().unwrap().length(), 4);
    assert_eq!(get(&step, "reward").as_f64(), Some(1.0));
    assert_eq!(get(&step, "terminated").as_bool(), Some(false));
    assert_eq!(get(&step, "truncated").as_bool(), Some(false));
    assert_eq!(env.state().length(), 4);
    assert_js_error(env.step(JsValue::from(2)), "action");
    assert_js_error(env.step(JsValue::from_str("left")), "action");
    // setState: a Float64Array or an array; a new episode from exactly that state.
    env.set_state(Float64Array::from(&[0.1, 0.0, -0.05, 0.0][..]).into()).unwrap();
    assert_eq!(env.state().to_vec(), vec![0.1, 0.0, -0.05, 0.0]);
    env.set_state(obj("[0, 0, 0, 0]")).unwrap();
    assert_js_error(env.set_state(obj("[0, 0, 0]")), "state");
    assert_js_error(env.set_state(obj("[0, 0, \"x\", 0]")), "state[2]");
    assert_js_error(env.set_state(JsValue::from(5)), "state");
    for bad in [JsValue::from(-1), JsValue::from(1.5), JsValue::from_str("7"), JsValue::UNDEFINED] {
        assert_js_error(CartPole::new(bad), "seed");
    }
}

#[test]
fn network_api() {
    let mut net = Network::new(obj(r#"{"architecture": "hybrid", "seed": 1}"#)).unwrap();
    let out = net.forward(Float32Array::from(&[0.0f32; 8][..]).into()).unwrap();
    assert_eq!(get(&out, "probs").dyn_into::<Float32Array>().unwrap().length(), 4);
    assert_eq!(get(&out, "values").dyn_into::<Float32Array>().unwrap().length(), 2);
    assert!(net.forward(obj("[0.1, 0.2, 0.3, 0.4]")).is_ok());
    assert_js_error(net.forward(Float32Array::from(&[0.0f32; 5][..]).into()), "obs");
    assert_js_error(net.forward(JsValue::from_str("obs")), "obs");
    let weights = net.weights();
    assert!(weights.contains("shared_encoder.0.weight"));
    assert_js_error(net.load_weights(JsValue::from_str("{}")), "missing parameter");
    assert_js_error(net.load_weights(JsValue::from(3)), "weights");
    net.load_weights(JsValue::from_str(&weights)).unwrap();
    assert_js_error(Network::new(obj(r#"{"architecture": "deep"}"#)), "architecture");
    assert_js_error(Network::new(obj(r#"{"lr": 0.1}"#)), "lr");
    assert_js_error(Network::new(obj("[1]")), "config");
}

#[test]
fn trainer_api() {
    let mut t = Trainer::new(obj(r#"{"preset": "sb3", "seed": 2}"#)).unwrap();
    let m = t.update().unwrap();
    for key in ["policy_loss", "value_loss", "entropy", "grad_norm", "total_loss", "global_step", "updates", "episodes", "mean_reward", "mean_length", "fps"] {
        assert!(Reflect::has(&m, &JsValue::from_str(key)).unwrap(), "metrics lack {key}");
    }
    assert_eq!(get(&m, "updates").as_f64(), Some(1.0));
    let m = t.train(JsValue::from(2000)).unwrap();
    assert!(get(&m, "global_step").as_f64().unwrap() >= 2040.0);
    assert_eq!(t.episode_rewards().length() as f64, get(&m, "episodes").as_f64().unwrap());
    assert_eq!(t.env0_trace().length(), 5 * 8);
    let eps = t.take_episodes();
    let lengths: Vec<u32> = get(&eps, "lengths").dyn_into::<js_sys::Uint32Array>().unwrap().to_vec();
    let values = get(&eps, "values").dyn_into::<Float32Array>().unwrap();
    assert_eq!(values.length(), lengths.iter().sum::<u32>());
    assert_eq!(get(&t.config(), "architecture").as_string().as_deref(), Some("separate"));
    assert_eq!(t.env_state(JsValue::from(0)).unwrap().length(), 4);
    assert_js_error(t.env_state(JsValue::from(8)), "env index");
    assert_js_error(t.train(JsValue::from(-5)), "env_steps");
    assert_js_error(t.train(JsValue::from_str("many")), "env_steps");
    assert_js_error(t.update_from_batch(JsValue::from(1)), "batch");
    let batch = obj(r#"{"obs": [0,0,0,0, 0.1,0,0,0], "actions": [0, 1], "advantages": [1, -1], "returns": [1, 2]}"#);
    assert!(t.update_from_batch(batch).is_ok());
    // Any typed array, and observations as rows, work too.
    let typed = Object::new();
    Reflect::set(&typed, &"obs".into(), &obj("[[0,0,0,0], [0.1,0,0,0]]")).unwrap();
    Reflect::set(&typed, &"actions".into(), &js_sys::Int32Array::from(&[0, 1][..])).unwrap();
    Reflect::set(&typed, &"advantages".into(), &js_sys::Uint8Array::from(&[1u8, 0][..])).unwrap();
    Reflect::set(&typed, &"returns".into(), &obj("[1, 2]")).unwrap();
    assert!(t.update_from_batch(typed.into()).is_ok());
    let bad = obj(r#"{"obs": [0,0,0,0], "actions": [3], "advantages": [1], "returns": [1]}"#);
    assert_js_error(t.update_from_batch(bad), "actions[0]");
    let no_returns = obj(r#"{"obs": [0,0,0,0], "actions": [1], "advantages": [1]}"#);
    assert_js_error(t.update_from_batch(no_returns), "returns");
    assert!(t.forward(obj("[0, 0, 0, 0]")).is_ok());
    let mut resumed = Trainer::from_checkpoint(JsValue::from_str(&t.checkpoint())).unwrap();
    let (a, b) = (t.update().unwrap(), resumed.update().unwrap());
    assert_eq!(get(&a, "total_loss").as_f64(), get(&b, "total_loss").as_f64());
    assert_js_error(Trainer::from_checkpoint(JsValue::from_str("{}")), "checkpoint");
    assert_js_error(Trainer::from_checkpoint(JsValue::from(1)), "checkpoint");
    t.reset().unwrap();
    assert_eq!(get(&t.metrics(), "updates").as_f64(), Some(0.0));
}

#[test]
fn config_errors_reach_js_with_the_field_named() {
    assert_js_error(Trainer::new(obj(r#"{"gae_lamda": 0.9}"#)), "did you mean \"gae_lambda\"");
    assert_js_error(Trainer::new(obj(r#"{"gamma": 1.5}"#)), "gamma");
    assert_js_error(Trainer::new(obj(r#"{"preset": "slow"}"#)), "preset");
    assert_js_error(Trainer::new(obj(r#"{"n_envs": 2.5}"#)), "n_envs");
    assert_js_error(Trainer::new(JsValue::from_str("fast")), "config");
    // undefined means every default.
    assert!(Trainer::new(JsValue::UNDEFINED).is_ok());
    assert_js_error(validate_config(obj(r#"{"optimizer": "sgd"}"#)), "optimizer");
    let full = validate_config(obj(r#"{"preset": "sb3", "lr": 0.001}"#)).unwrap();
    assert_eq!(get(&full, "lr").as_f64(), Some(0.001));
    assert_eq!(get(&full, "optimizer").as_string().as_deref(), Some("rmsprop"));
    assert_js_error(preset_config(JsValue::from_str("nope")), "preset");
    assert_eq!(get(&preset_config(JsValue::from_str("seed")).unwrap(), "hidden_dim").as_f64(), Some(256.0));
}

/// An object `{key: value}` for a value JSON text cannot hold.
fn with(key: &str, value: &JsValue) -> JsValue {
    let o = Object::new();
    Reflect::set(&o, &key.into(), value).unwrap();
    o.into()
}

#[test]
fn config_values_json_cannot_hold_are_refused_under_their_key() {
    // JSON.stringify made NaN and ±∞ null (so `actor_lr: NaN` was taken as
    // "off") and left functions and symbols out (so the default was used).
    for (key, value) in [
        ("actor_lr", JsValue::from(f64::NAN)),
        ("lr", JsValue::from(f64::INFINITY)),
        ("entropy_coef_final", JsValue::from(f64::NEG_INFINITY)),
        ("lr", js_sys::Function::new_no_args("return 1").into()),
        ("gamma", js_sys::Symbol::for_("x").into()),
        ("seed", js_sys::BigInt::from(5).into()),
    ] {
        let config = with(key, &value);
        assert_js_error(validate_config(config.clone()), &format!("{key} must be a finite number"));
        assert_js_error(Network::new(with("seed", &value)), "seed must be a finite number");
        let errors = get(&check_config(config), "errors");
        assert!(get(&errors, key).as_string().unwrap().contains(key));
    }
    // undefined is an absent key; an own "__proto__" key is an unknown one.
    let defaults = validate_config(JsValue::UNDEFINED).unwrap();
    let given = validate_config(with("lr", &JsValue::UNDEFINED)).unwrap();
    assert_eq!(js_sys::JSON::stringify(&given).unwrap(), js_sys::JSON::stringify(&defaults).unwrap());
    assert_js_error(validate_config(obj(r#"{"__proto__": 1}"#)), r#"unknown config key "__proto__""#);
    // checkConfig's error for it is a key of its own, not the errors' prototype.
    let errors = get(&check_config(obj(r#"{"__proto__": 1}"#)), "errors");
    let message = Object::get_own_property_descriptor(errors.unchecked_ref::<Object>(), &"__proto__".into());
    assert!(get(&message, "value").as_string().unwrap().contains("unknown config key"));
    // Whole numbers stay whole in messages; nesting is bounded.
    assert_js_error(validate_config(obj(r#"{"n_envs": 300}"#)), "got 300");
    let cyclic = Object::new();
    Reflect::set(&cyclic, &"lr".into(), &cyclic).unwrap();
    assert_js_error(validate_config(cyclic.into()), "nested more than 32 deep");
    // A key with a lone surrogate read as another key, U+FFFD in its place, and the error named that one.
    let lone = js_sys::Function::new_no_args("return {'\\ud83dx': 1}").call0(&JsValue::UNDEFINED).unwrap();
    assert_js_error(validate_config(lone.clone()), r#""\ud83dx": a key must be Unicode text, and this one holds a lone surrogate"#);
    assert_js_error(validate_config(with("lr", &lone)), r#"lr."\ud83dx": a key must be Unicode text"#);
}

#[test]
fn arguments_of_any_type_are_described_in_the_error() {
    // A symbol or a function has no JSON; describing one threw a message of its own.
    let values: [JsValue; 3] = [js_sys::Symbol::for_("x").into(), js_sys::Function::new_no_args("").into(), js_sys::BigInt::from(1).into()];
    for value in values {
        assert_js_error(CartPole::new(value.clone()), "seed: expected an integer");
        let mut env = CartPole::new(JsValue::from(1)).unwrap();
        env.reset();
        assert_js_error(env.step(value.clone()), "action: expected 0");
        assert_js_error(Trainer::from_checkpoint(value), "checkpoint: expected a JSON string");
    }
    assert_js_error(CartPole::new(JsValue::from(f64::NAN)), "got NaN");
}

#[test]
fn presets_and_their_notes() {
    let names: Vec<String> = preset_names().dyn_into::<Array>().unwrap().iter().map(|n| n.as_string().unwrap()).collect();
    let notes: Array = preset_notes().unwrap().dyn_into().unwrap();
    assert_eq!(notes.length() as usize, names.len());
    for (note, name) in notes.iter().zip(&names) {
        assert_eq!(get(&note, "name").as_string().as_ref(), Some(name));
        assert!(get(&note, "title").as_string().is_some_and(|t| !t.is_empty()));
        // Each preset's config is what presetConfig gives and what a Trainer accepts.
        let config = get(&note, "config");
        let same = preset_config(JsValue::from_str(name)).unwrap();
        assert_eq!(js_sys::JSON::stringify(&config).unwrap(), js_sys::JSON::stringify(&same).unwrap());
    }
    assert!(names.iter().any(|n| n == "fast") && names.iter().any(|n| n == "entropy-collapse-fixed"));
}

#[test]
fn config_fields_and_random_seeds() {
    let fields: Array = config_fields().dyn_into().unwrap();
    let names: Vec<String> = fields.iter().map(|f| get(&f, "name").as_string().unwrap()).collect();
    for key in ["n_envs", "n_steps", "gamma", "gae_lambda", "value_coef", "entropy_coef", "max_grad_norm", "lr", "optimizer", "seed"] {
        assert!(names.iter().any(|n| n == key), "configFields lacks {key}");
    }
    for f in fields.iter() {
        assert!(get(&f, "doc").as_string().is_some_and(|d| !d.is_empty()));
        assert!(Object::keys(f.unchecked_ref::<Object>()).length() >= 3);
    }
    let (a, b) = (random_seed().unwrap(), random_seed().unwrap());
    assert!(a != b && a.fract() == 0.0 && a < 9_007_199_254_740_992.0);
}

fn names(v: JsValue) -> Vec<String> {
    v.dyn_into::<Array>().unwrap().iter().map(|n| n.as_string().unwrap()).collect()
}

#[test]
fn metrics_as_a_fixed_order_array() {
    let scalars = names(metric_names());
    assert_eq!(scalars[..3], ["global_step", "updates", "episodes"]);
    // Two critic steps, so the last value step's layer norms are there too.
    let mut t = Trainer::new(obj(r#"{"preset": "sb3", "seed": 2, "critic_updates": 2}"#)).unwrap();
    let all = names(t.metric_names());
    assert_eq!(all[..scalars.len()], scalars[..]);
    let (own, value) = all[scalars.len()..].split_at((all.len() - scalars.len()) / 2);
    assert!(!own.is_empty() && own.iter().all(|n| n.starts_with("layer_grad_norms.")));
    assert!(own.iter().zip(value).all(|(o, v)| *v == format!("value_{o}")), "{value:?}");
    let m = t.update().unwrap();
    let row = t.metrics_array().to_vec();
    assert_eq!(row.len(), all.len());
    for (name, x) in all.iter().zip(row) {
        let want = match name.split_once('.') {
            Some((key, layer)) => get(&get(&m, key), layer),
            None => get(&m, name),
        };
        match want.as_f64() {
            Some(w) => assert_eq!(x, w, "{name}"),
            None => assert!(want.is_null() && x.is_nan(), "{name}"),
        }
    }
    assert_eq!(max_episode_steps(), 500);
    // updateArray() is update() answered as metricsArray(): a twin trainer
    // gives the same numbers, all but fps (the machine's speed).
    let mut twin = Trainer::new(obj(r#"{"preset": "sb3", "seed": 2, "critic_updates": 2}"#)).unwrap();
    let fps = all.iter().position(|n| n == "fps").unwrap();
    for update in 1..=3 {
        if update > 1 {
            t.update().unwrap();
        }
        let (want, got) = (t.metrics_array().to_vec(), twin.update_array().unwrap().to_vec());
        assert_eq!(got.len(), want.len());
        for (k, (g, w)) in got.iter().zip(&want).enumerate().filter(|(k, _)| *k != fps) {
            assert!(g == w || (g.is_nan() && w.is_nan()), "update {update}, {}: {g} vs {w}", all[k]);
        }
        let bits = |v: Vec<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(got), bits(twin.metrics_array().to_vec()), "updateArray() is the metricsArray() after it");
    }
}

#[test]
fn page_trace_and_finished_episodes() {
    let columns = names(trace_columns());
    assert_eq!(columns, ["x", "x_dot", "theta", "theta_dot", "p_left", "p_right", "value", "flag", "episode", "ret"]);
    let mut t = Trainer::new(obj(r#"{"preset": "sb3", "n_envs": 1, "n_steps": 32, "seed": 2}"#)).unwrap();
    let (mut rewards, mut next) = (Vec::new(), 1.0);
    for _ in 0..20 {
        let m = t.update().unwrap();
        let trace = t.page_trace().to_vec();
        assert_eq!(trace.len(), 32 * columns.len());
        assert_eq!(trace.chunks(10).map(|r| r[..8].to_vec()).collect::<Vec<_>>(), t.env0_trace().to_vec().chunks(8).map(<[f32]>::to_vec).collect::<Vec<_>>());
        let f = t.take_finished();
        assert_eq!(get(&f, "first_episode").as_f64(), Some(next));
        assert_eq!(get(&f, "global_step").as_f64(), get(&m, "global_step").as_f64());
        let r = get(&f, "rewards").dyn_into::<Float64Array>().unwrap().to_vec();
        let mean100 = get(&f, "mean100").dyn_into::<Float64Array>().unwrap().to_vec();
        let scatter = get(&f, "scatter").dyn_into::<Float32Array>().unwrap();
        assert_eq!(mean100.len(), r.len());
        assert_eq!(scatter.length() % 4, 0);
        if let Some(&last) = mean100.last() {
            assert_eq!(Some(last), get(&m, "mean_reward").as_f64());
        }
        next += r.len() as f64;
        rewards.extend(r);
    }
    let all: Vec<f64> = t.episode_rewards().to_vec().into_iter().map(f64::from).collect();
    assert_eq!(rewards, all);
    // takeEpisodes has its own queue: takeFinished took nothing from it.
    let lengths = get(&t.take_episodes(), "lengths").dyn_into::<js_sys::Uint32Array>().unwrap();
    assert_eq!(lengths.length() as usize, all.len().min(64));
}

#[test]
fn metrics_csv_has_a_line_per_update() {
    let mut t = Trainer::new(obj(r#"{"preset": "sb3", "seed": 2}"#)).unwrap();
    t.update().unwrap();
    t.train(JsValue::from(200)).unwrap();
    let csv = t.metrics_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], names(t.metric_names()).join(","));
    assert_eq!(lines.len() as f64 - 1.0, get(&t.metrics(), "updates").as_f64().unwrap());
    t.reset().unwrap();
    assert_eq!(t.metrics_csv().lines().count(), 1);
}

#[test]
fn check_config_never_throws() {
    let errors_of = |v: JsValue| {
        let checked = check_config(v);
        let errors = get(&checked, "errors");
        let keys: Vec<String> = Object::keys(errors.unchecked_ref::<Object>()).iter().map(|k| k.as_string().unwrap()).collect();
        assert_eq!(get(&checked, "config").is_null(), !keys.is_empty());
        (keys, errors, get(&checked, "config"))
    };
    let (keys, errors, _) = errors_of(obj(r#"{"gamma": 2, "lr": -1, "preset": "sb3", "hidden_dim": 64}"#));
    assert_eq!(keys, ["gamma", "lr"]);
    assert!(get(&errors, "lr").as_string().unwrap().contains("lr must be"));
    let (keys, _, _) = errors_of(obj(r#"{"n_envs": 256, "n_steps": 100}"#));
    assert_eq!(keys, ["n_envs"]);
    for bad in [JsValue::from_str("fast"), JsValue::from(3), obj("[1, 2]"), js_sys::BigInt::from(5).into()] {
        assert_eq!(errors_of(bad).0, [""]);
    }
    let cyclic = Object::new();
    Reflect::set(&cyclic, &"self".into(), &cyclic).unwrap();
    // The error goes under the key whose value contains the object itself.
    assert_eq!(errors_of(cyclic.into()).0, ["self"]);
    let (keys, _, config) = errors_of(JsValue::UNDEFINED);
    assert!(keys.is_empty());
    assert_eq!(js_sys::JSON::stringify(&config).unwrap(), js_sys::JSON::stringify(&validate_config(JsValue::UNDEFINED).unwrap()).unwrap());
}

#[test]
fn whole_episodes_through_the_js_api() {
    let mut t = Trainer::new(obj(r#"{"preset": "reinforce-baseline", "hidden_dim": 8, "seed": 2}"#)).unwrap();
    assert!(t.last_update().is_null());
    let m = t.update().unwrap();
    assert!(get(&m, "pg_variance").as_f64().is_some_and(|v| v > 0.0), "measured on the first update");
    let u = t.last_update();
    assert!(get(&u, "n_steps").is_null());
    let lengths: Vec<u32> = get(&u, "episode_lengths").dyn_into::<js_sys::Uint32Array>().unwrap().to_vec();
    assert_eq!(lengths.len(), 8);
    let total: u32 = lengths.iter().sum();
    assert_eq!(get(&u, "returns").dyn_into::<Float32Array>().unwrap().length(), total);
    assert_eq!(get(&m, "global_step").as_f64(), Some(total as f64));
    let mut gae = Trainer::new(obj(r#"{"preset": "sb3", "hidden_dim": 8}"#)).unwrap();
    gae.update().unwrap();
    assert!(get(&gae.last_update(), "episode_lengths").is_null());
    assert_eq!(get(&gae.last_update(), "n_steps").as_f64(), Some(5.0));
    assert_js_error(Trainer::new(obj(r#"{"advantage": "mc", "n_envs": 33}"#)), "n_envs must be at most 32");
    assert_js_error(Trainer::new(obj(r#"{"advantage": "mc_basline"}"#)), r#"did you mean "mc_baseline"?"#);
}

#[test]
fn a_session_hands_over_one_frame_of_typed_arrays() {
    let layout = frame_layout();
    assert_eq!(names(get(&layout, "metrics")), CHART_COLUMNS);
    assert_eq!(names(get(&layout, "episodes")), EPISODE_COLUMNS);
    assert_eq!(names(get(&layout, "trace")), names(trace_columns()));
    assert_eq!(get(&get(&layout, "bounds"), "series").as_f64(), Some(PAGE_BOUNDS.series as f64));
    let mut s = Session::new(obj(r#"{"preset": "fast", "seed": 4}"#), JsValue::from(2)).unwrap();
    let run = s.described();
    assert_eq!(get(&get(&run, "compare"), "config").dyn_into::<Object>().map(|c| get(&c, "a3c_workers").as_f64()).unwrap(), Some(2.0));
    let metric_names = names(get(&run, "names"));
    assert!(s.frame().is_null(), "nothing before an update");
    let clock = js_sys::Function::new_no_args("return performance.now()");
    s.restart_speed(clock.call0(&JsValue::UNDEFINED).unwrap()).unwrap();
    let steps = s.advance(JsValue::from(3), JsValue::from(1e9), clock.clone().into()).unwrap();
    assert_eq!(steps, 3.0 * s.env0_steps_per_update());
    let frame = s.frame();
    let series = |key: &str| get(&frame, key).dyn_into::<Array>().unwrap().iter().map(|c| c.dyn_into::<Float64Array>().unwrap().to_vec()).collect::<Vec<_>>();
    let metrics = series("metrics");
    assert_eq!(metrics.len(), 1 + CHART_COLUMNS.len());
    assert!(metrics.iter().all(|c| c.len() == 3));
    let latest = get(&frame, "latest").dyn_into::<Float64Array>().unwrap().to_vec();
    assert_eq!(latest.len(), metric_names.len());
    assert_eq!(metrics[0][2], latest[0], "x is global_step");
    let compare_latest = get(&frame, "compareLatest").dyn_into::<Float64Array>().unwrap().to_vec();
    assert_eq!(compare_latest[0], latest[0], "the companion caught up");
    assert!(get(&frame, "trace").dyn_into::<Float32Array>().unwrap().length() > 0);
    assert!(get(&frame, "sps").as_f64().is_some());
    for key in ["episodes", "compare", "scatter"] {
        assert!(get(&frame, key).is_null() || get(&frame, key).is_object(), "{key}");
    }
    s.step().unwrap();
    assert!(get(&s.frame(), "sps").as_f64().unwrap().is_nan(), "a single step is untimed");
    let trained = s.train(JsValue::from(2000), JsValue::from(1e9), clock.clone().into()).unwrap();
    assert_eq!(get(&trained, "latest").dyn_into::<Float64Array>().unwrap().length() as usize, metric_names.len());
    assert!(get(&trained, "steps").dyn_into::<Float64Array>().is_ok() && get(&trained, "rewards").dyn_into::<Float64Array>().is_ok());
    // The run's own methods, as Trainer's.
    assert!(s.forward(Float32Array::from(&[0.0f32; 4][..]).into()).is_ok());
    assert!(s.metrics_csv().lines().count() > 1);
    let resumed = Session::from_checkpoint(JsValue::from_str(&s.checkpoint())).unwrap();
    assert!(resumed.described().is_object());
    assert!(resumed.load_note().is_null() && get(&resumed.described(), "loadNote").is_null(), "restored whole: no note");
    // What a checkpoint of an older version could not restore is said on both.
    let v1 = include_str!("../fixtures/checkpoint_v1.json");
    let (old, old_trainer) = (Session::from_checkpoint(JsValue::from_str(v1)).unwrap(), Trainer::from_checkpoint(JsValue::from_str(v1)).unwrap());
    let note = old_trainer.load_note().as_string().expect("a note");
    assert!(note.starts_with("This run was saved by an older version (checkpoint version 1)"), "{note}");
    // The session's says too that a file from before runs kept their charts has none.
    let charts = "The file holds no charts (a trainer's checkpoint, or a run saved before runs kept them): they start from here.";
    assert_eq!(old.load_note().as_string(), Some(format!("{note} {charts}")));
    assert_eq!(get(&old.described(), "loadNote").as_string(), Some(format!("{note} {charts}")));
    let v4 = include_str!("../fixtures/checkpoint_v4.json");
    assert_eq!(Session::from_checkpoint(JsValue::from_str(v4)).unwrap().load_note().as_string().as_deref(), Some(charts));
    assert!(Trainer::from_checkpoint(JsValue::from_str(v4)).unwrap().load_note().is_null());
    // Bad input is named.
    assert_js_error(Session::new(obj(r#"{"preset": "fast"}"#), JsValue::from(0)), "compare");
    assert_js_error(Session::new(obj(r#"{"preset": "fast", "critic_updates": 2}"#), JsValue::from(2)), "critic_updates");
    assert_js_error(s.advance(JsValue::from_str("3"), JsValue::from(10), clock.clone().into()), "due");
    assert_js_error(s.advance(JsValue::from(3), JsValue::from(-1), clock.clone().into()), "budget_ms");
    assert_js_error(s.advance(JsValue::from(3), JsValue::from(10), JsValue::from(5)), "now");
    let broken = js_sys::Function::new_no_args("return 'soon'");
    assert_js_error(s.advance(JsValue::from(3), JsValue::from(10), broken.into()), "now");
    assert_js_error(s.train(JsValue::from(0.5), JsValue::from(10), clock.into()), "env_steps: expected a whole number of env steps from 1");
    assert_js_error(s.restart_speed(JsValue::from_str("now")), "now_ms");
    assert_js_error(s.add_trace(JsValue::from(1)), "rows");
}

fn json_text(v: &JsValue) -> String {
    js_sys::JSON::stringify(v).unwrap().as_string().unwrap()
}

#[test]
fn the_companion_config_is_the_one_a_session_trains() {
    // A2C's companion is A3C with the workers asked for, and nothing else differs.
    let a2c = obj(r#"{"preset": "fast", "seed": 3}"#);
    let a3c = companion_config(a2c.clone(), JsValue::from(3)).unwrap();
    assert_eq!(json_text(&a3c), json_text(&validate_config(obj(r#"{"preset": "fast", "seed": 3, "a3c_workers": 3}"#)).unwrap()));
    let session = Session::new(a2c, JsValue::from(3)).unwrap();
    assert_eq!(json_text(&get(&get(&session.described(), "compare"), "config")), json_text(&a3c));
    // An A3C run's companion is plain A2C, whatever the workers.
    let back = companion_config(a3c, JsValue::from(5)).unwrap();
    assert_eq!(get(&back, "a3c_workers").as_f64(), Some(0.0));
    assert_eq!(json_text(&back), json_text(&validate_config(obj(r#"{"preset": "fast", "seed": 3}"#)).unwrap()));
    // Bad input is named.
    for bad in [JsValue::from(0), JsValue::from(1.5), JsValue::from_str("4"), JsValue::NULL, JsValue::UNDEFINED] {
        assert_js_error(companion_config(obj(r#"{"preset": "fast"}"#), bad), "workers: expected a whole number of A3C workers from 1 to 64");
    }
    assert_js_error(companion_config(obj("[1]"), JsValue::from(2)), "config");
    assert_js_error(companion_config(obj(r#"{"lr": -1}"#), JsValue::from(2)), "lr");
    assert_js_error(companion_config(obj(r#"{"preset": "fast", "a3c_workers": 1000}"#), JsValue::from(2)), "a3c_workers");
    assert_js_error(companion_config(obj(r#"{"preset": "fast"}"#), JsValue::from(1000)), "workers: expected a whole number of A3C workers from 1 to 64, got 1000");
    // Settings with no A3C form: the validator's words for why.
    assert_js_error(companion_config(obj(r#"{"preset": "fast", "critic_updates": 2}"#), JsValue::from(2)), "critic_updates must be 1 when a3c_workers > 0");
}


#[test]
fn a_sessions_bad_arguments_are_named_and_change_nothing() {
    let cfg = || obj(r#"{"preset": "fast", "seed": 4}"#);
    // A number of workers out of a3c_workers' range was refused as a3c_workers (a key not given), or ignored beside an A3C run.
    for (config, compare) in [(cfg(), 0.0), (cfg(), 65.0), (obj(r#"{"preset": "fast", "a3c_workers": 2}"#), 1000.0)] {
        assert_js_error(Session::new(config, JsValue::from(compare)), &format!("compare: expected null or a whole number of A3C workers from 1 to 64, got {compare}"));
    }
    // A preset's critic_updates, which A3C cannot take, is the companion's problem.
    assert_js_error(Session::new(obj(r#"{"preset": "reinforce-baseline"}"#), JsValue::from(2)), "compare: the companion (A3C with 2 workers) cannot run with these settings: critic_updates must be 1");
    let mut s = Session::new(cfg(), JsValue::from(2)).unwrap();
    let clock = js_sys::Function::new_no_args("return performance.now()");
    // NaN, negative and fractional updates due were run as 0, 0 and 2.
    for due in [f64::NAN, -1.0, 1.5, f64::NEG_INFINITY] {
        assert_js_error(s.advance(JsValue::from(due), JsValue::from(1e9), clock.clone().into()), "due: expected a whole number of updates, at least 0, or Infinity");
    }
    // Rows cut short were added, their last row dropped.
    assert_js_error(s.add_trace(Float32Array::from(&[0.5f32; 7][..]).into()), "rows: expected whole rows of 10 numbers (the trace's columns), got 7 numbers");
    assert!(s.frame().is_null(), "nothing was added");
    assert_js_error(s.restart_speed(JsValue::from(f64::INFINITY)), "now_ms: expected the time in ms as `now` gives it, a finite number, got Infinity");
    // What a clock threw was described as JSON: {}.
    let gone = js_sys::Function::new_no_args("throw new Error('the clock is gone')");
    assert_js_error(s.advance(JsValue::from(1), JsValue::from(1e9), gone.into()), "now: threw Error: the clock is gone");
    assert_eq!(s.advance(JsValue::from(f64::INFINITY), JsValue::from(0), clock.into()).unwrap(), 0.0, "no time, no update");
    assert_eq!(get(&s.described(), "metrics").dyn_into::<Float64Array>().unwrap().get_index(0), 0.0, "no env step taken");
}
