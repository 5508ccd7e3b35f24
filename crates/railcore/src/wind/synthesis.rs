//! Spectral-representation synthesis of turbulence time histories (physics §8).
//!
//! Owns: tabulated one-sided spectra ([`TabulatedPsd`]), the time/frequency grid
//! ([`Sampling`]), one scalar process ([`synthesize`], §8.1), the hold of a coarse process
//! onto the integrator step ([`hold`], §9) and multi-point fields along a line
//! ([`synthesize_field`], §8.3–§8.4). Relies on [`crate::rng`] for the seeded phases, on
//! [`crate::linalg`] for the dense factorizations (faer stays behind it), on realfft for
//! the inverse FFTs and on rayon for an explicit, per-call thread pool. It touches no other
//! module.
//!
//! # Conventions and grid (shared by every function here)
//!
//! * One-sided PSD in Hz, `σ² = ∫₀^∞ S(n) dn`; SI units.
//! * FFT length `M` = [`Sampling::fft_len`]: the smallest **even** number `≥ n_steps`
//!   whose prime factors are all ≤ 7 (FFT-friendly; `M = n_steps` for the usual
//!   `n_steps = 12 000`, `2^20`, ...). Period `T0 = M·dt`, line spacing `Δn = 1/(M·dt)`,
//!   the output is the first `n_steps` samples of the period.
//! * Lines `n_k = k·Δn`, `k = 1..=N` with `N = M/2 − 1` ([`Sampling::n_lines`]). The
//!   mean line `k = 0` is zero (zero-mean process) and the Nyquist line `k = M/2` is left
//!   out: a cosine at Nyquist has a variance that depends on its phase, and without it the
//!   temporal variance over one period is exactly `Σ_k S(n_k) Δn`.
//! * Phase of line `k` of a stream = draw `k − 1` of that stream ([`crate::rng`]); so the
//!   same stream gives the same phases whatever the spectrum (runs with and without the
//!   spanwise correlation share their phases, physics §8.2).
//! * Field point `j` (caller's order) draws its phases from
//!   `Stream::in_domain(seed, Domain::WIND_FIELD, j)`; the result does not depend on the
//!   thread count or on the order of the points (threaded output is bitwise equal to
//!   serial output).

use crate::error::{Error, Result, all_finite, non_negative, positive};
use crate::linalg::{self, Factor, FactorMethod};
use crate::memory;
use crate::rng::{self, Domain, Stream};
use num_complex::Complex64;
use rayon::prelude::*;
use realfft::{ComplexToReal, RealFftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

// ---------------------------------------------------------------------------------------
// Tabulated spectrum
// ---------------------------------------------------------------------------------------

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
    fn fill_lines(&self, step: f64, first: usize, out: &mut [f64]) {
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
fn check_frequency_grid(name: &'static str, freqs: &[f64]) -> Result<()> {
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

// ---------------------------------------------------------------------------------------
// Sampling grid
// ---------------------------------------------------------------------------------------

/// Upper bound on `n_steps`, so that a huge `duration/dt` is an error, not an abort.
const MAX_STEPS: usize = 1 << 36;

/// What the synthesized values are called in an allocation error.
const FIELD: &str = "synthesized field (points × samples)";

/// The output time grid: `n_steps` samples `t_p = p·dt`, `p = 0..n_steps` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    pub dt: f64,
    pub n_steps: usize,
}

impl Sampling {
    /// The grid covering `duration` (s) with step `dt` (s): `n_steps = round(duration/dt)`
    /// when `duration/dt` is an integer within 1e-9 relative, else `ceil(duration/dt)`;
    /// at least 2.
    pub fn new(dt: f64, duration: f64) -> Result<Self> {
        positive("dt", dt)?;
        positive("duration", duration)?;
        let ratio = duration / dt;
        let rounded = ratio.round();
        let steps = if (ratio - rounded).abs() <= 1e-9 * rounded {
            rounded
        } else {
            ratio.ceil()
        };
        if steps > MAX_STEPS as f64 {
            return Err(Error::InvalidArgument {
                name: "duration",
                value: duration,
                reason: "duration/dt exceeds 2^36 samples",
            });
        }
        Self::from_steps(dt, (steps as usize).max(2))
    }

    /// The grid of `n_steps` samples (2 ≤ n_steps ≤ 2^36) with step `dt` (s).
    pub fn from_steps(dt: f64, n_steps: usize) -> Result<Self> {
        let s = Self { dt, n_steps };
        s.validate()?;
        Ok(s)
    }

    /// FFT length `M`: the smallest even 7-smooth number `≥ n_steps`.
    pub fn fft_len(&self) -> usize {
        let mut m = self.n_steps + self.n_steps % 2;
        while !is_7_smooth(m) {
            m += 2;
        }
        m
    }

    /// Line spacing `Δn = 1/(M·dt)` (Hz).
    pub fn df(&self) -> f64 {
        1.0 / (self.fft_len() as f64 * self.dt)
    }

    /// Period `T0 = M·dt` (s) of the synthesized processes.
    pub fn period(&self) -> f64 {
        self.fft_len() as f64 * self.dt
    }

    /// Number of frequency lines `N = M/2 − 1` (the mean and Nyquist lines are excluded).
    pub fn n_lines(&self) -> usize {
        self.fft_len() / 2 - 1
    }

    /// Checks a grid built by hand (the fields are public).
    fn validate(&self) -> Result<()> {
        positive("sampling.dt", self.dt)?;
        if self.n_steps < 2 || self.n_steps > MAX_STEPS {
            return Err(Error::InvalidArgument {
                name: "sampling.n_steps",
                value: self.n_steps as f64,
                reason: "must be in [2, 2^36]",
            });
        }
        Ok(())
    }
}

fn is_7_smooth(mut m: usize) -> bool {
    for p in [2, 3, 5, 7] {
        while m.is_multiple_of(p) {
            m /= p;
        }
    }
    m == 1
}

// ---------------------------------------------------------------------------------------
// FFT plumbing
// ---------------------------------------------------------------------------------------

thread_local! {
    /// One planner per calling thread: plans (twiddles) are reused across calls.
    static PLANNER: RefCell<RealFftPlanner<f64>> = RefCell::new(RealFftPlanner::new());
}

type InverseFft = Arc<dyn ComplexToReal<f64>>;

fn plan_inverse(len: usize) -> InverseFft {
    PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(len))
}

/// Scratch of one inverse real FFT; one per worker, reused for every row it handles.
struct FftScratch {
    fft: InverseFft,
    /// Full-period signal, used only when the output is shorter than the period.
    signal: Vec<f64>,
    scratch: Vec<Complex64>,
}

impl FftScratch {
    fn new(fft: &InverseFft) -> Self {
        Self {
            fft: Arc::clone(fft),
            signal: Vec::new(),
            scratch: fft.make_scratch_vec(),
        }
    }

    /// Inverse transform of `spectrum` (`len/2 + 1` bins, destroyed); the first
    /// `out.len()` samples of the period go to `out`.
    fn inverse_into(&mut self, spectrum: &mut [Complex64], out: &mut [f64]) -> Result<()> {
        let len = self.fft.len();
        let found = spectrum.len();
        let fft_error = |_: realfft::FftError| Error::ShapeMismatch {
            name: "fft buffer",
            found,
            expected: len / 2 + 1,
        };
        if out.len() == len {
            return self
                .fft
                .process_with_scratch(spectrum, out, &mut self.scratch)
                .map_err(fft_error);
        }
        self.signal.resize(len, 0.0);
        self.fft
            .process_with_scratch(spectrum, &mut self.signal, &mut self.scratch)
            .map_err(fft_error)?;
        out.copy_from_slice(&self.signal[..out.len()]);
        Ok(())
    }
}

/// An FFT scratch with its own spectrum buffer.
struct FftWork {
    spectrum: Vec<Complex64>,
    scratch: FftScratch,
}

impl FftWork {
    fn new(fft: &InverseFft) -> Self {
        Self {
            spectrum: fft.make_input_vec(),
            scratch: FftScratch::new(fft),
        }
    }

    /// Inverse transform of `self.spectrum` (destroyed) into `out` (first samples).
    fn inverse_into(&mut self, out: &mut [f64]) -> Result<()> {
        self.scratch.inverse_into(&mut self.spectrum, out)
    }
}

/// Rejects overflowing PSDs: the output must never carry NaN or infinity.
fn check_output(values: &[f64]) -> Result<()> {
    all_finite("synthesized output (PSD too large?)", values)
}

// ---------------------------------------------------------------------------------------
// One process (physics §8.1)
// ---------------------------------------------------------------------------------------

/// One zero-mean Gaussian-like process with one-sided PSD `psd` (unit²/Hz) on `sampling`,
/// physics §8.1: `X(p·dt) = Σ_{k=1}^{N} sqrt(2 S(n_k) Δn) cos(2π n_k p·dt + φ_k)`, by one
/// inverse real FFT of length `M` (see the module docs for `M`, `Δn`, `N`).
///
/// `φ_k` is draw `k − 1` of `stream`, so the same stream gives the same phases for any
/// PSD: `synthesize(4·S) == 2·synthesize(S)` exactly. Over one full period (`n_steps = M`)
/// the temporal mean is 0 and the temporal variance is `Σ_k S(n_k) Δn`.
pub fn synthesize(psd: &TabulatedPsd, sampling: Sampling, stream: Stream) -> Result<Vec<f64>> {
    sampling.validate()?;
    let fft = plan_inverse(sampling.fft_len());
    let mut work = FftWork::new(&fft);
    let n_lines = sampling.n_lines();
    let dn = sampling.df();
    let lines = &mut work.spectrum[1..=n_lines];
    rng::unit_phasors(stream, lines);
    let mut s = vec![0.0; n_lines];
    psd.fill_lines(dn, 1, &mut s);
    for (c, &s_k) in lines.iter_mut().zip(&s) {
        // c2r doubles lines 1..M/2-1: input sqrt(2SΔn)/2 = sqrt(SΔn/2).
        *c *= (0.5 * s_k * dn).sqrt();
    }
    let mut out = vec![0.0; sampling.n_steps];
    work.inverse_into(&mut out)?;
    check_output(&out)?;
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// Hold onto the integration step (physics §9)
// ---------------------------------------------------------------------------------------

/// How a process sampled at `Δt_w` is carried between its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Hold {
    /// `F(t) = F(t_j)` for `t ∈ [t_j, t_j + Δt_w)` (the paper's update scheme, §9).
    #[default]
    ZeroOrder,
    /// Linear interpolation between samples; the last sample is held.
    Linear,
}

/// Resamples `samples` (given at `t_j = j·dt_w`, s) onto `t_i = i·h`, `i = 0..n_out`.
/// `dt_w` must be an integer multiple of `h` (within 1e-9 relative), else
/// `InvalidArgument` naming `dt_w`. Past the last sample the last value is held.
pub fn hold(samples: &[f64], dt_w: f64, h: f64, n_out: usize, mode: Hold) -> Result<Vec<f64>> {
    positive("dt_w", dt_w)?;
    positive("h", h)?;
    if samples.is_empty() {
        return Err(Error::ShapeMismatch {
            name: "samples",
            found: 0,
            expected: 1,
        });
    }
    all_finite("samples", samples)?;
    let ratio = dt_w / h;
    let r = ratio.round();
    if r < 1.0 || (ratio - r).abs() > 1e-9 * r || r > MAX_STEPS as f64 {
        return Err(Error::InvalidArgument {
            name: "dt_w",
            value: dt_w,
            reason: "must be an integer multiple of h (within 1e-9 relative)",
        });
    }
    let r = r as usize;
    let last = samples.len() - 1;
    let out = (0..n_out)
        .map(|i| {
            let (j, q) = (i / r, i % r);
            if j >= last {
                samples[last]
            } else {
                match mode {
                    Hold::ZeroOrder => samples[j],
                    Hold::Linear => {
                        let t = q as f64 / r as f64;
                        samples[j] + t * (samples[j + 1] - samples[j])
                    }
                }
            }
        })
        .collect();
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// Multi-point field: public types
// ---------------------------------------------------------------------------------------

/// Coherence between the points of a field.
#[derive(Debug, Clone, PartialEq)]
pub enum FieldCoherence {
    /// `coh(n, Δx) = exp(−decay·n·|Δx|)` with `decay = C/U` (s/m), physics §3.5.
    Davenport { decay: f64 },
    /// Real symmetric matrices with unit diagonal at tabulated frequencies (Hz):
    /// `matrices` is `nf × P × P` row-major in the caller's point order. Linear
    /// interpolation in frequency, the end matrices held outside the table.
    Tabulated { freqs: Vec<f64>, matrices: Vec<f64> },
}

/// How the cross-spectral matrix is factored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Factorization {
    /// Markov for `Davenport`, Dense for `Tabulated`.
    #[default]
    Auto,
    /// The O(P) recursion of physics §8.4 (Davenport only).
    Markov,
    /// Cholesky (eigen fallback) on a coarse frequency grid, factor interpolated between.
    Dense,
}

/// Frequency indexing of the multi-point SRM.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Indexing {
    /// One independent phase per point and line, lines `k·Δn` (Veers; TurbSim, PyConTurb).
    #[default]
    Single,
    /// Deodatis (1996) ergodic double-index form: column `m` (sorted order, 1-based) of
    /// the factor is taken at `n_ml = (l − 1 + m/P)·Δn`, amplitude `sqrt(2Δn)|H_jm(n_ml)|`
    /// for the one-sided S in Hz. Computed with one inverse FFT of length `P·M` per point
    /// (spacing `Δn/P`, period `P·T0`), of which the first `n_steps` samples are kept.
    Double,
}

/// Options of [`synthesize_field`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldOptions {
    pub factorization: Factorization,
    pub indexing: Indexing,
    /// Worker threads (≥ 1; 1 = serial on the calling thread). A private rayon pool is
    /// built per call; the result does not depend on this number.
    pub threads: usize,
    /// Dense path: number of lines (≥ 2) at which the coherence is factored, spaced
    /// geometrically from line 1 to line N (every line if ≥ N); the factor is
    /// interpolated linearly in frequency in between.
    pub coarse_frequencies: usize,
}

impl Default for FieldOptions {
    fn default() -> Self {
        Self {
            factorization: Factorization::Auto,
            indexing: Indexing::Single,
            threads: 1,
            coarse_frequencies: 64,
        }
    }
}

/// What the synthesis did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldReport {
    /// The path taken: `Markov` or `Dense` (never `Auto`).
    pub method: Factorization,
    pub indexing: Indexing,
    /// Frequencies at which a dense factorization was computed (0 for Markov).
    pub frequencies_factored: usize,
    /// Of those, how many needed the clipped-eigenvalue fallback.
    pub eigen_fallbacks: usize,
    /// Largest clipped share `Σ|λ₋| / Σ|λ|` over the factored frequencies.
    pub max_clipped: f64,
}

/// A synthesized field: `values` is `n_points × n_steps` row-major, rows in the caller's
/// point order.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    pub values: Vec<f64>,
    pub n_points: usize,
    pub n_steps: usize,
    pub report: FieldReport,
}

impl Field {
    /// The time history of point `j` (caller's order); empty if `j` is out of range.
    pub fn point(&self, j: usize) -> &[f64] {
        self.values
            .get(j * self.n_steps..(j + 1) * self.n_steps)
            .unwrap_or(&[])
    }
}

// ---------------------------------------------------------------------------------------
// Multi-point field: validation and set-up
// ---------------------------------------------------------------------------------------

/// Lines per work block: fixed (never derived from the thread count) so that the work
/// split, and hence the result, is the same for any number of threads.
const BLOCK_LINES: usize = 512;

/// Everything the workers share, validated.
struct Setup<'a> {
    x: &'a [f64],
    psd: &'a [TabulatedPsd],
    /// `order[s]` = caller's index of the point at sorted position `s` (stable sort on x).
    order: Vec<usize>,
    /// `position[j]` = sorted position of caller's point `j`.
    position: Vec<usize>,
    sampling: Sampling,
    n_lines: usize,
    dn: f64,
    seed: u64,
    pool: Option<rayon::ThreadPool>,
}

impl Setup<'_> {
    fn n_points(&self) -> usize {
        self.x.len()
    }

    fn psd_of(&self, j: usize) -> &TabulatedPsd {
        if self.psd.len() == 1 {
            &self.psd[0]
        } else {
            &self.psd[j]
        }
    }

    fn stream(&self, j: usize) -> Stream {
        Stream::in_domain(self.seed, Domain::WIND_FIELD, j as u64)
    }

    /// Position along the line of the point at sorted position `s` (m).
    fn x_sorted(&self, s: usize) -> f64 {
        self.x[self.order[s]]
    }
}

fn validate_field(
    x: &[f64],
    psd: &[TabulatedPsd],
    coherence: &FieldCoherence,
    sampling: Sampling,
    options: &FieldOptions,
) -> Result<Factorization> {
    if x.is_empty() {
        return Err(Error::ShapeMismatch {
            name: "x",
            found: 0,
            expected: 1,
        });
    }
    all_finite("x", x)?;
    let span = x.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
        - x.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    if !span.is_finite() {
        return Err(Error::InvalidArgument {
            name: "x",
            value: span,
            reason: "the span of the points must be finite",
        });
    }
    if psd.len() != 1 && psd.len() != x.len() {
        return Err(Error::ShapeMismatch {
            name: "psd",
            found: psd.len(),
            expected: x.len(),
        });
    }
    sampling.validate()?;
    validate_coherence(coherence, x.len())?;
    validate_options(options)?;
    resolve_method(coherence, options.factorization)
}

fn validate_options(options: &FieldOptions) -> Result<()> {
    if options.threads == 0 {
        return Err(Error::InvalidArgument {
            name: "options.threads",
            value: 0.0,
            reason: "must be >= 1 (1 = serial)",
        });
    }
    if options.coarse_frequencies < 2 {
        return Err(Error::InvalidArgument {
            name: "options.coarse_frequencies",
            value: options.coarse_frequencies as f64,
            reason: "must be >= 2",
        });
    }
    Ok(())
}

fn validate_coherence(coherence: &FieldCoherence, p: usize) -> Result<()> {
    match coherence {
        FieldCoherence::Davenport { decay } => non_negative("coherence.decay", *decay).map(|_| ()),
        FieldCoherence::Tabulated { freqs, matrices } => {
            if freqs.is_empty() {
                return Err(Error::ShapeMismatch {
                    name: "coherence.freqs",
                    found: 0,
                    expected: 1,
                });
            }
            check_frequency_grid("coherence.freqs", freqs)?;
            let expected = freqs.len().saturating_mul(p).saturating_mul(p);
            if matrices.len() != expected {
                return Err(Error::ShapeMismatch {
                    name: "coherence.matrices",
                    found: matrices.len(),
                    expected,
                });
            }
            all_finite("coherence.matrices", matrices)?;
            matrices
                .chunks_exact(p * p)
                .try_for_each(|c| check_coherence_matrix(c, p))
        }
    }
}

/// Symmetric with unit diagonal (to 1e-9); positive definiteness is not required (the
/// dense path falls back to clipped eigenvalues and reports it).
fn check_coherence_matrix(c: &[f64], p: usize) -> Result<()> {
    const TOL: f64 = 1e-9;
    for i in 0..p {
        if (c[i * p + i] - 1.0).abs() > TOL {
            return Err(Error::InvalidArgument {
                name: "coherence.matrices",
                value: c[i * p + i],
                reason: "diagonal must be 1",
            });
        }
        for j in 0..i {
            if (c[i * p + j] - c[j * p + i]).abs() > TOL {
                return Err(Error::InvalidArgument {
                    name: "coherence.matrices",
                    value: c[i * p + j],
                    reason: "must be symmetric",
                });
            }
        }
    }
    Ok(())
}

fn resolve_method(coherence: &FieldCoherence, asked: Factorization) -> Result<Factorization> {
    match (coherence, asked) {
        (FieldCoherence::Davenport { .. }, Factorization::Auto) => Ok(Factorization::Markov),
        (FieldCoherence::Tabulated { .. }, Factorization::Auto) => Ok(Factorization::Dense),
        (FieldCoherence::Tabulated { .. }, Factorization::Markov) => Err(Error::UnknownName {
            kind: "factorization for a tabulated coherence",
            value: "Markov".to_string(),
            expected: "Auto, Dense (Markov needs the Davenport coherence)",
        }),
        (_, method) => Ok(method),
    }
}

fn build_setup<'a>(
    x: &'a [f64],
    psd: &'a [TabulatedPsd],
    sampling: Sampling,
    seed: u64,
    threads: usize,
) -> Result<Setup<'a>> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut position = vec![0; x.len()];
    for (s, &j) in order.iter().enumerate() {
        position[j] = s;
    }
    let pool = if threads > 1 {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|_| Error::InvalidArgument {
                name: "options.threads",
                value: threads as f64,
                reason: "could not start a thread pool of this size",
            })?;
        Some(pool)
    } else {
        None
    };
    Ok(Setup {
        x,
        psd,
        order,
        position,
        sampling,
        n_lines: sampling.n_lines(),
        dn: sampling.df(),
        seed,
        pool,
    })
}

/// Runs `f(state, index, item)` over `items`, on the pool if there is one. Each item is
/// computed by one worker with the same arithmetic, so the result is thread-independent.
fn run_each<T, S, I, F>(
    pool: Option<&rayon::ThreadPool>,
    items: &mut [T],
    init: I,
    f: F,
) -> Result<()>
where
    T: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize, &mut T) -> Result<()> + Sync + Send,
{
    match pool {
        Some(pool) => pool.install(|| {
            items
                .par_iter_mut()
                .enumerate()
                .try_for_each_init(&init, |state, (i, item)| f(state, i, item))
        }),
        None => {
            let mut state = init();
            items
                .iter_mut()
                .enumerate()
                .try_for_each(|(i, item)| f(&mut state, i, item))
        }
    }
}

// ---------------------------------------------------------------------------------------
// Multi-point field: entry point
// ---------------------------------------------------------------------------------------

/// A multi-point field along a line (physics §8.3–§8.4): points at `x` (m, any order),
/// one-sided PSDs `psd` (one shared, or one per point), coherence `coherence`, on
/// `sampling`, with the random phases of `seed`.
///
/// Cross-spectral target: `S_jk(n) = sqrt(S_j S_k)·coh_jk(n)`. The factor `H = diag(√S)·L`
/// with `L Lᵀ = coh` is built in the x-sorted order of the points, by the Markov recursion
/// (Davenport) or by dense factorizations ([`Factorization`]); both consume the phases
/// identically, so for the same seed they give the same field up to round-off (and up to
/// the interpolation of the dense factor between its coarse frequencies).
///
/// Errors name the argument: `x` (empty or non-finite), `psd` (length neither 1 nor P),
/// `coherence.*`, `sampling.*`, `options.*`.
pub fn synthesize_field(
    x: &[f64],
    psd: &[TabulatedPsd],
    coherence: &FieldCoherence,
    sampling: Sampling,
    seed: u64,
    options: &FieldOptions,
) -> Result<Field> {
    let method = validate_field(x, psd, coherence, sampling, options)?;
    let setup = build_setup(x, psd, sampling, seed, options.threads)?;
    let decay = match coherence {
        FieldCoherence::Davenport { decay } => *decay,
        FieldCoherence::Tabulated { .. } => 0.0,
    };
    let (values, report) = match (method, options.indexing) {
        (Factorization::Dense, indexing) => {
            let nodes = factor_nodes(&setup, coherence, options.coarse_frequencies)?;
            let report = nodes.report(indexing);
            let values = match indexing {
                Indexing::Single => single_index_dense(&setup, &nodes)?,
                Indexing::Double => double_index(&setup, &Columns::Dense(&nodes))?,
            };
            (values, report)
        }
        (_, indexing) => {
            let values = match indexing {
                Indexing::Single => single_index_markov(&setup, decay)?,
                Indexing::Double => double_index(&setup, &Columns::Markov { decay })?,
            };
            (values, markov_report(indexing))
        }
    };
    check_output(&values)?;
    Ok(Field {
        values,
        n_points: x.len(),
        n_steps: sampling.n_steps,
        report,
    })
}

fn markov_report(indexing: Indexing) -> FieldReport {
    FieldReport {
        method: Factorization::Markov,
        indexing,
        frequencies_factored: 0,
        eigen_fallbacks: 0,
        max_clipped: 0.0,
    }
}

// ---------------------------------------------------------------------------------------
// Single index: frequency blocks, then one inverse FFT per point
// ---------------------------------------------------------------------------------------

/// One line block with its slice of the carry and of every row of a group.
type BlockRows<'a> = (LineBlock, &'a mut [Complex64], Vec<&'a mut [Complex64]>);

/// A run of lines `first..first + len` (1-based line numbers) handled by one worker.
/// `node` is the coarse interval (dense path) the lines lie in.
#[derive(Debug, Clone, Copy)]
struct LineBlock {
    first: usize,
    len: usize,
    node: usize,
}

/// Splits `first..end` into blocks of at most `BLOCK_LINES` lines.
fn push_blocks(blocks: &mut Vec<LineBlock>, first: usize, end: usize, node: usize) {
    let mut k = first;
    while k < end {
        let len = BLOCK_LINES.min(end - k);
        blocks.push(LineBlock {
            first: k,
            len,
            node,
        });
        k += len;
    }
}

/// The coefficients of all points for the lines of each block, block-major: block `b`
/// holds `P × len` values at offset `P·(first − 1)`, row `s` = sorted position `s`.
/// Each entry is the c2r input `sqrt(S_j Δn / 2)·z_j(n_k)`, `z = L·e^{iφ}`.
fn split_blocks<'b>(
    coef: &'b mut [Complex64],
    blocks: &[LineBlock],
    p: usize,
) -> Vec<(LineBlock, &'b mut [Complex64])> {
    let mut rest = coef;
    let mut out = Vec::with_capacity(blocks.len());
    for b in blocks {
        let (head, tail) = rest.split_at_mut(b.len * p);
        out.push((*b, head));
        rest = tail;
    }
    out
}

/// One inverse FFT per point: gathers the point's row from every block, transforms, keeps
/// the first `n_steps` samples. Rows come out in the caller's order.
fn inverse_per_point(
    setup: &Setup<'_>,
    coef: &[Complex64],
    blocks: &[LineBlock],
) -> Result<Vec<f64>> {
    let (p, n_steps) = (setup.n_points(), setup.sampling.n_steps);
    let fft = plan_inverse(setup.sampling.fft_len());
    let mut values = memory::zeros(FIELD, memory::count(FIELD, p, n_steps)?)?;
    let mut rows: Vec<&mut [f64]> = values.chunks_mut(n_steps).collect();
    run_each(
        setup.pool.as_ref(),
        &mut rows,
        || FftWork::new(&fft),
        |work, j, row| {
            let s = setup.position[j];
            work.spectrum.fill(Complex64::new(0.0, 0.0));
            for b in blocks {
                let start = p * (b.first - 1) + s * b.len;
                work.spectrum[b.first..b.first + b.len]
                    .copy_from_slice(&coef[start..start + b.len]);
            }
            work.inverse_into(row)
        },
    )?;
    Ok(values)
}

/// Multiplies row `s` of a block by `sqrt(S_j(n_k) Δn / 2)` (the c2r doubling turns this
/// into the amplitude `sqrt(2 S Δn)` of §8.1).
fn scale_block(setup: &Setup<'_>, b: &LineBlock, chunk: &mut [Complex64], amp: &mut [f64]) {
    let shared = setup.psd.len() == 1;
    if shared {
        fill_amplitudes(setup.psd_of(0), setup.dn, b.first, amp);
    }
    for (s, row) in chunk.chunks_exact_mut(b.len).enumerate() {
        if !shared {
            fill_amplitudes(setup.psd_of(setup.order[s]), setup.dn, b.first, amp);
        }
        for (c, &a) in row.iter_mut().zip(amp.iter()) {
            *c *= a;
        }
    }
}

fn fill_amplitudes(psd: &TabulatedPsd, dn: f64, first: usize, amp: &mut [f64]) {
    psd.fill_lines(dn, first, amp);
    for a in amp.iter_mut() {
        *a = (0.5 * *a * dn).sqrt();
    }
}

/// Sorted points per group of the Markov path: the group's spectra (`GROUP × (M/2+1)`
/// complex) are one reused buffer, so the path allocates little beyond its output.
const GROUP: usize = 32;

/// Markov path, physics §8.4, on the normalised `z_j = c_j / sqrt(S_j Δn)`:
/// `z_1 = e^{iφ_1}`, `z_j = ρ_j z_{j−1} + sqrt(1 − ρ_j²) e^{iφ_j}`,
/// `ρ_j = exp(−decay·n·(x_j − x_{j−1}))` in sorted order. Working on `z` avoids the
/// division by `S_{j−1}` (which may be 0); coincident points get `ρ = 1`.
///
/// The sorted points go in groups of `GROUP`: (a) phases and recursion, in parallel over
/// blocks of lines, carrying `z` of the group's last point to the next group; (b) scaling
/// by `sqrt(S_j Δn / 2)` and the inverse FFT, in place, in parallel over points.
fn single_index_markov(setup: &Setup<'_>, decay: f64) -> Result<Vec<f64>> {
    let (p, n_lines, n_steps) = (setup.n_points(), setup.n_lines, setup.sampling.n_steps);
    let fft = plan_inverse(setup.sampling.fft_len());
    let width = n_lines + 2;
    let mut blocks = Vec::new();
    push_blocks(&mut blocks, 1, n_lines + 1, 0);
    let shared_amp = (setup.psd.len() == 1).then(|| {
        let mut amp = vec![0.0; n_lines];
        fill_amplitudes(setup.psd_of(0), setup.dn, 1, &mut amp);
        amp
    });
    let mut values = memory::zeros(FIELD, memory::count(FIELD, p, n_steps)?)?;
    let mut rows: Vec<(usize, &mut [f64])> = values
        .chunks_mut(n_steps)
        .enumerate()
        .map(|(j, r)| (setup.position[j], r))
        .collect();
    rows.sort_by_key(|(s, _)| *s);
    let mut spectra = vec![Complex64::new(0.0, 0.0); GROUP.min(p) * width];
    let mut carry = vec![Complex64::new(0.0, 0.0); n_lines];
    for (g, group_rows) in rows.chunks_mut(GROUP).enumerate() {
        let group = &mut spectra[..group_rows.len() * width];
        markov_group(setup, decay, &blocks, g * GROUP, group, &mut carry)?;
        let mut items: Vec<(&mut [Complex64], &mut [f64])> = group
            .chunks_exact_mut(width)
            .zip(group_rows.iter_mut())
            .map(|(spec, (_, out))| (spec, &mut **out))
            .collect();
        run_each(
            setup.pool.as_ref(),
            &mut items,
            || (FftScratch::new(&fft), vec![0.0; n_lines]),
            |(work, amp), i, (spec, out)| {
                let j = setup.order[g * GROUP + i];
                let amp = match &shared_amp {
                    Some(shared) => &shared[..],
                    None => {
                        fill_amplitudes(setup.psd_of(j), setup.dn, 1, amp);
                        &amp[..]
                    }
                };
                for (c, &a) in spec[1..=n_lines].iter_mut().zip(amp) {
                    *c *= a;
                }
                spec[0] = Complex64::new(0.0, 0.0);
                spec[n_lines + 1] = Complex64::new(0.0, 0.0);
                work.inverse_into(spec, out)
            },
        )?;
    }
    Ok(values)
}

/// Stage (a) of [`single_index_markov`] for the sorted points `s0..s0 + rows`: fills lines
/// `1..=N` of each row of `group` (row width `N + 2`) with `z`, and leaves in `carry` the
/// `z` of the group's last point.
fn markov_group(
    setup: &Setup<'_>,
    decay: f64,
    blocks: &[LineBlock],
    s0: usize,
    group: &mut [Complex64],
    carry: &mut [Complex64],
) -> Result<()> {
    let width = setup.n_lines + 2;
    // Cut every row (and the carry) into the line blocks: work[b] = (carry, rows) of block b.
    let mut work: Vec<BlockRows<'_>> = Vec::new();
    let mut carry_rest = carry;
    for b in blocks {
        let (head, tail) = carry_rest.split_at_mut(b.len);
        work.push((*b, head, Vec::with_capacity(group.len() / width)));
        carry_rest = tail;
    }
    for row in group.chunks_exact_mut(width) {
        let mut rest = &mut row[1..=setup.n_lines];
        for (b, _, segments) in work.iter_mut() {
            let (head, tail) = std::mem::take(&mut rest).split_at_mut(b.len);
            segments.push(head);
            rest = tail;
        }
    }
    run_each(
        setup.pool.as_ref(),
        &mut work,
        || (),
        |_, _, (b, carry, segments)| {
            markov_block(setup, decay, b, s0, carry, segments);
            Ok(())
        },
    )
}

/// The Markov recursion for the lines of one block and the sorted points `s0..`: each
/// segment receives the phasors of its point, then `z_s = ρ z_{s−1} + sqrt(1 − ρ²) z_s`;
/// `carry` holds `z_{s0−1}` on entry and the last point's `z` on exit.
fn markov_block(
    setup: &Setup<'_>,
    decay: f64,
    b: &LineBlock,
    s0: usize,
    carry: &mut [Complex64],
    segments: &mut [&mut [Complex64]],
) {
    for i in 0..segments.len() {
        let s = s0 + i;
        let (before, after) = segments.split_at_mut(i);
        let Some(row) = after.first_mut() else {
            break;
        };
        rng::unit_phasors_from(setup.stream(setup.order[s]), (b.first - 1) as u64, row);
        if s == 0 {
            continue;
        }
        let prev: &[Complex64] = match before.last() {
            Some(prev) => prev,
            None => carry,
        };
        let gap = setup.x_sorted(s) - setup.x_sorted(s - 1);
        let mut ladder = RhoLadder::new(decay * gap * setup.dn, b.first);
        for (z, &z_prev) in row.iter_mut().zip(prev) {
            let (rho, innovation) = ladder.next_line();
            *z = z_prev * rho + *z * innovation;
        }
    }
    if let Some(last) = segments.last() {
        carry.copy_from_slice(last);
    }
}

/// `ρ(k) = exp(−rate·k)` and `sqrt(1 − ρ(k)²)` on consecutive lines `k = first, first+1, ...`
/// without two transcendental calls per line (they dominated the Markov path):
/// `ρ(k+1) = r·ρ(k)` and `1 − ρ(k+1)² = (1 − r²) + r²·(1 − ρ(k)²)`, with `r = exp(−rate)`.
/// Every term is positive, so `1 − ρ²` keeps its full relative accuracy as ρ → 1; the
/// drift over one block (≤ `BLOCK_LINES` steps from an exact start) is ~1e-13 relative.
struct RhoLadder {
    rho: f64,
    one_minus_rho2: f64,
    r: f64,
    r2: f64,
    one_minus_r2: f64,
}

impl RhoLadder {
    fn new(rate: f64, first: usize) -> Self {
        let arg = rate * first as f64;
        let r = (-rate).exp();
        Self {
            rho: (-arg).exp(),
            one_minus_rho2: -(-2.0 * arg).exp_m1(),
            r,
            r2: r * r,
            one_minus_r2: -(-2.0 * rate).exp_m1(),
        }
    }

    /// `(ρ, sqrt(1 − ρ²))` at the current line, then steps to the next one.
    fn next_line(&mut self) -> (f64, f64) {
        let out = (self.rho, self.one_minus_rho2.sqrt());
        self.rho *= self.r;
        self.one_minus_rho2 = self.one_minus_r2 + self.r2 * self.one_minus_rho2;
        out
    }
}

// ---------------------------------------------------------------------------------------
// Dense path: coarse factorizations
// ---------------------------------------------------------------------------------------

/// Coherence factors at the coarse lines (sorted point order).
struct Nodes {
    /// Line numbers (1-based, strictly increasing; first 1, last N).
    lines: Vec<usize>,
    factors: Vec<Factor>,
}

impl Nodes {
    fn report(&self, indexing: Indexing) -> FieldReport {
        let eigen: Vec<&Factor> = self
            .factors
            .iter()
            .filter(|f| f.report.method == FactorMethod::Eigen)
            .collect();
        FieldReport {
            method: Factorization::Dense,
            indexing,
            frequencies_factored: self.factors.len(),
            eigen_fallbacks: eigen.len(),
            max_clipped: eigen.iter().map(|f| f.report.clipped).fold(0.0, f64::max),
        }
    }

    /// Interval `a` and weight `t` of the point `u` (in line units) between nodes `a` and
    /// `a + 1`, starting the search at `a` (callers sweep `u` upwards). Outside the node
    /// range the end factor is held (`t` = 0 or 1).
    fn locate(&self, u: f64, mut a: usize) -> (usize, f64) {
        let last = self.lines.len() - 1;
        if last == 0 || u <= self.lines[0] as f64 {
            return (0, 0.0);
        }
        while a + 1 < last && u > self.lines[a + 1] as f64 {
            a += 1;
        }
        let (ka, kb) = (self.lines[a] as f64, self.lines[a + 1] as f64);
        (a, ((u - ka) / (kb - ka)).min(1.0))
    }
}

/// `count` node lines from 1 to `n_lines`, geometric (the coherence varies on a relative
/// frequency scale: exp(−a n Δx)), at least one line apart; every line if `count ≥ n_lines`.
fn node_lines(n_lines: usize, count: usize) -> Vec<usize> {
    if count >= n_lines {
        return (1..=n_lines).collect();
    }
    let ln_n = (n_lines as f64).ln();
    let mut lines: Vec<usize> = Vec::with_capacity(count);
    for i in 0..count {
        let geometric = (ln_n * i as f64 / (count - 1) as f64).exp().round() as usize;
        let next = lines.last().map_or(1, |&k| k + 1);
        lines.push(geometric.max(next).min(n_lines));
    }
    lines
}

/// The coherence matrix at frequency `n` (Hz) in sorted point order.
fn coherence_matrix(setup: &Setup<'_>, coherence: &FieldCoherence, n: f64, out: &mut [f64]) {
    let p = setup.n_points();
    match coherence {
        FieldCoherence::Davenport { decay } => {
            for s in 0..p {
                for t in 0..p {
                    let dx = (setup.x_sorted(s) - setup.x_sorted(t)).abs();
                    out[s * p + t] = (-decay * n * dx).exp();
                }
            }
        }
        FieldCoherence::Tabulated { freqs, matrices } => {
            let i = freqs.partition_point(|&f| f <= n);
            let (lo, hi, t) = if i == 0 {
                (0, 0, 0.0)
            } else if i == freqs.len() {
                (i - 1, i - 1, 0.0)
            } else {
                (i - 1, i, (n - freqs[i - 1]) / (freqs[i] - freqs[i - 1]))
            };
            let (a, b) = (&matrices[lo * p * p..], &matrices[hi * p * p..]);
            for s in 0..p {
                for u in 0..p {
                    let idx = setup.order[s] * p + setup.order[u];
                    out[s * p + u] = a[idx] + t * (b[idx] - a[idx]);
                }
            }
        }
    }
}

/// Factors the coherence at the node lines, in parallel over nodes.
fn factor_nodes(setup: &Setup<'_>, coherence: &FieldCoherence, count: usize) -> Result<Nodes> {
    let p = setup.n_points();
    let lines = node_lines(setup.n_lines, count);
    let constant = matches!(coherence, FieldCoherence::Tabulated { freqs, .. } if freqs.len() == 1);
    let mut slots: Vec<Option<Factor>> = vec![
        None;
        if constant {
            lines.len().min(1)
        } else {
            lines.len()
        }
    ];
    run_each(
        setup.pool.as_ref(),
        &mut slots,
        || vec![0.0; p * p],
        |c, a, slot| {
            let n = lines[a] as f64 * setup.dn;
            coherence_matrix(setup, coherence, n, c);
            let factor = linalg::factor_symmetric(c, p).map_err(|e| match e {
                Error::Factorization { what, .. } => Error::Factorization { what, frequency: n },
                other => other,
            })?;
            *slot = Some(factor);
            Ok(())
        },
    )?;
    let mut factors: Vec<Factor> = slots.into_iter().flatten().collect();
    if constant && let Some(f) = factors.first().cloned() {
        // One tabulated matrix: the same factor at every node, factored once.
        factors.resize(lines.len(), f);
    }
    Ok(Nodes { lines, factors })
}

/// Blocks of the dense path: the lines of each coarse interval, split at `BLOCK_LINES`.
fn dense_blocks(nodes: &Nodes) -> Vec<LineBlock> {
    let mut blocks = Vec::new();
    for (a, w) in nodes.lines.windows(2).enumerate() {
        push_blocks(&mut blocks, w[0], w[1], a);
    }
    if let Some(&last) = nodes.lines.last() {
        push_blocks(&mut blocks, last, last + 1, nodes.lines.len() - 1);
    }
    blocks
}

/// Per-worker buffers of the dense path.
struct DenseWork {
    phasors: Vec<Complex64>,
    phi: Vec<f64>,
    ya: Vec<f64>,
    yb: Vec<f64>,
    amp: Vec<f64>,
}

fn single_index_dense(setup: &Setup<'_>, nodes: &Nodes) -> Result<Vec<f64>> {
    let p = setup.n_points();
    let blocks = dense_blocks(nodes);
    let mut coef = vec![Complex64::new(0.0, 0.0); p * setup.n_lines];
    let mut work = split_blocks(&mut coef, &blocks, p);
    let init = || DenseWork {
        phasors: vec![Complex64::new(0.0, 0.0); BLOCK_LINES],
        phi: vec![0.0; 2 * p * BLOCK_LINES],
        ya: vec![0.0; 2 * p * BLOCK_LINES],
        yb: vec![0.0; 2 * p * BLOCK_LINES],
        amp: vec![0.0; BLOCK_LINES],
    };
    run_each(setup.pool.as_ref(), &mut work, init, |w, _, (b, chunk)| {
        dense_block(setup, nodes, b, chunk, w)?;
        scale_block(setup, b, chunk, &mut w.amp[..b.len]);
        Ok(())
    })?;
    drop(work);
    inverse_per_point(setup, &coef, &blocks)
}

/// `z(n_k) = L(n_k)·e^{iφ(k)}` for the lines of one block, with
/// `L(n_k) = (1 − t) L_a + t L_b` between the nodes `a`, `b = a + 1`. The interpolation is
/// applied to the products, `(1 − t)(L_a Φ) + t (L_b Φ)`, so the work is two matrix
/// products per block instead of one matrix-vector product per line.
fn dense_block(
    setup: &Setup<'_>,
    nodes: &Nodes,
    b: &LineBlock,
    chunk: &mut [Complex64],
    w: &mut DenseWork,
) -> Result<()> {
    let (p, len) = (setup.n_points(), b.len);
    let cols = 2 * len;
    // Φ: row s = [cos φ_s(k) ..., sin φ_s(k) ...] over the block's lines.
    let phi = &mut w.phi[..p * cols];
    for s in 0..p {
        let z = &mut w.phasors[..len];
        rng::unit_phasors_from(setup.stream(setup.order[s]), (b.first - 1) as u64, z);
        let row = &mut phi[s * cols..(s + 1) * cols];
        for (i, zi) in z.iter().enumerate() {
            row[i] = zi.re;
            row[len + i] = zi.im;
        }
    }
    let ka = nodes.lines[b.node];
    let has_b = b.node + 1 < nodes.lines.len() && b.first + len - 1 > ka;
    linalg::matmul(
        &nodes.factors[b.node].l,
        phi,
        &mut w.ya[..p * cols],
        (p, p, cols),
    )?;
    if has_b {
        linalg::matmul(
            &nodes.factors[b.node + 1].l,
            phi,
            &mut w.yb[..p * cols],
            (p, p, cols),
        )?;
    }
    let kb = nodes.lines.get(b.node + 1).copied().unwrap_or(ka);
    for (s, row) in chunk.chunks_exact_mut(len).enumerate() {
        let ya = &w.ya[s * cols..(s + 1) * cols];
        let yb = &w.yb[s * cols..(s + 1) * cols];
        for (i, c) in row.iter_mut().enumerate() {
            *c = if has_b {
                let t = (b.first + i - ka) as f64 / (kb - ka) as f64;
                Complex64::new(
                    (1.0 - t) * ya[i] + t * yb[i],
                    (1.0 - t) * ya[len + i] + t * yb[len + i],
                )
            } else {
                Complex64::new(ya[i], ya[len + i])
            };
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Double index (Deodatis 1996), physics §8.3
// ---------------------------------------------------------------------------------------

/// The columns `L_js(n)` of the coherence factor, in sorted order.
enum Columns<'n> {
    /// `L_js(n) = exp(−decay·n·(x_j − x_s))·sqrt(1 − exp(−2·decay·n·(x_s − x_{s−1})))`
    /// (the closed form of the Markov recursion; the root is 1 for `s = 0`).
    Markov { decay: f64 },
    /// Interpolated coarse factors.
    Dense(&'n Nodes),
}

/// Double-index field: for each point, one inverse FFT of length `P·M` whose bin
/// `f = l0·P + s + 1` (`l0 = 0..N`, `s = 0..P` the sorted column) carries
/// `sqrt(Δn/2)·sqrt(S_j(n_f))·L_js(n_f)·e^{iφ_s(l0)}`, `n_f = f·Δn/P`; the first `n_steps`
/// samples are kept. Bin spacing Δn/P, time step dt, period P·T0.
fn double_index(setup: &Setup<'_>, columns: &Columns<'_>) -> Result<Vec<f64>> {
    let (p, n_steps) = (setup.n_points(), setup.sampling.n_steps);
    let innovations = double_index_innovations(setup, columns)?;
    let fft = plan_inverse(p * setup.sampling.fft_len());
    let mut values = memory::zeros(FIELD, memory::count(FIELD, p, n_steps)?)?;
    let mut rows: Vec<&mut [f64]> = values.chunks_mut(n_steps).collect();
    run_each(
        setup.pool.as_ref(),
        &mut rows,
        || (FftWork::new(&fft), vec![0.0; p * setup.n_lines]),
        |(work, amp), j, row| {
            double_index_spectrum(setup, columns, &innovations, j, amp, &mut work.spectrum);
            work.inverse_into(row)
        },
    )?;
    Ok(values)
}

/// The phasors of every sorted column `s` (row `s`, `N` lines), times the innovation root
/// `sqrt(1 − ρ²)` of the Markov columns at each column's own frequencies `n_f`.
fn double_index_innovations(setup: &Setup<'_>, columns: &Columns<'_>) -> Result<Vec<Complex64>> {
    let (p, n_lines) = (setup.n_points(), setup.n_lines);
    let mut phasors = vec![Complex64::new(0.0, 0.0); p * n_lines];
    let mut rows: Vec<&mut [Complex64]> = phasors.chunks_mut(n_lines.max(1)).collect();
    let fine = setup.dn / p as f64;
    run_each(
        setup.pool.as_ref(),
        &mut rows,
        || (),
        |_, s, row| {
            rng::unit_phasors(setup.stream(setup.order[s]), row);
            if let (Columns::Markov { decay }, true) = (columns, s > 0) {
                let gap = setup.x_sorted(s) - setup.x_sorted(s - 1);
                for (l0, z) in row.iter_mut().enumerate() {
                    let n = (l0 * p + s + 1) as f64 * fine;
                    *z *= (-(-2.0 * decay * n * gap).exp_m1()).sqrt();
                }
            }
            Ok(())
        },
    )?;
    Ok(phasors)
}

/// Fills the `P·M/2 + 1` c2r bins of caller's point `j` (see [`double_index`]).
fn double_index_spectrum(
    setup: &Setup<'_>,
    columns: &Columns<'_>,
    innovations: &[Complex64],
    j: usize,
    amp: &mut [f64],
    spectrum: &mut [Complex64],
) {
    let (p, n_lines) = (setup.n_points(), setup.n_lines);
    let sj = setup.position[j];
    let fine = setup.dn / p as f64;
    spectrum.fill(Complex64::new(0.0, 0.0));
    // amp[f − 1] = sqrt(S_j(n_f)·Δn/2) at the fine frequencies.
    setup.psd_of(j).fill_lines(fine, 1, amp);
    let mut node = 0;
    for l0 in 0..n_lines {
        for s in 0..=sj {
            let f = l0 * p + s + 1;
            let n = f as f64 * fine;
            let l_js = match columns {
                Columns::Markov { decay } => {
                    (-decay * n * (setup.x_sorted(sj) - setup.x_sorted(s))).exp()
                }
                Columns::Dense(nodes) => {
                    let (a, t) = nodes.locate(f as f64 / p as f64, node);
                    node = a;
                    let la = nodes.factors[a].l[sj * p + s];
                    let lb = nodes.factors.get(a + 1).map_or(la, |fb| fb.l[sj * p + s]);
                    la + t * (lb - la)
                }
            };
            let a = (0.5 * amp[f - 1] * setup.dn).sqrt();
            spectrum[f] = innovations[s * n_lines + l0] * (a * l_js);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat_psd(level: f64, f_max: f64) -> TabulatedPsd {
        TabulatedPsd::new(vec![0.0, f_max], vec![level, level]).unwrap()
    }

    #[test]
    fn fft_len_is_even_and_smooth() {
        let s = Sampling::from_steps(0.05, 12_000).unwrap();
        assert_eq!(s.fft_len(), 12_000);
        let s = Sampling::from_steps(0.05, 12_001).unwrap();
        assert!(s.fft_len() >= 12_002 && s.fft_len().is_multiple_of(2) && is_7_smooth(s.fft_len()));
        assert_eq!(
            Sampling::from_steps(0.1, 1 << 20).unwrap().fft_len(),
            1 << 20
        );
    }

    #[test]
    fn node_lines_are_strictly_increasing_and_span_the_band() {
        for (n, k) in [(6000, 64), (100, 90), (10, 64), (1, 2), (2, 2)] {
            let lines = node_lines(n, k);
            assert_eq!(lines.len(), k.min(n));
            assert_eq!(lines.first(), Some(&1));
            assert_eq!(lines.last(), Some(&n));
            assert!(lines.windows(2).all(|w| w[1] > w[0]));
        }
    }

    /// Full-period variance of one double-index point equals `Σ_f Δn S_j(n_f) L_js(n_f)²`.
    #[test]
    fn double_index_full_period_variance_is_exact() {
        let x = [0.0, 3.0, 5.0];
        let psd = [flat_psd(2.0, 5.0)];
        let sampling = Sampling::from_steps(0.1, 64).unwrap();
        let setup = build_setup(&x, &psd, sampling, 9, 1).unwrap();
        let decay = 0.3;
        let columns = Columns::Markov { decay };
        let innovations = double_index_innovations(&setup, &columns).unwrap();
        let p = x.len();
        let m = sampling.fft_len();
        let fft = plan_inverse(p * m);
        let fine = setup.dn / p as f64;
        for j in 0..p {
            let mut work = FftWork::new(&fft);
            let mut amp = vec![0.0; p * setup.n_lines];
            double_index_spectrum(
                &setup,
                &columns,
                &innovations,
                j,
                &mut amp,
                &mut work.spectrum,
            );
            let mut full = vec![0.0; p * m];
            work.inverse_into(&mut full).unwrap();
            let var = full.iter().map(|v| v * v).sum::<f64>() / full.len() as f64;
            let sj = setup.position[j];
            let mut target = 0.0;
            for l0 in 0..setup.n_lines {
                for s in 0..=sj {
                    let n = (l0 * p + s + 1) as f64 * fine;
                    let g = if s == 0 {
                        1.0
                    } else {
                        -(-2.0 * decay * n * (x[s] - x[s - 1])).exp_m1()
                    };
                    let e = (-2.0 * decay * n * (x[sj] - x[s])).exp();
                    target += setup.dn * psd[0].value(n) * e * g;
                }
            }
            assert!((var - target).abs() < 1e-10 * target, "{var} vs {target}");
            // With a flat PSD, Σ_m L_jm² = 1 at every line, so the variance is ≈ ∫S.
            assert!((target - 2.0 * setup.n_lines as f64 * setup.dn).abs() < 0.2 * target);
        }
    }

    #[test]
    fn tabulated_markov_is_rejected_by_name() {
        let coh = FieldCoherence::Tabulated {
            freqs: vec![0.0],
            matrices: vec![1.0],
        };
        let opts = FieldOptions {
            factorization: Factorization::Markov,
            ..FieldOptions::default()
        };
        let s = Sampling::from_steps(0.1, 16).unwrap();
        let err = synthesize_field(&[0.0], &[flat_psd(1.0, 1.0)], &coh, s, 1, &opts);
        assert!(matches!(err, Err(Error::UnknownName { .. })));
    }
}
