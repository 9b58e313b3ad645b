//! Helpers shared by the network integration tests of the scenario reader.

use lacs_dde::History;

/// The constant initial history x(t) = x0, for evaluating a loop's right-hand side or Jacobian
/// estimate outside a solve.
pub struct Constant(pub Vec<f64>);

impl History for Constant {
    fn state(&self, _t: f64, out: &mut [f64]) {
        let n = out.len().min(self.0.len());
        out[..n].copy_from_slice(&self.0[..n]);
    }
    fn component(&self, _t: f64, i: usize) -> f64 {
        self.0.get(i).copied().unwrap_or(f64::NAN)
    }
}
