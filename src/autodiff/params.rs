//! Parameters live outside the tape: the tape reads them by id and adds into
//! their gradients, so a forward pass never copies a weight matrix.
use super::Matrix;
use crate::error::Result;
use crate::snapshot::{Reader, Snapshot, Writer};

/// Index of a parameter in a [`Params`] store.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ParamId(pub usize);

/// Named parameter matrices with their gradients, in registration order.
/// That order is the fixed order every loop over parameters follows
/// (gradient norm, optimiser step, weights export), which keeps sums reproducible.
#[derive(Clone, Debug, Default)]
pub struct Params {
    names: Vec<String>,
    values: Vec<Matrix>,
    grads: Vec<Matrix>,
}

impl Params {
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers a parameter; its gradient starts at zero.
    pub fn add(&mut self, name: &str, value: Matrix) -> ParamId {
        let (r, c) = value.shape();
        self.names.push(name.to_string());
        self.values.push(value);
        self.grads.push(Matrix::zeros(r, c));
        ParamId(self.values.len() - 1)
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Every id, in registration order.
    pub fn ids(&self) -> impl Iterator<Item = ParamId> {
        (0..self.values.len()).map(ParamId)
    }

    pub fn name(&self, id: ParamId) -> &str {
        &self.names[id.0]
    }

    pub fn find(&self, name: &str) -> Option<ParamId> {
        self.names.iter().position(|n| n == name).map(ParamId)
    }

    pub fn value(&self, id: ParamId) -> &Matrix {
        &self.values[id.0]
    }

    pub fn value_mut(&mut self, id: ParamId) -> &mut Matrix {
        &mut self.values[id.0]
    }

    pub fn grad(&self, id: ParamId) -> &Matrix {
        &self.grads[id.0]
    }

    pub fn grad_mut(&mut self, id: ParamId) -> &mut Matrix {
        &mut self.grads[id.0]
    }

    /// A parameter's value and gradient together, for optimisers.
    pub fn value_and_grad_mut(&mut self, id: ParamId) -> (&mut Matrix, &Matrix) {
        (&mut self.values[id.0], &self.grads[id.0])
    }

    pub fn zero_grad(&mut self) {
        for g in &mut self.grads {
            g.as_mut_slice().fill(0.0);
        }
    }

    /// Every value, indexed by id: the tape reads parameters through this.
    pub(super) fn values(&self) -> &[Matrix] {
        &self.values
    }

    /// Every value and every gradient, so the tape can read one while it adds into another.
    pub(super) fn values_and_grads_mut(&mut self) -> (&[Matrix], &mut [Matrix]) {
        (&self.values, &mut self.grads)
    }
}

/// The values only: gradients are recomputed from zero by every update.
impl Snapshot for Params {
    fn save(&self, w: &mut Writer) {
        self.values.iter().for_each(|v| w.f32s(v.as_slice()));
    }
    fn load(&mut self, r: &mut Reader) -> Result<()> {
        for v in &mut self.values {
            r.f32s_into(v.as_mut_slice())?;
        }
        Ok(())
    }
}
