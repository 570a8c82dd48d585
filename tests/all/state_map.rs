//! The maps of V(s) and π(right | s): the grid's layout and ranges, and a bad spec named by its field.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::state_map::{state_map, MapSpec, Plane};
use a2c_playground::autodiff::Tape;
use a2c_playground::nn::{ActorCritic, Activation, Architecture, NetworkShape};
use serde_json::json;

fn net() -> ActorCritic {
    let shape = NetworkShape { architecture: Architecture::Separate, hidden_dim: 16, shared_dim: 16, separate_dim: 8, activation: Activation::Tanh };
    ActorCritic::new(shape, 5).unwrap()
}

#[test]
fn each_cell_is_the_forward_pass_of_its_state() {
    let net = net();
    let spec = MapSpec::from_json(&json!({"plane": "x", "fixed": [0.1, -0.5], "size": 5})).unwrap();
    let map = state_map(&net, &mut Tape::new(), &spec).unwrap();
    assert_eq!((map.value.len(), map.p_right.len()), (25, 25));
    assert_eq!(Plane::X.x_range(), [-2.4, 2.4]);
    // Row 3 (ẋ = −2 + 4·3/4 = 1), column 1 (x = −2.4 + 4.8/4 = −1.2).
    let (probs, values) = net.forward(&mut Tape::new(), &[-1.2, 1.0, 0.1, -0.5]).unwrap();
    assert_eq!((map.value[3 * 5 + 1], map.p_right[3 * 5 + 1]), (values[0], probs[1]));
    let theta = state_map(&net, &mut Tape::new(), &MapSpec::default()).unwrap();
    assert_eq!(theta.value.len(), 64 * 64);
    let bound = 12.0_f64.to_radians();
    assert!((Plane::Theta.x_range()[1] - bound).abs() < 1e-15);
    let (_, corner) = net.forward(&mut Tape::new(), &[0.0, 0.0, bound as f32, 2.0]).unwrap();
    assert_eq!(theta.value[64 * 64 - 1], corner[0]);
}

#[test]
fn a_bad_spec_names_its_field() {
    for (spec, field) in [
        (json!({"plane": "y"}), "plane"),
        (json!({"fixed": [1]}), "fixed"),
        (json!({"fixed": [1, "a"]}), "fixed"),
        (json!({"fixed": [1, 1e300]}), "fixed"),
        (json!({"size": 1}), "size"),
        (json!({"size": 129}), "size"),
        (json!({"size": 2.5}), "size"),
        (json!({"sizes": 3}), "sizes"),
        (json!("theta"), "spec"),
    ] {
        let err = MapSpec::from_json(&spec).unwrap_err().to_string();
        assert!(err.starts_with(field) || err.contains(&format!("\"{field}\"")), "{spec}: {err}");
    }
    assert_eq!(MapSpec::from_json(&json!({})).unwrap(), MapSpec::default());
}
