//! The canonical system, the forcing term's radial basis and the weight regression,
//! shared by the position and orientation DMPs.
//!
//! Everything here follows movement_primitives 0.9.1 (`dmp/_canonical_system.py`,
//! `dmp/_forcing_term.py`, `dmp/_dmp.py`) formula for formula, so fitted weights agree
//! with its to rounding.

use nalgebra::{DMatrix, Vector3};

use super::{DmpError, DmpParams};

/// The closed-form phase `z(t) = exp(−α t / τ)`, `α = −ln(final_phase)`, so that the phase
/// reaches `final_phase` at `t = τ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Phase {
    /// `α` of the canonical system `τ ż = −α z`.
    alpha: f64,
}

impl Phase {
    /// The phase that reaches `final_phase` (in (0, 1)) at the end of the movement.
    pub(crate) fn new(final_phase: f64) -> Self {
        Self {
            alpha: -final_phase.ln(),
        }
    }

    /// The phase at time `t` of a movement of duration `tau`.
    pub(crate) fn at(self, t: f64, tau: f64) -> f64 {
        (-self.alpha * t / tau).exp()
    }
}

/// Gaussian basis functions in phase space with their centres at the phase of equally
/// spaced times (first at t = 0, last at t = τ) and widths chosen so that neighbours
/// overlap at `overlap`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Basis {
    /// Phase of each centre.
    centers: Vec<f64>,
    /// `h_i` of `ψ_i(z) = exp(−h_i (z − c_i)²)`.
    widths: Vec<f64>,
    /// The canonical system the centres were placed with.
    phase: Phase,
}

impl Basis {
    /// The basis of `params` (validated: at least 2 weights, overlap in (0, 1)).
    ///
    /// The centres are phases, and the phase of the i-th of n equally spaced times is
    /// `exp(−α i/(n−1))` whatever the duration, so one basis serves every duration.
    pub(crate) fn new(params: &DmpParams) -> Self {
        let n = params.n_weights_per_dim;
        let phase = Phase::new(params.final_phase);
        // movement_primitives places the centres on a time axis of unit length; only the
        // ratio t/τ matters.
        let step = 1.0 / (n as f64 - 1.0);
        let centers: Vec<f64> = (0..n).map(|i| phase.at(i as f64 * step, 1.0)).collect();
        let log_overlap = -params.overlap.ln();
        let mut widths: Vec<f64> = centers
            .windows(2)
            .map(|pair| log_overlap / (pair[1] - pair[0]).powi(2))
            .collect();
        // The last width cannot be derived from a next centre: reuse the previous one.
        widths.push(widths[widths.len() - 1]);
        Self {
            centers,
            widths,
            phase,
        }
    }

    /// Number of basis functions.
    pub(crate) fn len(&self) -> usize {
        self.centers.len()
    }

    /// The canonical system of this basis.
    pub(crate) fn phase(&self) -> Phase {
        self.phase
    }

    /// The features `z ψ_i(z) / Σ_j ψ_j(z)` at phase `z`, written into `out`.
    fn features_into(&self, z: f64, out: &mut [f64]) {
        let mut sum = 0.0;
        for ((feature, &center), &width) in out.iter_mut().zip(&self.centers).zip(&self.widths) {
            *feature = (-width * (z - center).powi(2)).exp();
            sum += *feature;
        }
        for feature in out.iter_mut() {
            *feature = z * *feature / sum;
        }
    }

    /// The forcing term `f(z) = z Σψ_i w_i / Σψ_i` of three dimensions' weights.
    pub(crate) fn forcing(&self, z: f64, weights: &[Vec<f64>; 3]) -> Vector3<f64> {
        let mut sum = 0.0;
        let mut weighted = Vector3::zeros();
        for (i, (&center, &width)) in self.centers.iter().zip(&self.widths).enumerate() {
            let activation = (-width * (z - center).powi(2)).exp();
            sum += activation;
            for (dim, dim_weights) in weights.iter().enumerate() {
                weighted[dim] += activation * dim_weights[i];
            }
        }
        weighted * (z / sum)
    }

    /// Least-squares weights (ridge with `regularization`) that make the forcing term
    /// produce `forces` (one row per sample, three dimensions) at the sample `times`
    /// (relative to the first, which is 0) of a movement of duration `tau`.
    ///
    /// Solves the normal equations with the SVD pseudo-inverse and NumPy's default cut-off
    /// (1e-15 × the largest singular value), as movement_primitives' `ridge_regression`.
    pub(crate) fn fit_weights(
        &self,
        times: &[f64],
        tau: f64,
        forces: &[Vector3<f64>],
        regularization: f64,
    ) -> Result<[Vec<f64>; 3], DmpError> {
        let n = self.len();
        let mut gram = DMatrix::<f64>::zeros(n, n);
        let mut rhs = DMatrix::<f64>::zeros(n, 3);
        let mut features = vec![0.0; n];
        for (&t, force) in times.iter().zip(forces) {
            self.features_into(self.phase.at(t, tau), &mut features);
            for i in 0..n {
                for j in 0..n {
                    gram[(i, j)] += features[i] * features[j];
                }
                for dim in 0..3 {
                    rhs[(i, dim)] += features[i] * force[dim];
                }
            }
        }
        for i in 0..n {
            gram[(i, i)] += regularization;
        }
        let svd = gram.svd(true, true);
        let cutoff = 1e-15 * svd.singular_values.max();
        let solution = svd
            .solve(&rhs, cutoff)
            .map_err(|reason| DmpError::Regression(reason.to_owned()))?;
        if solution.iter().any(|w| !w.is_finite()) {
            return Err(DmpError::Regression(
                "the weights are not finite".to_owned(),
            ));
        }
        Ok([0, 1, 2].map(|dim| solution.column(dim).iter().copied().collect()))
    }
}

/// NumPy's `np.gradient` with unit spacing and first-order edges: central differences
/// `(f[i+1] − f[i−1]) / 2` inside, one-sided differences at both ends. Needs ≥ 2 samples.
pub(crate) fn unit_gradient(values: &[f64]) -> Vec<f64> {
    let n = values.len();
    let mut out = vec![0.0; n];
    if n < 2 {
        return out;
    }
    out[0] = values[1] - values[0];
    out[n - 1] = values[n - 1] - values[n - 2];
    for i in 1..n - 1 {
        out[i] = (values[i + 1] - values[i - 1]) / 2.0;
    }
    out
}

/// [`unit_gradient`] of each component of a sequence of 3-vectors, divided per sample by
/// `spacing` (movement_primitives divides the unit-spacing gradient by `np.gradient(T)`).
pub(crate) fn gradient3(values: &[Vector3<f64>], spacing: &[f64]) -> Vec<Vector3<f64>> {
    let mut out = vec![Vector3::zeros(); values.len()];
    for dim in 0..3 {
        let component: Vec<f64> = values.iter().map(|v| v[dim]).collect();
        for ((o, g), dt) in out.iter_mut().zip(unit_gradient(&component)).zip(spacing) {
            o[dim] = g / dt;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_reaches_final_value_at_the_duration() {
        let phase = Phase::new(0.01);
        assert_eq!(phase.at(0.0, 2.5), 1.0);
        assert!((phase.at(2.5, 2.5) - 0.01).abs() < 1e-15);
    }

    #[test]
    fn neighbouring_basis_functions_overlap_at_the_chosen_value() {
        let basis = Basis::new(&DmpParams::default());
        assert_eq!(basis.len(), 20);
        assert_eq!(basis.centers[0], 1.0);
        assert!((basis.centers[19] - 0.01).abs() < 1e-15);
        for i in 0..19 {
            let at_next =
                (-basis.widths[i] * (basis.centers[i + 1] - basis.centers[i]).powi(2)).exp();
            assert!((at_next - 0.8).abs() < 1e-12);
        }
        assert_eq!(basis.widths[19], basis.widths[18]);
    }

    #[test]
    fn forcing_term_matches_the_feature_dot_product() {
        let params = DmpParams {
            n_weights_per_dim: 70,
            ..DmpParams::default()
        };
        let basis = Basis::new(&params);
        let weights = [0, 1, 2].map(|d| {
            (0..70)
                .map(|i| (i as f64 * 0.37 + d as f64).sin())
                .collect()
        });
        let mut features = vec![0.0; 70];
        for z in [1.0, 0.5, 0.1, 0.01] {
            basis.features_into(z, &mut features);
            let force = basis.forcing(z, &weights);
            for d in 0..3 {
                let expected: f64 = features.iter().zip(&weights[d]).map(|(a, w)| a * w).sum();
                assert!((force[d] - expected).abs() < 1e-12 * expected.abs().max(1.0));
            }
        }
    }

    #[test]
    fn gradient_is_numpys() {
        assert_eq!(
            unit_gradient(&[1.0, 2.0, 4.0, 7.0]),
            vec![1.0, 1.5, 2.5, 3.0]
        );
        let g = gradient3(
            &[Vector3::new(0.0, 0.0, 0.0), Vector3::new(2.0, 4.0, 6.0)],
            &[2.0, 2.0],
        );
        assert_eq!(g[0], Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(g[1], Vector3::new(1.0, 2.0, 3.0));
    }
}
