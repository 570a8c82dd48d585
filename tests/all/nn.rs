//! The tutorial's networks: names, shapes, init, forward, weights JSON, and the
//! native = wasm fingerprint.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::autodiff::{Matrix, Tape};
use a2c_playground::categorical;
use a2c_playground::nn::{Activation, ActorCritic, Architecture, NetworkShape, Role};
use a2c_playground::rng::Rng;

fn shape(architecture: Architecture, activation: Activation) -> NetworkShape {
    NetworkShape { architecture, hidden_dim: 256, shared_dim: 128, separate_dim: 64, activation }
}

fn names_and_shapes(net: &ActorCritic) -> Vec<(String, (usize, usize))> {
    net.params.ids().map(|id| (net.params.name(id).to_string(), net.params.value(id).shape())).collect()
}

#[test]
fn parameter_names_and_shapes_are_pytorchs() {
    let shared = ActorCritic::new(shape(Architecture::Shared, Activation::Relu), 0).unwrap();
    let want: Vec<(String, (usize, usize))> = [
        ("shared.0.weight", (256, 4)),
        ("shared.0.bias", (256, 1)),
        ("shared.2.weight", (256, 256)),
        ("shared.2.bias", (256, 1)),
        ("actor_head.weight", (2, 256)),
        ("actor_head.bias", (2, 1)),
        ("critic_head.weight", (1, 256)),
        ("critic_head.bias", (1, 1)),
    ]
    .iter()
    .map(|(n, s)| (n.to_string(), *s))
    .collect();
    assert_eq!(names_and_shapes(&shared), want);

    let separate = ActorCritic::new(shape(Architecture::Separate, Activation::Relu), 0).unwrap();
    let names: Vec<String> = names_and_shapes(&separate).into_iter().map(|(n, _)| n).collect();
    let want: Vec<String> = ["actor.0", "actor.2", "actor.4", "critic.0", "critic.2", "critic.4"]
        .iter()
        .flat_map(|l| [format!("{l}.weight"), format!("{l}.bias")])
        .collect();
    assert_eq!(names, want);
    assert_eq!(separate.params.value(separate.params.find("actor.4.weight").unwrap()).shape(), (2, 256));
    assert_eq!(separate.params.value(separate.params.find("critic.4.weight").unwrap()).shape(), (1, 256));

    let hybrid = ActorCritic::new(shape(Architecture::Hybrid, Activation::Relu), 0).unwrap();
    let got = names_and_shapes(&hybrid);
    let weights: Vec<(String, (usize, usize))> = got.into_iter().filter(|(n, _)| n.ends_with("weight")).collect();
    let want: Vec<(String, (usize, usize))> = [
        ("shared_encoder.0.weight", (128, 4)),
        ("actor_layers.0.weight", (64, 128)),
        ("actor_layers.2.weight", (2, 64)),
        ("critic_layers.0.weight", (64, 128)),
        ("critic_layers.2.weight", (1, 64)),
    ]
    .iter()
    .map(|(n, s)| (n.to_string(), *s))
    .collect();
    assert_eq!(weights, want);
    assert_eq!(hybrid.role(hybrid.params.find("shared_encoder.0.bias").unwrap()), Role::Shared);
    assert_eq!(hybrid.role(hybrid.params.find("critic_layers.2.weight").unwrap()), Role::Critic);
}

/// W·Wᵀ (wide) or Wᵀ·W (tall) equals gain²·I.
fn assert_orthogonal(w: &Matrix, gain: f32) {
    let gram = if w.nrows() < w.ncols() { w * w.transpose() } else { w.transpose() * w };
    for r in 0..gram.nrows() {
        for c in 0..gram.ncols() {
            let want = if r == c { gain * gain } else { 0.0 };
            assert!((gram[(r, c)] - want).abs() < 1e-4 * gain * gain.max(1.0) + 1e-6, "gram[{r},{c}] = {}", gram[(r, c)]);
        }
    }
}

#[test]
fn init_is_orthogonal_with_the_tutorials_gains_and_zero_biases() {
    let net = ActorCritic::new(shape(Architecture::Shared, Activation::Relu), 3).unwrap();
    let get = |n: &str| net.params.value(net.params.find(n).unwrap()).clone();
    assert_orthogonal(&get("shared.0.weight"), std::f32::consts::SQRT_2);
    assert_orthogonal(&get("shared.2.weight"), std::f32::consts::SQRT_2);
    assert_orthogonal(&get("actor_head.weight"), 0.01);
    assert_orthogonal(&get("critic_head.weight"), 1.0);
    for id in net.params.ids().filter(|&id| net.params.name(id).ends_with("bias")) {
        assert!(net.params.value(id).iter().all(|&b| b == 0.0));
    }
    // Seeds matter: another seed, other weights; the same seed, the same bits.
    let again = ActorCritic::new(shape(Architecture::Shared, Activation::Relu), 3).unwrap();
    let other = ActorCritic::new(shape(Architecture::Shared, Activation::Relu), 4).unwrap();
    assert_eq!(again.weights_json(), net.weights_json());
    assert_ne!(other.weights_json(), net.weights_json());
}

#[test]
fn forward_gives_probabilities_and_values() {
    for arch in [Architecture::Shared, Architecture::Separate, Architecture::Hybrid] {
        for act in [Activation::Relu, Activation::Tanh] {
            let net = ActorCritic::new(shape(arch, act), 1).unwrap();
            let mut tape = Tape::new();
            let obs = [0.01, -0.02, 0.03, 0.5, 1.0, 2.0, -0.1, 0.0];
            let (probs, values) = net.forward(&mut tape, &obs).unwrap();
            assert_eq!((probs.len(), values.len()), (4, 2));
            for p in probs.chunks(2) {
                assert!((p[0] + p[1] - 1.0).abs() < 1e-6);
                // The actor head starts tiny (gain 0.01): π is close to uniform.
                assert!((p[0] - 0.5).abs() < 0.05, "{arch:?} {act:?}: {p:?}");
            }
            // The same network answers the same, on a reused tape.
            assert_eq!(net.forward(&mut tape, &obs).unwrap(), (probs, values));
        }
    }
}

#[test]
fn forward_rejects_bad_observations() {
    let net = ActorCritic::new(shape(Architecture::Shared, Activation::Relu), 1).unwrap();
    let mut tape = Tape::new();
    let err = net.forward(&mut tape, &[0.0; 5]).unwrap_err().to_string();
    assert!(err.contains("obs") && err.contains("N×4"), "{err}");
    assert!(net.forward(&mut tape, &[]).is_err());
    let err = net.forward(&mut tape, &[0.0, f32::NAN, 0.0, 0.0]).unwrap_err().to_string();
    assert!(err.contains("obs[1]"), "{err}");
}

#[test]
fn categorical_stays_finite_for_large_logits() {
    let mut logp = [0.0f32; 2];
    a2c_playground::autodiff::log_softmax_column(&[500.0, -500.0], &mut logp);
    assert_eq!(logp, [0.0, -1000.0]);
    let mut rng = Rng::new(0, 0);
    assert!((0..100).all(|_| categorical::sample(&logp, &mut rng) == 0));
    // Uniform: sampling hits both actions about equally.
    let uniform = [-std::f32::consts::LN_2; 2];
    let ones: usize = (0..10_000).map(|_| categorical::sample(&uniform, &mut rng)).sum();
    assert!((4_800..5_200).contains(&ones), "{ones}");
}

#[test]
fn weights_round_trip_exactly() {
    for arch in [Architecture::Shared, Architecture::Separate, Architecture::Hybrid] {
        let a = ActorCritic::new(shape(arch, Activation::Tanh), 11).unwrap();
        let mut b = ActorCritic::new(shape(arch, Activation::Tanh), 12).unwrap();
        b.load_weights_json(&a.weights_json()).unwrap();
        for id in a.params.ids() {
            let (x, y) = (a.params.value(id), b.params.value(id));
            assert!(x.iter().zip(y.iter()).all(|(p, q)| p.to_bits() == q.to_bits()));
        }
        let mut tape = Tape::new();
        let obs = [0.1, 0.2, -0.3, 0.4];
        assert_eq!(a.forward(&mut tape, &obs).unwrap(), b.forward(&mut tape, &obs).unwrap());
    }
}

#[test]
fn weights_layout_is_a_row_major_state_dict() {
    let net = ActorCritic::new(shape(Architecture::Hybrid, Activation::Relu), 5).unwrap();
    let json: serde_json::Value = serde_json::from_str(&net.weights_json()).unwrap();
    let w = &json["actor_layers.2.weight"];
    assert_eq!(w["shape"], serde_json::json!([2, 64]));
    let m = net.params.value(net.params.find("actor_layers.2.weight").unwrap());
    // data[r·64 + c] = W[r, c]
    assert_eq!(w["data"][64 + 3].as_f64().unwrap() as f32, m[(1, 3)]);
    assert_eq!(json["critic_layers.2.bias"]["shape"], serde_json::json!([1]));
}

#[test]
fn bad_weights_are_rejected_and_change_nothing() {
    let mut net = ActorCritic::new(shape(Architecture::Shared, Activation::Relu), 1).unwrap();
    let before = net.weights_json();
    let good: serde_json::Value = serde_json::from_str(&before).unwrap();
    let edit = |f: &dyn Fn(&mut serde_json::Map<String, serde_json::Value>)| {
        let mut v = good.clone();
        f(v.as_object_mut().unwrap());
        v.to_string()
    };
    let cases = [
        ("not json".to_string(), "not valid JSON"),
        ("[1, 2]".to_string(), "JSON object"),
        (edit(&|m| { m.remove("critic_head.bias"); }), "missing parameter \"critic_head.bias\""),
        (edit(&|m| { m.insert("actor.0.weight".into(), serde_json::json!({})); }), "unknown parameter \"actor.0.weight\""),
        (edit(&|m| { m["actor_head.weight"]["shape"] = serde_json::json!([256, 2]); }), "\"actor_head.weight\".shape must be [2, 256]"),
        (edit(&|m| { m["actor_head.bias"]["data"] = serde_json::json!([0.0]); }), "\"actor_head.bias\".data has 1 numbers"),
        (edit(&|m| { m["actor_head.bias"]["data"] = serde_json::json!([0.0, "x"]); }), "\"actor_head.bias\".data[1] must be a finite number"),
        // A value too large for f32 becomes infinite: rejected too.
        (edit(&|m| { m["actor_head.bias"]["data"] = serde_json::json!([0.0, 1e300]); }), "data[1] must be a finite number"),
    ];
    for (json, want) in cases {
        let err = net.load_weights_json(&json).unwrap_err().to_string();
        assert!(err.contains(want), "expected «{want}» in «{err}»");
        assert_eq!(net.weights_json(), before, "a rejected load changed the weights");
    }
}

#[test]
fn zero_widths_are_rejected() {
    let mut s = shape(Architecture::Hybrid, Activation::Relu);
    s.shared_dim = 0;
    let err = ActorCritic::new(s, 0).unwrap_err().to_string();
    assert!(err.contains("shared_dim"), "{err}");
}
