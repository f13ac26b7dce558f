//! Running estimates: the mean of independent samples and its standard
//! error, for the Monte Carlo measurements (albedos) and the statistical
//! tests.

/// Σx and Σx² of the samples so far.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Estimate {
    n: u64,
    sum: f64,
    sum2: f64,
}

impl Estimate {
    /// The estimate of all the samples of `xs`.
    pub fn of(xs: impl IntoIterator<Item = f64>) -> Self {
        let mut e = Self::default();
        for x in xs {
            e.add(x);
        }
        e
    }

    pub fn add(&mut self, x: f64) {
        self.n += 1;
        self.sum += x;
        self.sum2 += x * x;
    }

    /// x̄ = Σx / n.
    pub fn mean(&self) -> f64 {
        self.sum / self.n.max(1) as f64
    }

    /// √((Σx²/n − x̄²) / n): the standard error of x̄.
    pub fn standard_error(&self) -> f64 {
        let n = self.n.max(1) as f64;
        let mean = self.mean();
        ((self.sum2 / n - mean * mean).max(0.0) / n).sqrt()
    }

    /// (mean, standard error).
    pub fn result(&self) -> (f64, f64) {
        (self.mean(), self.standard_error())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_standard_error_of_known_samples() {
        // 1, 2, 3, 4: mean 2.5, population variance 1.25, error √(1.25/4).
        let e = Estimate::of([1.0, 2.0, 3.0, 4.0]);
        assert_eq!(e.mean(), 2.5);
        assert!((e.standard_error() - (1.25f64 / 4.0).sqrt()).abs() < 1e-15);
        assert_eq!(Estimate::default().result(), (0.0, 0.0));
    }
}
