//! A checkpoint resumes a run bit for bit; a bad one is refused by name.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::metrics::Metrics;
use a2c_playground::a2c::trainer::Trainer;
use serde_json::Value;

/// A checkpoint of every version ever written, each by a build of its time
/// (version 1: 7209710, 2: 1f2ef65, 3: the one before 9492f71, 4: ef0af43),
/// all but the last after ten or eleven updates of a four-unit network, with
/// the metrics of the next update as that build computed them, and what
/// loading it says starts afresh.
struct Fixture {
    version: u64,
    checkpoint: &'static str,
    next_update: &'static str,
    note: Option<&'static str>,
    /// The metrics of that next update that later builds compute otherwise.
    computed_otherwise: &'static [&'static str],
}

/// The fixture `tests/fixtures/<name>.json` and its `<name>_next_update.json`.
macro_rules! fixture {
    ($version:expr, $name:literal, $note:expr, $computed_otherwise:expr) => {
        Fixture {
            version: $version,
            checkpoint: include_str!(concat!("../fixtures/", $name, ".json")),
            next_update: include_str!(concat!("../fixtures/", $name, "_next_update.json")),
            note: $note,
            computed_otherwise: $computed_otherwise,
        }
    };
}

/// The note of a version-1 or -2 file, which starts the same.
macro_rules! older {
    ($version:literal, $parts:literal) => {
        Some(concat!("This run was saved by an older version (checkpoint version ", $version, "): ", $parts, " afresh."))
    };
}

const FIXTURES: [Fixture; 5] = [
    // critic_updates 2, so that the last update had a value step of its own.
    // Later builds sum its total_loss in the tutorial's order, which moves its last bits.
    fixture!(1, "checkpoint_v1", older!(1, "the clipping record of the last optimiser steps and the last value step's layer norms start"), &["total_loss"]),
    fixture!(2, "checkpoint_v2", older!(2, "the clipping record of the last optimiser steps starts"), &[]),
    // Nothing it lacks did this run have: it never solved, so solved_at is none.
    fixture!(3, "checkpoint_v3", None, &[]),
    fixture!(4, "checkpoint_v4", None, &[]),
    // Trained (sb3, eight units, one env) until it had solved and an episode
    // the time limit cut was waiting to be shown, the finished episodes taken
    // before each update as the page takes them. Its next update's losses are
    // all 0, whatever the order of the sum.
    fixture!(
        1,
        "checkpoint_v1_solved",
        older!(1, "the state the time limit cut the latest episodes in (the scatter shows their returns uncompleted), the clipping record of the last optimiser steps and when the run first solved CartPole (solved_at) start"),
        &[]
    ),
];

/// The weights `Trainer::network().weights_json()` wrote at 7209710, of the
/// version-1 fixture's run at the same update: the format has not changed
/// since the networks were written (7c70b87).
const WEIGHTS: &str = include_str!("../fixtures/weights.json");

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
fn every_checkpoint_version_ever_written_loads_and_says_what_starts_afresh() {
    for f in &FIXTURES {
        let v: Value = serde_json::from_str(f.checkpoint).unwrap();
        assert_eq!(v["version"], f.version);
        let mut t = Trainer::from_checkpoint_json(f.checkpoint).unwrap_or_else(|e| panic!("version {}: {e}", f.version));
        assert_eq!(t.load_note(), f.note, "version {}", f.version);
        let mut again = Trainer::from_checkpoint_json(f.checkpoint).unwrap();
        let next = updates(&mut t, 1).remove(0);
        assert_eq!(updates(&mut again, 1)[0], next, "version {}: the next update is deterministic", f.version);
        let got = next.to_json();
        for (name, n) in got.as_object().unwrap() {
            assert!(!n.is_number() || n.as_f64().unwrap().is_finite(), "version {}: {name} is {n}", f.version);
        }
        // What that build computed of the metrics it had, this one computes too.
        let want: Value = serde_json::from_str(f.next_update).unwrap();
        let want = want.as_object().unwrap();
        let differ: Vec<&str> = want.iter().filter(|(name, w)| &got[name.as_str()] != *w).map(|(name, _)| name.as_str()).collect();
        assert_eq!(differ, f.computed_otherwise, "version {}: {got} after {want:?}", f.version);
        // Saved again, it is the current version, restored whole.
        let resaved = Trainer::from_checkpoint_json(&t.checkpoint_json()).unwrap();
        assert_eq!(resaved.load_note(), None);
        let unkept = Metrics { pg_variance: None, approx_kl: None, ..t.metrics().deterministic_part() };
        assert_eq!(resaved.metrics().deterministic_part(), unkept);
    }
    assert_eq!(Trainer::new(Config::default()).unwrap().load_note(), None, "a fresh run has no note");
}

#[test]
fn a_version_is_refused_unless_it_is_one_written_and_its_state_fits_it() {
    let (v1, v4) = (&FIXTURES[0], &FIXTURES[3]);
    let good: Value = serde_json::from_str(v4.checkpoint).unwrap();
    for version in [Value::from(0), Value::from(5), Value::from("x"), Value::from(-1), Value::from(3.5), Value::Null] {
        let mut v = good.clone();
        v["version"] = version.clone();
        let err = Trainer::from_checkpoint_json(&v.to_string()).err().expect("refused").to_string();
        assert_eq!(err, format!("checkpoint: \"version\" must be one of 1, 2, 3, 4, got {version}"));
    }
    let mut v = good.clone();
    v.as_object_mut().unwrap().remove("version");
    assert!(Trainer::from_checkpoint_json(&v.to_string()).err().unwrap().to_string().ends_with("got null"));
    // A state read as another version's does not fit it.
    for (f, version) in [(v1, 2), (v1, 4), (v4, 3), (v4, 1)] {
        let mut v: Value = serde_json::from_str(f.checkpoint).unwrap();
        v["version"] = version.into();
        let err = Trainer::from_checkpoint_json(&v.to_string()).err().expect("refused").to_string();
        assert!(err.starts_with("checkpoint: "), "version {} read as {version}: {err}", f.version);
    }
}

#[test]
fn weights_of_the_first_build_load() {
    let resumed = Trainer::from_checkpoint_json(FIXTURES[0].checkpoint).unwrap();
    assert_eq!(resumed.network().weights_json(), WEIGHTS, "the weights file and the checkpoint of the same run agree");
    let mut t = Trainer::new(resumed.config().clone()).unwrap();
    t.load_weights_json(WEIGHTS).unwrap();
    assert_eq!(t.network().weights_json(), WEIGHTS);
    assert!(t.update().unwrap().total_loss.is_finite());
    // For another network, the first parameter that does not fit is named.
    let mut other = Trainer::new(Config::from_json_str(r#"{"hidden_dim": 8}"#).unwrap()).unwrap();
    let before = other.network().weights_json();
    let err = other.load_weights_json(WEIGHTS).err().expect("refused").to_string();
    assert!(err.starts_with("weights: \"shared.0.weight\".shape must be [8, 4]"), "{err}");
    assert_eq!(other.network().weights_json(), before, "a refused file changes nothing");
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
