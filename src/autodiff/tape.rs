//! The tape: a recorded list of ops, their values, and one backward pass.
//!
//! Node `i` is `ops[i]`, with its value in `values[i]` and, after a backward
//! pass, its gradient in `grads[i]`; a parameter's value and gradient live in
//! [`Params`] instead. Keeping them in separate vectors lets a backward rule
//! read values while it adds into gradients.
//!
//! A [`Tape`] is meant to be reused: [`Tape::graph`] starts a new recording
//! but keeps every node's buffers, so a network that records the same ops
//! with the same batch size each step allocates nothing after the first.
use super::kernels::{self, Activation};
use super::{Matrix, ParamId, Params};
use crate::math;

/// A node on the tape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Var(usize);

/// The recorded graph: one variant per op, naming its inputs (always earlier nodes).
#[derive(Clone, Copy, Debug)]
enum Op {
    /// A constant (observations, advantages, returns): no gradient.
    Input,
    /// A parameter: its value and gradient live in [`Params`].
    Param(ParamId),
    Matmul(Var, Var),
    AddBias(Var, Var),
    /// `act(w·x + b·1ᵀ)`: a linear layer and its activation as one node.
    Dense { w: Var, x: Var, b: Var, activation: Activation },
    Relu(Var),
    Tanh(Var),
    LogSoftmax(Var),
    /// The row indices start at this offset in [`Tape::indices`], one per column.
    Gather(Var, usize),
    Add(Var, Var),
    Sub(Var, Var),
    Mul(Var, Var),
    Square(Var),
    Exp(Var),
    Scale(Var, f32),
    Sum(Var),
    Mean(Var),
}

impl Op {
    fn inputs(self) -> [Option<Var>; 3] {
        match self {
            Op::Input | Op::Param(_) => [None, None, None],
            Op::Dense { w, x, b, .. } => [Some(w), Some(x), Some(b)],
            Op::Matmul(a, b) | Op::AddBias(a, b) | Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) => {
                [Some(a), Some(b), None]
            }
            Op::Relu(x)
            | Op::Tanh(x)
            | Op::LogSoftmax(x)
            | Op::Gather(x, _)
            | Op::Square(x)
            | Op::Exp(x)
            | Op::Scale(x, _)
            | Op::Sum(x)
            | Op::Mean(x) => [Some(x), None, None],
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Tape {
    /// The ops of the current recording, in the order they were recorded.
    ops: Vec<Op>,
    /// Whether a node depends on a parameter.
    needs_grad: Vec<bool>,
    /// Node values (a parameter's slot is unused); kept past `ops.len()` for reuse.
    values: Vec<Matrix>,
    /// Node gradients, filled by a backward pass for the nodes it visits.
    grads: Vec<Matrix>,
    /// The row indices of every gather, one run after another.
    indices: Vec<usize>,
    /// Which nodes a backward pass visits.
    reach: Vec<bool>,
    /// Room for a transposed matrix in `aᵀ·g`.
    scratch: Vec<f32>,
    /// Room for the gradient before a dense node's activation.
    dz: Vec<f32>,
}

/// A recording in progress: the tape plus read access to the parameters.
pub struct Graph<'a> {
    tape: &'a mut Tape,
    params: &'a Params,
    /// Outputs of the dense nodes still to be recorded, known already (see
    /// [`Tape::graph_with_dense_outputs`]).
    dense_outputs: std::slice::Iter<'a, Matrix>,
}

/// The values of the recorded nodes, a parameter's read from [`Params`].
struct Values<'a> {
    ops: &'a [Op],
    nodes: &'a [Matrix],
    params: &'a [Matrix],
}

impl<'a> Values<'a> {
    fn get(&self, v: Var) -> &'a Matrix {
        match self.ops[v.0] {
            Op::Param(id) => &self.params[id.0],
            _ => &self.nodes[v.0],
        }
    }

    fn of(&self, v: Var) -> &'a [f32] {
        self.get(v).as_slice()
    }
}

/// The gradients of the nodes before the one being differentiated, a
/// parameter's in [`Params`].
struct Grads<'a> {
    ops: &'a [Op],
    nodes: &'a mut [Matrix],
    params: &'a mut [Matrix],
}

impl Grads<'_> {
    fn of(&mut self, v: Var) -> &mut [f32] {
        match self.ops[v.0] {
            Op::Param(id) => self.params[id.0].as_mut_slice(),
            _ => self.nodes[v.0].as_mut_slice(),
        }
    }
}

/// Makes `m` an `r × c` matrix, keeping its allocation when the shape matches.
fn shape_to(m: &mut Matrix, r: usize, c: usize) {
    if m.shape() != (r, c) {
        *m = Matrix::zeros(r, c);
    }
}

impl Tape {
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts a new recording, forgetting the previous one but not its buffers.
    pub fn graph<'a>(&'a mut self, params: &'a Params) -> Graph<'a> {
        self.graph_with_dense_outputs(params, &[])
    }

    /// Starts a new recording in which the first dense nodes take their
    /// values from `outputs`, one matrix per node in recording order, instead
    /// of computing them; later ones are computed. Each must be what
    /// [`Graph::dense`] would compute there, with these parameters: then the
    /// recording, and its backward pass, are the same as without them, and the
    /// forward products are not done twice. (A product's columns do not
    /// depend on each other, so the outputs of several smaller batches, put
    /// side by side, are the bits of the whole batch's.)
    pub fn graph_with_dense_outputs<'a>(&'a mut self, params: &'a Params, outputs: &'a [Matrix]) -> Graph<'a> {
        self.ops.clear();
        self.needs_grad.clear();
        self.indices.clear();
        Graph { tape: self, params, dense_outputs: outputs.iter() }
    }

    /// The values of the recording's dense nodes, in recording order.
    pub fn dense_values(&self) -> impl Iterator<Item = &Matrix> {
        self.ops.iter().zip(&self.values).filter(|(op, _)| matches!(op, Op::Dense { .. })).map(|(_, v)| v)
    }

    /// The value of a recorded node (parameters are read from `params`).
    pub fn value<'a>(&'a self, params: &'a Params, v: Var) -> &'a Matrix {
        debug_assert!(v.0 < self.ops.len());
        Values { ops: &self.ops, nodes: &self.values, params: params.values() }.get(v)
    }

    /// Adds d`loss`/dθ into every parameter's gradient (gradients accumulate;
    /// call [`Params::zero_grad`] first for a fresh one). `loss` must be 1×1.
    ///
    /// Only nodes that `loss` depends on and that lead to a parameter are
    /// visited, from the last recorded to the first.
    pub fn backward(&mut self, params: &mut Params, loss: Var) {
        assert_eq!(self.value(params, loss).shape(), (1, 1), "backward needs a scalar loss");
        self.prune_and_zero(loss);
        self.grads[loss.0].fill(1.0);
        let (param_values, param_grads) = params.values_and_grads_mut();
        for i in (0..self.ops.len()).rev() {
            if !self.reach[i] || matches!(self.ops[i], Op::Param(_)) {
                continue;
            }
            let (earlier, rest) = self.grads.split_at_mut(i);
            let (g, y) = (rest[0].as_slice(), self.values[i].as_slice());
            let values = Values { ops: &self.ops, nodes: &self.values, params: param_values };
            let mut grads = Grads { ops: &self.ops, nodes: earlier, params: param_grads };
            let wants = |v: Var| self.reach[v.0];
            match self.ops[i] {
                Op::Input | Op::Param(_) => {}
                // d(a·b) = g·bᵀ, aᵀ·g
                Op::Matmul(a, b) => {
                    let ((m, k), n) = (values.get(a).shape(), self.values[i].ncols());
                    if wants(a) {
                        kernels::add_a_bt(g, m, n, values.of(b), k, grads.of(a));
                    }
                    if wants(b) {
                        kernels::add_at_b(values.of(a), m, k, g, n, grads.of(b), &mut self.scratch);
                    }
                }
                // y = act(z), z = w·x + b·1ᵀ: dz = g·act'(z), then as Matmul and AddBias:
                // dw = dz·xᵀ, dx = wᵀ·dz, db = Σ_columns dz
                Op::Dense { w, x, b, activation } => {
                    kernels::activation_grad(activation, g, y, &mut self.dz);
                    let ((m, k), n) = (values.get(w).shape(), self.values[i].ncols());
                    if wants(w) {
                        kernels::add_a_bt(&self.dz, m, n, values.of(x), k, grads.of(w));
                    }
                    if wants(x) {
                        kernels::add_at_b(values.of(w), m, k, &self.dz, n, grads.of(x), &mut self.scratch);
                    }
                    if wants(b) {
                        let db = grads.of(b);
                        for col in self.dz.chunks_exact(m) {
                            add_assign(db, col);
                        }
                    }
                }
                // d(x + b·1ᵀ) = g, Σ_columns g
                Op::AddBias(x, b) => {
                    if wants(x) {
                        add_assign(grads.of(x), g);
                    }
                    if wants(b) {
                        let db = grads.of(b);
                        for col in g.chunks_exact(db.len()) {
                            add_assign(db, col);
                        }
                    }
                }
                // d relu(x) = g·[y > 0]
                Op::Relu(x) => {
                    for ((d, &gi), &yi) in grads.of(x).iter_mut().zip(g).zip(y) {
                        if yi > 0.0 {
                            *d += gi;
                        }
                    }
                }
                // d tanh(x) = g·(1 − y²)
                Op::Tanh(x) => add_zip(grads.of(x), g, y, |gi, yi| gi * (1.0 - yi * yi)),
                // d log_softmax(x) = g − exp(y)·Σ g, per column
                Op::LogSoftmax(x) => {
                    let rows = self.values[i].nrows();
                    let dx = grads.of(x).chunks_exact_mut(rows);
                    for ((dc, gc), yc) in dx.zip(g.chunks_exact(rows)).zip(y.chunks_exact(rows)) {
                        let gsum: f32 = gc.iter().sum();
                        add_zip(dc, gc, yc, |gi, yi| gi - math::exp_f32(yi) * gsum);
                    }
                }
                // d x[index[j], j] = g[j]
                Op::Gather(x, start) => {
                    let rows = values.get(x).nrows();
                    let dx = grads.of(x);
                    for (j, (&row, &gj)) in self.indices[start..].iter().zip(g).enumerate() {
                        dx[j * rows + row] += gj;
                    }
                }
                // d(a + b) = g, g
                Op::Add(a, b) => {
                    if wants(a) {
                        add_assign(grads.of(a), g);
                    }
                    if wants(b) {
                        add_assign(grads.of(b), g);
                    }
                }
                // d(a − b) = g, −g
                Op::Sub(a, b) => {
                    if wants(a) {
                        add_assign(grads.of(a), g);
                    }
                    if wants(b) {
                        add_zip(grads.of(b), g, g, |gi, _| -gi);
                    }
                }
                // d(a⊙b) = g⊙b, g⊙a
                Op::Mul(a, b) => {
                    if wants(a) {
                        add_zip(grads.of(a), g, values.of(b), |gi, bi| gi * bi);
                    }
                    if wants(b) {
                        add_zip(grads.of(b), g, values.of(a), |gi, ai| gi * ai);
                    }
                }
                // d x² = 2·x·g
                Op::Square(x) => add_zip(grads.of(x), g, values.of(x), |gi, xi| 2.0 * xi * gi),
                // d exp(x) = g·y
                Op::Exp(x) => add_zip(grads.of(x), g, y, |gi, yi| gi * yi),
                // d(k·x) = k·g
                Op::Scale(x, k) => add_zip(grads.of(x), g, g, |gi, _| k * gi),
                // d Σx = g, in every element
                Op::Sum(x) => grads.of(x).iter_mut().for_each(|d| *d += g[0]),
                // d mean(x) = g / len, in every element
                Op::Mean(x) => {
                    let share = g[0] / values.get(x).len() as f32;
                    grads.of(x).iter_mut().for_each(|d| *d += share);
                }
            }
        }
    }

    /// Marks the nodes on a path from `loss` to a parameter (the only ones
    /// [`Tape::backward`] visits) and zeroes their gradients.
    fn prune_and_zero(&mut self, loss: Var) {
        let n = self.ops.len();
        self.reach.clear();
        self.reach.resize(n, false);
        self.reach[loss.0] = true;
        for i in (0..n).rev() {
            if !self.reach[i] || !self.needs_grad[i] {
                self.reach[i] = false;
                continue;
            }
            for v in self.ops[i].inputs().into_iter().flatten() {
                self.reach[v.0] = true;
            }
            if !matches!(self.ops[i], Op::Param(_)) {
                let (r, c) = self.values[i].shape();
                shape_to(&mut self.grads[i], r, c);
                self.grads[i].as_mut_slice().fill(0.0);
            }
        }
    }
}

fn add_assign(acc: &mut [f32], x: &[f32]) {
    for (a, &b) in acc.iter_mut().zip(x) {
        *a += b;
    }
}

/// `acc[i] += f(g[i], other[i])`.
fn add_zip(acc: &mut [f32], g: &[f32], other: &[f32], f: impl Fn(f32, f32) -> f32) {
    for ((a, &gi), &oi) in acc.iter_mut().zip(g).zip(other) {
        *a += f(gi, oi);
    }
}

/// `out[i] = f(x[i])`.
fn map(out: &mut [f32], x: &[f32], f: impl Fn(f32) -> f32) {
    for (o, &xi) in out.iter_mut().zip(x) {
        *o = f(xi);
    }
}

/// `out[i] = f(a[i], b[i])`.
fn zip(out: &mut [f32], a: &[f32], b: &[f32], f: impl Fn(f32, f32) -> f32) {
    for ((o, &ai), &bi) in out.iter_mut().zip(a).zip(b) {
        *o = f(ai, bi);
    }
}

impl Graph<'_> {
    pub fn value(&self, v: Var) -> &Matrix {
        self.tape.value(self.params, v)
    }

    fn shape(&self, v: Var) -> (usize, usize) {
        self.value(v).shape()
    }

    /// Records a node of shape `r × c` and computes its value with `forward`,
    /// which gets the (reused) output buffer and the earlier nodes' values.
    fn record(&mut self, op: Op, r: usize, c: usize, forward: impl FnOnce(&mut [f32], &Values)) -> Var {
        let t = &mut *self.tape;
        let i = t.ops.len();
        let needs_grad = match op {
            Op::Input => false,
            Op::Param(_) => true,
            _ => op.inputs().into_iter().flatten().any(|v| t.needs_grad[v.0]),
        };
        t.ops.push(op);
        t.needs_grad.push(needs_grad);
        if t.values.len() == i {
            t.values.push(Matrix::zeros(0, 0));
            t.grads.push(Matrix::zeros(0, 0));
        }
        if !matches!(op, Op::Param(_)) {
            let (earlier, rest) = t.values.split_at_mut(i);
            shape_to(&mut rest[0], r, c);
            forward(rest[0].as_mut_slice(), &Values { ops: &t.ops, nodes: earlier, params: self.params.values() });
        }
        Var(i)
    }

    /// A constant `rows × cols` matrix from column-major data.
    pub fn input(&mut self, rows: usize, cols: usize, data: &[f32]) -> Var {
        assert_eq!(data.len(), rows * cols, "input data does not fit {rows}×{cols}");
        self.record(Op::Input, rows, cols, |out, _| out.copy_from_slice(data))
    }

    pub fn param(&mut self, id: ParamId) -> Var {
        let (r, c) = self.params.value(id).shape();
        self.record(Op::Param(id), r, c, |_, _| {})
    }

    /// `a·b`.
    pub fn matmul(&mut self, a: Var, b: Var) -> Var {
        let ((m, k), (k2, n)) = (self.shape(a), self.shape(b));
        assert_eq!(k, k2, "matmul of {m}×{k} by {k2}×{n}");
        self.record(Op::Matmul(a, b), m, n, |out, values| kernels::matmul(values.of(a), m, k, values.of(b), n, out))
    }

    /// `x + b·1ᵀ`: the column `b` added to every column of `x`.
    pub fn add_bias(&mut self, x: Var, b: Var) -> Var {
        let (r, c) = self.shape(x);
        assert_eq!(self.shape(b), (r, 1), "bias must be a {r}×1 column");
        self.record(Op::AddBias(x, b), r, c, |out, values| {
            for (oc, xc) in out.chunks_exact_mut(r).zip(values.of(x).chunks_exact(r)) {
                zip(oc, xc, values.of(b), |xi, bi| xi + bi);
            }
        })
    }

    /// `act(w·x + b·1ᵀ)`: [`Graph::matmul`], [`Graph::add_bias`] and the
    /// activation in one node, with the same bits; one pass over the output
    /// forward, and no gradient buffers between the three backward.
    pub fn dense(&mut self, w: Var, x: Var, b: Var, activation: Activation) -> Var {
        let ((m, k), (k2, n)) = (self.shape(w), self.shape(x));
        assert_eq!(k, k2, "dense layer of {m}×{k} weights on a {k2}×{n} input");
        assert_eq!(self.shape(b), (m, 1), "bias must be a {m}×1 column");
        let op = Op::Dense { w, x, b, activation };
        if let Some(given) = self.dense_outputs.next() {
            assert_eq!(given.shape(), (m, n), "a given dense output must be {m}×{n}");
            return self.record(op, m, n, |out, _| out.copy_from_slice(given.as_slice()));
        }
        self.record(op, m, n, |out, values| {
            kernels::dense(values.of(w), m, k, values.of(x), n, values.of(b), activation, out)
        })
    }

    /// `relu(x) = max(x, 0)`.
    pub fn relu(&mut self, x: Var) -> Var {
        let (r, c) = self.shape(x);
        self.record(Op::Relu(x), r, c, |out, values| map(out, values.of(x), kernels::relu))
    }

    /// `tanh(x)`.
    pub fn tanh(&mut self, x: Var) -> Var {
        let (r, c) = self.shape(x);
        self.record(Op::Tanh(x), r, c, |out, values| map(out, values.of(x), math::tanh_f32))
    }

    /// Log-softmax of each column, through the column maximum so that large
    /// logits stay finite.
    pub fn log_softmax(&mut self, x: Var) -> Var {
        let (r, c) = self.shape(x);
        self.record(Op::LogSoftmax(x), r, c, |out, values| {
            for (oc, xc) in out.chunks_exact_mut(r).zip(values.of(x).chunks_exact(r)) {
                log_softmax_column(xc, oc);
            }
        })
    }

    /// `x[index[j], j]`: row `index[j]` of column `j`, as a 1×N row.
    pub fn gather(&mut self, x: Var, index: &[usize]) -> Var {
        let (r, c) = self.shape(x);
        assert_eq!(index.len(), c, "gather needs one index per column");
        assert!(index.iter().all(|&i| i < r), "gather index out of range 0..{r}");
        let start = self.tape.indices.len();
        self.tape.indices.extend_from_slice(index);
        self.record(Op::Gather(x, start), 1, c, |out, values| {
            let xv = values.of(x);
            for (j, (o, &row)) in out.iter_mut().zip(index).enumerate() {
                *o = xv[j * r + row];
            }
        })
    }

    fn elementwise(&mut self, op: Op, a: Var, b: Var, f: impl Fn(f32, f32) -> f32) -> Var {
        let (r, c) = self.shape(a);
        assert_eq!(self.shape(b), (r, c), "elementwise op on different shapes");
        self.record(op, r, c, |out, values| zip(out, values.of(a), values.of(b), f))
    }

    /// `a + b`.
    pub fn add(&mut self, a: Var, b: Var) -> Var {
        self.elementwise(Op::Add(a, b), a, b, |x, y| x + y)
    }

    /// `a − b`.
    pub fn sub(&mut self, a: Var, b: Var) -> Var {
        self.elementwise(Op::Sub(a, b), a, b, |x, y| x - y)
    }

    /// `a·b`, elementwise.
    pub fn mul(&mut self, a: Var, b: Var) -> Var {
        self.elementwise(Op::Mul(a, b), a, b, |x, y| x * y)
    }

    /// `x²`.
    pub fn square(&mut self, x: Var) -> Var {
        let (r, c) = self.shape(x);
        self.record(Op::Square(x), r, c, |out, values| map(out, values.of(x), |xi| xi * xi))
    }

    /// `exp(x)`.
    pub fn exp(&mut self, x: Var) -> Var {
        let (r, c) = self.shape(x);
        self.record(Op::Exp(x), r, c, |out, values| map(out, values.of(x), math::exp_f32))
    }

    /// `k·x`.
    pub fn scale(&mut self, x: Var, k: f32) -> Var {
        let (r, c) = self.shape(x);
        self.record(Op::Scale(x, k), r, c, |out, values| map(out, values.of(x), |xi| k * xi))
    }

    /// `Σx`, every element, as 1×1.
    pub fn sum(&mut self, x: Var) -> Var {
        self.record(Op::Sum(x), 1, 1, |out, values| out[0] = values.of(x).iter().sum())
    }

    /// `mean(x)`, every element, as 1×1.
    pub fn mean(&mut self, x: Var) -> Var {
        self.record(Op::Mean(x), 1, 1, |out, values| {
            let xv = values.of(x);
            out[0] = xv.iter().sum::<f32>() / xv.len() as f32;
        })
    }
}

/// `out = x − log Σ exp(x)`, computed as `x − m − log Σ exp(x − m)` with `m = max x`.
pub fn log_softmax_column(x: &[f32], out: &mut [f32]) {
    let m = x.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let lse = m + math::ln_f32(x.iter().map(|&v| math::exp_f32(v - m)).sum());
    for (o, &v) in out.iter_mut().zip(x) {
        *o = v - lse;
    }
}
