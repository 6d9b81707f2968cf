//! Build time, size, certified accuracy and evaluation speed of the velocity table, against the
//! series: `cargo run --release -p janus-brownian --example velocity_table_speed [chi beta alpha]`.

use janus_brownian::velocity_table::{TableOptions, VelocityTable};
use janus_series::{JanusParticle, SeriesOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse::<f64>())
        .collect::<Result<_, _>>()?;
    let (chi, beta, alpha) = match args.as_slice() {
        [c, b, a] => (*c, *b, *a),
        _ => (0.0, -2.0, 10.0),
    };
    let start = Instant::now();
    let table = VelocityTable::build(chi, beta, alpha, 1.0, TableOptions::default())?;
    let build = start.elapsed().as_secs_f64();
    println!(
        "chi {chi} beta {beta} alpha {alpha}: build {build:.2} s ({} threads), {} panels, {} series calls, {:.2} MB, {:.0} coefficients kept per component and panel on average, certified {:.2e} of the row scale",
        rayon::current_num_threads(),
        table.panel_count(),
        table.series_calls(),
        table.memory_bytes() as f64 / 1e6,
        table.mean_kept(),
        table.relative_bound()
    );
    let particle = JanusParticle::new(chi, beta, 1.0)?;
    let options = SeriesOptions::default();
    for (lo, hi) in [(1.01, 1.1), (1.1, 2.0), (2.0, 10.0), (10.0, 100.0)] {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let points: Vec<(f64, f64)> = (0..200_000)
            .map(|_| (rng.random_range(lo..hi), rng.random_range(0.0..PI)))
            .collect();
        let t = Instant::now();
        let mut sink = 0.0;
        for &(r, th) in &points {
            sink += table.velocity(r, th)?.velocity[0];
        }
        let per_table = t.elapsed().as_secs_f64() / points.len() as f64;
        // The same points in (R, Theta) order: consecutive look-ups in one panel (as a walker's
        // consecutive steps are), the coefficients in cache.
        let mut sorted = points.clone();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let t = Instant::now();
        for &(r, th) in &sorted {
            sink += table.velocity(r, th)?.velocity[0];
        }
        let per_sorted = t.elapsed().as_secs_f64() / points.len() as f64;
        let few = &points[..2000];
        let t = Instant::now();
        for &(r, th) in few {
            sink += particle.velocity(alpha, r, th, &options)?.velocity.u_r;
        }
        let per_series = t.elapsed().as_secs_f64() / few.len() as f64;
        println!(
            "R in [{lo}, {hi}]: table {:.0} ns (random order), {:.0} ns (sorted), series (1e-12) {:.0} ns per evaluation (checksum {sink:.3e})",
            per_table * 1e9,
            per_sorted * 1e9,
            per_series * 1e9
        );
    }
    Ok(())
}
