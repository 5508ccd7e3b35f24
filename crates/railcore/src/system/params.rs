//! The settings of a coupled run ([`SystemParams`]), with their defaults and provenance.

/// Settings of a coupled run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SystemParams {
    /// Running speed V, m/s.
    pub speed: f64,
    /// Position of the car-body centre at t = 0, m (negative: on the approach track).
    pub x_start: f64,
    /// Wheel lift above its rail that stops a run as derailed, m.
    pub derailment_lift: f64,
    /// Span whose mid-span response is recorded.
    pub report_span: usize,
    /// Height of the car-body floor above the rail top, m [default, assumed: 1.26 m].
    pub floor_height: f64,
    /// Length over which the irregularities fade in ahead of the car's starting position, m:
    /// the static step sees perfect track and the car runs smoothly onto the irregular one
    /// [default, assumed: 20 m].
    pub irregularity_ramp: f64,
    /// Time over which the wind loads fade in from t = 0, s: the static step carries gravity
    /// only (a steady side force would be held by the flanges alone, as creep forces need
    /// motion), and the running car takes up the wind smoothly on the approach
    /// [default, assumed: 0.5 s].
    pub wind_ramp: f64,
}

impl Default for SystemParams {
    fn default() -> Self {
        Self {
            speed: 60.0,
            x_start: -60.0,
            derailment_lift: 0.025,
            report_span: 0,
            floor_height: 1.26,
            irregularity_ramp: 20.0,
            wind_ramp: 0.5,
        }
    }
}
