//! The tape: a recorded list of ops, their values, and one backward pass.
//!
//! A [`Tape`] is meant to be reused: [`Tape::graph`] starts a new recording
//! but keeps every node's buffers, so a network that records the same ops
//! with the same batch size each step allocates nothing after the first.
use super::kernels;
use super::{Matrix, ParamId, Params};
use crate::math;

/// A node on the tape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Var(usize);

/// The recorded graph: one variant per op, naming its inputs.
#[derive(Clone, Copy, Debug)]
enum Op {
    /// A constant (observations, advantages, returns): no gradient.
    Input,
    /// A parameter: its value and gradient live in [`Params`].
    Param(ParamId),
    /// `a · b`.
    Matmul(Var, Var),
    /// `x + b·1ᵀ`: the column `b` added to every column of `x`.
    AddBias(Var, Var),
    Relu(Var),
    Tanh(Var),
    /// Log-softmax of each column.
    LogSoftmax(Var),
    /// Row `index[j]` of column `j`, as a 1×N row; the indices are the node's.
    Gather(Var),
    Add(Var, Var),
    Sub(Var, Var),
    Mul(Var, Var),
    Square(Var),
    Exp(Var),
    Scale(Var, f32),
    /// Sum of every element, 1×1.
    Sum(Var),
    /// Mean of every element, 1×1.
    Mean(Var),
}

#[derive(Clone, Debug)]
struct Node {
    op: Op,
    value: Matrix,
    grad: Matrix,
    needs_grad: bool,
    index: Vec<usize>,
}

fn empty() -> Matrix {
    Matrix::zeros(0, 0)
}

/// Makes `m` an `r × c` matrix, keeping its allocation when the shape matches.
fn shape_to(m: &mut Matrix, r: usize, c: usize) {
    if m.shape() != (r, c) {
        *m = Matrix::zeros(r, c);
    }
}

#[derive(Clone, Debug, Default)]
pub struct Tape {
    nodes: Vec<Node>,
    len: usize,
    /// Room for a transposed weight in the input-gradient product.
    scratch: Vec<f32>,
}

/// A recording in progress: the tape plus read access to the parameters.
pub struct Graph<'a> {
    tape: &'a mut Tape,
    params: &'a Params,
}

impl Tape {
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts a new recording, forgetting the previous one but not its buffers.
    pub fn graph<'a>(&'a mut self, params: &'a Params) -> Graph<'a> {
        self.len = 0;
        Graph { tape: self, params }
    }

    /// The value of a recorded node (parameters are read from `params`).
    pub fn value<'a>(&'a self, params: &'a Params, v: Var) -> &'a Matrix {
        debug_assert!(v.0 < self.len);
        match self.nodes[v.0].op {
            Op::Param(id) => params.value(id),
            _ => &self.nodes[v.0].value,
        }
    }

    /// The value of a 1×1 node.
    pub fn scalar(&self, params: &Params, v: Var) -> f32 {
        self.value(params, v)[(0, 0)]
    }

    /// The gradient of the last backward pass with respect to an intermediate node.
    pub fn grad(&self, v: Var) -> &Matrix {
        &self.nodes[v.0].grad
    }

    /// Adds d`loss`/dθ into every parameter's gradient (gradients accumulate;
    /// call [`Params::zero_grad`] first for a fresh one). `loss` must be 1×1.
    ///
    /// Only nodes that `loss` depends on and that lead to a parameter are visited.
    pub fn backward(&mut self, params: &mut Params, loss: Var) {
        assert_eq!(self.value(params, loss).shape(), (1, 1), "backward needs a scalar loss");
        let mut reach = vec![false; self.len];
        reach[loss.0] = true;
        for i in (0..self.len).rev() {
            if !reach[i] || !self.nodes[i].needs_grad {
                reach[i] = false;
                continue;
            }
            for v in inputs(self.nodes[i].op).into_iter().flatten() {
                reach[v.0] = true;
            }
            let (r, c) = self.nodes[i].value.shape();
            if !matches!(self.nodes[i].op, Op::Param(_)) {
                shape_to(&mut self.nodes[i].grad, r, c);
                self.nodes[i].grad.fill(0.0);
            }
        }
        self.nodes[loss.0].grad.fill(1.0);
        for i in (0..self.len).rev() {
            if reach[i] && !matches!(self.nodes[i].op, Op::Param(_)) {
                self.backward_node(params, i, &reach);
            }
        }
    }

    /// Runs one node's local rule, adding into its inputs' gradients.
    fn backward_node(&mut self, params: &mut Params, i: usize, reach: &[bool]) {
        let g = std::mem::replace(&mut self.nodes[i].grad, empty());
        let op = self.nodes[i].op;
        let wants = |v: Var| reach[v.0];
        match op {
            Op::Input | Op::Param(_) => {}
            // dA = G·Bᵀ, dB = Aᵀ·G
            Op::Matmul(a, b) => {
                let (m, k) = self.value(params, a).shape();
                let n = g.ncols();
                if wants(a) {
                    let mut ga = self.take_grad(params, a);
                    kernels::add_a_bt(
                        g.as_slice(),
                        m,
                        n,
                        self.value(params, b).as_slice(),
                        k,
                        ga.as_mut_slice(),
                    );
                    self.put_grad(params, a, ga);
                }
                if wants(b) {
                    let mut gb = self.take_grad(params, b);
                    let mut scratch = std::mem::take(&mut self.scratch);
                    kernels::add_at_b(
                        self.value(params, a).as_slice(),
                        m,
                        k,
                        g.as_slice(),
                        n,
                        gb.as_mut_slice(),
                        &mut scratch,
                    );
                    self.scratch = scratch;
                    self.put_grad(params, b, gb);
                }
            }
            // dx = g, db = Σ_columns g
            Op::AddBias(x, b) => {
                if wants(x) {
                    self.add_to_grad(params, x, |gx| add_assign(gx, g.as_slice()));
                }
                if wants(b) {
                    self.add_to_grad(params, b, |gb| {
                        for col in g.as_slice().chunks_exact(gb.len()) {
                            add_assign(gb, col);
                        }
                    });
                }
            }
            // dx = g·[y > 0]
            Op::Relu(x) => {
                let y = std::mem::replace(&mut self.nodes[i].value, empty());
                self.add_to_grad(params, x, |gx| {
                    for ((d, &gi), &yi) in gx.iter_mut().zip(g.as_slice()).zip(y.as_slice()) {
                        if yi > 0.0 {
                            *d += gi;
                        }
                    }
                });
                self.nodes[i].value = y;
            }
            // dx = g·(1 − y²)
            Op::Tanh(x) => {
                let y = std::mem::replace(&mut self.nodes[i].value, empty());
                self.add_to_grad(params, x, |gx| {
                    for ((d, &gi), &yi) in gx.iter_mut().zip(g.as_slice()).zip(y.as_slice()) {
                        *d += gi * (1.0 - yi * yi);
                    }
                });
                self.nodes[i].value = y;
            }
            // dx = g − softmax·Σ g, per column (softmax = exp(y))
            Op::LogSoftmax(x) => {
                let y = std::mem::replace(&mut self.nodes[i].value, empty());
                let rows = y.nrows();
                self.add_to_grad(params, x, |gx| {
                    for ((dc, gc), yc) in gx
                        .chunks_exact_mut(rows)
                        .zip(g.as_slice().chunks_exact(rows))
                        .zip(y.as_slice().chunks_exact(rows))
                    {
                        let gsum: f32 = gc.iter().sum();
                        for ((d, &gi), &yi) in dc.iter_mut().zip(gc).zip(yc) {
                            *d += gi - math::exp_f32(yi) * gsum;
                        }
                    }
                });
                self.nodes[i].value = y;
            }
            // dx[index[j], j] += g[j]
            Op::Gather(x) => {
                let index = std::mem::take(&mut self.nodes[i].index);
                let rows = self.value(params, x).nrows();
                self.add_to_grad(params, x, |gx| {
                    for (j, (&row, &gj)) in index.iter().zip(g.as_slice()).enumerate() {
                        gx[j * rows + row] += gj;
                    }
                });
                self.nodes[i].index = index;
            }
            // da = g, db = ±g
            Op::Add(a, b) | Op::Sub(a, b) => {
                let sign = if matches!(op, Op::Add(..)) { 1.0 } else { -1.0 };
                if wants(a) {
                    self.add_to_grad(params, a, |ga| add_assign(ga, g.as_slice()));
                }
                if wants(b) {
                    self.add_to_grad(params, b, |gb| {
                        for (d, &gi) in gb.iter_mut().zip(g.as_slice()) {
                            *d += sign * gi;
                        }
                    });
                }
            }
            // da = g·b, db = g·a
            Op::Mul(a, b) => {
                for (target, other) in [(a, b), (b, a)] {
                    if wants(target) {
                        let mut gt = self.take_grad(params, target);
                        let o = self.value(params, other).as_slice();
                        for ((d, &gi), &oi) in gt.as_mut_slice().iter_mut().zip(g.as_slice()).zip(o) {
                            *d += gi * oi;
                        }
                        self.put_grad(params, target, gt);
                    }
                }
            }
            // dx = 2·x·g
            Op::Square(x) => {
                let mut gx = self.take_grad(params, x);
                let xs = self.value(params, x).as_slice();
                for ((d, &gi), &xi) in gx.as_mut_slice().iter_mut().zip(g.as_slice()).zip(xs) {
                    *d += 2.0 * xi * gi;
                }
                self.put_grad(params, x, gx);
            }
            // dx = y·g
            Op::Exp(x) => {
                let y = std::mem::replace(&mut self.nodes[i].value, empty());
                self.add_to_grad(params, x, |gx| {
                    for ((d, &gi), &yi) in gx.iter_mut().zip(g.as_slice()).zip(y.as_slice()) {
                        *d += gi * yi;
                    }
                });
                self.nodes[i].value = y;
            }
            // dx = k·g
            Op::Scale(x, k) => {
                self.add_to_grad(params, x, |gx| {
                    for (d, &gi) in gx.iter_mut().zip(g.as_slice()) {
                        *d += k * gi;
                    }
                });
            }
            // dx = g (every element); for the mean g / len
            Op::Sum(x) | Op::Mean(x) => {
                let len = self.value(params, x).len();
                let share = if matches!(op, Op::Sum(_)) { g[(0, 0)] } else { g[(0, 0)] / len as f32 };
                self.add_to_grad(params, x, |gx| {
                    for d in gx.iter_mut() {
                        *d += share;
                    }
                });
            }
        }
        self.nodes[i].grad = g;
    }

    /// Takes a node's gradient buffer out, so it can be written while other
    /// nodes' values are read; [`Tape::put_grad`] puts it back.
    fn take_grad(&mut self, params: &mut Params, v: Var) -> Matrix {
        match self.nodes[v.0].op {
            Op::Param(id) => std::mem::replace(params.grad_mut(id), empty()),
            _ => std::mem::replace(&mut self.nodes[v.0].grad, empty()),
        }
    }

    fn put_grad(&mut self, params: &mut Params, v: Var, grad: Matrix) {
        match self.nodes[v.0].op {
            Op::Param(id) => *params.grad_mut(id) = grad,
            _ => self.nodes[v.0].grad = grad,
        }
    }

    fn add_to_grad(&mut self, params: &mut Params, v: Var, f: impl FnOnce(&mut [f32])) {
        let mut gv = self.take_grad(params, v);
        f(gv.as_mut_slice());
        self.put_grad(params, v, gv);
    }
}

fn inputs(op: Op) -> [Option<Var>; 2] {
    match op {
        Op::Input | Op::Param(_) => [None, None],
        Op::Matmul(a, b) | Op::AddBias(a, b) | Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) => {
            [Some(a), Some(b)]
        }
        Op::Relu(x)
        | Op::Tanh(x)
        | Op::LogSoftmax(x)
        | Op::Gather(x)
        | Op::Square(x)
        | Op::Exp(x)
        | Op::Scale(x, _)
        | Op::Sum(x)
        | Op::Mean(x) => [Some(x), None],
    }
}

fn add_assign(acc: &mut [f32], x: &[f32]) {
    for (a, &b) in acc.iter_mut().zip(x) {
        *a += b;
    }
}

impl Graph<'_> {
    pub fn value(&self, v: Var) -> &Matrix {
        self.tape.value(self.params, v)
    }

    /// Records a node of shape `r × c` and fills its value with `fill`, which
    /// gets the (reused) output buffer and the tape to read inputs from.
    fn record(
        &mut self,
        op: Op,
        r: usize,
        c: usize,
        fill: impl FnOnce(&mut Matrix, &Tape, &Params),
    ) -> Var {
        let tape = &mut *self.tape;
        let i = tape.len;
        if i == tape.nodes.len() {
            tape.nodes.push(Node { op, value: empty(), grad: empty(), needs_grad: false, index: Vec::new() });
        }
        let needs_grad = match op {
            Op::Input => false,
            Op::Param(_) => true,
            _ => inputs(op).into_iter().flatten().any(|v| tape.nodes[v.0].needs_grad),
        };
        let mut value = std::mem::replace(&mut tape.nodes[i].value, empty());
        if !matches!(op, Op::Param(_)) {
            shape_to(&mut value, r, c);
            fill(&mut value, tape, self.params);
        }
        let node = &mut tape.nodes[i];
        node.op = op;
        node.needs_grad = needs_grad;
        node.value = value;
        tape.len += 1;
        Var(i)
    }

    /// A constant `rows × cols` matrix from column-major data.
    pub fn input(&mut self, rows: usize, cols: usize, data: &[f32]) -> Var {
        assert_eq!(data.len(), rows * cols, "input data does not fit {rows}×{cols}");
        self.record(Op::Input, rows, cols, |out, _, _| out.as_mut_slice().copy_from_slice(data))
    }

    pub fn param(&mut self, id: ParamId) -> Var {
        let (r, c) = self.params.value(id).shape();
        self.record(Op::Param(id), r, c, |_, _, _| {})
    }

    pub fn matmul(&mut self, a: Var, b: Var) -> Var {
        let (m, k) = self.value(a).shape();
        let (k2, n) = self.value(b).shape();
        assert_eq!(k, k2, "matmul of {m}×{k} by {k2}×{n}");
        self.record(Op::Matmul(a, b), m, n, |out, t, p| {
            let (av, bv) = (t.value(p, a), t.value(p, b));
            kernels::matmul(av.as_slice(), m, k, bv.as_slice(), n, out.as_mut_slice());
        })
    }

    pub fn add_bias(&mut self, x: Var, b: Var) -> Var {
        let (r, c) = self.value(x).shape();
        assert_eq!(self.value(b).shape(), (r, 1), "bias must be a {r}×1 column");
        self.record(Op::AddBias(x, b), r, c, |out, t, p| {
            let (xv, bv) = (t.value(p, x).as_slice(), t.value(p, b).as_slice());
            for (oc, xc) in out.as_mut_slice().chunks_exact_mut(r).zip(xv.chunks_exact(r)) {
                for ((o, &xi), &bi) in oc.iter_mut().zip(xc).zip(bv) {
                    *o = xi + bi;
                }
            }
        })
    }

    fn unary(&mut self, op: Op, x: Var, f: impl Fn(f32) -> f32) -> Var {
        let (r, c) = self.value(x).shape();
        self.record(op, r, c, |out, t, p| {
            for (o, &xi) in out.as_mut_slice().iter_mut().zip(t.value(p, x).as_slice()) {
                *o = f(xi);
            }
        })
    }

    pub fn relu(&mut self, x: Var) -> Var {
        self.unary(Op::Relu(x), x, |v| if v > 0.0 { v } else { 0.0 })
    }

    pub fn tanh(&mut self, x: Var) -> Var {
        self.unary(Op::Tanh(x), x, math::tanh_f32)
    }

    pub fn exp(&mut self, x: Var) -> Var {
        self.unary(Op::Exp(x), x, math::exp_f32)
    }

    pub fn square(&mut self, x: Var) -> Var {
        self.unary(Op::Square(x), x, |v| v * v)
    }

    pub fn scale(&mut self, x: Var, k: f32) -> Var {
        self.unary(Op::Scale(x, k), x, |v| k * v)
    }

    /// Log-softmax of each column, through the column maximum so that large
    /// logits stay finite.
    pub fn log_softmax(&mut self, x: Var) -> Var {
        let (r, c) = self.value(x).shape();
        self.record(Op::LogSoftmax(x), r, c, |out, t, p| {
            let xv = t.value(p, x).as_slice();
            for (oc, xc) in out.as_mut_slice().chunks_exact_mut(r).zip(xv.chunks_exact(r)) {
                log_softmax_column(xc, oc);
            }
        })
    }

    /// Row `index[j]` of column `j` of `x`, as a 1×N row.
    pub fn gather(&mut self, x: Var, index: &[usize]) -> Var {
        let (r, c) = self.value(x).shape();
        assert_eq!(index.len(), c, "gather needs one index per column");
        assert!(index.iter().all(|&i| i < r), "gather index out of range 0..{r}");
        let v = self.record(Op::Gather(x), 1, c, |out, t, p| {
            let xv = t.value(p, x).as_slice();
            for (j, (o, &row)) in out.as_mut_slice().iter_mut().zip(index).enumerate() {
                *o = xv[j * r + row];
            }
        });
        let node_index = &mut self.tape.nodes[v.0].index;
        node_index.clear();
        node_index.extend_from_slice(index);
        v
    }

    fn binary(&mut self, op: Op, a: Var, b: Var, f: impl Fn(f32, f32) -> f32) -> Var {
        let (r, c) = self.value(a).shape();
        assert_eq!(self.value(b).shape(), (r, c), "elementwise op on different shapes");
        self.record(op, r, c, |out, t, p| {
            let (av, bv) = (t.value(p, a).as_slice(), t.value(p, b).as_slice());
            for ((o, &x), &y) in out.as_mut_slice().iter_mut().zip(av).zip(bv) {
                *o = f(x, y);
            }
        })
    }

    pub fn add(&mut self, a: Var, b: Var) -> Var {
        self.binary(Op::Add(a, b), a, b, |x, y| x + y)
    }

    pub fn sub(&mut self, a: Var, b: Var) -> Var {
        self.binary(Op::Sub(a, b), a, b, |x, y| x - y)
    }

    pub fn mul(&mut self, a: Var, b: Var) -> Var {
        self.binary(Op::Mul(a, b), a, b, |x, y| x * y)
    }

    pub fn sum(&mut self, x: Var) -> Var {
        self.record(Op::Sum(x), 1, 1, |out, t, p| out[(0, 0)] = t.value(p, x).as_slice().iter().sum())
    }

    pub fn mean(&mut self, x: Var) -> Var {
        self.record(Op::Mean(x), 1, 1, |out, t, p| {
            let xv = t.value(p, x).as_slice();
            out[(0, 0)] = xv.iter().sum::<f32>() / xv.len() as f32;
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
