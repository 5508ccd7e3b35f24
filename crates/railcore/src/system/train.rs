//! The train's assembly: the settings check of a train of identical cars, its linear
//! block (the cars' matrices, neighbours joined at the car-body ends by lateral and
//! vertical coupler spring–dampers) and the DOF indices of every wheelset. Relies on
//! [`crate::vehicle`] and [`crate::solver::model`].

use crate::error::{Error, Result, all_finite, positive};
use crate::solver::model::{Block, SparseRow};
use crate::vehicle::elements::{Anchor, add_outer};
use crate::vehicle::{Body, Motion, Vehicle};

use super::SystemParams;

/// One wheelset's DOF indices (y, z, roll, pitch, yaw; x if the set has it).
#[derive(Debug, Clone, Copy)]
pub(super) struct WheelsetDofs {
    pub(super) x: Option<usize>,
    pub(super) y: usize,
    pub(super) z: usize,
    pub(super) roll: usize,
    pub(super) pitch: usize,
    pub(super) yaw: usize,
}

/// Wheelset `i` of the car whose DOFs start at `offset`.
pub(super) fn wheelset_dofs(vehicle: &Vehicle, i: usize, offset: usize) -> WheelsetDofs {
    let dof = |m| vehicle.dof(Body::Wheelset(i), m).map(|j| j + offset);
    // Every DOF set has y, z, roll, pitch and yaw for the wheelsets.
    let must = |m| dof(m).unwrap_or(offset);
    WheelsetDofs {
        x: dof(Motion::Longitudinal),
        y: must(Motion::Lateral),
        z: must(Motion::Vertical),
        roll: must(Motion::Roll),
        pitch: must(Motion::Pitch),
        yaw: must(Motion::Yaw),
    }
}

/// Checks the train settings: at least one car, cars spaced apart, couplers not negative.
pub(super) fn check_train(params: &SystemParams) -> Result<()> {
    if params.cars == 0 {
        return Err(Error::InvalidArgument {
            name: "cars",
            value: 0.0,
            reason: "must be >= 1",
        });
    }
    positive("car_spacing", params.car_spacing)?;
    crate::error::non_negative("coupler_stiffness", params.coupler_stiffness)?;
    crate::error::non_negative("coupler_damping", params.coupler_damping)?;
    all_finite("coupler_height", &[params.coupler_height])
}

/// The train's linear block: the cars' matrices on the diagonal, and between neighbours
/// a lateral and a vertical spring–damper joining the rear end of one car body to the
/// front end of the next (at `car_spacing / 2` from each CG, at the coupler height).
pub(super) fn train_block(vehicle: &Vehicle, params: &SystemParams) -> Result<Block> {
    let (nv, cars) = (vehicle.n_dofs(), params.cars);
    let n = nv * cars;
    let mut mats = [vehicle.mass(), vehicle.damping(), vehicle.stiffness()].map(|car| {
        let mut m = vec![0.0; n * n];
        for k in 0..cars {
            for i in 0..nv {
                let row = (k * nv + i) * n + k * nv;
                m[row..row + nv].copy_from_slice(&car[i * nv..(i + 1) * nv]);
            }
        }
        m
    });
    let height = params.coupler_height - vehicle.params.carbody.cg_height;
    let half = 0.5 * params.car_spacing;
    let end =
        |sign: f64| vehicle.point_rows(Anchor::Body(Body::CarBody), [sign * half, 0.0, height]);
    let (rear, front) = (end(-1.0), end(1.0));
    for k in 0..cars.saturating_sub(1) {
        for axis in [1, 2] {
            let mut gap = SparseRow::default();
            gap.extend_shifted(&rear[axis], 1.0, k * nv);
            gap.extend_shifted(&front[axis], -1.0, (k + 1) * nv);
            add_outer(&mut mats[1], n, &gap, params.coupler_damping);
            add_outer(&mut mats[2], n, &gap, params.coupler_stiffness);
        }
    }
    let [m, c, k] = mats;
    Block::dense(n, m, c, k)
}
