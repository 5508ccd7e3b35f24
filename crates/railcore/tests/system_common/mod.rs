//! Shared set-up of the coupled-system tests: the CRH3 car (35 DOF), the default box girder
//! with a chosen number of spans, and the S1002/UIC60 1:40 contact from the Manchester
//! benchmark profiles under tests/data (read only).
#![allow(dead_code)]

use railcore::bridge::{Bridge, BridgeParams};
use railcore::contact::profile::parse_simpack;
use railcore::contact::{ContactParams, Profile, WheelsetContact};
use railcore::vehicle::{DofSet, Vehicle, VehicleParams};

/// A SIMPACK profile of the Manchester benchmark.
pub fn profile(file: &str, name: &str, inclination: f64) -> Profile {
    let path = format!(
        "{}/../../tests/data/contact_mbench/profiles/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    parse_simpack(&std::fs::read_to_string(path).unwrap(), name, inclination).unwrap()
}

/// The CRH3 car with 35 DOFs.
pub fn car() -> Vehicle {
    Vehicle::new(&VehicleParams::crh3(), DofSet::Reduced35).unwrap()
}

/// The default girder with `spans` spans and the loaded track at `track_offset` (m).
pub fn bridge_with_offset(spans: usize, track_offset: f64) -> Bridge {
    let mut params = BridgeParams {
        spans,
        ..BridgeParams::default()
    };
    params.track.offset = track_offset;
    Bridge::new(params).unwrap()
}

/// The default girder with `spans` spans.
pub fn bridge(spans: usize) -> Bridge {
    bridge_with_offset(spans, BridgeParams::default().track.offset)
}

/// S1002 on UIC60 1:40 (the file is already inclined), default contact settings.
pub fn contact() -> WheelsetContact {
    let wheel = profile("MBench_S1002_v3.prw", "S1002", 0.0);
    let rail = profile("MBench_UIC60_v3.prr", "UIC60", 1.0 / 40.0);
    WheelsetContact::new(&wheel, &rail, &ContactParams::default()).unwrap()
}

/// Car, bridge of `spans` spans and contact.
pub fn parts(spans: usize) -> (Vehicle, Bridge, WheelsetContact) {
    (car(), bridge(spans), contact())
}
