//! Piecewise-constant distributions for importance sampling: a 1D one over
//! n cells of [0, 1) (or n discrete items) and a 2D one over an image
//! (a marginal over rows, a conditional within each row), as pbrt builds
//! them for environment maps.
//!
//! Cell i of f has probability f_i / Σf; the continuous density on [0, 1) is
//! p(x) = f_i / (Σf / n) in cell i.

use glam::Vec2;

use crate::sampling::ONE_MINUS_EPSILON;

/// Up to this many cells `sample_discrete` compares u with all the inner
/// bounds of the cdf at once instead of searching them by halves (fewer
/// instructions, no branch on u; the same cell).
const LINEAR_SEARCH: usize = 8;

/// A piecewise-constant density proportional to non-negative weights.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution1D {
    func: Vec<f32>,
    /// cdf[i] = Σ_{j<i} f_j / Σf; cdf[n] = 1.
    cdf: Vec<f32>,
    /// For n ≤ [`LINEAR_SEARCH`] cells, the inner bounds cdf[1..n] padded
    /// with +∞ (which no u reaches).
    few: Option<[f32; LINEAR_SEARCH]>,
    /// Σf / n, the integral of the step function over [0, 1).
    integral: f32,
}

impl Distribution1D {
    /// `None` when no weight is positive (or any is negative or not finite).
    pub fn new(func: Vec<f32>) -> Option<Self> {
        if func.is_empty() || func.iter().any(|f| !(f.is_finite() && *f >= 0.0)) {
            return None;
        }
        let mut cdf = Vec::with_capacity(func.len() + 1);
        let mut sum = 0.0f64;
        cdf.push(0.0);
        for &f in &func {
            sum += f as f64;
            cdf.push(sum);
        }
        if sum <= 0.0 {
            return None;
        }
        let n = func.len();
        let cdf: Vec<f32> = cdf.iter().map(|&c| (c / sum) as f32).collect();
        let few = (n <= LINEAR_SEARCH).then(|| {
            let mut bounds = [f32::INFINITY; LINEAR_SEARCH];
            bounds[..n - 1].copy_from_slice(&cdf[1..n]);
            bounds
        });
        Some(Self {
            cdf,
            few,
            integral: (sum / n as f64) as f32,
            func,
        })
    }

    pub fn len(&self) -> usize {
        self.func.len()
    }

    pub fn is_empty(&self) -> bool {
        self.func.is_empty()
    }

    /// Σf / n.
    pub fn integral(&self) -> f32 {
        self.integral
    }

    /// The cell u falls in, its probability and u rescaled to [0, 1) within it.
    #[inline(always)]
    pub fn sample_discrete(&self, u: f32) -> (usize, f32, f32) {
        let n = self.func.len();
        // The last cell whose cdf is ≤ u: for a few cells (an area light of
        // two triangles) the count of the inner bounds ≤ u (the cdf does not
        // decrease), without a branch on u; a binary search for many.
        let i = if let Some(bounds) = &self.few {
            bounds.iter().map(|&c| (c <= u) as usize).sum()
        } else {
            (self.cdf.partition_point(|&c| c <= u) - 1).min(n - 1)
        };
        let (lo, hi) = (self.cdf[i], self.cdf[i + 1]);
        let rest = if hi > lo {
            ((u - lo) / (hi - lo)).clamp(0.0, ONE_MINUS_EPSILON)
        } else {
            0.0
        };
        (i, hi - lo, rest)
    }

    /// Probability of cell i.
    pub fn discrete_pdf(&self, i: usize) -> f32 {
        self.func[i] / (self.integral * self.func.len() as f32)
    }

    /// x ∈ [0, 1) with density p(x), the density and the cell.
    pub fn sample_continuous(&self, u: f32) -> (f32, f32, usize) {
        let (i, _, rest) = self.sample_discrete(u);
        let x = ((i as f32 + rest) / self.func.len() as f32).min(ONE_MINUS_EPSILON);
        (x, self.func[i] / self.integral, i)
    }

    /// p(x) for x ∈ [0, 1).
    pub fn pdf(&self, x: f32) -> f32 {
        let i = ((x * self.func.len() as f32) as usize).min(self.func.len() - 1);
        self.func[i] / self.integral
    }
}

/// A piecewise-constant density over [0, 1)² from a row-major grid of
/// weights (`width` × `height`, rows along v).
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution2D {
    rows: Vec<Option<Distribution1D>>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// `None` when no weight is positive.
    pub fn new(weights: &[f32], width: usize, height: usize) -> Option<Self> {
        assert_eq!(weights.len(), width * height);
        let rows: Vec<Option<Distribution1D>> = weights
            .chunks_exact(width)
            .map(|row| Distribution1D::new(row.to_vec()))
            .collect();
        let marginal = Distribution1D::new(
            rows.iter()
                .map(|r| r.as_ref().map_or(0.0, |d| d.integral()))
                .collect(),
        )?;
        Some(Self { rows, marginal })
    }

    /// (u, v) with density p(u, v), and the density.
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (v, pdf_v, row) = self.marginal.sample_continuous(u.y);
        let conditional = self.rows[row]
            .as_ref()
            .expect("a row of positive marginal has weights");
        let (x, pdf_u, _) = conditional.sample_continuous(u.x);
        (Vec2::new(x, v), pdf_u * pdf_v)
    }

    /// p(u, v).
    pub fn pdf(&self, uv: Vec2) -> f32 {
        let n = self.rows.len();
        let row = ((uv.y * n as f32) as usize).min(n - 1);
        match &self.rows[row] {
            Some(d) => self.marginal.pdf(uv.y) * d.pdf(uv.x),
            None => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;

    #[test]
    fn cells_are_drawn_in_proportion_to_their_weights() {
        let d = Distribution1D::new(vec![1.0, 0.0, 3.0, 4.0]).unwrap();
        let mut counts = [0u32; 4];
        let mut rng = Rng::new(1);
        let n = 80_000;
        for _ in 0..n {
            let (i, p, rest) = d.sample_discrete(rng.f32());
            assert!((0.0..1.0).contains(&rest));
            assert_eq!(p, d.discrete_pdf(i));
            counts[i] += 1;
        }
        assert_eq!(counts[1], 0, "a zero weight is never drawn");
        for (i, w) in [(0, 1.0), (2, 3.0), (3, 4.0)] {
            let want = n as f64 * w / 8.0;
            let sd = (want * (1.0 - w / 8.0)).sqrt();
            assert!(
                (counts[i] as f64 - want).abs() < 4.0 * sd,
                "{i}: {counts:?}"
            );
        }
        assert!(Distribution1D::new(vec![0.0, 0.0]).is_none());
        assert!(Distribution1D::new(vec![1.0, f32::NAN]).is_none());
    }

    #[test]
    fn the_cell_drawn_is_the_last_whose_cdf_is_at_most_u() {
        // Few cells (scanned) and many (searched), with zero weights (equal
        // cdf values) and u exactly on a cdf value.
        let mut rng = Rng::new(4);
        for n in [1usize, 2, 3, 5, 8, 9, 40] {
            let w: Vec<f32> = (0..n)
                .map(|i| if i % 3 == 1 { 0.0 } else { rng.range(0.1, 2.0) })
                .collect();
            let d = Distribution1D::new(w).unwrap();
            let mut us: Vec<f32> = (0..200).map(|_| rng.f32()).collect();
            us.extend(d.cdf[..n].iter().copied());
            for u in us {
                let want = (0..n).filter(|&i| d.cdf[i] <= u).max().unwrap();
                assert_eq!(d.sample_discrete(u).0, want, "n {n}, u {u}");
            }
        }
    }

    #[test]
    fn the_2d_density_integrates_to_one_and_matches_the_samples() {
        let (w, h) = (8, 4);
        let weights: Vec<f32> = (0..w * h).map(|i| ((i * 7) % 5) as f32).collect();
        let d = Distribution2D::new(&weights, w, h).unwrap();
        // ∫ p = Σ_cells p · (1/w)(1/h) = 1.
        let mut total = 0.0;
        for j in 0..h {
            for i in 0..w {
                let uv = Vec2::new((i as f32 + 0.5) / w as f32, (j as f32 + 0.5) / h as f32);
                total += d.pdf(uv) / (w * h) as f32;
            }
        }
        assert!((total - 1.0).abs() < 1e-5, "{total}");
        // The density a sample reports is the density at its point, and it
        // lands in a cell of positive weight.
        let mut rng = Rng::new(3);
        for _ in 0..10_000 {
            let (uv, pdf) = d.sample(Vec2::new(rng.f32(), rng.f32()));
            assert!((pdf - d.pdf(uv)).abs() <= 1e-4 * pdf, "{uv} {pdf}");
            let cell = (uv.y * h as f32) as usize * w + (uv.x * w as f32) as usize;
            assert!(weights[cell] > 0.0);
        }
    }
}
