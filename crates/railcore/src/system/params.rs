//! The settings of a coupled run ([`SystemParams`]), with their defaults and provenance.

use super::RailPads;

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
    /// Cars of the train, identical, car 0 leading [default: 1, the paper's single car].
    pub cars: usize,
    /// Distance between neighbouring car centres, m [default, assumed: 25.0 m; the
    /// CRH3/Velaro intermediate car is 24.775 m long (physics §10)].
    pub car_spacing: f64,
    /// Lateral and vertical stiffness of the connection between neighbouring car-body ends
    /// (coupler with its centring and the inter-car elements), N/m [default, assumed: 5e5].
    pub coupler_stiffness: f64,
    /// Lateral and vertical damping of that connection (inter-car dampers), N·s/m
    /// [default, assumed: 2e4].
    pub coupler_damping: f64,
    /// Height of the connection above the rail top, m [default, assumed: 1.0 m, the usual
    /// coupler height of high-speed multiple units].
    pub coupler_height: f64,
    /// The rail-pad/fastener layer between the rails and the deck (a moving rail mass on a
    /// spring–damper under each wheel, [`RailPads`]); `None`: the rails follow the deck
    /// rigidly [default: `None`].
    pub rail_pads: Option<RailPads>,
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
            cars: 1,
            car_spacing: 25.0,
            coupler_stiffness: 5.0e5,
            coupler_damping: 2.0e4,
            coupler_height: 1.0,
            rail_pads: None,
        }
    }
}

impl crate::params::Params for SystemParams {
    const KIND: &'static str = "run setting";
    const EXPECTED: &'static str = "the names of SystemParams::keys(), e.g. \"speed\"";

    /// [`SystemParams::default`].
    fn defaults() -> Self {
        Self::default()
    }

    /// The scalar settings; the rail-pad layer is its own parameter set.
    fn slots(&mut self) -> Vec<(&'static str, crate::params::Slot<'_>)> {
        use crate::params::Slot::{Count, Real};
        vec![
            ("speed", Real(&mut self.speed)),
            ("x_start", Real(&mut self.x_start)),
            ("derailment_lift", Real(&mut self.derailment_lift)),
            ("report_span", Count(&mut self.report_span)),
            ("floor_height", Real(&mut self.floor_height)),
            ("irregularity_ramp", Real(&mut self.irregularity_ramp)),
            ("wind_ramp", Real(&mut self.wind_ramp)),
            ("cars", Count(&mut self.cars)),
            ("car_spacing", Real(&mut self.car_spacing)),
            ("coupler_stiffness", Real(&mut self.coupler_stiffness)),
            ("coupler_damping", Real(&mut self.coupler_damping)),
            ("coupler_height", Real(&mut self.coupler_height)),
        ]
    }
}
