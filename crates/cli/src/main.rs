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
mod shard;
mod table;

/// Write to standard output; on a closed pipe exit with status 141 without a message, on any other
/// write error report it and exit with status 2.
fn emit(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            output::exit(141);
        }
        eprintln!("error: writing to standard output: {e}");
        output::exit(2);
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
    /// A noisy particle next to the source: Langevin trajectories and ensembles.
    #[command(subcommand)]
    Brownian(commands::brownian::BrownianCommand),
    /// Studies: truncation accuracy, hard cases (CSV, markdown and PNG into a folder).
    #[command(subcommand)]
    Study(commands::study::StudyCommand),
    /// Flow and concentration fields around the particle from a scene file (CSV, VTK, PNG).
    Field(commands::field::FieldArgs),
    /// The default validation run: closed forms against the independent quadrature reference.
    Validate(commands::validate::ValidateArgs),
    /// Join the folders of a sharded run (`--shard K/N`, every K once) into the unsharded outputs.
    Merge(commands::merge::MergeArgs),
}

fn main() -> ExitCode {
    if let Err(e) = output::install_interrupt_cleanup() {
        eprintln!("warning: {e:#}: an interrupted run may leave a temporary output file behind");
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Series(cmd) => commands::series::run(cmd),
        Command::Mesh(cmd) => commands::mesh::run(cmd),
        Command::Bem(cmd) => commands::bem::run(cmd),
        Command::Dynamics(cmd) => commands::dynamics::run(cmd),
        Command::Brownian(cmd) => commands::brownian::run(cmd),
        Command::Study(cmd) => commands::study::run(cmd),
        Command::Validate(args) => commands::validate::run(args),
        Command::Field(args) => commands::field::run(args),
        Command::Merge(args) => commands::merge::run(args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            // Numbers of more than 20 digits (the libraries print 1e308 with `{}`) in exponent form.
            let message = janus_core::message::compact_long_numbers(&chain_message(&err));
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

/// The error and its causes joined by `": "`, as `{err:#}` prints them, except that a cause whose text
/// already ends the message so far (an error that prints its source in its own text and also returns
/// it as `source()`) is not repeated.
fn chain_message(err: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in err.chain() {
        let text = cause.to_string();
        if !out.is_empty() && out.ends_with(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An error that prints its source and returns it as `source()` is printed once; a context line and
    /// a plain chain keep every link.
    #[test]
    fn error_chains_print_each_cause_once() {
        #[derive(Debug, thiserror::Error)]
        #[error("inner failure 1e-3")]
        struct Inner;
        #[derive(Debug, thiserror::Error)]
        #[error("gradient recovery: {source}")]
        struct Outer {
            #[source]
            source: Inner,
        }
        #[derive(Debug, thiserror::Error)]
        #[error("plain")]
        struct Plain {
            #[source]
            source: Inner,
        }
        let e = anyhow::Error::new(Outer { source: Inner }).context("in scene s.toml");
        assert_eq!(
            chain_message(&e),
            "in scene s.toml: gradient recovery: inner failure 1e-3"
        );
        let e = anyhow::Error::new(Plain { source: Inner });
        assert_eq!(chain_message(&e), "plain: inner failure 1e-3");
    }
    use clap::CommandFactory;

    /// Every subcommand, depth first, with its path.
    fn walk(cmd: &clap::Command, path: String, out: &mut Vec<(String, clap::Command)>) {
        for sub in cmd.get_subcommands() {
            let p = format!("{path} {}", sub.get_name());
            out.push((p.clone(), sub.clone()));
            walk(sub, p, out);
        }
    }

    #[test]
    fn a_physical_parameter_has_one_help_and_one_parser_everywhere() {
        use args::help;
        let mut cmds = Vec::new();
        walk(&Cli::command(), "janus".into(), &mut cmds);
        let shared = [
            ("chi", help::CHI),
            ("beta", help::BETA),
            ("alpha", help::ALPHA),
            ("u0", help::U0),
            ("r", help::R),
            ("theta", help::THETA),
        ];
        let mut seen = 0;
        for (path, cmd) in &cmds {
            // `study flow-rim --beta` (commands/study.rs, another owner this round) still has its own help.
            if path.starts_with("janus study") {
                continue;
            }
            for arg in cmd.get_arguments() {
                let Some(&(_, want)) = shared.iter().find(|(id, _)| arg.get_id() == *id) else {
                    continue;
                };
                // The state diagram's --alpha and --beta are ranges (two values), not one parameter.
                if path.ends_with("dynamics diagram")
                    && matches!(arg.get_id().as_str(), "alpha" | "beta")
                {
                    assert!(
                        arg.is_allow_negative_numbers_set(),
                        "{path} --{}",
                        arg.get_id()
                    );
                    continue;
                }
                let got = arg.get_help().map(ToString::to_string);
                assert_eq!(got.as_deref(), Some(want), "{path} --{}", arg.get_id());
                assert!(
                    arg.is_allow_negative_numbers_set(),
                    "{path} --{}",
                    arg.get_id()
                );
                seen += 1;
            }
        }
        // series velocity (6), dynamics trajectory|fixed-points|portrait (4 each), diagram (chi, u0).
        assert!(seen >= 6 + 3 * 4 + 2, "{seen}");
    }
}
