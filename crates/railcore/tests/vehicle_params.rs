//! Bad vehicle parameters: each is rejected with an error naming the field and its value.

use railcore::Error;
use railcore::params::Params;
use railcore::vehicle::{DofSet, Vehicle, VehicleParams};

fn rejected(key: &str, value: f64) -> Error {
    let mut p = VehicleParams::crh3();
    p.set(key, value).unwrap();
    Vehicle::new(&p, DofSet::Full42).unwrap_err()
}

#[test]
fn negative_or_non_finite_values_name_their_field() {
    for (key, value) in [
        ("carbody.mass", -1.0),
        ("bogie.iyy", 0.0),
        ("primary.kz", -5.0),
        ("air_spring.ky", f64::NAN),
        ("wheelset.radius", 0.0),
        ("wheelset.radius", -0.46),
        ("yaw_damper.blow_off_force", 0.0),
    ] {
        let e = rejected(key, value);
        assert!(
            matches!(e, Error::InvalidArgument { name, .. } if name == key),
            "{key}: {e}"
        );
        assert!(e.to_string().contains(key), "{e}");
    }
}

#[test]
fn a_bogie_outside_the_car_is_rejected() {
    let e = rejected("geometry.bogie_centre_distance", 23.0);
    assert!(e.to_string().contains("bogie_centre_distance"), "{e}");
    assert!(e.to_string().contains("outside"), "{e}");
    let e = rejected("geometry.wheelbase", 18.0);
    assert!(e.to_string().contains("wheelbase"), "{e}");
}

#[test]
fn unknown_names_are_rejected() {
    let mut p = VehicleParams::crh3();
    let e = p.set("carbody.mas", 1.0).unwrap_err();
    assert!(e.to_string().contains("carbody.mas"), "{e}");
    assert!(p.get("nonsense").is_err());
    assert!(DofSet::from_count(36).is_err());
}

#[test]
fn zero_stiffness_and_damping_are_allowed() {
    let mut p = VehicleParams::crh3();
    for key in [
        "bump_stop.stiffness",
        "yaw_damper.damping",
        "anti_roll_bar.stiffness",
    ] {
        p.set(key, 0.0).unwrap();
    }
    Vehicle::new(&p, DofSet::Reduced35).unwrap();
}
