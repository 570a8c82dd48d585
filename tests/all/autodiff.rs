//! One small test per op: a gradient check against central finite differences
//! on random inputs, and an exact case with the derivative in a comment.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::autodiff::{kernels, Graph, Matrix, Params, Tape, Var};
use a2c_playground::rng::Rng;

fn random(rng: &mut Rng, r: usize, c: usize) -> Matrix {
    // Away from zero, so relu's kink is never within a finite-difference step.
    Matrix::from_fn(r, c, |_, _| {
        let v = rng.normal() as f32;
        if v.abs() < 0.1 { v.signum() * 0.1 + v } else { v }
    })
}

/// Checks d(Σ out ⊙ R)/d(inputs) for a random weighting R against central
/// differences, where `build` maps the inputs (registered as parameters) to `out`.
fn check(inputs: &[Matrix], build: impl Fn(&mut Graph, &[Var]) -> Var) {
    let mut rng = Rng::new(7, 0);
    let mut params = Params::new();
    let ids: Vec<_> = inputs.iter().enumerate().map(|(i, m)| params.add(&format!("x{i}"), m.clone())).collect();
    let mut tape = Tape::new();
    let mut weight: Option<Matrix> = None;
    let mut loss_of = |params: &Params, tape: &mut Tape, weight: &mut Option<Matrix>| {
        let mut g = tape.graph(params);
        let xs: Vec<Var> = ids.iter().map(|&id| g.param(id)).collect();
        let out = build(&mut g, &xs);
        let (r, c) = g.value(out).shape();
        let w = weight.get_or_insert_with(|| random(&mut rng, r, c)).clone();
        let wv = g.input(r, c, w.as_slice());
        let prod = g.mul(out, wv);
        let loss = g.sum(prod);
        (loss, g.value(loss)[(0, 0)])
    };
    let (loss, _) = loss_of(&params, &mut tape, &mut weight);
    tape.backward(&mut params, loss);
    let eps = 1e-2f32;
    for &id in &ids {
        let analytic = params.grad(id).clone();
        for k in 0..analytic.len() {
            let orig = params.value(id)[k];
            params.value_mut(id)[k] = orig + eps;
            let (_, up) = loss_of(&params, &mut tape, &mut weight);
            params.value_mut(id)[k] = orig - eps;
            let (_, down) = loss_of(&params, &mut tape, &mut weight);
            params.value_mut(id)[k] = orig;
            let numeric = (up - down) / (2.0 * eps);
            let a = analytic[k];
            assert!(
                (a - numeric).abs() <= 2e-2 * (1.0 + numeric.abs()),
                "{}[{k}]: analytic {a} vs numeric {numeric}",
                params.name(id)
            );
        }
    }
}

/// Runs `build` on the given inputs, backpropagates `out` (a scalar) and
/// returns its value and the gradient of each input.
fn exact(inputs: &[Matrix], build: impl Fn(&mut Graph, &[Var]) -> Var) -> (Matrix, Vec<Matrix>) {
    let mut params = Params::new();
    let ids: Vec<_> = inputs.iter().enumerate().map(|(i, m)| params.add(&format!("x{i}"), m.clone())).collect();
    let mut tape = Tape::new();
    let mut g = tape.graph(&params);
    let xs: Vec<Var> = ids.iter().map(|&id| g.param(id)).collect();
    let out = build(&mut g, &xs);
    let value = g.value(out).clone();
    let loss = if value.len() == 1 { out } else { g.sum(out) };
    tape.backward(&mut params, loss);
    (value, ids.iter().map(|&id| params.grad(id).clone()).collect())
}

fn m(r: usize, c: usize, col_major: &[f32]) -> Matrix {
    Matrix::from_column_slice(r, c, col_major)
}

#[test]
fn matmul_gradients() {
    let mut rng = Rng::new(1, 0);
    // Shapes that exercise the 8×4 register blocks and their remainders.
    for (mm, k, n) in [(3, 2, 5), (9, 7, 6), (16, 4, 8), (2, 17, 3)] {
        check(&[random(&mut rng, mm, k), random(&mut rng, k, n)], |g, x| g.matmul(x[0], x[1]));
    }
}

#[test]
fn matmul_exact() {
    // A = [[1, 2], [3, 4]], B = [[5], [6]]: A·B = [[17], [39]].
    // Σ(A·B): dA[r, s] = B[s], dB[s] = Σ_r A[r, s] = [4, 6].
    let (v, g) = exact(&[m(2, 2, &[1.0, 3.0, 2.0, 4.0]), m(2, 1, &[5.0, 6.0])], |g, x| g.matmul(x[0], x[1]));
    assert_eq!(v.as_slice(), &[17.0, 39.0]);
    assert_eq!(g[0].as_slice(), &[5.0, 5.0, 6.0, 6.0]);
    assert_eq!(g[1].as_slice(), &[4.0, 6.0]);
}

#[test]
fn kernels_match_the_textbook_loop_bit_for_bit() {
    let mut rng = Rng::new(2, 0);
    // With whole vector blocks of every width: (64, 64, 40) transposes A for
    // Aᵀ·G, (100, 90, 40) transposes G and the product instead.
    for (mm, k, n) in [(37, 19, 11), (8, 4, 4), (1, 64, 40), (2, 9, 3), (64, 64, 40), (100, 90, 40)] {
        let a = random(&mut rng, mm, k);
        let b = random(&mut rng, k, n);
        let g = random(&mut rng, mm, n);
        // Σ_p in ascending order from zero, as the triple loop sums.
        let textbook = |f: &dyn Fn(usize) -> f32, len: usize| (0..len).fold(0.0f32, |s, p| s + f(p));
        let mut out = vec![0.0; mm * n];
        kernels::matmul(a.as_slice(), mm, k, b.as_slice(), n, &mut out);
        for (r, c) in (0..mm).flat_map(|r| (0..n).map(move |c| (r, c))) {
            let want = textbook(&|p| a[(r, p)] * b[(p, c)], k);
            assert_eq!(out[c * mm + r].to_bits(), want.to_bits(), "A·B");
        }
        // The gradient forms add into what is there: start from 1.
        let mut da = vec![1.0; mm * k];
        kernels::add_a_bt(g.as_slice(), mm, n, b.as_slice(), k, &mut da);
        for (r, p) in (0..mm).flat_map(|r| (0..k).map(move |p| (r, p))) {
            let want = 1.0 + textbook(&|j| g[(r, j)] * b[(p, j)], n);
            assert_eq!(da[p * mm + r].to_bits(), want.to_bits(), "G·Bᵀ");
        }
        let mut db = vec![1.0; k * n];
        kernels::add_at_b(a.as_slice(), mm, k, g.as_slice(), n, &mut db, &mut Vec::new());
        for (p, j) in (0..k).flat_map(|p| (0..n).map(move |j| (p, j))) {
            let want = 1.0 + textbook(&|r| a[(r, p)] * g[(r, j)], mm);
            assert_eq!(db[j * k + p].to_bits(), want.to_bits(), "Aᵀ·G");
        }
    }
}

#[test]
fn dense_tanh_is_tanh_f32_of_each_sum_bit_for_bit() {
    use a2c_playground::autodiff::Activation;
    use a2c_playground::math::tanh_f32;
    // One column of 70 sums: runs of 16 all small, all large, mixed, one with
    // a NaN, and a remainder of 6; from w = I, x = 0, they are the biases.
    let sums: Vec<f32> = (0..70)
        .map(|i| match i / 16 {
            0 => (i as f32 - 8.0) * 0.06,
            1 => (i as f32 - 24.0) * 1.3 + 0.3f32.copysign(i as f32 - 24.0),
            2 => (i as f32 - 40.0) * 0.1,
            3 if i == 50 => f32::NAN,
            _ => (i as f32 - 60.0) * 0.2,
        })
        .collect();
    let identity = Matrix::identity(70, 70);
    let mut out = vec![0.0; 70];
    kernels::dense(identity.as_slice(), 70, 70, &[0.0; 70], 1, &sums, Activation::Tanh, &mut out);
    for (&got, &z) in out.iter().zip(&sums) {
        assert_eq!(got.to_bits(), tanh_f32(z).to_bits(), "tanh({z})");
    }
}

#[test]
fn add_bias_gradients() {
    let mut rng = Rng::new(3, 0);
    check(&[random(&mut rng, 5, 3), random(&mut rng, 5, 1)], |g, x| g.add_bias(x[0], x[1]));
}

#[test]
fn add_bias_exact() {
    // x = [[1, 2]], b = [10]: x + b = [[11, 12]]; Σ: dx = 1, db = number of columns = 2.
    let (v, g) = exact(&[m(1, 2, &[1.0, 2.0]), m(1, 1, &[10.0])], |g, x| g.add_bias(x[0], x[1]));
    assert_eq!(v.as_slice(), &[11.0, 12.0]);
    assert_eq!(g[0].as_slice(), &[1.0, 1.0]);
    assert_eq!(g[1].as_slice(), &[2.0]);
}

#[test]
fn relu_gradients() {
    let mut rng = Rng::new(4, 0);
    check(&[random(&mut rng, 4, 3)], |g, x| g.relu(x[0]));
}

#[test]
fn relu_exact() {
    // relu(x) = max(x, 0); d/dx = 1 where x > 0, else 0.
    let (v, g) = exact(&[m(1, 3, &[-1.0, 0.0, 2.0])], |g, x| g.relu(x[0]));
    assert_eq!(v.as_slice(), &[0.0, 0.0, 2.0]);
    assert_eq!(g[0].as_slice(), &[0.0, 0.0, 1.0]);
}

#[test]
fn tanh_gradients() {
    let mut rng = Rng::new(5, 0);
    check(&[random(&mut rng, 4, 3)], |g, x| g.tanh(x[0]));
}

#[test]
fn tanh_exact() {
    // tanh(0) = 0 and d/dx tanh = 1 − tanh² = 1 at 0.
    let (v, g) = exact(&[m(1, 1, &[0.0])], |g, x| g.tanh(x[0]));
    assert_eq!(v.as_slice(), &[0.0]);
    assert_eq!(g[0].as_slice(), &[1.0]);
}

#[test]
fn log_softmax_gradients() {
    let mut rng = Rng::new(6, 0);
    check(&[random(&mut rng, 3, 4)], |g, x| g.log_softmax(x[0]));
}

#[test]
fn log_softmax_exact_and_finite_for_large_logits() {
    // Equal logits: log_softmax = −ln 2 each; Σ over both rows is constant in x, so dx = 1 − 2·½ = 0.
    let (v, g) = exact(&[m(2, 1, &[3.0, 3.0])], |g, x| g.log_softmax(x[0]));
    assert_eq!(v.as_slice(), &[-std::f32::consts::LN_2, -std::f32::consts::LN_2]);
    assert_eq!(g[0].as_slice(), &[0.0, 0.0]);
    let (v, _) = exact(&[m(2, 1, &[1000.0, 0.0])], |g, x| g.log_softmax(x[0]));
    assert_eq!(v.as_slice(), &[0.0, -1000.0]);
}

#[test]
fn gather_gradients() {
    let mut rng = Rng::new(8, 0);
    check(&[random(&mut rng, 3, 4)], |g, x| g.gather(x[0], &[0, 2, 1, 2]));
}

#[test]
fn gather_exact() {
    // Picks x[1, 0] and x[0, 1]; the gradient is 1 at exactly those places.
    let (v, g) = exact(&[m(2, 2, &[1.0, 2.0, 3.0, 4.0])], |g, x| g.gather(x[0], &[1, 0]));
    assert_eq!(v.as_slice(), &[2.0, 3.0]);
    assert_eq!(g[0].as_slice(), &[0.0, 1.0, 1.0, 0.0]);
    // Two gathers on one tape each keep their own indices: x[1, 0] − x[0, 0] and x[0, 1] − x[1, 1].
    let (v, g) = exact(&[m(2, 2, &[1.0, 2.0, 3.0, 4.0])], |g, x| {
        let first = g.gather(x[0], &[1, 0]);
        let second = g.gather(x[0], &[0, 1]);
        g.sub(first, second)
    });
    assert_eq!(v.as_slice(), &[1.0, -1.0]);
    assert_eq!(g[0].as_slice(), &[-1.0, 1.0, 1.0, -1.0]);
}

#[test]
fn elementwise_gradients() {
    let mut rng = Rng::new(9, 0);
    let (a, b) = (random(&mut rng, 3, 2), random(&mut rng, 3, 2));
    check(&[a.clone(), b.clone()], |g, x| g.add(x[0], x[1]));
    check(&[a.clone(), b.clone()], |g, x| g.sub(x[0], x[1]));
    check(&[a.clone(), b], |g, x| g.mul(x[0], x[1]));
    check(&[a.clone()], |g, x| g.square(x[0]));
    check(&[a.clone()], |g, x| g.exp(x[0]));
    check(&[a], |g, x| g.scale(x[0], -0.7));
}

#[test]
fn elementwise_exact() {
    // a − b with a = 5, b = 3: d/da = 1, d/db = −1.
    let (v, g) = exact(&[m(1, 1, &[5.0]), m(1, 1, &[3.0])], |g, x| g.sub(x[0], x[1]));
    assert_eq!((v[0], g[0][0], g[1][0]), (2.0, 1.0, -1.0));
    // a·b: d/da = b = 3, d/db = a = 5.
    let (v, g) = exact(&[m(1, 1, &[5.0]), m(1, 1, &[3.0])], |g, x| g.mul(x[0], x[1]));
    assert_eq!((v[0], g[0][0], g[1][0]), (15.0, 3.0, 5.0));
    // x·x, one node as both inputs: the two halves add up to 2x = 10.
    let (v, g) = exact(&[m(1, 1, &[5.0])], |g, x| g.mul(x[0], x[0]));
    assert_eq!((v[0], g[0][0]), (25.0, 10.0));
    // x² at 3: 9, derivative 2x = 6.
    let (v, g) = exact(&[m(1, 1, &[3.0])], |g, x| g.square(x[0]));
    assert_eq!((v[0], g[0][0]), (9.0, 6.0));
    // eˣ at 0: 1, derivative 1.
    let (v, g) = exact(&[m(1, 1, &[0.0])], |g, x| g.exp(x[0]));
    assert_eq!((v[0], g[0][0]), (1.0, 1.0));
    // k·x with k = −2: derivative −2.
    let (v, g) = exact(&[m(1, 1, &[4.0])], |g, x| g.scale(x[0], -2.0));
    assert_eq!((v[0], g[0][0]), (-8.0, -2.0));
}

#[test]
fn reductions() {
    let mut rng = Rng::new(10, 0);
    check(&[random(&mut rng, 3, 4)], |g, x| g.sum(x[0]));
    check(&[random(&mut rng, 3, 4)], |g, x| g.mean(x[0]));
    // mean of [1, 2, 3, 6] = 3; d/dx = 1/4 each. Sum: d/dx = 1 each.
    let (v, g) = exact(&[m(2, 2, &[1.0, 2.0, 3.0, 6.0])], |g, x| g.mean(x[0]));
    assert_eq!((v[0], g[0].as_slice()), (3.0, &[0.25f32; 4][..]));
    let (v, g) = exact(&[m(2, 2, &[1.0, 2.0, 3.0, 6.0])], |g, x| g.sum(x[0]));
    assert_eq!((v[0], g[0].as_slice()), (12.0, &[1.0f32; 4][..]));
}

#[test]
fn a_composed_loss_and_accumulation() {
    // A two-layer net with a policy-style loss: every op on one tape.
    let mut rng = Rng::new(11, 0);
    let inputs = [random(&mut rng, 5, 4), random(&mut rng, 5, 1), random(&mut rng, 2, 5), random(&mut rng, 4, 6)];
    check(&inputs, |g, x| {
        let h = g.matmul(x[0], x[3]);
        let h = g.add_bias(h, x[1]);
        let h = g.tanh(h);
        let logits = g.matmul(x[2], h);
        let logp = g.log_softmax(logits);
        let p = g.exp(logp);
        let plogp = g.mul(p, logp);
        let picked = g.gather(logp, &[0, 1, 1, 0, 1, 0]);
        let a = g.mean(picked);
        let b = g.sum(plogp);
        let b = g.scale(b, 0.1);
        g.add(a, b)
    });
    // Two backward passes without zero_grad add up: gradients accumulate.
    let mut params = Params::new();
    let id = params.add("x", m(1, 1, &[3.0]));
    let mut tape = Tape::new();
    for _ in 0..2 {
        let mut g = tape.graph(&params);
        let x = g.param(id);
        let y = g.square(x);
        tape.backward(&mut params, y);
    }
    assert_eq!(params.grad(id)[0], 12.0);
}

#[test]
fn the_tape_reuses_its_buffers_and_recomputes() {
    let mut params = Params::new();
    let id = params.add("w", m(1, 1, &[2.0]));
    let mut tape = Tape::new();
    for (x, want) in [(3.0f32, 6.0f32), (5.0, 10.0)] {
        let mut g = tape.graph(&params);
        let w = g.param(id);
        let xv = g.input(1, 1, &[x]);
        let y = g.mul(w, xv);
        let y = g.sum(y);
        assert_eq!(g.value(y)[0], want);
        params.zero_grad();
        tape.backward(&mut params, y);
        // d(w·x)/dw = x, fresh on every recording.
        assert_eq!(params.grad(id)[0], x);
    }
}

#[test]
fn a_negligible_gradient_stops_at_a_dense_layer() {
    use kernels::Activation;
    // d(k·Σ (w·x + b))/dw = k·Σ_columns xᵀ, db = k per column: exact in f32 for these k.
    let (w, x, b) = (m(1, 2, &[0.5, -0.25]), m(2, 2, &[1.0, 2.0, 3.0, 4.0]), m(1, 1, &[0.0]));
    let grads = |k: f32| {
        exact(&[w.clone(), x.clone(), b.clone()], |g, v| {
            let y = g.dense(v[0], v[1], v[2], Activation::Identity);
            let s = g.sum(y);
            g.scale(s, k)
        })
        .1
    };
    let at = 2.0f32.powi(-64);
    let kept = grads(at);
    assert_eq!(kept[0].as_slice(), &[4.0 * at, 6.0 * at]);
    assert_eq!(kept[2].as_slice(), &[2.0 * at]);
    // Below 2^-64 the products would head for subnormals: the layer passes nothing on.
    let dropped = grads(at / 2.0);
    for grad in &dropped {
        assert!(grad.as_slice().iter().all(|&d| d == 0.0), "{:?}", grad.as_slice());
    }
}

#[test]
fn given_dense_outputs_record_the_same_values_and_gradients() {
    use a2c_playground::autodiff::Activation;
    let mut rng = Rng::new(5, 0);
    let mut params = Params::new();
    let mut layer = |name: &str, rows, cols| {
        let w = params.add(&format!("{name}.weight"), random(&mut rng, rows, cols));
        (w, params.add(&format!("{name}.bias"), random(&mut rng, rows, 1)))
    };
    let layers = [layer("0", 6, 4), layer("1", 2, 6)];
    let x = random(&mut rng, 4, 5);
    // The net on columns `cols` of x, its loss Σ out², with the dense outputs given or not.
    let run = |tape: &mut Tape, params: &Params, cols: std::ops::Range<usize>, given: &[Matrix]| {
        let mut g = tape.graph_with_dense_outputs(params, given);
        let mut h = g.input(4, cols.len(), &x.as_slice()[cols.start * 4..cols.end * 4]);
        for (i, &(w, b)) in layers.iter().enumerate() {
            let (w, b) = (g.param(w), g.param(b));
            h = g.dense(w, h, b, if i == 0 { Activation::Tanh } else { Activation::Identity });
        }
        let sq = g.square(h);
        g.sum(sq)
    };
    let mut tape = Tape::new();
    // Two batches' outputs side by side are the whole batch's.
    let halves: Vec<Vec<Matrix>> = [0..2, 2..5]
        .into_iter()
        .map(|cols| {
            run(&mut tape, &params, cols, &[]);
            tape.dense_values().cloned().collect()
        })
        .collect();
    let given: Vec<Matrix> = (0..2)
        .map(|j| {
            let (a, b) = (&halves[0][j], &halves[1][j]);
            Matrix::from_iterator(a.nrows(), 5, a.iter().chain(b.iter()).copied())
        })
        .collect();
    let mut results = Vec::new();
    for given in [&[][..], &given] {
        params.zero_grad();
        let loss = run(&mut tape, &params, 0..5, given);
        let value = tape.value(&params, loss).clone();
        tape.backward(&mut params, loss);
        results.push((value, params.ids().map(|id| params.grad(id).clone()).collect::<Vec<_>>()));
    }
    assert_eq!(results[0], results[1]);
    // The given outputs are used, not recomputed: a zero output gives a zero loss.
    let zero_output = [given[0].clone(), Matrix::zeros(2, 5)];
    let loss = run(&mut tape, &params, 0..5, &zero_output);
    assert_eq!(tape.value(&params, loss)[0], 0.0);
}
