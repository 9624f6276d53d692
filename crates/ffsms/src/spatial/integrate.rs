//! The classical fourth-order Runge–Kutta step on a dynamically sized state, with its stage
//! buffers allocated once, and the full model's step with attitude renormalisation.

use super::full::SpatialFullModel;
use crate::ModelError;

/// RK4 with preallocated stages for states of one length.
#[derive(Debug, Clone)]
pub struct SpatialRk4 {
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
}

impl SpatialRk4 {
    /// Buffers for states of length `len`.
    pub fn new(len: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; len]),
            stage: vec![0.0; len],
        }
    }

    /// One step of length `dt` from (t, x), in place; `f(t, x, ẋ)` writes the derivative into a
    /// slice of x's length.
    pub fn step<E>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &mut [f64],
        dt: f64,
    ) -> Result<(), E> {
        if x.len() != self.stage.len() {
            // A state of another length: the buffers follow (this allocates once).
            *self = Self::new(x.len());
        }
        let [k1, k2, k3, k4] = &mut self.k;
        f(t, x, k1)?;
        for (s, (xi, k)) in self.stage.iter_mut().zip(x.iter().zip(k1.iter())) {
            *s = xi + 0.5 * dt * k;
        }
        f(t + 0.5 * dt, &self.stage, k2)?;
        for (s, (xi, k)) in self.stage.iter_mut().zip(x.iter().zip(k2.iter())) {
            *s = xi + 0.5 * dt * k;
        }
        f(t + 0.5 * dt, &self.stage, k3)?;
        for (s, (xi, k)) in self.stage.iter_mut().zip(x.iter().zip(k3.iter())) {
            *s = xi + dt * k;
        }
        f(t + dt, &self.stage, k4)?;
        for (i, xi) in x.iter_mut().enumerate() {
            *xi += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        Ok(())
    }
}

impl SpatialFullModel {
    /// One RK4 step of the full model under torques `tau(t, x)`, then the attitude
    /// quaternion rescaled to unit norm.
    pub fn rk4_step(
        &mut self,
        rk: &mut SpatialRk4,
        tau: &mut impl FnMut(f64, &[f64], &mut [f64]),
        torque: &mut [f64],
        t: f64,
        x: &mut [f64],
        dt: f64,
    ) -> Result<(), ModelError> {
        rk.step(
            &mut |t, state: &[f64], dx: &mut [f64]| {
                tau(t, state, torque);
                self.state_derivative(state, torque, dx)
            },
            t,
            x,
            dt,
        )?;
        self.renormalize(x)
    }
}
