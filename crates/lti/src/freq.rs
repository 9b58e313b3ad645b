//! Frequency-domain tools: singular-value responses (`sigma`), frequency grids and
//! gain-crossover detection.

use crate::error::{LtiError, Result};
use crate::ss::Ss;

/// `n` points logarithmically spaced from `10^start_exp` to `10^stop_exp` (numpy's `logspace`).
pub fn logspace(start_exp: f64, stop_exp: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![10f64.powf(start_exp)],
        _ => (0..n)
            .map(|k| 10f64.powf(start_exp + (stop_exp - start_exp) * k as f64 / (n - 1) as f64))
            .collect(),
    }
}

/// Singular values of `G(jω)` for each ω of `omegas_rad_s`: the outer index is the
/// frequency, the inner vector the singular values in nonincreasing order (python-control's
/// `singular_values_response`, transposed). SVDs by `faer`.
pub fn sigma(sys: &Ss, omegas_rad_s: &[f64]) -> Result<Vec<Vec<f64>>> {
    omegas_rad_s
        .iter()
        .map(|&w| sys.freqresp(w)?.singular_values())
        .collect()
}

/// Largest singular value of `G(jω)`.
pub fn sigma_max(sys: &Ss, omega_rad_s: f64) -> Result<f64> {
    Ok(sys
        .freqresp(omega_rad_s)?
        .singular_values()?
        .first()
        .copied()
        .unwrap_or(0.0))
}

/// Gain crossover of a system: the first ω of the grid interval `[omega_min, omega_max]`
/// (scanned on `n_grid` log-spaced points) where σ_max(G(jω)) crosses 1, refined to relative
/// precision 1e-12 in ω. `None` when σ_max − 1 keeps one sign on the grid.
pub fn gain_crossover(
    sys: &Ss,
    omega_min: f64,
    omega_max: f64,
    n_grid: usize,
) -> Result<Option<f64>> {
    crossing_of(|w| sigma_max(sys, w), 1.0, omega_min, omega_max, n_grid)
}

/// First ω in `[omega_min, omega_max]` where `f(ω)` crosses `level`, for any function of
/// frequency (e.g. σ_max of a loop built pointwise from complex matrices): a scan on `n_grid`
/// log-spaced points, then a safeguarded secant (Illinois) iteration in log ω.
pub fn crossing_of(
    mut f: impl FnMut(f64) -> Result<f64>,
    level: f64,
    omega_min: f64,
    omega_max: f64,
    n_grid: usize,
) -> Result<Option<f64>> {
    if !(omega_min > 0.0 && omega_max > omega_min && omega_max.is_finite()) || n_grid < 2 {
        return Err(LtiError::InvalidArgument(format!(
            "frequency window [{omega_min}, {omega_max}] with {n_grid} points"
        )));
    }
    let grid = logspace(omega_min.log10(), omega_max.log10(), n_grid);
    let mut prev_w = grid[0];
    let mut prev_g = f(prev_w)? - level;
    if prev_g == 0.0 {
        return Ok(Some(prev_w));
    }
    for &w in &grid[1..] {
        let g = f(w)? - level;
        if g == 0.0 {
            return Ok(Some(w));
        }
        if g.signum() != prev_g.signum() {
            return refine(&mut f, level, prev_w.ln(), prev_g, w.ln(), g).map(Some);
        }
        prev_w = w;
        prev_g = g;
    }
    Ok(None)
}

/// Illinois (modified regula falsi) on `x = ln ω` inside a bracket with a sign change.
fn refine(
    f: &mut impl FnMut(f64) -> Result<f64>,
    level: f64,
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
) -> Result<f64> {
    let mut side = 0i8;
    for _ in 0..200 {
        if (b - a).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs())) {
            break;
        }
        let mut x = (a * fb - b * fa) / (fb - fa);
        if !(x > a.min(b) && x < a.max(b)) {
            x = 0.5 * (a + b);
        }
        let fx = f(x.exp())? - level;
        if fx == 0.0 {
            return Ok(x.exp());
        }
        if fx.signum() == fb.signum() {
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = x;
            fa = fx;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    Ok((0.5 * (a + b)).exp())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tf::Tf;

    #[test]
    fn first_order_loop_crosses_unit_gain_at_sqrt_k2_minus_a2() {
        // |k/(jω + a)| = 1 at ω = sqrt(k² − a²): k = 5, a = 3 gives ω = 4.
        let g = Tf::new(vec![5.0], vec![1.0, 3.0]).unwrap().to_ss().unwrap();
        let w = gain_crossover(&g, 1e-2, 1e3, 50).unwrap().unwrap();
        assert!((w - 4.0).abs() < 1e-10, "{w}");
        let s = sigma(&g, &[4.0]).unwrap();
        assert!((s[0][0] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn no_crossing_when_gain_stays_below_one() {
        let g = Tf::new(vec![0.5], vec![1.0, 1.0]).unwrap().to_ss().unwrap();
        assert_eq!(gain_crossover(&g, 1e-3, 1e3, 30).unwrap(), None);
    }

    #[test]
    fn mimo_sigma_of_diagonal_system_is_sorted_moduli() {
        // diag(2/(s+1), 1/(s+4)) at ω = 1: |2/(1+j)| = √2, |1/(4+j)| = 1/√17
        let g = crate::tf::TfMatrix::from_rows(vec![
            vec![
                Tf::new(vec![2.0], vec![1.0, 1.0]).unwrap(),
                Tf::gain(0.0).unwrap(),
            ],
            vec![
                Tf::gain(0.0).unwrap(),
                Tf::new(vec![1.0], vec![1.0, 4.0]).unwrap(),
            ],
        ])
        .unwrap()
        .to_ss()
        .unwrap();
        let s = sigma(&g, &[1.0]).unwrap();
        assert!((s[0][0] - 2f64.sqrt()).abs() < 1e-13);
        assert!((s[0][1] - 1.0 / 17f64.sqrt()).abs() < 1e-13);
    }
}
