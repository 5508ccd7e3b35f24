//! Wind loads on the car body and the deck, sampled every `dt_w` and held in between
//! (physics §9, by [`Hold::weights`]), and the reduction of nodal deck loads to modal
//! forces. Touches [`crate::bridge`] (modal forces), [`crate::vehicle::CarBodyLoad`] and
//! the hold of [`crate::wind::synthesis`] only.

use crate::bridge::Bridge;
use crate::error::{Error, Result, all_finite, positive};
use crate::vehicle::CarBodyLoad;
use crate::wind::synthesis::Hold;

/// Wind loads sampled every `dt_w` (s) from t = 0, held in between (physics §9).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WindLoads {
    pub dt_w: f64,
    pub hold: Hold,
    /// Car-body loads about each car's CG (track axes): one series per car of the train,
    /// car 0 leading, one load per sample.
    pub car: Vec<Vec<CarBodyLoad>>,
    /// Modal forces of the deck loads, `samples × n_modes` row-major (may be empty).
    pub deck: Vec<f64>,
}

impl WindLoads {
    /// Number of samples (of the leading car's series).
    pub fn samples(&self) -> usize {
        self.car.first().map_or(0, Vec::len)
    }

    /// One series per car, all of the same non-zero length, deck forces to match, all
    /// finite.
    pub(super) fn check(&self, n_modes: usize, cars: usize) -> Result<()> {
        positive("wind.dt_w", self.dt_w)?;
        if self.car.len() != cars {
            return Err(Error::ShapeMismatch {
                name: "wind.car (cars)",
                found: self.car.len(),
                expected: cars,
            });
        }
        let samples = self.samples();
        for series in &self.car {
            if series.len() != samples || samples == 0 {
                return Err(Error::ShapeMismatch {
                    name: "wind.car (samples)",
                    found: series.len(),
                    expected: samples.max(1),
                });
            }
            for l in series {
                all_finite("wind.car", &[l.side, l.lift, l.roll, l.pitch, l.yaw])?;
            }
        }
        if !self.deck.is_empty() && self.deck.len() != samples * n_modes {
            return Err(Error::ShapeMismatch {
                name: "wind.deck",
                found: self.deck.len(),
                expected: samples * n_modes,
            });
        }
        all_finite("wind.deck", &self.deck)
    }
}

/// Modal forces (`samples × n_modes`, row-major) of deck wind loads per unit length given
/// at the bridge's deck nodes (`samples × nodes` each: drag N/m along +y, lift N/m along +z,
/// moment N·m/m about +x), for [`WindLoads::deck`].
pub fn deck_modal_forces(
    bridge: &Bridge,
    drag: &[f64],
    lift: &[f64],
    moment: &[f64],
    samples: usize,
) -> Result<Vec<f64>> {
    let nodes = bridge.deck_nodes().len();
    for (name, a) in [
        ("deck_drag", drag),
        ("deck_lift", lift),
        ("deck_moment", moment),
    ] {
        if a.len() != samples * nodes {
            return Err(Error::ShapeMismatch {
                name,
                found: a.len(),
                expected: samples * nodes,
            });
        }
    }
    let p = bridge.n_modes();
    let mut out = vec![0.0; samples * p];
    for (j, chunk) in out.chunks_exact_mut(p).enumerate() {
        let at = j * nodes..(j + 1) * nodes;
        bridge.wind_modal_forces(&drag[at.clone()], &lift[at.clone()], &moment[at], chunk)?;
    }
    Ok(out)
}
