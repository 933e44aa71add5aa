//! Means and 95 % confidence intervals over repeated trials (the experiment's `summary.csv`).
//!
//! The interval is Student's t: `mean ± t(0.975, n − 1) · s / √n`, with `s` the sample standard
//! deviation (n − 1 in the denominator). The quantiles for 1–30 degrees of freedom are tabulated
//! (to 3 decimals, as printed tables give them); above 30 the next tabulated row below is used
//! (40, 60, 120), and 1.960 beyond 120 — a slightly wider interval, never a narrower one.
//! Values are summed in the order given, so the same values in the same order give bit-identical
//! results.

use serde::Serialize;

/// Two-sided 97.5 % quantiles of Student's t for 1–30 degrees of freedom.
const T_975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
    2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
    2.052, 2.048, 2.045, 2.042,
];

/// The 0.975 quantile of Student's t with `df` degrees of freedom (`None` for `df` = 0).
pub fn t_quantile_975(df: usize) -> Option<f64> {
    match df {
        0 => None,
        1..=30 => Some(T_975[df - 1]),
        31..=39 => Some(T_975[29]),
        40..=59 => Some(2.021),
        60..=119 => Some(2.000),
        120..=999 => Some(1.980),
        _ => Some(1.960),
    }
}

/// The mean of a sample and the half-width of its 95 % confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeanCi {
    /// Number of values.
    pub n: usize,
    /// Their mean.
    pub mean: f64,
    /// Half-width of the 95 % interval (`None` for fewer than two values).
    pub ci95: Option<f64>,
}

/// Mean and 95 % confidence half-width of `values` (`None` when there are none).
pub fn mean_ci95(values: &[f64]) -> Option<MeanCi> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let ci95 = t_quantile_975(n - 1).map(|t| {
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        t * (var / n as f64).sqrt()
    });
    Some(MeanCi { n, mean, ci95 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_single_and_constant_samples() {
        assert_eq!(mean_ci95(&[]), None);
        assert_eq!(
            mean_ci95(&[4.0]),
            Some(MeanCi {
                n: 1,
                mean: 4.0,
                ci95: None
            })
        );
        let c = mean_ci95(&[2.5, 2.5, 2.5]).unwrap();
        assert_eq!((c.mean, c.ci95), (2.5, Some(0.0)));
    }

    #[test]
    fn worked_example() {
        // 1..=5: mean 3, s² = 2.5, s/√n = √0.5, t(4) = 2.776.
        let c = mean_ci95(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!(c.n, 5);
        assert!((c.mean - 3.0).abs() < 1e-12);
        assert!((c.ci95.unwrap() - 2.776 * 0.5f64.sqrt()).abs() < 1e-12);
        // Two values 0 and 2: s = √2, s/√2 = 1, t(1) = 12.706.
        let c = mean_ci95(&[0.0, 2.0]).unwrap();
        assert!((c.ci95.unwrap() - 12.706).abs() < 1e-12);
    }

    #[test]
    fn quantiles_fall_with_the_degrees_of_freedom_and_never_below_normal() {
        let mut last = f64::INFINITY;
        for df in 1..2000 {
            let t = t_quantile_975(df).unwrap();
            assert!(t <= last, "df {df}");
            assert!(t >= 1.96, "df {df}");
            last = t;
        }
        assert_eq!(t_quantile_975(0), None);
        assert_eq!(t_quantile_975(19), Some(2.093));
    }
}
