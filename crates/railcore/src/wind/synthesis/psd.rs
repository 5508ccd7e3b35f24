//! The tabulated one-sided spectrum a synthesis draws its line amplitudes from
//! ([`TabulatedPsd`]), and the check of a frequency axis that the tabulated coherence
//! shares. Relies on [`crate::error`] only.

use crate::error::{Error, Result, all_finite, non_negative};

/// A one-sided PSD `S(n)` in (unit)²/Hz given at tabulated frequencies (Hz).
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedPsd {
    freqs: Vec<f64>,
    values: Vec<f64>,
}

impl TabulatedPsd {
    /// Validates and stores the table: same length ≥ 2, all finite, `freqs` strictly
    /// increasing and ≥ 0 (Hz), `values` ≥ 0.
    pub fn new(freqs: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        if freqs.len() < 2 {
            return Err(Error::ShapeMismatch {
                name: "freqs",
                found: freqs.len(),
                expected: 2,
            });
        }
        if values.len() != freqs.len() {
            return Err(Error::ShapeMismatch {
                name: "values",
                found: values.len(),
                expected: freqs.len(),
            });
        }
        check_frequency_grid("freqs", &freqs)?;
        all_finite("values", &values)?;
        if let Some(&v) = values.iter().find(|&&v| v < 0.0) {
            return Err(Error::InvalidArgument {
                name: "values",
                value: v,
                reason: "a PSD must be >= 0",
            });
        }
        Ok(Self { freqs, values })
    }

    /// The tabulated frequencies (Hz).
    pub fn freqs(&self) -> &[f64] {
        &self.freqs
    }

    /// The tabulated values ((unit)²/Hz).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// `S(n)` by linear interpolation; zero outside `[freqs[0], freqs[last]]` (and for NaN).
    pub fn value(&self, n: f64) -> f64 {
        let i = self.freqs.partition_point(|&f| f <= n);
        self.interpolate(i, n)
    }

    /// `∫ S dn` over the table by the trapezoidal rule (exact for the linear interpolant).
    pub fn integral(&self) -> f64 {
        let f = &self.freqs;
        let v = &self.values;
        (1..f.len())
            .map(|i| 0.5 * (v[i] + v[i - 1]) * (f[i] - f[i - 1]))
            .sum()
    }

    /// Interpolation given `i` = number of tabulated frequencies `<= n`.
    fn interpolate(&self, i: usize, n: f64) -> f64 {
        let (f, v) = (&self.freqs, &self.values);
        let last = f.len() - 1;
        if i == 0 || n.is_nan() || n > f[last] {
            0.0
        } else if i > last {
            v[last]
        } else {
            v[i - 1] + (v[i] - v[i - 1]) * ((n - f[i - 1]) / (f[i] - f[i - 1]))
        }
    }

    /// `out[q] = S((first + q)·step)`: one sweep through the table instead of one search
    /// per line.
    pub(super) fn fill_lines(&self, step: f64, first: usize, out: &mut [f64]) {
        let f = &self.freqs;
        let mut i = f.partition_point(|&x| x <= first as f64 * step);
        for (q, o) in out.iter_mut().enumerate() {
            let n = (first + q) as f64 * step;
            while i < f.len() && f[i] <= n {
                i += 1;
            }
            *o = self.interpolate(i, n);
        }
    }
}

/// Checks a frequency axis: finite, ≥ 0 and strictly increasing.
pub(super) fn check_frequency_grid(name: &'static str, freqs: &[f64]) -> Result<()> {
    all_finite(name, freqs)?;
    if let Some(&f) = freqs.first() {
        non_negative(name, f)?;
    }
    match freqs.windows(2).find(|w| w[1] <= w[0]) {
        Some(w) => Err(Error::InvalidArgument {
            name,
            value: w[1],
            reason: "frequencies must be strictly increasing",
        }),
        None => Ok(()),
    }
}
