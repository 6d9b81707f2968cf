//! Steps per second of the Langevin integrator, one thread: the zero drift, self-propulsion, the
//! series drift and the certified table's drift (Heun: two velocity calls per step; Euler: one),
//! next to a source with a reflecting contact and an absorbing sphere; and the table's build time.
//!
//! Run: `cargo run -p janus-brownian --example langevin_speed` (the dev profile is opt-level 3).

use janus_brownian::velocity_table::TableOptions;
use janus_brownian::{
    BrownianError, BrownianModel, Diffusion, Domain, Drift, Integrator, JanusDrift, ParticleState,
    Scheme, SelfPropulsion, SolverDrift, StepOutcome, ZeroDrift,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

fn rate<D: Drift>(
    name: &str,
    drift: D,
    diffusion: Diffusion,
    scheme: Scheme,
    steps: u64,
) -> Result<(), BrownianError> {
    let integ = Integrator::new(drift, diffusion, 1e-3, scheme, Domain::source(Some(6.0))?)?;
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let start = ParticleState::from_polar(2.0, 1.0)?;
    let mut state = start;
    let (t0, c0) = (Instant::now(), cpu_seconds());
    for _ in 0..steps {
        if integ.step(&mut state, &mut rng)? == StepOutcome::Absorbed {
            state = start;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - c0;
    println!(
        "{name:<40} {scheme:?}: {:>10.0} steps/s CPU ({:.3} us/step CPU, {:.3} us wall, {steps} steps)",
        steps as f64 / cpu,
        1e6 * cpu / steps as f64,
        1e6 * wall / steps as f64
    );
    Ok(())
}

/// This process's user + system CPU seconds (Linux `/proc/self/stat`, clock ticks of 1/100 s), so
/// that the rate does not depend on how loaded the machine is; `NaN` elsewhere.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    // Fields after the command name (which ends at the last ')'): utime and stime are the 12th
    // and 13th.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| fields.get(i).and_then(|f| f.parse::<f64>().ok());
    match (tick(11), tick(12)) {
        (Some(u), Some(s)) => (u + s) / 100.0,
        _ => f64::NAN,
    }
}

fn main() -> Result<(), BrownianError> {
    let model = BrownianModel::new(0.3, 0.5, 1.5, -1.0, 20.0)?;
    let diffusion = model.diffusion();
    let (t0, c0) = (Instant::now(), cpu_seconds());
    let table = JanusDrift::table(&model, TableOptions::default())?;
    println!(
        "table build (chi 0.3, beta 0.5, alpha 1.5): {:.1} s wall, {:.1} s CPU (all threads)",
        t0.elapsed().as_secs_f64(),
        cpu_seconds() - c0
    );
    for scheme in [Scheme::Euler, Scheme::Heun] {
        rate("zero drift", ZeroDrift, diffusion, scheme, 10_000_000)?;
        rate(
            "self-propulsion",
            SelfPropulsion::new(-1.0)?,
            diffusion,
            scheme,
            10_000_000,
        )?;
        rate(
            "series (chi 0.3, beta 0.5, alpha 1.5)",
            SolverDrift::series(&model)?,
            diffusion,
            scheme,
            100_000,
        )?;
        rate(
            "table (chi 0.3, beta 0.5, alpha 1.5)",
            &table,
            diffusion,
            scheme,
            2_000_000,
        )?;
    }
    Ok(())
}
