//! Property tests (proptest) of the periodic Green's function over random positions, frequencies and
//! track parameters: reciprocity, periodicity, and passivity (the point receptance dissipates).

// Native only: proptest (a native-only dev-dependency) does not build for wasm32, so for wasm32
// (`wasm-pack test`, scripts/test-wasm.sh) this file compiles to nothing.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use rollnoise::params::{DampingModel, Params};
use rollnoise::track::Track;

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

    /// `G(x|x0) = G(x0|x)` and `G(x+L|x0+L) = G(x|x0)` to 1e-8 relative.
    #[test]
    fn green_function_is_reciprocal_and_periodic(
        x in -3.0f64..3.0, x0 in -3.0f64..3.0, f in 10.0f64..6000.0,
        pad in 5e7f64..3e9, ballast in 2e7f64..5e8, viscous in any::<bool>(),
    ) {
        let t = track(pad, ballast, viscous);
        let table = t.at(f).floquet(12);
        let g = table.green(x, x0);
        let l = t.spacing_m();
        prop_assert!((g - table.green(x0, x)).norm() <= 1e-8 * g.norm());
        prop_assert!((g - table.green(x + l, x0 + l)).norm() <= 1e-8 * g.norm());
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
