//! Ensembles of independent walkers: first-passage times to `R_out`, the escaped fraction by the
//! time limit, the survival curve, the occupancy histogram over `(R, Theta)`, the mean squared
//! displacement and the axis autocorrelation, reproducible bit for bit.
//!
//! Reproducibility: walker `i` draws from its own stream, `ChaCha8Rng::seed_from_u64(seed)` with
//! `set_stream(i)` (ChaCha's 64-bit stream number: 2^64 independent streams of one key), first its
//! start (for a [`Start::Shell`]) and then its steps. A walker's path depends on `(seed, i)` only,
//! so a run does not depend on the thread count (rayon over blocks of walkers, results gathered
//! in index order) nor on how the walkers are split ([`WalkerSet::Shard`]): [`EnsembleRun::merge`]
//! joins shards by walker index (the occupancy counts are integers, summed exactly), and
//! [`EnsembleStats::new`] reduces the per-walker records in index order, so the statistics of
//! merged shards equal the serial run's bit for bit.
//!
//! Statistics ([`EnsembleStats`]): the mean first-passage time over the walkers that escaped,
//! with its standard error `s / sqrt(n)` (a censored mean when some did not escape by the time
//! limit: then [`EnsembleStats::escaped`] `< walkers` and the mean is a lower bound on the true
//! MFPT, not an estimate of it); the escaped fraction with its binomial standard error; the survival
//! `S(t_k)`, the MSD `<|x(t_k) - x(0)|^2>` and `<d(t_k) . d(0)>` (over the walkers alive at
//! `t_k`) at the sample times `t_k = k * sample_every * dt`; the occupancy counts (steps spent in
//! each `(R, Theta)` bin, after each step).
//!
//! Tested by: `crates/brownian/tests/langevin/ensemble.rs` (`pure_diffusion_mfpt_is_the_closed_form`,
//! `thread_counts_give_the_same_bits`, `shards_merge_to_the_serial_statistics`,
//! `merge_refuses_shards_of_another_ensemble`, `the_ensemble_checks_its_arguments`).

use crate::drift::Drift;
use crate::error::BrownianError;
use crate::integrator::{dot, sub, Integrator, ParticleState, StepOutcome};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Walkers per rayon task.
const BLOCK: usize = 256;

/// The default limit on the bytes of per-walker records an ensemble keeps.
pub const DEFAULT_RECORD_LIMIT: u64 = 1 << 30;

/// Where the walkers start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// All at distance `r0` and orientation `theta0` ([`ParticleState::from_polar`]).
    Point {
        /// Centre distance.
        r0: f64,
        /// Orientation from R-hat (radians).
        theta0: f64,
    },
    /// Uniform in the shell `r_min <= R <= r_max` in the measure `R^2 sin(Theta) dR dTheta`
    /// (uniform in volume and in the direction of d-hat), drawn from each walker's stream.
    Shell {
        /// Inner radius.
        r_min: f64,
        /// Outer radius.
        r_max: f64,
    },
}

impl Start {
    fn draw(&self, rng: &mut ChaCha8Rng) -> Result<ParticleState, BrownianError> {
        match *self {
            Self::Point { r0, theta0 } => ParticleState::from_polar(r0, theta0),
            Self::Shell { r_min, r_max } => {
                let (a, b) = (r_min.powi(3), r_max.powi(3));
                let r = (a + (b - a) * rng.random::<f64>()).cbrt();
                let cos_t: f64 = 2.0 * rng.random::<f64>() - 1.0;
                ParticleState::from_polar(r, cos_t.clamp(-1.0, 1.0).acos())
            }
        }
    }

    /// The radii the start spans.
    fn radii(&self) -> (f64, f64) {
        match *self {
            Self::Point { r0, .. } => (r0, r0),
            Self::Shell { r_min, r_max } => (r_min, r_max),
        }
    }
}

/// The bins of the occupancy histogram: `r_bins` equal bins of R over `[r_lo, r_hi)` and
/// `theta_bins` equal bins of Theta over `[0, pi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistogramSpec {
    r_lo: f64,
    r_hi: f64,
    r_bins: usize,
    theta_bins: usize,
}

/// The most bins a histogram takes.
pub const MAX_BINS: usize = 1 << 20;

impl HistogramSpec {
    /// `0 <= r_lo < r_hi` finite, and `1 <= r_bins * theta_bins <= `[`MAX_BINS`].
    pub fn new(
        r_lo: f64,
        r_hi: f64,
        r_bins: usize,
        theta_bins: usize,
    ) -> Result<Self, BrownianError> {
        let r_lo = crate::error::non_negative("r_lo", r_lo)?;
        if !(r_hi.is_finite() && r_hi > r_lo) {
            return Err(BrownianError::InvalidParameter {
                name: "r_hi",
                value: r_hi,
                reason: "must be finite and > r_lo",
            });
        }
        for (name, n) in [("r_bins", r_bins), ("theta_bins", theta_bins)] {
            if n == 0 {
                return Err(BrownianError::InvalidCount {
                    name,
                    value: 0,
                    reason: "must be at least 1",
                });
            }
        }
        let total = r_bins.saturating_mul(theta_bins);
        if total > MAX_BINS {
            return Err(BrownianError::InvalidCount {
                name: "r_bins * theta_bins",
                value: total as u64,
                reason: "must be at most 2^20",
            });
        }
        Ok(Self {
            r_lo,
            r_hi,
            r_bins,
            theta_bins,
        })
    }

    /// Bins along R.
    pub fn r_bins(&self) -> usize {
        self.r_bins
    }

    /// Bins along Theta.
    pub fn theta_bins(&self) -> usize {
        self.theta_bins
    }

    /// The edges of R bin `i`.
    pub fn r_edges(&self, i: usize) -> (f64, f64) {
        let h = (self.r_hi - self.r_lo) / self.r_bins as f64;
        (self.r_lo + h * i as f64, self.r_lo + h * (i + 1) as f64)
    }

    /// The edges of Theta bin `j`.
    pub fn theta_edges(&self, j: usize) -> (f64, f64) {
        let h = PI / self.theta_bins as f64;
        (h * j as f64, h * (j + 1) as f64)
    }

    /// The flat index `i * theta_bins + j` of the bin holding `(r, theta)`, if R is in range.
    fn bin(&self, r: f64, theta: f64) -> Option<usize> {
        if !(r >= self.r_lo && r < self.r_hi) {
            return None;
        }
        let i = ((r - self.r_lo) / (self.r_hi - self.r_lo) * self.r_bins as f64) as usize;
        let j = (theta / PI * self.theta_bins as f64) as usize;
        Some(i.min(self.r_bins - 1) * self.theta_bins + j.min(self.theta_bins - 1))
    }
}

/// The settings of an ensemble: every shard of one ensemble has the same.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnsembleOptions {
    walkers: u64,
    seed: u64,
    steps: u64,
    sample_every: u64,
    start: Start,
    histogram: Option<HistogramSpec>,
    record_limit: u64,
}

impl EnsembleOptions {
    /// `walkers >= 1` walkers from `start`, `steps >= 1` steps each (the time limit is
    /// `steps * dt`), MSD and axis samples every `sample_every` steps (`1 <= sample_every <=
    /// steps`), streams from `seed`.
    pub fn new(
        walkers: u64,
        seed: u64,
        steps: u64,
        sample_every: u64,
        start: Start,
    ) -> Result<Self, BrownianError> {
        let count = |name, value: u64, ok: bool, reason| {
            if ok {
                Ok(())
            } else {
                Err(BrownianError::InvalidCount {
                    name,
                    value,
                    reason,
                })
            }
        };
        count("walkers", walkers, walkers >= 1, "must be at least 1")?;
        count("steps", steps, steps >= 1, "must be at least 1")?;
        count(
            "sample_every",
            sample_every,
            sample_every >= 1 && sample_every <= steps,
            "must lie in 1..=steps",
        )?;
        match start {
            Start::Point { r0, theta0 } => {
                ParticleState::from_polar(r0, theta0)?;
            }
            Start::Shell { r_min, r_max } => {
                crate::error::positive("r_min", r_min)?;
                if !(r_max.is_finite() && r_max >= r_min) {
                    return Err(BrownianError::InvalidParameter {
                        name: "r_max",
                        value: r_max,
                        reason: "must be finite and >= r_min",
                    });
                }
            }
        }
        Ok(Self {
            walkers,
            seed,
            steps,
            sample_every,
            start,
            histogram: None,
            record_limit: DEFAULT_RECORD_LIMIT,
        })
    }

    /// With an occupancy histogram.
    pub fn with_histogram(self, histogram: HistogramSpec) -> Self {
        Self {
            histogram: Some(histogram),
            ..self
        }
    }

    /// With another limit on the bytes of records kept (default [`DEFAULT_RECORD_LIMIT`]).
    pub fn with_record_limit(self, bytes: u64) -> Self {
        Self {
            record_limit: bytes,
            ..self
        }
    }

    /// The number of walkers.
    pub fn walkers(&self) -> u64 {
        self.walkers
    }

    /// The steps per walker.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Samples per walker at most (`steps / sample_every`).
    pub fn samples(&self) -> u64 {
        self.steps / self.sample_every
    }

    /// The steps of the whole ensemble, `walkers * steps` (saturating): the work a caller checks
    /// against its time limit (each step is one drift call with Euler, two with Heun).
    pub fn total_steps(&self) -> u64 {
        self.walkers.saturating_mul(self.steps)
    }

    /// The bytes the records of `n` walkers take at most.
    pub fn record_bytes(&self, n: u64) -> u64 {
        let per_walker = self.samples().saturating_mul(16).saturating_add(64);
        n.saturating_mul(per_walker)
    }
}

/// Which walkers a run takes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum WalkerSet {
    /// All of them, `0..walkers`.
    All,
    /// Shard `k` (1-based) of `n`: the contiguous block `floor((k-1) W / n) .. floor(k W / n)` of the
    /// `W` walkers.
    Shard {
        /// Which shard, `1..=n`.
        k: u64,
        /// How many shards.
        n: u64,
    },
}

impl WalkerSet {
    /// `K/N` with `1 <= K <= N`.
    pub fn parse(text: &str) -> Result<Self, BrownianError> {
        let bad = || BrownianError::BadShard {
            text: text.to_string(),
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let k: u64 = k.trim().parse().map_err(|_| bad())?;
        let n: u64 = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Self::Shard { k, n })
    }

    /// The walker indices of this set among `walkers`.
    pub fn range(&self, walkers: u64) -> std::ops::Range<u64> {
        match *self {
            Self::All => 0..walkers,
            Self::Shard { k, n } => {
                let at = |j: u64| (j as u128 * walkers as u128 / n as u128) as u64;
                at(k - 1)..at(k)
            }
        }
    }
}

/// What one walker did.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkerRecord {
    /// Its index.
    pub index: u64,
    /// The step at which it reached `R_out` (its first-passage time is `exit_step * dt`), if it did.
    pub exit_step: Option<u64>,
    /// `|x(t_k) - x(0)|^2` at the sample times it was alive for, `k = 1, 2, ...`.
    pub sq_displacement: Vec<f64>,
    /// `d(t_k) . d(0)` at the same times.
    pub axis_correlation: Vec<f64>,
}

/// The walkers of one run (a shard or the whole ensemble), in index order, with their settings.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsembleRun {
    options: EnsembleOptions,
    dt: f64,
    records: Vec<WalkerRecord>,
    occupancy: Vec<u64>,
}

impl EnsembleRun {
    /// Run the walkers of `set` with `integrator`. The start must lie in the integrator's domain
    /// (`R >= 1` with a contact wall, `R < R_out`); the records must fit the options' limit.
    pub fn run<D: Drift>(
        integrator: &Integrator<D>,
        options: &EnsembleOptions,
        set: &WalkerSet,
    ) -> Result<Self, BrownianError> {
        let (lo, hi) = options.start.radii();
        let domain = integrator.domain();
        if domain.contact() && lo < 1.0 {
            return Err(BrownianError::InvalidParameter {
                name: "r0",
                value: lo,
                reason: "must be >= 1 (contact with the source)",
            });
        }
        if let Some(r_out) = domain.r_out() {
            if hi >= r_out {
                return Err(BrownianError::InvalidParameter {
                    name: "r0",
                    value: hi,
                    reason: "must be < r_out",
                });
            }
        }
        if let Some(r_wall) = domain.r_wall() {
            if hi > r_wall {
                return Err(BrownianError::InvalidParameter {
                    name: "r0",
                    value: hi,
                    reason: "must be <= the reflecting outer radius",
                });
            }
        }
        let range = set.range(options.walkers);
        let bytes = options.record_bytes(range.end - range.start);
        if bytes > options.record_limit {
            return Err(BrownianError::TooLarge {
                bytes,
                limit: options.record_limit,
            });
        }
        let bins = options.histogram.map_or(0, |h| h.r_bins * h.theta_bins);
        let indices: Vec<u64> = range.collect();
        let blocks: Vec<(Vec<WalkerRecord>, Vec<u64>)> = indices
            .par_chunks(BLOCK)
            .map(|block| {
                let mut counts = vec![0u64; bins];
                let records = block
                    .iter()
                    .map(|&i| walk(integrator, options, i, &mut counts))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok((records, counts))
            })
            .collect::<Result<_, BrownianError>>()?;
        let mut records = Vec::with_capacity(indices.len());
        let mut occupancy = vec![0u64; bins];
        for (block, counts) in blocks {
            records.extend(block);
            for (o, c) in occupancy.iter_mut().zip(counts) {
                *o += c;
            }
        }
        Ok(Self {
            options: *options,
            dt: integrator.dt(),
            records,
            occupancy,
        })
    }

    /// Join runs of one ensemble (the same options and time step; no walker twice) into one, in
    /// walker index order, the occupancy counts summed.
    pub fn merge(runs: Vec<Self>) -> Result<Self, BrownianError> {
        let mut runs = runs.into_iter();
        let Some(first) = runs.next() else {
            return Err(BrownianError::ShardMismatch {
                walker: 0,
                reason: "no shard to merge",
            });
        };
        let mut merged = first;
        for run in runs {
            if run.options != merged.options || run.dt.to_bits() != merged.dt.to_bits() {
                return Err(BrownianError::ShardMismatch {
                    walker: run.records.first().map_or(0, |r| r.index),
                    reason: "another ensemble's settings",
                });
            }
            merged.records.extend(run.records);
            for (o, c) in merged.occupancy.iter_mut().zip(run.occupancy) {
                *o += c;
            }
        }
        merged.records.sort_by_key(|r| r.index);
        if let Some(w) = merged.records.windows(2).find(|w| w[0].index == w[1].index) {
            return Err(BrownianError::ShardMismatch {
                walker: w[0].index,
                reason: "a walker in two shards",
            });
        }
        Ok(merged)
    }

    /// The per-walker records, in index order.
    pub fn records(&self) -> &[WalkerRecord] {
        &self.records
    }

    /// The occupancy counts, flat (`i * theta_bins + j`), empty without a histogram.
    pub fn occupancy(&self) -> &[u64] {
        &self.occupancy
    }

    /// The settings.
    pub fn options(&self) -> &EnsembleOptions {
        &self.options
    }

    /// The time step.
    pub fn dt(&self) -> f64 {
        self.dt
    }
}

/// A mean with its standard error over `count` values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanEstimate {
    /// The sample mean.
    pub mean: f64,
    /// `s / sqrt(count)` (0 for fewer than two values).
    pub stderr: f64,
    /// How many values.
    pub count: u64,
}

impl MeanEstimate {
    /// The mean and standard error of `values` (two passes, in order); `None` when empty.
    pub fn of(values: impl Iterator<Item = f64> + Clone) -> Option<Self> {
        let (n, sum) = values.clone().fold((0u64, 0.0), |(n, s), v| (n + 1, s + v));
        if n == 0 {
            return None;
        }
        let mean = sum / n as f64;
        let ss = values.fold(0.0, |s, v| s + (v - mean) * (v - mean));
        let stderr = if n > 1 {
            (ss / (n - 1) as f64 / n as f64).sqrt()
        } else {
            0.0
        };
        Some(Self {
            mean,
            stderr,
            count: n,
        })
    }
}

/// A statistic at one sample time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeSample {
    /// The time `t_k`.
    pub t: f64,
    /// The estimate over the walkers alive at `t_k`.
    pub value: MeanEstimate,
}

/// The statistics of a whole ensemble.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsembleStats {
    /// The number of walkers.
    pub walkers: u64,
    /// How many reached `R_out` by the time limit.
    pub escaped: u64,
    /// The time limit `steps * dt`.
    pub t_max: f64,
    /// The mean first-passage time over the walkers that escaped (censored when
    /// `escaped < walkers`).
    pub mfpt: Option<MeanEstimate>,
    /// The escaped fraction with its binomial standard error `sqrt(p (1 - p) / walkers)`.
    pub escape_probability: MeanEstimate,
    /// `(t_k, S(t_k))`, `k = 0, 1, ...`: the fraction not yet escaped.
    pub survival: Vec<(f64, f64)>,
    /// `<|x(t_k) - x(0)|^2>`, `k = 1, 2, ...`.
    pub msd: Vec<TimeSample>,
    /// `<d(t_k) . d(0)>`, `k = 1, 2, ...`.
    pub axis_correlation: Vec<TimeSample>,
    /// The occupancy counts (flat, `i * theta_bins + j`) and their bins.
    pub occupancy: Option<(HistogramSpec, Vec<u64>)>,
}

impl EnsembleStats {
    /// The statistics of a run holding every walker `0..walkers` once
    /// ([`BrownianError::ShardMismatch`] names the first one missing).
    pub fn new(run: &EnsembleRun) -> Result<Self, BrownianError> {
        let o = &run.options;
        for (i, r) in run.records.iter().enumerate() {
            if r.index != i as u64 {
                return Err(BrownianError::ShardMismatch {
                    walker: i as u64,
                    reason: "a walker missing",
                });
            }
        }
        if run.records.len() as u64 != o.walkers {
            return Err(BrownianError::ShardMismatch {
                walker: run.records.len() as u64,
                reason: "a walker missing",
            });
        }
        let dt = run.dt;
        let n = o.walkers;
        let exits = || run.records.iter().filter_map(|r| r.exit_step);
        let escaped = exits().count() as u64;
        let mfpt = MeanEstimate::of(exits().map(|s| s as f64 * dt));
        let p = escaped as f64 / n as f64;
        let escape_probability = MeanEstimate {
            mean: p,
            stderr: (p * (1.0 - p) / n as f64).sqrt(),
            count: n,
        };
        let samples = o.samples();
        let mut survival = Vec::with_capacity(samples as usize + 1);
        let mut msd = Vec::with_capacity(samples as usize);
        let mut axis = Vec::with_capacity(samples as usize);
        survival.push((0.0, 1.0));
        for k in 1..=samples {
            let step = k * o.sample_every;
            let t = step as f64 * dt;
            let alive = run
                .records
                .iter()
                .filter(|r| r.exit_step.is_none_or(|e| e > step))
                .count();
            survival.push((t, alive as f64 / n as f64));
            let at = |f: fn(&WalkerRecord) -> &Vec<f64>| {
                let values = run
                    .records
                    .iter()
                    .filter_map(move |r| f(r).get(k as usize - 1).copied());
                MeanEstimate::of(values).map(|value| TimeSample { t, value })
            };
            msd.extend(at(|r| &r.sq_displacement));
            axis.extend(at(|r| &r.axis_correlation));
        }
        Ok(Self {
            walkers: n,
            escaped,
            t_max: o.steps as f64 * dt,
            mfpt,
            escape_probability,
            survival,
            msd,
            axis_correlation: axis,
            occupancy: o.histogram.map(|h| (h, run.occupancy.clone())),
        })
    }
}

/// Walker `index`'s path: its stream, its start, its steps.
fn walk<D: Drift>(
    integrator: &Integrator<D>,
    options: &EnsembleOptions,
    index: u64,
    counts: &mut [u64],
) -> Result<WalkerRecord, BrownianError> {
    let mut rng = walker_rng(options.seed, index);
    let mut state = options.start.draw(&mut rng)?;
    let (x0, d0) = (state.x, state.d);
    let samples = options.samples() as usize;
    let mut record = WalkerRecord {
        index,
        exit_step: None,
        sq_displacement: Vec::with_capacity(samples),
        axis_correlation: Vec::with_capacity(samples),
    };
    for n in 1..=options.steps {
        if integrator.step(&mut state, &mut rng)? == StepOutcome::Absorbed {
            record.exit_step = Some(n);
            break;
        }
        if let Some(h) = &options.histogram {
            if let Some(b) = h.bin(state.r(), state.theta()) {
                counts[b] += 1;
            }
        }
        if n % options.sample_every == 0 {
            let dx = sub(state.x, x0);
            record.sq_displacement.push(dot(dx, dx));
            record.axis_correlation.push(dot(state.d, d0));
        }
    }
    Ok(record)
}

/// The random stream of walker `index`: ChaCha8 keyed by `seed`, stream `index`.
pub fn walker_rng(seed: u64, index: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    rng
}
