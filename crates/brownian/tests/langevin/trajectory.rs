use janus_brownian::{
    trajectory, BrownianModel, Domain, EnsembleOptions, EnsembleRun, Integrator, ParticleState,
    Scheme, SolverDrift, Start, WalkerSet,
};

#[test]
fn a_trajectory_is_walker_zero() {
    // The series drift next to a source: the path's exit step and its squared displacements at
    // the sample times are ensemble walker 0's, bit for bit.
    let model = BrownianModel::new(0.0, 0.5, 1.0, -1.0, 5.0).unwrap();
    let integ = Integrator::new(
        SolverDrift::series(&model).unwrap(),
        model.diffusion(),
        0.02,
        Scheme::Heun,
        Domain::source(Some(2.5)).unwrap(),
    )
    .unwrap();
    let (r0, theta0, seed) = (2.0, 0.5, 99);
    let mut found_exit = false;
    for seed in seed..seed + 8 {
        let path = trajectory(
            &integ,
            ParticleState::from_polar(r0, theta0).unwrap(),
            seed,
            200,
            5,
        )
        .unwrap();
        let options = EnsembleOptions::new(1, seed, 200, 5, Start::Point { r0, theta0 }).unwrap();
        let run = EnsembleRun::run(&integ, &options, &WalkerSet::All).unwrap();
        let walker = &run.records()[0];
        assert_eq!(path.exit_step, walker.exit_step);
        found_exit |= path.exit_step.is_some();
        let x0 = path.points[0].x;
        let sampled: Vec<f64> = path
            .points
            .iter()
            .skip(1)
            .filter(|p| {
                path.exit_step
                    .is_none_or(|e| (p.t / 0.02).round() as u64 != e)
            })
            .map(|p| (0..3).map(|i| (p.x[i] - x0[i]) * (p.x[i] - x0[i])).sum())
            .collect();
        assert_eq!(sampled, walker.sq_displacement);
        assert!(path
            .points
            .iter()
            .all(|p| p.r >= 1.0 && p.theta >= 0.0 && p.theta <= 3.2));
    }
    assert!(found_exit, "no path reached R_out: the exit is not checked");
    let path = trajectory(
        &integ,
        ParticleState::from_polar(r0, theta0).unwrap(),
        seed,
        10,
        5,
    )
    .unwrap();
    let csv = path.csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "t,r,theta,x,y,z,dx,dy,dz");
    assert_eq!(lines.len(), path.points.len() + 1);
    let cells: Vec<f64> = lines[1].split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!(cells[..2], [0.0, r0]);
    assert!((cells[2] - theta0).abs() < 1e-15);
}

#[test]
fn the_trajectory_checks_its_arguments() {
    let model = BrownianModel::new(0.0, 0.5, 1.0, -1.0, 5.0).unwrap();
    let integ = Integrator::new(
        SolverDrift::series(&model).unwrap(),
        model.diffusion(),
        0.02,
        Scheme::Euler,
        Domain::source(None).unwrap(),
    )
    .unwrap();
    let start = ParticleState::from_polar(2.0, 0.0).unwrap();
    assert!(trajectory(&integ, start, 1, 0, 1).is_err());
    assert!(trajectory(&integ, start, 1, 10, 0).is_err());
    assert!(trajectory(&integ, start, 1, 10, 11).is_err());
    assert!(trajectory(&integ, start, 1, u64::MAX, 1).is_err());
}
