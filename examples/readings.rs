//! How much the frequency-domain force depends on where along the bay the stationary receptance is
//! read (mid-span, above a sleeper, bay mean): third-octave force levels 630 Hz – 2 kHz, Table 1,
//! TSI + 3 dB. `cargo run --release --example readings`
use rollnoise::frequency_domain::{frequency_domain, local_receptances};
use rollnoise::model::Model;
use rollnoise::params::Params;
use rollnoise::spectrum::{band_mean_squares, level_db, third_octave_bands, Quantity};
use rollnoise::track::moving::{MovingIrfKey, MovingIrfTable};

fn main() {
    let p = Params::default();
    let model = Model::new(&p).unwrap();
    let mut key = MovingIrfKey::for_params(&p);
    key.speed_m_s = 0.0;
    let table = MovingIrfTable::build(&key, &mut |_| true).unwrap();
    let f: Vec<f64> = (1..2400).map(|i| i as f64 * 2.5).collect();
    let bands = third_octave_bands(630.0, 2000.0).unwrap();
    let levels = |t: &MovingIrfTable| {
        let fd = frequency_domain(&model, &local_receptances(t, &f), &f);
        band_mean_squares(&f, &fd.mean_receptance.force_psd_n2_per_hz, &bands)
            .unwrap()
            .into_iter()
            .map(|m| level_db(Quantity::Force, m))
            .collect::<Vec<_>>()
    };
    let at = |q: usize| {
        let mut t = table.clone();
        let w = t.weights[q].clone();
        for row in &mut t.weights {
            row.clone_from(&w);
        }
        t
    };
    println!("band Hz: {:?}", bands.iter().map(|b| b.nominal).collect::<Vec<_>>());
    println!("mean:      {:?}", levels(&table).iter().map(|l| (l * 10.0).round() / 10.0).collect::<Vec<_>>());
    println!(
        "mid-span:  {:?}",
        levels(&at(table.weights.len() / 2)).iter().map(|l| (l * 10.0).round() / 10.0).collect::<Vec<_>>()
    );
    println!("sleeper:   {:?}", levels(&at(0)).iter().map(|l| (l * 10.0).round() / 10.0).collect::<Vec<_>>());
}
