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

/// The particle of `PARTICLE` without the Langevin flags, for `mfpt`.
const FP_PARTICLE: [&str; 16] = [
    "--chi", "0.2", "--beta", "0.5", "--alpha", "1.5", "--u0", "-1", "--pe", "5", "--r0", "2",
    "--theta0", "0.5", "--r-out", "2.5",
];

/// The library's `tau(2, 0.5)` of the `FP_PARTICLE` at `n_r x n_l`, reflecting at contact.
fn library_tau(n_r: usize, n_l: usize) -> janus_brownian::kolmogorov::MfptValue {
    use janus_brownian::kolmogorov::{mean_first_passage, FokkerPlanckParams, Resolution};
    let model = BrownianModel::new(0.2, 0.5, 1.5, -1.0, 5.0).unwrap();
    let d = model.diffusion();
    let params = FokkerPlanckParams::new(d.d_t(), d.d_r(), 1.0, 2.5).unwrap();
    let drift = janus_brownian::JanusDrift::series(&model).unwrap();
    mean_first_passage(
        &params,
        Resolution { n_r, n_l },
        &janus_brownian::Planar(&drift),
    )
    .unwrap()
    .at(2.0, 0.5)
    .unwrap()
}

#[test]
fn brownian_mfpt_json_is_the_library_solve() {
    let dir = tempfile::tempdir().unwrap();
    let want = library_tau(24, 12);
    for drift in ["auto", "series"] {
        let mut args = vec![
            "brownian", "mfpt", "--n-r", "24", "--n-l", "12", "--json", "--drift", drift,
        ];
        args.extend(FP_PARTICLE);
        let o = janus(dir.path(), &args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["tau"].as_f64().unwrap().to_bits(), want.tau.to_bits());
        assert_eq!(
            v["tau_err"].as_f64().unwrap().to_bits(),
            want.tau_err.to_bits()
        );
        assert_eq!(v["drift"], "series");
        assert_eq!(v["r_in"].as_f64().unwrap(), 1.0);
    }
    // A resolved first-passage time (the solve itself is checked in janus-brownian's tests).
    assert!(want.tau > 0.0 && want.tau_err < 1e-3 * want.tau, "{want:?}");
}

/// Replace the value after `flag` in `args`.
fn with<'a>(args: &[&'a str], flag: &str, value: &'a str) -> Vec<&'a str> {
    let mut v = args.to_vec();
    let i = v.iter().position(|a| *a == flag).unwrap();
    v[i + 1] = value;
    v
}

/// A flag, a bad value for it, and what the error must name.
type BadFlag = (&'static str, &'static str, &'static str);

#[test]
fn brownian_refuses_bad_input_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let common: [BadFlag; 5] = [
        ("--chi", "NaN", "chi"),
        ("--chi", "1", "chi"),
        ("--chi", "-1.5", "chi"),
        ("--pe", "NaN", "pe"),
        ("--beta", "inf", "beta"),
    ];
    let start: [BadFlag; 5] = [
        ("--r0", "0.9", "--r0"),
        ("--r0", "NaN", "--r0"),
        ("--r-out", "2", "--r-out"),
        ("--r-out", "NaN", "--r-out"),
        ("--theta0", "4", "--theta0"),
    ];
    let stationary: Vec<&str> = FP_PARTICLE[..10]
        .iter()
        .chain(&FP_PARTICLE[14..])
        .copied()
        .collect();
    let runs: [(&str, Vec<&str>, Vec<BadFlag>); 3] = [
        ("mfpt", FP_PARTICLE.to_vec(), [common, start].concat()),
        ("ensemble", PARTICLE.to_vec(), [common, start].concat()),
        (
            "stationary",
            stationary,
            [&common[..], &[("--r-out", "1", "--r-out")]].concat(),
        ),
    ];
    for (command, particle, cases) in runs {
        for (flag, value, named) in cases {
            let mut args = vec!["brownian", command];
            if command == "stationary" {
                args.extend(["--out", "rho"]);
            }
            args.extend(with(&particle, flag, value));
            let o = janus(dir.path(), &args);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains(named), "{args:?}: {err}");
            assert!(
                err.to_lowercase().contains(&value.to_lowercase()),
                "{args:?}: {err}"
            );
            assert!(!err.contains("panicked"), "{args:?}: {err}");
            assert!(!dir.path().join("rho").exists(), "{args:?}");
        }
    }
}

#[test]
fn brownian_stationary_writes_its_csv_once() {
    use janus_brownian::kolmogorov::{FokkerPlanckParams, Resolution};
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec![
        "brownian",
        "stationary",
        "--out",
        "rho",
        "--n-r",
        "20",
        "--n-l",
        "10",
        "--points-r",
        "5",
        "--points-theta",
        "4",
    ];
    args.extend(FP_PARTICLE[..10].iter().chain(&FP_PARTICLE[14..]));
    let o = janus(dir.path(), &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.path().join("rho/density.csv")).unwrap();
    let radial = std::fs::read_to_string(dir.path().join("rho/radial.csv")).unwrap();
    assert_eq!(csv.lines().next().unwrap(), "r,theta,density,density_err");
    assert_eq!(
        radial.lines().next().unwrap(),
        "r,radial_density,radial_err"
    );
    assert_eq!(csv.lines().count(), 1 + 5 * 4);
    assert_eq!(radial.lines().count(), 1 + 5);
    // Every row is the library's density to the last bit.
    let model = BrownianModel::new(0.2, 0.5, 1.5, -1.0, 5.0).unwrap();
    let d = model.diffusion();
    let params = FokkerPlanckParams::new(d.d_t(), d.d_r(), 1.0, 2.5).unwrap();
    let drift = janus_brownian::JanusDrift::series(&model).unwrap();
    let rho = janus_brownian::stationary::stationary_density(
        &params,
        Resolution { n_r: 20, n_l: 10 },
        &janus_brownian::Planar(&drift),
    )
    .unwrap();
    for line in csv.lines().skip(1) {
        let c: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let want = rho.density(c[0], c[1]).unwrap();
        assert_eq!(c[2].to_bits(), want.density.to_bits(), "{line}");
        assert_eq!(c[3].to_bits(), want.density_err.to_bits(), "{line}");
        assert!(c[2] > 0.0, "{line}");
    }
    // The walls and the poles are on the grid.
    let first: Vec<f64> = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    assert_eq!((first[0], first[1]), (1.0, 0.0));
    assert_eq!((last[0], last[1]), (2.5, std::f64::consts::PI));
    // A second run does not overwrite without --force, and leaves the files as they were.
    std::fs::write(dir.path().join("rho/radial.csv"), "kept").unwrap();
    let o = janus(dir.path(), &args);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--force"));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("rho/radial.csv")).unwrap(),
        "kept"
    );
    args.push("--force");
    let o = janus(dir.path(), &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("rho/radial.csv")).unwrap(),
        radial
    );
}

#[test]
fn brownian_auto_drift_takes_the_table_for_a_long_run() {
    // 300 walkers x 10^6 Heun steps by the time limit: 6 10^8 velocity calls by the estimate, above
    // the break-even 3 10^6 per thread on up to 200 threads, so `auto` builds the table (the walkers
    // escape within t = 1, so the run itself is short), and the
    // numbers are the library's run with the table to the last bit.
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["brownian", "ensemble", "--walkers", "300", "--json"];
    args.extend(with(&PARTICLE, "--t-max", "10000"));
    let o = janus(dir.path(), &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["drift"], "table");
    let model = BrownianModel::new(0.2, 0.5, 1.5, -1.0, 5.0).unwrap();
    let table = janus_brownian::JanusDrift::table(
        &model,
        janus_brownian::velocity_table::TableOptions::default(),
    )
    .unwrap();
    let integ = Integrator::new(
        table,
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
    let options = EnsembleOptions::new(300, 7, 1_000_000, 1_000_000, start).unwrap();
    let run = EnsembleRun::run(&integ, &options, &WalkerSet::All).unwrap();
    let s = EnsembleStats::new(&run).unwrap();
    assert_eq!(s.escaped, 300);
    let mfpt = s.mfpt.unwrap();
    assert_eq!(
        v["mfpt_mean"].as_f64().unwrap().to_bits(),
        mfpt.mean.to_bits()
    );
    assert_eq!(
        v["mfpt_stderr"].as_f64().unwrap().to_bits(),
        mfpt.stderr.to_bits()
    );
    // The short run of the first test takes the series.
    let mut args = vec!["brownian", "ensemble", "--walkers", "300", "--json"];
    args.extend(PARTICLE);
    let o = janus(dir.path(), &args);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["drift"], "series");
}
