//! `janus brownian ensemble|trajectory`: the library's numbers, the refusals before any work.

use super::janus;
use janus_brownian::{
    BrownianModel, Domain, EnsembleOptions, EnsembleRun, EnsembleStats, Integrator, Scheme,
    SolverDrift, Start, WalkerSet,
};

const PARTICLE: [&str; 22] = [
    "--chi", "0.2", "--beta", "0.5", "--alpha", "1.5", "--u0", "-1", "--pe", "5", "--r0", "2",
    "--theta0", "0.5", "--r-out", "2.5", "--dt", "0.01", "--t-max", "2", "--seed", "7",
];

#[test]
fn brownian_ensemble_json_is_the_library_run() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["brownian", "ensemble", "--walkers", "300", "--json"];
    args.extend(PARTICLE);
    let o = janus(dir.path(), &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let model = BrownianModel::new(0.2, 0.5, 1.5, -1.0, 5.0).unwrap();
    let integ = Integrator::new(
        SolverDrift::series(&model).unwrap(),
        model.diffusion(),
        0.01,
        Scheme::Heun,
        Domain::source(Some(2.5)).unwrap(),
    )
    .unwrap();
    let start = Start::Point {
        r0: 2.0,
        theta0: 0.5,
    };
    let options = EnsembleOptions::new(300, 7, 200, 200, start).unwrap();
    let run = EnsembleRun::run(&integ, &options, &WalkerSet::All).unwrap();
    let s = EnsembleStats::new(&run).unwrap();
    let mfpt = s.mfpt.unwrap();
    assert_eq!(v["mfpt_mean"].as_f64().unwrap(), mfpt.mean);
    assert_eq!(v["mfpt_stderr"].as_f64().unwrap(), mfpt.stderr);
    assert_eq!(v["escaped"].as_u64().unwrap(), s.escaped);
    assert_eq!(v["walkers"].as_u64().unwrap(), 300);
    assert!(s.escaped > 0);
}

#[test]
fn brownian_refuses_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec![
        "brownian",
        "ensemble",
        "--walkers",
        "1000000",
        "--max-seconds",
        "1",
    ];
    args.extend(PARTICLE);
    let o = janus(dir.path(), &args);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--max-seconds"));
    let mut args = vec!["brownian", "trajectory", "--out", "path", "--pe", "0"];
    args.extend(PARTICLE.iter().filter(|a| **a != "--pe" && **a != "5"));
    let o = janus(dir.path(), &args);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("pe"));
    assert!(!dir.path().join("path").exists());
}

#[test]
fn brownian_trajectory_writes_its_csv() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["brownian", "trajectory", "--out", "path", "--every", "5"];
    args.extend(PARTICLE);
    let o = janus(dir.path(), &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.path().join("path/trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "t,r,theta,x,y,z,dx,dy,dz");
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    assert_eq!(first[..2], [0.0, 2.0]);
}
