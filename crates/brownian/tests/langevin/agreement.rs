//! The Langevin ensemble against the backward Kolmogorov equation of the reduced process: one
//! model (the certified table, frozen below R = 1.01, reflecting at contact R = 1, absorbing at
//! R_out), two methods. The ensemble's mean first-passage time must lie within 3 standard errors
//! (plus the solver's `tau_err`) of `tau(R0, Theta0)`; neither number comes from the other. Between
//! reflecting spheres the ensemble's occupancy must be the Fokker-Planck stationary density.

use janus_brownian::kolmogorov::{mean_first_passage, FokkerPlanckParams, Resolution};
use janus_brownian::stationary::stationary_density;
use janus_brownian::velocity_table::TableOptions;
use janus_brownian::{
    BrownianModel, Domain, EnsembleOptions, EnsembleRun, EnsembleStats, HistogramSpec, Integrator,
    JanusDrift, MeanEstimate, Planar, Scheme, Start, WalkerSet,
};

/// One configuration: the particle, its Peclet number, the start and the absorbing radius, and
/// the ensemble's size and step.
struct Case {
    particle: [f64; 4],
    pe: f64,
    r0: f64,
    theta0: f64,
    r_out: f64,
    walkers: u64,
    dt: f64,
    /// Chebyshev points per panel of the table (fewer than the default 24: a faster build, a
    /// looser but still certified bound; both methods see the same table).
    degree: usize,
}

/// `(ensemble mean, its standard error, tau, tau_err)`.
fn both(c: &Case) -> (f64, f64, f64, f64) {
    let [chi, beta, alpha, u0] = c.particle;
    let model = BrownianModel::new(chi, beta, alpha, u0, c.pe).unwrap();
    let options = TableOptions {
        degree: c.degree,
        ..TableOptions::default()
    };
    let drift = JanusDrift::table(&model, options).unwrap();
    let d = model.diffusion();
    let params = FokkerPlanckParams::new(d.d_t(), d.d_r(), 1.0, c.r_out).unwrap();
    let res = Resolution { n_r: 48, n_l: 32 };
    let fp = mean_first_passage(&params, res, &Planar(&drift))
        .unwrap()
        .at(c.r0, c.theta0)
        .unwrap();
    let integ = Integrator::new(
        &drift,
        d,
        c.dt,
        Scheme::Heun,
        Domain::source(Some(c.r_out)).unwrap(),
    )
    .unwrap();
    // A time limit of 20 tau: every walker escapes (checked), so the mean is not censored.
    let steps = (20.0 * fp.tau / c.dt).ceil() as u64;
    let start = Start::Point {
        r0: c.r0,
        theta0: c.theta0,
    };
    let opts = EnsembleOptions::new(c.walkers, 2025, steps, steps, start).unwrap();
    let run = EnsembleRun::run(&integ, &opts, &WalkerSet::All).unwrap();
    let s = EnsembleStats::new(&run).unwrap();
    assert_eq!(s.escaped, s.walkers, "a walker did not escape by 20 tau");
    let m = s.mfpt.unwrap();
    (m.mean, m.stderr, fp.tau, fp.tau_err)
}

fn check(name: &str, c: &Case, max_relative_stderr: f64) {
    let (mean, stderr, tau, tau_err) = both(c);
    eprintln!("{name}: ensemble {mean:.5} +- {stderr:.5}, Kolmogorov {tau:.7} +- {tau_err:.1e}");
    // The ensemble must be large enough for the comparison to mean something.
    assert!(
        stderr < max_relative_stderr * tau,
        "{name}: standard error {stderr} is not below {max_relative_stderr} of tau = {tau}"
    );
    assert!(
        tau_err < 1e-3 * tau,
        "{name}: tau_err = {tau_err}, tau = {tau}"
    );
    assert!(
        (mean - tau).abs() < 3.0 * stderr + tau_err,
        "{name}: ensemble {mean} +- {stderr} against tau = {tau} +- {tau_err}"
    );
}

#[test]
fn the_ensemble_mfpt_is_the_kolmogorov_tau_in_the_fig7a_trap() {
    // Fig. 5c/7a: chi = 0, beta = 10, alpha = -10, U0 = 1 (stable node R = 3.861, Theta = pi),
    // Pe = 1, from the node to the figure's R_out = 8 (tau = 9.68).
    let c = Case {
        particle: [0.0, 10.0, -10.0, 1.0],
        pe: 1.0,
        r0: 3.861,
        theta0: std::f64::consts::PI,
        r_out: 8.0,
        walkers: 4000,
        dt: 1e-2,
        degree: 12,
    };
    check("Fig. 7a trap, Pe = 1", &c, 0.03);
}

#[test]
fn the_ensemble_mfpt_is_the_kolmogorov_tau_for_an_unbalanced_particle() {
    // chi = 0.4 (the rim off the equator), beta = -0.5, alpha = 2, U0 = 1 at Pe = 1, from R0 = 2,
    // Theta0 = 1 to R_out = 4: tau = 2.74, 43 % above free diffusion's 1.92 (the drift matters).
    let c = Case {
        particle: [0.4, -0.5, 2.0, 1.0],
        pe: 1.0,
        r0: 2.0,
        theta0: 1.0,
        r_out: 4.0,
        walkers: 4000,
        dt: 5e-3,
        degree: 12,
    };
    check("chi = 0.4, Pe = 1", &c, 0.03);
}

/// The probability of each `(R, Theta)` bin of `spec` under the density `rho` (with respect to
/// `R^2 sin(Theta) dR dTheta`): 16 x 16 Gauss-Legendre points per bin.
fn bin_probabilities(spec: &HistogramSpec, rho: &dyn Fn(f64, f64) -> f64) -> Vec<f64> {
    let (x, w) = janus_core::quadrature::gauss_legendre(16);
    let mut p = Vec::with_capacity(spec.r_bins() * spec.theta_bins());
    for i in 0..spec.r_bins() {
        let (r0, r1) = spec.r_edges(i);
        for j in 0..spec.theta_bins() {
            let (t0, t1) = spec.theta_edges(j);
            let mut sum = 0.0;
            for (xa, wa) in x.iter().zip(&w) {
                let r = 0.5 * (r0 + r1) + 0.5 * (r1 - r0) * xa;
                for (xb, wb) in x.iter().zip(&w) {
                    let t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * xb;
                    sum += wa * wb * rho(r, t) * r * r * t.sin();
                }
            }
            p.push(sum * 0.25 * (r1 - r0) * (t1 - t0));
        }
    }
    p
}

#[test]
fn the_occupancy_is_the_stationary_density() {
    // chi = 0.4, beta = -0.5, alpha = 2, U0 = 1 at Pe = 1 between reflecting spheres R = 1 and 3,
    // the walkers uniform in the shell at t = 0. The occupancy over t in (3, 6] (the run to t = 6
    // minus the run to t = 3: the same paths, the walkers' streams being fixed) is compared bin by
    // bin (4 x 4 bins of R and Theta) with the Fokker-Planck stationary density integrated over the
    // bin. The error of a bin is the spread of its occupied fraction over 16 shards of 250 walkers
    // (independent walkers, so the shards' fractions are independent): every bin within 5 of its
    // standard errors (Student t of 15 degrees of freedom: 1.6e-4 per bin by chance), while the
    // uniform density (no drift) is more than 5 standard errors off in some bin (the test sees the
    // drift).
    let model = BrownianModel::new(0.4, -0.5, 2.0, 1.0, 1.0).unwrap();
    let options = TableOptions {
        degree: 12,
        ..TableOptions::default()
    };
    let drift = JanusDrift::table(&model, options).unwrap();
    let d = model.diffusion();
    let params = FokkerPlanckParams::new(d.d_t(), d.d_r(), 1.0, 3.0).unwrap();
    let rho =
        stationary_density(&params, Resolution { n_r: 48, n_l: 32 }, &Planar(&drift)).unwrap();
    let spec = HistogramSpec::new(1.0, 3.0, 4, 4).unwrap();
    let want = bin_probabilities(&spec, &|r, t| rho.density(r, t).unwrap().density);
    let uniform = bin_probabilities(&spec, &|_, _| 3.0 / (2.0 * (27.0 - 1.0)));
    let total = want.iter().sum::<f64>();
    // 1 - 4e-10 measured: the quadrature of the bins meets the frozen layer's kink at R = 1.01.
    assert!((total - 1.0).abs() < 1e-8, "the bins hold {total}");
    assert!((uniform.iter().sum::<f64>() - 1.0).abs() < 1e-10);
    let integ =
        Integrator::new(&drift, d, 5e-3, Scheme::Heun, Domain::shell(3.0).unwrap()).unwrap();
    let (walkers, shards, half) = (4000u64, 16u64, 600u64);
    let start = Start::Shell {
        r_min: 1.0,
        r_max: 3.0,
    };
    let occupancy = |steps: u64, k: u64| {
        let o = EnsembleOptions::new(walkers, 2025, steps, steps, start)
            .unwrap()
            .with_histogram(spec);
        EnsembleRun::run(&integ, &o, &WalkerSet::Shard { k, n: shards })
            .unwrap()
            .occupancy()
            .to_vec()
    };
    let bins = want.len();
    let mut fractions = vec![Vec::new(); bins];
    for k in 1..=shards {
        let (a, b) = (occupancy(half, k), occupancy(2 * half, k));
        let total: u64 = b.iter().zip(&a).map(|(b, a)| b - a).sum();
        // No walker leaves the shell: every step of the second half is in some bin.
        assert_eq!(total, walkers / shards * half);
        for (f, (b, a)) in fractions.iter_mut().zip(b.iter().zip(&a)) {
            f.push((b - a) as f64 / total as f64);
        }
    }
    let t_max = |p: &[f64]| {
        fractions
            .iter()
            .zip(p)
            .map(|(f, p)| {
                let m = MeanEstimate::of(f.iter().copied()).unwrap();
                (m.mean - p).abs() / m.stderr
            })
            .fold(0.0_f64, f64::max)
    };
    let (fp, flat) = (t_max(&want), t_max(&uniform));
    eprintln!(
        "occupancy: largest |t| {fp:.2} against the stationary density (its bins sum to \
         {total:.12}), {flat:.2} against uniform"
    );
    assert!(
        fp < 5.0,
        "the occupancy is {fp} standard errors off the stationary density"
    );
    assert!(
        flat > 5.0,
        "the test does not see the drift: {flat} standard errors off uniform"
    );
}
