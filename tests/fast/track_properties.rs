//! Property tests (proptest) of the periodic Green's function over random positions, frequencies and
//! track parameters: reciprocity, periodicity, and passivity (the point receptance dissipates).

// Native only: proptest (a native-only dev-dependency) does not build for wasm32, so for wasm32
// (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use rollnoise::params::{DampingModel, Params};
use rollnoise::track::{Track, FLOQUET_TOLERANCE};

fn track(pad: f64, ballast: f64, viscous: bool) -> Track {
    let mut p = Params::default();
    p.support.pad_stiffness_n_m = pad;
    p.support.ballast_stiffness_n_m = ballast;
    if viscous {
        p.damping.model = DampingModel::Viscous;
    }
    Track::new(&p)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `G(x|x0) = G(x0|x)` and `G(x+L|x0+L) = G(x|x0)` to twice `FLOQUET_TOLERANCE` (1e-8) of |G|
    /// plus `FLOQUET_TOLERANCE` of the free beam's `|G∞(0)|`. G is the free beam less the supports'
    /// sum, two terms of the size of `G∞(0)` that cancel where G is small (far from the load, or at
    /// low frequency on stiff supports: at 17 Hz on 1.15 GN/m pads and 440 MN/m ballast |G| is
    /// 1.3e-3 of |G∞(0)| a bay from the load), and the supports' sum carries the Floquet transforms'
    /// error, whose tolerance is relative to their own size, that of `G∞(0)`. Measured over 150 000
    /// random cases of these ranges: at most 7.6e-10 of |G∞(0)| beyond 2e-8 of |G| (that case, 6e-7
    /// of its |G|); the 64 cases a run and a 20 000-case run had failed at a floor of 1e-13.
    #[test]
    fn green_function_is_reciprocal_and_periodic(
        x in -3.0f64..3.0, x0 in -3.0f64..3.0, f in 10.0f64..6000.0,
        pad in 5e7f64..3e9, ballast in 2e7f64..5e8, viscous in any::<bool>(),
    ) {
        let t = track(pad, ballast, viscous);
        let table = t.at(f).floquet(12);
        let g = table.green(x, x0);
        let l = t.spacing_m();
        let tolerance = 2.0 * FLOQUET_TOLERANCE * g.norm() + FLOQUET_TOLERANCE * t.at(f).free_beam(0.0).norm();
        prop_assert!((g - table.green(x0, x)).norm() <= tolerance);
        prop_assert!((g - table.green(x + l, x0 + l)).norm() <= tolerance);
    }

    /// A passive, damped track absorbs power at the load: with e^{iωt} and displacement positive in
    /// the direction of the force, Im G(x0|x0) < 0.
    #[test]
    fn point_receptance_is_dissipative(x0 in 0.0f64..0.6, f in 5.0f64..8000.0, viscous in any::<bool>()) {
        let t = track(1e9, 1e8, viscous);
        let g = t.at(f).floquet(0).green(x0, x0);
        prop_assert!(g.im < 0.0, "f = {f}, x0 = {x0}: G = {g}");
    }
}

/// The case that a random run found (x = 2.8352 m, x0 = −2.9726 m, 10 Hz, pads 1.76 GN/m,
/// ballast 447 MN/m): reciprocity to 5e-7 of G, 2.6e-15 of `|G∞(0)|`.
#[test]
fn green_function_far_in_a_stop_band_is_reciprocal_to_round_off() {
    let t = track(1761961440.6420443, 447199164.18083733, false);
    let table = t.at(10.0).floquet(12);
    let (x, x0) = (2.8352221098332016, -2.9725629055013743);
    let g = table.green(x, x0);
    let floor = 1e-13 * t.at(10.0).free_beam(0.0).norm();
    assert!((g - table.green(x0, x)).norm() <= 1e-8 * g.norm() + floor);
}

/// Cases that random runs found: reciprocity there to the tables' accuracy (the property above),
/// and in fact within 1e-9 of |G∞(0)|, a tenth of that bound's floor.
/// (x, x0, f, pads, ballast): 5.3 bays apart at 69 Hz, 1.8e-8 of G (1.5e-11 of |G∞(0)|); 9.2 bays
/// apart at 277 Hz, 3.9e-8 of G (1.1e-12 of |G∞(0)|); a bay apart at 17 Hz, 6e-7 of G (7.6e-10 of
/// |G∞(0)|), all with viscous damping.
#[test]
fn green_function_on_stiff_supports_is_reciprocal_to_the_tables_accuracy() {
    let cases = [
        (-0.5578384406985595, 2.6250914294404804, 69.31374021590013, 1815466744.2580252, 109822294.83187029),
        (-2.6641504851138045, 2.8584622040993355, 277.2042530780748, 2304180626.0808396, 265203747.2259348),
        (2.130092864406836, 2.8142859344716538, 17.348197097629026, 1146875170.1893184, 440647276.3607667),
    ];
    for (x, x0, f, pad, ballast) in cases {
        let t = track(pad, ballast, true);
        let table = t.at(f).floquet(12);
        let g = table.green(x, x0);
        let free = t.at(f).free_beam(0.0).norm();
        let difference = (g - table.green(x0, x)).norm();
        assert!(
            difference <= 2.0 * FLOQUET_TOLERANCE * g.norm() + FLOQUET_TOLERANCE * free,
            "{f} Hz: {difference:e} against |G| = {:e}, |G∞(0)| = {free:e}",
            g.norm()
        );
        assert!(difference <= 1e-9 * free, "{f} Hz: {:e} of |G∞(0)|", difference / free);
    }
}
