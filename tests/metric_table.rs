//! Every metric comes from one declaration row: the names, numbers, JSON,
//! checkpoint and chart list agree with it.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::metrics::{fields_json, Metrics, METRIC_FIELDS};
use a2c_playground::a2c::trainer::Trainer;

const V3_CHECKPOINT: &str = include_str!("fixtures/checkpoint_v3.json");
/// The metrics of the update after `V3_CHECKPOINT`, as the build that wrote it computed them.
const V3_NEXT_UPDATE: &str = include_str!("fixtures/checkpoint_v3_next_update.json");

fn config(json: &str) -> Config {
    Config::from_json_str(json).unwrap()
}

#[test]
fn names_numbers_json_and_fields_follow_the_table() {
    let names: Vec<&str> = METRIC_FIELDS.iter().map(|f| f.name).collect();
    assert_eq!(Metrics::NAMES.to_vec(), names);
    let mut t = Trainer::new(config(r#"{"preset": "sb3", "diagnostics_every": 1}"#)).unwrap();
    let m = t.update().unwrap().clone();
    assert_eq!(m.numbers().len(), names.len());
    let json = m.to_json();
    for (name, n) in names.iter().zip(m.numbers()) {
        let v = &json[*name];
        assert_eq!(v.as_f64().unwrap_or(f64::NAN).to_bits(), n.to_f64().to_bits(), "{name}");
    }
    let fields = fields_json();
    let listed: Vec<&str> = fields.as_array().unwrap().iter().map(|f| f["name"].as_str().unwrap()).collect();
    assert_eq!(listed, names);
}

#[test]
fn a_version_3_checkpoint_resumes_as_its_build_would_have() {
    let mut t = Trainer::from_checkpoint_json(V3_CHECKPOINT).unwrap();
    let got = t.update().unwrap().deterministic_part().to_json();
    let want: serde_json::Value = serde_json::from_str(V3_NEXT_UPDATE).unwrap();
    assert_eq!(got, want);
    // Saved again, it is the current version and resumes the same.
    let again = Trainer::from_checkpoint_json(&t.checkpoint_json()).unwrap();
    assert_eq!(again.metrics().deterministic_part(), Metrics { pg_variance: None, ..t.metrics().deterministic_part() });
}
