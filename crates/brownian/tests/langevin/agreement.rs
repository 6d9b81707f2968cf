//! The Langevin ensemble against the backward Kolmogorov equation of the reduced process: one
//! model (the certified table, frozen below R = 1.01, reflecting at contact R = 1, absorbing at
//! R_out), two methods. The ensemble's mean first-passage time must lie within 3 standard errors
//! (plus the solver's `tau_err`) of `tau(R0, Theta0)`; neither number comes from the other.

use janus_brownian::kolmogorov::{mean_first_passage, FokkerPlanckParams, Resolution};
use janus_brownian::velocity_table::TableOptions;
use janus_brownian::{
    BrownianModel, Domain, EnsembleOptions, EnsembleRun, EnsembleStats, Integrator, JanusDrift,
    Planar, Scheme, Start, WalkerSet,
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
