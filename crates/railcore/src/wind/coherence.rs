//! Davenport coherence between two fixed points separated across the mean wind (physics §3.5).
//! Real-valued: a separation normal to the wind has no convective phase.

/// Default Davenport decay constant for u and w [default, assumed; physics §3.5].
pub const DEFAULT_DECAY: f64 = 7.0;

/// Davenport coherence `exp(−C n |dx| / U)` of points `dx` metres apart, at `n` Hz.
pub fn davenport(n: f64, dx: f64, decay: f64, u_mean: f64) -> f64 {
    (-decay * n * dx.abs() / u_mean).exp()
}
