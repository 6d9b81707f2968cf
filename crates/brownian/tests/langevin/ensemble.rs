use janus_brownian::{
    BrownianError, BrownianModel, Diffusion, Domain, EnsembleOptions, EnsembleRun, EnsembleStats,
    HistogramSpec, Integrator, Scheme, SolverDrift, Start, WalkerSet, ZeroDrift,
};

/// The mean first-passage time of pure diffusion from `r0` to the absorbing sphere `r_out`,
/// reflecting at `R = 1`: `D_t (tau'' + 2 tau' / r) = -1`, `tau'(1) = 0`, `tau(r_out) = 0`.
fn mfpt_exact(d_t: f64, r0: f64, r_out: f64) -> f64 {
    (r_out * r_out - r0 * r0) / (6.0 * d_t) + (1.0 / r_out - 1.0 / r0) / (3.0 * d_t)
}

fn diffusion_mfpt(dt: f64, r0: f64, walkers: u64) -> EnsembleStats {
    let integ = Integrator::new(
        ZeroDrift,
        Diffusion::new(1.0, 0.0).unwrap(),
        dt,
        Scheme::Heun,
        Domain::source(Some(3.0)).unwrap(),
    )
    .unwrap();
    let steps = (20.0 / dt).round() as u64;
    let start = Start::Point { r0, theta0: 0.0 };
    let options = EnsembleOptions::new(walkers, 3, steps, steps, start).unwrap();
    let run = EnsembleRun::run(&integ, &options, &WalkerSet::All).unwrap();
    EnsembleStats::new(&run).unwrap()
}

#[test]
fn pure_diffusion_mfpt_is_the_closed_form() {
    // Reflecting contact R = 1, absorbing R_out = 3, D_t = 1, at dt = 1e-3 (10^4 walkers) and
    // dt = 1e-2 (4 10^4 walkers). The bias at dt is the weak-order-1 estimate from the two step
    // sizes, b = |m(10 dt) - m(dt)| / 9; the coarse run must be within 4 standard errors plus
    // 10 b (b capped at one standard error). Measured: dt = 1e-2 is 0.012-0.016 late (order 1).
    // Monitoring the exit at the grid times without the Brownian-bridge test is
    // 0.58 sqrt(2 D_t dt) (dtau / dR_out) = 0.08 late at dt = 1e-2 (20 standard errors).
    for r0 in [1.0, 2.0] {
        let exact = mfpt_exact(1.0, r0, 3.0);
        let fine = diffusion_mfpt(1e-3, r0, 10_000);
        let coarse = diffusion_mfpt(1e-2, r0, 40_000);
        for s in [&fine, &coarse] {
            assert_eq!(s.escaped, s.walkers, "t_max too short");
        }
        let (f, c) = (fine.mfpt.unwrap(), coarse.mfpt.unwrap());
        let bias = (c.mean - f.mean).abs() / 9.0;
        eprintln!(
            "r0 = {r0}: exact {exact:.5}, dt 1e-3 {:.5} +- {:.5}, dt 1e-2 {:.5} +- {:.5}",
            f.mean, f.stderr, c.mean, c.stderr
        );
        assert!(
            (f.mean - exact).abs() < 4.0 * f.stderr + bias,
            "r0 = {r0}: {} +- {} (bias {bias}) against {exact}",
            f.mean,
            f.stderr
        );
        assert!(
            (c.mean - exact).abs() < 4.0 * c.stderr + 10.0 * bias.min(c.stderr),
            "r0 = {r0}, dt = 1e-2: {} +- {} against {exact}",
            c.mean,
            c.stderr
        );
        assert_eq!(fine.survival.last().unwrap().1, 0.0);
        assert_eq!(fine.escape_probability.mean, 1.0);
    }
}

fn series_ensemble(
    walkers: u64,
) -> (
    Integrator<SolverDrift<std::sync::Arc<janus_particle::SeriesSolver>>>,
    EnsembleOptions,
) {
    // A chi != 0 particle next to a source (the series drift), walkers from a shell.
    let model = BrownianModel::new(0.3, 0.5, 1.5, -1.0, 20.0).unwrap();
    let integ = Integrator::new(
        SolverDrift::series(&model).unwrap(),
        model.diffusion(),
        0.01,
        Scheme::Heun,
        Domain::source(Some(4.0)).unwrap(),
    )
    .unwrap();
    let options = EnsembleOptions::new(
        walkers,
        2025,
        40,
        8,
        Start::Shell {
            r_min: 1.2,
            r_max: 3.9,
        },
    )
    .unwrap()
    .with_histogram(HistogramSpec::new(1.0, 4.0, 6, 5).unwrap());
    (integ, options)
}

#[test]
fn thread_counts_give_the_same_bits() {
    let (integ, options) = series_ensemble(600);
    let run_with = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| EnsembleRun::run(&integ, &options, &WalkerSet::All).unwrap())
    };
    let one = run_with(1);
    let two = run_with(2);
    assert_eq!(one, two);
    let (s1, s2) = (
        EnsembleStats::new(&one).unwrap(),
        EnsembleStats::new(&two).unwrap(),
    );
    assert_eq!(format!("{s1:?}"), format!("{s2:?}"));
    assert!(
        s1.escaped > 0,
        "no walker escaped: the test sees no exit times"
    );
    assert!(one.occupancy().iter().sum::<u64>() > 0);
}

#[test]
fn shards_merge_to_the_serial_statistics() {
    let (integ, options) = series_ensemble(700);
    let serial = EnsembleRun::run(&integ, &options, &WalkerSet::All).unwrap();
    let shard = |k| EnsembleRun::run(&integ, &options, &WalkerSet::Shard { k, n: 3 }).unwrap();
    let (a, b, c) = (shard(1), shard(2), shard(3));
    assert_eq!(
        a.records().len() + b.records().len() + c.records().len(),
        700
    );
    let merged = EnsembleRun::merge(vec![c.clone(), a.clone(), b.clone()]).unwrap();
    assert_eq!(merged, serial);
    let (s, m) = (
        EnsembleStats::new(&serial).unwrap(),
        EnsembleStats::new(&merged).unwrap(),
    );
    assert_eq!(format!("{s:?}"), format!("{m:?}"));
    // Two shards are not the ensemble.
    let partial = EnsembleRun::merge(vec![a, c]).unwrap();
    assert!(matches!(
        EnsembleStats::new(&partial),
        Err(BrownianError::ShardMismatch { .. })
    ));
}

#[test]
fn merge_refuses_shards_of_another_ensemble() {
    let (integ, options) = series_ensemble(20);
    let a = EnsembleRun::run(&integ, &options, &WalkerSet::Shard { k: 1, n: 2 }).unwrap();
    let other = EnsembleOptions::new(
        20,
        2026,
        40,
        8,
        Start::Shell {
            r_min: 1.2,
            r_max: 3.9,
        },
    )
    .unwrap()
    .with_histogram(HistogramSpec::new(1.0, 4.0, 6, 5).unwrap());
    let b = EnsembleRun::run(&integ, &other, &WalkerSet::Shard { k: 2, n: 2 }).unwrap();
    assert!(EnsembleRun::merge(vec![a.clone(), b]).is_err());
    assert!(matches!(
        EnsembleRun::merge(vec![a.clone(), a]),
        Err(BrownianError::ShardMismatch { walker: 0, .. })
    ));
    assert!(EnsembleRun::merge(vec![]).is_err());
}

#[test]
fn the_ensemble_checks_its_arguments() {
    let start = Start::Point {
        r0: 2.0,
        theta0: 0.0,
    };
    assert!(EnsembleOptions::new(0, 1, 10, 1, start).is_err());
    assert!(EnsembleOptions::new(1, 1, 0, 1, start).is_err());
    assert!(EnsembleOptions::new(1, 1, 10, 11, start).is_err());
    assert!(EnsembleOptions::new(1, 1, 10, 0, start).is_err());
    let bad_shell = Start::Shell {
        r_min: 2.0,
        r_max: 1.5,
    };
    assert!(EnsembleOptions::new(1, 1, 10, 1, bad_shell).is_err());
    assert!(HistogramSpec::new(1.0, 1.0, 4, 4).is_err());
    assert!(HistogramSpec::new(1.0, 2.0, 0, 4).is_err());
    assert!(HistogramSpec::new(1.0, 2.0, 1 << 11, 1 << 10).is_err());
    let integ = Integrator::new(
        ZeroDrift,
        Diffusion::new(1.0, 0.0).unwrap(),
        0.01,
        Scheme::Euler,
        Domain::source(Some(3.0)).unwrap(),
    )
    .unwrap();
    for r0 in [0.9, 3.0, 3.5] {
        let o = EnsembleOptions::new(1, 1, 10, 1, Start::Point { r0, theta0: 0.0 }).unwrap();
        match EnsembleRun::run(&integ, &o, &WalkerSet::All) {
            Err(BrownianError::InvalidParameter { name: "r0", .. }) => {}
            other => panic!("r0 = {r0}: {other:?}"),
        }
    }
    let big = EnsembleOptions::new(1 << 20, 1, 1000, 1, start)
        .unwrap()
        .with_record_limit(1 << 20);
    assert!(matches!(
        EnsembleRun::run(&integ, &big, &WalkerSet::All),
        Err(BrownianError::TooLarge { .. })
    ));
    let huge = EnsembleOptions::new(1 << 40, 1, u64::MAX, 1, start).unwrap();
    assert_eq!(huge.total_steps(), u64::MAX);
    assert!(matches!(
        EnsembleRun::run(&integ, &huge, &WalkerSet::All),
        Err(BrownianError::TooLarge { .. })
    ));
    for text in ["0/3", "4/3", "a/b", "3", ""] {
        assert!(WalkerSet::parse(text).is_err(), "{text}");
    }
    assert_eq!(
        WalkerSet::parse("2/3").unwrap(),
        WalkerSet::Shard { k: 2, n: 3 }
    );
    assert_eq!(WalkerSet::Shard { k: 2, n: 3 }.range(10), 3..6);
}
