//! `janus`: the command line of the Janus validation suite.
//!
//! Conventions (the public contract): particle radius a = 1, lengths in a; velocities in units of U0
//! (U0 may be negative), Omega in U0 / a; concentration in C0 = a Q_e / D; alpha is the paper's
//! alpha-tilde; angles in radians; R-hat points from the singularity to the particle centre;
//! d-hat = cos(Theta) R-hat + sin(Theta) phi-hat; Omega_z is about z-hat = R-hat x phi-hat.
//!
//! Only this crate prints; the libraries return typed errors.

/// `print!` that ends the process quietly when standard output is closed (`janus ... | head`): status
/// 141, as a SIGPIPE would (the default signal disposition needs `unsafe`, which the workspace forbids).
macro_rules! out {
    ($($t:tt)*) => {
        $crate::emit(format_args!($($t)*))
    };
}

/// `println!` with the closed-pipe handling of [`out!`].
macro_rules! outln {
    () => {
        $crate::emit(format_args!("\n"))
    };
    ($($t:tt)*) => {
        $crate::emit(format_args!("{}\n", format_args!($($t)*)))
    };
}

mod args;
mod commands;
mod output;
mod table;

/// Write to standard output; on a closed pipe exit with status 141 without a message, on any other
/// write error report it and exit with status 2.
fn emit(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(141);
        }
        eprintln!("error: writing to standard output: {e}");
        std::process::exit(2);
    }
}

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Validation suite for phoretic Janus particles near a point source or sink.
#[derive(Debug, Parser)]
#[command(name = "janus", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The analytic Legendre-series solution (paper Eq. 7, SI A5-B23).
    #[command(subcommand)]
    Series(commands::series::SeriesCommand),
    /// Triangulated surfaces: generation, STL input/output, validation.
    #[command(subcommand)]
    Mesh(commands::mesh::MeshCommand),
    /// Boundary-element solvers: concentration (Laplace) and velocities/flow (Stokes).
    #[command(subcommand)]
    Bem(commands::bem::BemCommand),
    /// Trajectories, fixed points, phase portraits and state diagrams (paper Eq. 1, Figs. 3-6).
    #[command(subcommand)]
    Dynamics(commands::dynamics::DynamicsCommand),
    /// Studies: truncation accuracy, hard cases (CSV, markdown and PNG into a folder).
    #[command(subcommand)]
    Study(commands::study::StudyCommand),
    /// Flow and concentration fields around the particle from a scene file (CSV, VTK, PNG).
    Field(commands::field::FieldArgs),
    /// The default validation run: closed forms against the independent quadrature reference.
    Validate(commands::validate::ValidateArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Series(cmd) => commands::series::run(cmd),
        Command::Mesh(cmd) => commands::mesh::run(cmd),
        Command::Bem(cmd) => commands::bem::run(cmd),
        Command::Dynamics(cmd) => commands::dynamics::run(cmd),
        Command::Study(cmd) => commands::study::run(cmd),
        Command::Validate(args) => commands::validate::run(args),
        Command::Field(args) => commands::field::run(args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}
