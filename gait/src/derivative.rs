//! Finite-difference derivatives of evenly sampled, filtered signals, as
//! Winter computes his velocities and accelerations (Winter 2009, chapter
//! 3): central differences inside, second-order one-sided differences at
//! the first and last samples. All are exact for quadratics.

/// First derivative of `x` sampled every `h` s (unit of x per s).
pub fn first(x: &[f64], h: f64) -> Vec<f64> {
    let n = x.len();
    assert!(n >= 4, "derivatives need at least 4 samples");
    (0..n)
        .map(|i| match i {
            0 => (-3.0 * x[0] + 4.0 * x[1] - x[2]) / (2.0 * h),
            i if i == n - 1 => (3.0 * x[i] - 4.0 * x[i - 1] + x[i - 2]) / (2.0 * h),
            i => (x[i + 1] - x[i - 1]) / (2.0 * h),
        })
        .collect()
}

/// Second derivative of `x` sampled every `h` s (unit of x per s^2).
pub fn second(x: &[f64], h: f64) -> Vec<f64> {
    let n = x.len();
    assert!(n >= 4, "derivatives need at least 4 samples");
    (0..n)
        .map(|i| match i {
            0 => (2.0 * x[0] - 5.0 * x[1] + 4.0 * x[2] - x[3]) / (h * h),
            i if i == n - 1 => (2.0 * x[i] - 5.0 * x[i - 1] + 4.0 * x[i - 2] - x[i - 3]) / (h * h),
            i => (x[i + 1] - 2.0 * x[i] + x[i - 1]) / (h * h),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_on_quadratics_and_second_order_on_a_sine() {
        let h = 0.01;
        let x: Vec<f64> = (0..20)
            .map(|i| 3.0 + 2.0 * (i as f64 * h) - 5.0 * (i as f64 * h).powi(2))
            .collect();
        for (i, (v, a)) in first(&x, h).iter().zip(second(&x, h)).enumerate() {
            assert!((v - (2.0 - 10.0 * i as f64 * h)).abs() < 1e-10, "{i}");
            assert!((a + 10.0).abs() < 1e-8, "{i}: {a}");
        }
        // sin at 100 Hz sampling: interior error h^2/6 |x'''| = 1.7e-5.
        let s: Vec<f64> = (0..100).map(|i| (i as f64 * h).sin()).collect();
        let v = first(&s, h);
        for (i, v) in v.iter().enumerate().take(99).skip(1) {
            assert!((v - (i as f64 * h).cos()).abs() < 2e-5);
        }
    }
}
