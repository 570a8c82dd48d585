//! A checkpoint resumes a run bit for bit; a bad one is refused by name.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::metrics::Metrics;
use a2c_playground::a2c::trainer::Trainer;

fn updates(t: &mut Trainer, n: usize) -> Vec<Metrics> {
    (0..n).map(|_| t.update().unwrap().deterministic_part()).collect()
}

fn resumes_exactly(json: &str) {
    let mut t = Trainer::new(Config::from_json_str(json).unwrap()).unwrap();
    updates(&mut t, 60);
    let checkpoint = t.checkpoint_json();
    let went_on = updates(&mut t, 40);
    let mut resumed = Trainer::from_checkpoint_json(&checkpoint).unwrap();
    assert_eq!(resumed.metrics().updates, 60);
    assert_eq!(updates(&mut resumed, 40), went_on, "{json}");
    assert_eq!(resumed.network().weights_json(), t.network().weights_json());
    assert_eq!(resumed.episode_rewards(), t.episode_rewards());
    assert_eq!(resumed.take_episodes(), t.take_episodes());
}

#[test]
fn a_checkpoint_resumes_bit_for_bit() {
    resumes_exactly(r#"{"preset": "sb3", "seed": 9}"#);
    resumes_exactly(r#"{"architecture": "hybrid", "shared_dim": 16, "separate_dim": 8, "seed": 1}"#);
    resumes_exactly(r#"{"preset": "sb3", "target_tau": 0.1, "a3c_workers": 2, "n_envs": 3}"#);
}

#[test]
fn bad_checkpoints_are_refused() {
    let t = Trainer::new(Config::from_json_str(r#"{"preset": "sb3"}"#).unwrap()).unwrap();
    let good: serde_json::Value = serde_json::from_str(&t.checkpoint_json()).unwrap();
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = good.clone();
        f(&mut v);
        v.to_string()
    };
    let state = good["state"].as_str().unwrap().to_string();
    let cases = [
        ("{".to_string(), "not valid JSON"),
        (edit(&|v| v["format"] = "weights".into()), "\"format\""),
        (edit(&|v| v["version"] = 7.into()), "\"version\" must be 3"),
        (edit(&|v| v["config"]["n_envs"] = 4.into()), "another config"),
        (edit(&|v| v["config"]["gamma"] = 2.into()), "checkpoint: config: gamma"),
        (edit(&|v| v["state"] = state[..state.len() - 8].into()), "checkpoint"),
        (edit(&|v| v["state"] = "@@@@".into()), "base64"),
        (edit(&|v| v["global_step"] = 5.into()), "global_step"),
    ];
    for (text, want) in cases {
        let err = Trainer::from_checkpoint_json(&text).err().expect(want).to_string();
        assert!(err.contains(want), "expected «{want}» in «{err}»");
    }
}

#[test]
fn base64_round_trips() {
    use a2c_playground::snapshot::{base64_decode, base64_encode};
    for len in 0..20 {
        let bytes: Vec<u8> = (0..len).map(|i| (i * 37 + 11) as u8).collect();
        assert_eq!(base64_decode(&base64_encode(&bytes)).unwrap(), bytes);
    }
    assert_eq!(base64_encode(b"Man"), "TWFu");
    assert_eq!(base64_encode(b"Ma"), "TWE=");
    assert!(base64_decode("TW=u").is_none());
    assert!(base64_decode("TWF").is_none());
}
