//! The coupled car–track–bridge system (design: `docs/coupling.md`): a train of identical
//! cars of [`crate::vehicle`] (one by default, neighbours joined by couplers) running at
//! constant speed over the modal [`crate::bridge`], the four wheelsets of every car meeting
//! the two rails through [`crate::contact`], the rails following the deck with the
//! [`crate::track`] irregularities (rigidly or on the optional rail-pad layer), and wind loads
//! on the car bodies and the deck held between their samples (physics §9).
//!
//! - [`params`]: the settings of a coupled run ([`SystemParams`]);
//! - [`wind_loads`]: the held wind loads on car and deck ([`WindLoads`]);
//! - [`rail_pads`]: the optional rail-pad/fastener layer under each wheel ([`RailPads`]);
//! - [`coupled`]: the system the solver advances ([`CoupledSystem`], a [`crate::solver::Model`]);
//! - `train`: the train's linear block and its wheelsets' DOFs;
//! - `track_contact`: each wheelset's rails and contact forces, with their tangent;
//! - [`channels`]: the recorded time histories ([`Channels`]);
//! - [`run`]: static equilibrium, steady rolling and the time integration ([`simulate`]).
//!
//! State: `q = [q_vehicle ; q_bridge ; q_rails]`, the vehicle's DOFs, the bridge's modal
//! coordinates, then (only with the rail-pad layer) four rail-mass DOFs per wheelset.
//! Track axes: x forward, y to the left, z up; the bridge starts at x = 0. The submodules touch the rest of railcore only through its public APIs.

pub mod channels;
pub mod coupled;
pub mod modes;
pub mod params;
pub mod rail_pads;
pub mod run;
pub mod stability;
mod track_contact;
mod train;
pub mod wind_loads;

pub use channels::Channels;
pub use coupled::CoupledSystem;
pub use params::SystemParams;
pub use rail_pads::{DiscreteSupport, RailPads};
pub use run::{Equilibrium, RunOptions, RunResult, Status, equilibrium, simulate, simulate_from};
pub use wind_loads::{WindLoads, deck_modal_forces};

/// Number of wheelsets of a car.
pub const WHEELSETS: usize = 4;
