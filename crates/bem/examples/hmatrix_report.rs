//! Memory and time of the compressed (H-matrix) exterior Neumann solver against unknowns, on the
//! exact-geometry P2 icosphere, levels 3 up to the level given (default 4): for each level the
//! estimate before assembly, the built operators' bytes and compression, the peak resident memory,
//! the assembly time of V and K, one product with K, the GMRES iterations and time of the solve with
//! Neumann data P_2, and its error against the exact `u = -P_2 / 3`. The exponents of time and
//! memory against unknowns are fitted between consecutive levels.
//!
//! Run: `cargo run -p janus-bem --example hmatrix_report -- 5` (the last argument is the finest level).

#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use janus_bem::hmatrix::{HBudget, HExteriorNeumann, HOptions};
use janus_bem::solver::LinearOperator;
use janus_bem::{BoundarySpace, GmresOptions, NeumannData, QuadratureOptions};
use janus_mesh::{sphere, QuadMesh, Shape, SphereKind, SphereOptions};
use nalgebra::Point3;
use std::time::Instant;

fn peak_rss_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|kb| kb.parse::<u64>().ok())
        .map_or(0, |kb| kb * 1024)
}

/// CPU seconds of the process so far (user + system, all threads), insensitive to other jobs
/// sharing the cores.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name (which is in parentheses): utime and stime are fields 14, 15.
    let rest = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

fn main() {
    let top: u32 = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("level: a whole number"))
        .unwrap_or(4);
    let opts = HOptions::default();
    let gm = GmresOptions {
        tolerance: 1e-10,
        restart: 60,
        max_iterations: 300,
    };
    println!(
        "threads {}, ACA tolerance {:e}, eta {}, leaf {}, GMRES tolerance {:e}",
        rayon::current_num_threads(),
        opts.tolerance,
        opts.eta,
        opts.leaf_size,
        gm.tolerance
    );
    println!("| level | unknowns | estimate MB | built MB | peak RSS MB | dense V+K MB | far compression | mean/max rank | near entries/row | assembly s (CPU s) | K matvec s | GMRES it | solve s (CPU s) | max error P_2 |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut rows: Vec<(f64, f64, f64, f64, f64)> = Vec::new();
    for level in 3..=top {
        let flat = sphere(&SphereOptions {
            kind: SphereKind::Icosahedron,
            level,
        })
        .unwrap();
        let q = QuadMesh::from_flat(&flat, &Shape::Sphere).unwrap();
        let s = BoundarySpace::quadratic_on_sphere(
            &q,
            Point3::origin(),
            1.0,
            &QuadratureOptions::default(),
        )
        .unwrap();
        let n = s.n_dofs();
        let est = HExteriorNeumann::estimate(&s, &opts).unwrap();
        let p2: Vec<f64> = s
            .nodes()
            .iter()
            .map(|x| janus_exact::legendre::legendre_p(2, x.z))
            .collect();
        let exact: Vec<f64> = s
            .nodes()
            .iter()
            .map(|x| janus_exact::laplace_sphere::neumann_harmonic(2, 1.0, x.z))
            .collect();
        let c0 = cpu_seconds();
        let h = match HExteriorNeumann::new(s, &opts, &HBudget::default(), gm) {
            Ok(h) => h,
            Err(e) => {
                println!(
                    "| {level} | {n} | {:.0} | refused: {e} |",
                    est.bytes as f64 / 1e6
                );
                break;
            }
        };
        let assembly_cpu = cpu_seconds() - c0;
        let t = Instant::now();
        let mut y = vec![0.0; n];
        h.double_layer().apply(&p2, &mut y);
        let matvec_s = t.elapsed().as_secs_f64();
        let c1 = cpu_seconds();
        let sol = h.solve(&NeumannData::nodal(p2)).unwrap();
        let solve_cpu = cpu_seconds() - c1;
        let err = sol
            .u
            .iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let (sv, kv) = (h.single_layer().stats(), h.double_layer().stats());
        let far_entries = (sv.far.dense_entries + sv.far.low_rank_entries) as f64;
        let compression = far_entries / (n as f64 * n as f64);
        let rss = peak_rss_bytes();
        let mb = |b: u64| b as f64 / 1e6;
        println!(
            "| {level} | {n} | {:.0} | {:.0} | {:.0} | {:.0} | {:.3} | {:.1}/{} | {:.0} | {:.1} ({:.1}) | {:.3} | {} | {:.2} ({:.2}) | {:.2e} |",
            mb(est.bytes),
            mb(h.timings().bytes),
            mb(rss),
            mb(16 * (n as u64) * (n as u64)),
            compression,
            kv.far.mean_rank,
            kv.far.max_rank,
            kv.near_entries as f64 / n as f64,
            h.timings().assembly_s,
            assembly_cpu,
            matvec_s,
            sol.iterations,
            sol.solve_s,
            solve_cpu,
            err
        );
        rows.push((
            n as f64,
            h.timings().bytes as f64,
            assembly_cpu,
            matvec_s,
            solve_cpu,
        ));
    }
    for w in rows.windows(2) {
        let r = (w[1].0 / w[0].0).ln();
        println!(
            "exponents {:.0} -> {:.0} unknowns: memory {:.2}, assembly CPU {:.2}, matvec wall {:.2}, solve CPU {:.2}",
            w[0].0,
            w[1].0,
            (w[1].1 / w[0].1).ln() / r,
            (w[1].2 / w[0].2).ln() / r,
            (w[1].3 / w[0].3).ln() / r,
            (w[1].4 / w[0].4).ln() / r
        );
    }
}
