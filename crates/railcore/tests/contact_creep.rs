//! Tangential contact: Kalker's table at its nodes, FASTSIM against the linear theory at
//! small creepage and against μN at large creepage, FASTSIM against CONTACT's FASTSIM
//! results (tests/data/contact_hertz_fastsim), and the Shen–Hedrick–Elkins curve.

use railcore::contact::fastsim::{FastsimGrid, fastsim};
use railcore::contact::kalker::{
    CreepForces, Creepages, coefficients, linear, shen_hedrick_elkins,
};

/// Spot checks of physics §14.2's table, all three ν columns (incl. the two corrected entries).
#[test]
fn kalker_table_is_reproduced_at_its_nodes() {
    for (g, nu, c11, c22, c23) in [
        (0.1, 0.0, 2.51, 2.51, 0.334),
        (1.0, 0.25, 4.12, 3.67, 1.47),
        (0.8, 0.25, 3.91, 3.41, 1.25),
        (2.5, 0.5, 6.57, 6.31, 3.70),
        (10.0, 0.5, 12.9, 16.0, 18.0),
    ] {
        let c = coefficients(g, nu).unwrap();
        assert!(
            (c.c11 - c11).abs() < 1e-9 && (c.c22 - c22).abs() < 1e-9 && (c.c23 - c23).abs() < 1e-9,
            "{g} {nu}"
        );
    }
    // Between nodes: linear in a/b, quadratic in ν, hence exact for ν at a node.
    let mid = coefficients(0.55, 0.25).unwrap();
    assert!((mid.c11 - 0.5 * (3.62 + 3.72)).abs() < 1e-9);
    assert!(coefficients(0.05, 0.3).is_err() && coefficients(1.0, 0.6).is_err());
}

/// Eurosprinter geometry of CONTACT (a = 6.304, b = 12.61 mm, N = 106.7 kN, G = 82 GPa,
/// ν = 0.28, μ = 0.33).
const A: f64 = 6.304e-3;
const B: f64 = 12.61e-3;
const N: f64 = 106.7e3;
const G: f64 = 82e9;
const MU: f64 = 0.33;

fn grid() -> FastsimGrid {
    FastsimGrid {
        strips: 60,
        cells: 60,
    }
}

#[test]
fn fastsim_is_within_5_percent_of_the_linear_theory_at_small_creepage() {
    let c = coefficients(A / B, 0.28).unwrap();
    for s in [
        Creepages {
            xi_x: 1e-5,
            xi_y: 0.0,
            spin: 0.0,
        },
        Creepages {
            xi_x: 0.0,
            xi_y: 1e-5,
            spin: 0.0,
        },
        Creepages {
            xi_x: 0.0,
            xi_y: 0.0,
            spin: 1e-4,
        },
    ] {
        let (f, l) = (
            fastsim(&c, G, A, B, N, MU, &s, grid()),
            linear(&c, G, A, B, &s),
        );
        let (fv, lv) = if s.xi_x != 0.0 {
            (f.fx, l.fx)
        } else {
            (f.fy, l.fy)
        };
        assert!((fv / lv - 1.0).abs() < 0.05, "{s:?}: {fv} vs {lv}");
    }
}

#[test]
fn fastsim_saturates_at_mu_n() {
    let c = coefficients(A / B, 0.28).unwrap();
    for s in [
        Creepages {
            xi_x: 0.05,
            xi_y: 0.0,
            spin: 0.0,
        },
        Creepages {
            xi_x: 0.03,
            xi_y: -0.04,
            spin: 0.0,
        },
    ] {
        let f = fastsim(&c, G, A, B, N, MU, &s, grid());
        assert!((f.fx.hypot(f.fy) / (MU * N) - 1.0).abs() < 2e-3, "{s:?}");
    }
}

/// CONTACT's original FASTSIM (series 3 of the Eurosprinter curve): within 3 % over the
/// whole curve (the rest is the small difference in the Kalker coefficients and the grid).
#[test]
fn fastsim_follows_contacts_fastsim_traction_curve() {
    let c = coefficients(A / B, 0.28).unwrap();
    for (xi, fx_ref) in [
        (1e-5, -250.9),
        (4e-4, -9075.0),
        (1.2e-3, -22110.0),
        (2.4e-3, -31960.0),
        (3.6e-3, -34910.0),
        (0.01, -35210.0),
    ] {
        let f = fastsim(
            &c,
            G,
            A,
            B,
            N,
            MU,
            &Creepages {
                xi_x: xi,
                xi_y: 0.0,
                spin: 0.0,
            },
            grid(),
        );
        assert!(
            (f.fx / fx_ref - 1.0).abs() < 0.03,
            "ξ = {xi}: {} vs {fx_ref}",
            f.fx
        );
    }
}

/// CONTACT's FASTSIM example with spin (a = 8, b = 4 mm, N = 82 kN, μ = 0.3, η = −6.25e-4,
/// φ = 0.625 1/m; 220 × 220 parabolic bound): F_y = −15 640 N, M_z = −37.98 N·m, within 3 % / 6 %.
#[test]
fn fastsim_with_spin_matches_contacts_example() {
    let (a, b, n) = (8e-3, 4e-3, 82e3);
    let c = coefficients(a / b, 0.28).unwrap();
    let s = Creepages {
        xi_x: 0.0,
        xi_y: -6.25e-4,
        spin: 0.625,
    };
    let f = fastsim(
        &c,
        G,
        a,
        b,
        n,
        0.3,
        &s,
        FastsimGrid {
            strips: 100,
            cells: 100,
        },
    );
    assert!(f.fx.abs() < 1e-6 * n);
    assert!((f.fy / -15640.0 - 1.0).abs() < 0.03, "{}", f.fy);
    assert!((f.mz / -37.98 - 1.0).abs() < 0.06, "{}", f.mz);
}

#[test]
fn shen_hedrick_elkins_curve_is_as_specified() {
    let mu_n = 1000.0;
    let at = |beta: f64| {
        let lin = CreepForces {
            fx: 0.6 * beta * mu_n,
            fy: -0.8 * beta * mu_n,
            mz: 1.0,
        };
        shen_hedrick_elkins(&lin, mu_n)
    };
    let f1 = at(1.0);
    assert!((f1.fx.hypot(f1.fy) - mu_n * (1.0 - 1.0 / 3.0 + 1.0 / 27.0)).abs() < 1e-9);
    assert!((f1.fx / f1.fy + 0.75).abs() < 1e-12, "direction kept");
    assert!((at(3.0).fx.hypot(at(3.0).fy) - mu_n).abs() < 1e-9);
    assert!((at(30.0).fx.hypot(at(30.0).fy) - mu_n).abs() < 1e-9);
    let small = at(1e-6);
    assert!(
        (small.fx / (0.6e-6 * mu_n) - 1.0).abs() < 1e-5,
        "linear at small creepage"
    );
    // Monotone in β up to saturation.
    let mut last = 0.0;
    for i in 1..=60 {
        let f = at(i as f64 * 0.05);
        let v = f.fx.hypot(f.fy);
        assert!(v >= last);
        last = v;
    }
}
