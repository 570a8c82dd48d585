//! The validated config: defaults, presets, overrides and every kind of error.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::{
    fields, fields_json, preset_names, Config, Named, NetworkConfig, OptimizerKind, MAX_BATCH,
};
use a2c_playground::nn::{Activation, Architecture};
use serde_json::{json, Value};

/// Every preset, as the error for a bad `preset` lists them.
fn all_presets() -> String {
    let quoted: Vec<String> = preset_names().iter().map(|n| format!("\"{n}\"")).collect();
    quoted.join(", ")
}

fn parse(value: Value) -> Config {
    Config::from_json_value(&value).unwrap_or_else(|e| panic!("{value} should parse: {e}"))
}

fn error(value: Value) -> String {
    match Config::from_json_value(&value) {
        Ok(config) => panic!("{value} should be rejected, parsed as {config:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn defaults_are_the_tutorials() {
    let c = Config::default();
    assert_eq!((c.n_envs, c.n_steps), (8, 5));
    assert_eq!((c.gamma, c.gae_lambda), (0.99, 0.95));
    assert_eq!(
        (c.value_coef, c.entropy_coef, c.max_grad_norm),
        (0.5, 0.01, 0.5)
    );
    assert_eq!(
        (c.lr, c.optimizer, c.adam_eps),
        (3e-4, OptimizerKind::Adam, 1e-8)
    );
    assert_eq!((c.rmsprop_alpha, c.rmsprop_eps), (0.99, 1e-5));
    assert!(c.normalize_advantage);
    assert!(c.bootstrap_truncated);
    let n = &c.network;
    assert_eq!(
        (n.architecture, n.hidden_dim, n.activation),
        (Architecture::Shared, 256, Activation::Relu)
    );
    assert_eq!((n.shared_dim, n.separate_dim, n.seed), (128, 64, 42));
    assert_eq!(parse(json!({})), c);
    assert_eq!(parse(json!({"preset": "seed"})), c);
    assert_eq!(Config::preset("seed").unwrap(), c);
    c.validate().unwrap();
}

#[test]
fn sb3_preset_is_the_zoo_settings() {
    let c = parse(json!({"preset": "sb3"}));
    let n = &c.network;
    assert_eq!(
        (n.architecture, n.hidden_dim, n.activation),
        (Architecture::Separate, 64, Activation::Tanh)
    );
    assert_eq!(
        (c.optimizer, c.lr, c.rmsprop_alpha, c.rmsprop_eps),
        (OptimizerKind::RmsProp, 7e-4, 0.99, 1e-5)
    );
    assert_eq!(
        (c.n_envs, c.n_steps, c.gamma, c.gae_lambda),
        (8, 5, 0.99, 1.0)
    );
    assert_eq!(
        (c.value_coef, c.entropy_coef, c.max_grad_norm),
        (0.5, 0.0, 0.5)
    );
    assert!(!c.normalize_advantage);
    assert!(c.bootstrap_truncated);
}

#[test]
fn every_preset_is_valid_and_listed() {
    let names = preset_names();
    assert_eq!(names[0], "fast", "the menu opens on the preset that learns fastest");
    for (i, name) in names.iter().enumerate() {
        assert!(!names[..i].contains(name), "{name} is listed twice");
    }
    for name in names {
        let c = Config::preset(name).unwrap();
        c.validate().unwrap();
        assert_eq!(parse(json!({"preset": name})), c);
    }
}

#[test]
fn keys_override_the_preset() {
    let c = parse(json!({"preset": "sb3", "lr": 0.001, "architecture": "hybrid", "seed": 7}));
    assert_eq!(c.lr, 0.001);
    assert_eq!(c.network.architecture, Architecture::Hybrid);
    assert_eq!(c.network.seed, 7);
    assert_eq!(
        c.optimizer,
        OptimizerKind::RmsProp,
        "keys not given keep the preset's value"
    );
    assert_eq!(c.network.hidden_dim, 64);
    // Without a preset the keys override the tutorial's defaults.
    let c = parse(json!({"optimizer": "rmsprop", "normalize_advantage": false}));
    assert_eq!(
        (c.optimizer, c.normalize_advantage, c.lr),
        (OptimizerKind::RmsProp, false, 3e-4)
    );
}

#[test]
fn integers_may_be_written_as_integral_floats() {
    let c = parse(json!({"n_envs": 4.0, "seed": 9007199254740991.0_f64}));
    assert_eq!((c.n_envs, c.network.seed), (4, (1 << 53) - 1));
    let c = parse(json!({"lr": 1}));
    assert_eq!(c.lr, 1.0);
}

#[test]
fn unknown_keys_suggest_the_nearest() {
    assert_eq!(
        error(json!({"gae_lamda": 0.9})),
        r#"unknown config key "gae_lamda"; did you mean "gae_lambda"?"#
    );
    assert!(error(json!({"nEnvs": 4})).ends_with(r#"did you mean "n_envs"?"#));
    assert!(error(json!({"max-grad-norm": 4})).ends_with(r#"did you mean "max_grad_norm"?"#));
    assert!(error(json!({"lambda": 1})).ends_with(r#"did you mean "gae_lambda"?"#));
    assert!(error(json!({"presett": "sb3"})).ends_with(r#"did you mean "preset"?"#));
    let far = error(json!({"banana": 1}));
    assert!(
        far.starts_with(r#"unknown config key "banana"; valid keys: n_envs, n_steps"#),
        "{far}"
    );
}

#[test]
fn a_huge_unknown_key_is_named_without_a_table_of_its_length() {
    // A suggestion compared the key with every valid name in a table of
    // len × name-length cells: 4 million characters took gigabytes and
    // seconds (in wasm, a trap). Names this far off are not compared at all.
    let key = "x".repeat(4_000_000);
    let err = error(Value::Object([(key.clone(), json!(1))].into_iter().collect()));
    assert!(err.starts_with(r#"unknown config key "xxxx"#) && err.contains("; valid keys: n_envs"), "{}", &err[..40]);
    assert!(err.contains(&key));
}

#[test]
fn bad_values_name_the_field_the_range_and_the_value() {
    let cases = [
        (
            json!({"n_envs": 0}),
            "n_envs must be an integer from 1 to 256, got 0",
        ),
        (
            json!({"n_envs": 2.5}),
            "n_envs must be an integer from 1 to 256, got 2.5",
        ),
        (
            json!({"n_steps": "5"}),
            r#"n_steps must be an integer from 1 to 2048, got "5""#,
        ),
        (
            json!({"hidden_dim": -1}),
            "hidden_dim must be an integer from 1 to 1024, got -1",
        ),
        (
            json!({"seed": 9007199254740992_u64}),
            "seed must be an integer from 0 to 9007199254740991, got 9007199254740992",
        ),
        (
            json!({"gamma": 1.5}),
            "gamma must be a number in [0, 1], got 1.5",
        ),
        (json!({"lr": 0}), "lr must be a number in (0, 1], got 0"),
        (
            json!({"adam_eps": 1e-50}),
            "adam_eps must be a number in (0, 1], got 1e-50",
        ),
        (
            json!({"entropy_coef": -0.1}),
            "entropy_coef must be a number >= 0 that fits in f32, got -0.1",
        ),
        (
            json!({"max_grad_norm": 0}),
            "max_grad_norm must be a number > 0 that fits in f32, got 0",
        ),
        (
            json!({"max_grad_norm": 1e300}),
            "max_grad_norm must be a number > 0 that fits in f32, got 1e+300",
        ),
        (
            json!({"value_coef": null}),
            "value_coef must be a number >= 0 that fits in f32, got null",
        ),
        (
            json!({"normalize_advantage": 1}),
            "normalize_advantage must be true or false, got 1",
        ),
        (
            json!({"optimizer": "sgd"}),
            r#"optimizer must be one of "adam", "rmsprop", got "sgd""#,
        ),
        (
            json!({"architecture": "shard"}),
            r#"architecture must be one of "shared", "separate", "hybrid", got "shard"; did you mean "shared"?"#,
        ),
        (
            json!({"activation": true}),
            r#"activation must be one of "relu", "tanh", got true"#,
        ),
        (
            json!({"preset": "sb2"}),
            &format!(r#"preset must be one of {}, got "sb2"; did you mean "sb3"?"#, all_presets()),
        ),
        (
            json!({"preset": 3}),
            &format!(r#"preset must be one of {}, got 3"#, all_presets()),
        ),
    ];
    for (value, message) in cases {
        assert_eq!(error(value), message);
    }
    assert!(error(json!([1, 2])).starts_with("config must be an object"));
    let batch = error(json!({"n_envs": 256, "n_steps": 2048}));
    assert!(
        batch.contains("n_envs × n_steps") && batch.contains(&MAX_BATCH.to_string()),
        "{batch}"
    );
    assert!(Config::from_json_str("{\"lr\": ")
        .unwrap_err()
        .to_string()
        .starts_with("config is not valid JSON"));
}

#[test]
fn a_config_built_in_rust_is_validated_too() {
    let c = Config {
        gamma: 2.0,
        ..Config::default()
    };
    assert_eq!(
        c.validate().unwrap_err().to_string(),
        "gamma must be a number in [0, 1], got 2.0"
    );
    let n = NetworkConfig {
        hidden_dim: 0,
        ..NetworkConfig::default()
    };
    assert!(n
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("hidden_dim must be"));
}

#[test]
fn json_round_trips() {
    let mut configs: Vec<Config> = preset_names()
        .iter()
        .map(|p| Config::preset(p).unwrap())
        .collect();
    configs.push(parse(json!({
        "n_envs": 3, "n_steps": 17, "gamma": 0.97, "gae_lambda": 0.5, "value_coef": 0.25,
        "entropy_coef": 0.003, "max_grad_norm": 1e30, "lr": 1.5e-3, "optimizer": "rmsprop",
        "adam_eps": 1e-7, "rmsprop_alpha": 0.9, "rmsprop_eps": 1e-6, "normalize_advantage": false,
        "bootstrap_truncated": false, "architecture": "hybrid", "hidden_dim": 32, "shared_dim": 48,
        "separate_dim": 16, "activation": "tanh", "seed": 123456789,
    })));
    for c in configs {
        let value = c.to_json_value();
        assert_eq!(Config::from_json_value(&value).unwrap(), c);
        assert_eq!(Config::from_json_str(&value.to_string()).unwrap(), c);
    }
}

#[test]
fn the_table_describes_exactly_the_serialised_keys() {
    let mut table: Vec<&str> = fields().iter().map(|f| f.name).collect();
    let serialised = Config::default().to_json_value();
    let mut keys: Vec<&str> = serialised
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    table.sort_unstable();
    keys.sort_unstable();
    assert_eq!(table, keys);
    let network: Vec<&str> = fields()
        .iter()
        .filter(|f| f.network)
        .map(|f| f.name)
        .collect();
    let mut net_keys: Vec<String> = NetworkConfig::default()
        .to_json_value()
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    net_keys.sort_unstable();
    let mut network_sorted = network.clone();
    network_sorted.sort_unstable();
    assert_eq!(network_sorted, net_keys);
    assert!(fields()
        .iter()
        .all(|f| !f.doc.is_empty() && !f.doc.contains('\n')));
}

#[test]
fn fields_json_gives_the_page_everything() {
    let table = fields_json();
    let entries = table.as_array().unwrap();
    assert_eq!(entries.len(), fields().len());
    let defaults = Config::default().to_json_value();
    for entry in entries {
        let name = entry["name"].as_str().unwrap();
        assert_eq!(entry["default"], defaults[name], "{name}");
        assert!(
            entry["doc"].is_string() && entry["accepts"].is_string(),
            "{name}"
        );
        assert!(entry["network"].is_boolean(), "{name}");
    }
    let n_envs = &entries[0];
    assert_eq!(
        (
            &n_envs["name"],
            &n_envs["type"],
            &n_envs["min"],
            &n_envs["max"]
        ),
        (&json!("n_envs"), &json!("integer"), &json!(1), &json!(256))
    );
    let optimizer = entries.iter().find(|e| e["name"] == "optimizer").unwrap();
    assert_eq!(optimizer["choices"], json!(["adam", "rmsprop"]));
    let lr = entries.iter().find(|e| e["name"] == "lr").unwrap();
    assert_eq!(
        (&lr["type"], &lr["min_exclusive"]),
        (&json!("number"), &json!(true))
    );
    // The whole-episode modes make the rollout's settings moot, and only them.
    let moot: Vec<_> = entries.iter().filter(|e| e.get("moot_when").is_some()).map(|e| &e["name"]).collect();
    assert_eq!(moot, [&json!("n_steps"), &json!("gae_lambda")]);
    let when = &entries.iter().find(|e| e["name"] == "n_steps").unwrap()["moot_when"];
    assert_eq!((&when["key"], &when["values"]), (&json!("advantage"), &json!(["mc", "mc_baseline"])));
}

#[test]
fn names_round_trip() {
    fn check<T: Named + std::fmt::Debug>() {
        assert_eq!(T::VARIANTS.len(), T::NAMES.len());
        for (&v, &name) in T::VARIANTS.iter().zip(T::NAMES) {
            assert_eq!(v.name(), name);
            assert_eq!(T::from_name(name), Some(v));
        }
        assert_eq!(T::from_name("nope"), None);
    }
    check::<OptimizerKind>();
    check::<Architecture>();
    check::<Activation>();
}

#[test]
fn network_config_accepts_only_network_keys() {
    let n = NetworkConfig::from_json_value(&json!({})).unwrap();
    assert_eq!(n, NetworkConfig::default());
    assert_eq!(n, Config::default().network);
    let n = NetworkConfig::from_json_str(
        r#"{"architecture": "separate", "hidden_dim": 64, "activation": "tanh", "seed": 3}"#,
    )
    .unwrap();
    assert_eq!(
        (n.architecture, n.hidden_dim, n.activation, n.seed),
        (Architecture::Separate, 64, Activation::Tanh, 3)
    );
    let shape = n.shape();
    assert_eq!(
        (shape.architecture, shape.hidden_dim, shape.shared_dim),
        (Architecture::Separate, 64, 128)
    );
    assert_eq!(
        NetworkConfig::from_json_value(&n.to_json_value()).unwrap(),
        n
    );
    assert_eq!(
        parse(json!({"preset": "sb3"})).network,
        NetworkConfig::from_json_value(
            &json!({"architecture": "separate", "hidden_dim": 64, "activation": "tanh"})
        )
        .unwrap()
    );

    let err = |v: Value| NetworkConfig::from_json_value(&v).unwrap_err().to_string();
    assert_eq!(
        err(json!({"n_envs": 4})),
        r#"config key "n_envs" belongs to the trainer; a network accepts only architecture, hidden_dim, shared_dim, separate_dim, activation, seed"#
    );
    assert!(
        err(json!({"preset": "sb3"})).starts_with(r#"config key "preset" belongs to the trainer"#)
    );
    assert_eq!(
        err(json!({"hiden_dim": 4})),
        r#"unknown network config key "hiden_dim"; did you mean "hidden_dim"?"#
    );
    assert_eq!(
        err(json!({"shared_dim": 0})),
        "shared_dim must be an integer from 1 to 1024, got 0"
    );
    assert!(err(json!("shared")).starts_with("network config must be an object"));
}
