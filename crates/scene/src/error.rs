//! Typed errors of scene parsing, evaluation and output.

use thiserror::Error;

/// Everything that can go wrong with a scene.
#[derive(Debug, Error)]
pub enum SceneError {
    /// TOML syntax, a missing or unknown key, or a wrong type (the message carries the line and column).
    #[error("scene file: {message}")]
    Toml {
        /// The parser's message, with its line, column and a snippet.
        message: String,
    },
    /// A value out of range.
    #[error("scene file, line {line}: `{key}` {reason}")]
    Invalid {
        /// Dotted key, e.g. `particle.chi`.
        key: String,
        /// 1-based line of the value.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// The scene asks for no output.
    #[error("scene file: nothing requested (set outputs.velocities = true or add an [outputs.grid] with concentration or flow)")]
    NothingRequested,
    /// The analytic series failed.
    #[error("series: {0}")]
    Series(#[from] janus_series::SeriesError),
    /// The Laplace BEM or the Janus layer failed.
    #[error("particle BEM: {0}")]
    Particle(#[from] janus_particle::ParticleError),
    /// The Stokes BEM failed.
    #[error("Stokes BEM: {0}")]
    Bem(#[from] janus_bem::BemError),
    /// Plotting failed.
    #[error("plot: {0}")]
    Plot(#[from] janus_plot::PlotError),
}
