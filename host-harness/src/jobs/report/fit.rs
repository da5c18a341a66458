//! Nonlinear least squares for the paper's fitted models, by Levenberg-Marquardt (the
//! `levenberg-marquardt` crate on `nalgebra`): Eq. (pstar), the logistic `p*(r, L)`, and
//! Eq. (L1), `p = a exp((b r + c) D)`. Each model gives its value and gradient in the
//! parameters; the fit reports the parameters, R² and the termination.

use super::ReportError;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::storage::Owned;
use nalgebra::{DMatrix, DVector, Dyn};
use serde::Serialize;

/// A model `y = g(theta; x)`: its value and gradient with respect to `theta` at `x`.
pub type Model = fn(theta: &[f64], x: &[f64]) -> (f64, Vec<f64>);

/// Eq. (pstar): `theta = [a, b, c, d, f]`, `x = [r, L]`,
/// `p = f / (1 + e^{-a (L - b)(r - c)}) + d / L^2`.
pub fn pstar_model(theta: &[f64], x: &[f64]) -> (f64, Vec<f64>) {
    let (a, b, c, d, f) = (theta[0], theta[1], theta[2], theta[3], theta[4]);
    let (r, l) = (x[0], x[1]);
    let z = -a * (l - b) * (r - c);
    let g = 1.0 / (1.0 + z.exp());
    // dp/dz = -f g (1 - g); dz/da = -(L - b)(r - c), dz/db = a (r - c), dz/dc = a (L - b).
    let dz = -f * g * (1.0 - g);
    let grad = vec![dz * -(l - b) * (r - c), dz * a * (r - c), dz * a * (l - b), 1.0 / (l * l), g];
    (f * g + d / (l * l), grad)
}

/// Eq. (L1): `theta = [a, b, c]`, `x = [r, D]`, `p = a e^{(b r + c) D}`.
pub fn l1_model(theta: &[f64], x: &[f64]) -> (f64, Vec<f64>) {
    let (a, b, c) = (theta[0], theta[1], theta[2]);
    let (r, d) = (x[0], x[1]);
    let e = ((b * r + c) * d).exp();
    (a * e, vec![e, a * e * r * d, a * e * d])
}

/// A finished fit.
#[derive(Debug, Clone, Serialize)]
pub struct Fit {
    /// Fitted parameters, in the model's order.
    pub params: Vec<f64>,
    /// Ordinary coefficient of determination `1 - SS_res / SS_tot`.
    pub r2: f64,
    /// Root-mean-square residual.
    pub rmse: f64,
    /// Data points.
    pub points: usize,
    /// How Levenberg-Marquardt stopped.
    pub termination: String,
}

struct Problem<'a> {
    model: Model,
    xs: &'a [Vec<f64>],
    ys: &'a [f64],
    theta: DVector<f64>,
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.theta.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let th = self.theta.as_slice();
        let r = DVector::from_iterator(
            self.ys.len(),
            self.xs.iter().zip(self.ys).map(|(x, &y)| (self.model)(th, x).0 - y),
        );
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let th = self.theta.as_slice();
        let mut j = DMatrix::zeros(self.ys.len(), th.len());
        for (i, x) in self.xs.iter().enumerate() {
            for (k, g) in (self.model)(th, x).1.into_iter().enumerate() {
                j[(i, k)] = g;
            }
        }
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

/// Fit `model` to the points `(xs[i], ys[i])` from the initial guess `init` (ordinary least
/// squares, as the paper fitted).
pub fn fit(model: Model, xs: &[Vec<f64>], ys: &[f64], init: &[f64]) -> Result<Fit, ReportError> {
    if xs.len() != ys.len() || ys.len() <= init.len() {
        return Err(ReportError::FitTooFewPoints { parameters: init.len(), points: ys.len() });
    }
    let problem = Problem { model, xs, ys, theta: DVector::from_column_slice(init) };
    let (done, report) = LevenbergMarquardt::new().with_patience(400).minimize(problem);
    if !report.termination.was_successful() {
        return Err(ReportError::FitDiverged(format!("{:?}", report.termination)));
    }
    let params: Vec<f64> = done.theta.iter().copied().collect();
    let (r2, rmse) = goodness(model, &params, xs, ys);
    Ok(Fit { params, r2, rmse, points: ys.len(), termination: format!("{:?}", report.termination) })
}

/// R² and RMS residual of `model` at `params` on the points.
pub fn goodness(model: Model, params: &[f64], xs: &[Vec<f64>], ys: &[f64]) -> (f64, f64) {
    let n = ys.len().max(1) as f64;
    let mean = ys.iter().sum::<f64>() / n;
    let ss_tot: f64 = ys.iter().map(|y| (y - mean).powi(2)).sum();
    let ss_res: f64 = xs.iter().zip(ys).map(|(x, y)| (model(params, x).0 - y).powi(2)).sum();
    (1.0 - ss_res / ss_tot, (ss_res / n).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic gradients agree with central differences.
    #[test]
    fn gradients_match_finite_differences() {
        let cases: [(Model, Vec<f64>, Vec<f64>); 2] = [
            (pstar_model, vec![-0.1597, -54.59, 0.3212, 1.195, 0.9542], vec![0.45, 40.0]),
            (l1_model, vec![0.479, -1.72, 0.674], vec![0.55, 3.0]),
        ];
        for (model, theta, x) in cases {
            let (_, grad) = model(&theta, &x);
            for k in 0..theta.len() {
                let h = 1e-6 * theta[k].abs().max(1.0);
                let (mut up, mut down) = (theta.clone(), theta.clone());
                up[k] += h;
                down[k] -= h;
                let numeric = (model(&up, &x).0 - model(&down, &x).0) / (2.0 * h);
                assert!(
                    (numeric - grad[k]).abs() < 1e-6 * numeric.abs().max(1.0),
                    "{k}: {numeric} vs {}",
                    grad[k]
                );
            }
        }
    }

    /// Data made by the model with known parameters are fitted back to them, from the
    /// paper's coefficients as the start.
    #[test]
    fn recovers_known_parameters() {
        let truth = [-0.2, -40.0, 0.35, 1.5, 0.9];
        let mut xs = Vec::new();
        for i in 0..19 {
            for l in [8.0, 16.0, 32.0, 64.0, 128.0] {
                xs.push(vec![i as f64 * 0.05, l]);
            }
        }
        let ys: Vec<f64> = xs.iter().map(|x| pstar_model(&truth, x).0).collect();
        let fit = fit(pstar_model, &xs, &ys, &[-0.1597, -54.59, 0.3212, 1.195, 0.9542]).unwrap();
        for (got, want) in fit.params.iter().zip(truth) {
            assert!((got - want).abs() < 1e-4 * want.abs().max(1.0), "{:?}", fit.params);
        }
        assert!(fit.r2 > 0.999_999);
    }
}
