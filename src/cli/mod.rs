//! Command line: one file per subcommand. Errors that are the user's to fix
//! (a bad scenario, a missing network, SUMO not installed) are [`densemerge::bad_input::BadInput`]
//! and exit with code 2.

mod batch;
mod check;
#[cfg(test)]
mod doc_commands;
mod net;
mod plot_episode;
mod report;
mod run;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub use densemerge::bad_input::bad_input;
use densemerge::outputs;

/// A simulator error as a CLI error: bad input (exit 2) when the installation
/// or the scenario's files are the cause, a failure (exit 1) otherwise.
pub fn sim_error(e: densemerge::simulator::SimError) -> anyhow::Error {
    densemerge::bad_input::sim_error(e)
}

/// A simulator error while running `scenario`, as [`densemerge::bad_input::sim_error_in`].
pub fn sim_error_in(scenario: &std::path::Path) -> impl Fn(densemerge::simulator::SimError) -> anyhow::Error + '_ {
    move |e| densemerge::bad_input::sim_error_in(scenario, e)
}

/// The exit code for an error returned by [`run`].
pub fn exit_code_of(e: &anyhow::Error) -> ExitCode {
    if densemerge::bad_input::is_bad_input(e) {
        ExitCode::from(2)
    } else {
        ExitCode::from(1)
    }
}

/// Merge an autonomous car into dense traffic by game-tree decision making,
/// co-simulated with Eclipse SUMO (libsumo, in-process, headless).
///
/// A scenario file (TOML, see scenarios/ and docs/reference.md) fixes the network, the
/// traffic density, the policy and every model parameter. Results are CSV rows,
/// one per episode.
#[derive(Debug, Parser)]
#[command(name = "densemerge", version, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Run(run::RunArgs),
    Check(check::CheckArgs),
    Batch(batch::BatchArgs),
    Report(report::ReportArgs),
    Net(net::NetArgs),
    PlotEpisode(plot_episode::PlotEpisodeArgs),
    /// Internal: a batch worker process (reads jobs on stdin).
    #[command(hide = true)]
    Worker {
        /// Keep the wall_* columns.
        #[arg(long)]
        timings: bool,
    },
}

/// Parses the process arguments and runs the subcommand.
pub fn run() -> anyhow::Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(a) => run::run(a),
        Command::Check(a) => check::run(a),
        Command::Batch(a) => batch::run(a),
        Command::Report(a) => report::run(a),
        Command::Net(a) => net::run(a),
        Command::PlotEpisode(a) => plot_episode::run(a),
        Command::Worker { timings } => {
            densemerge::batch::worker::serve(timings)?;
            Ok(ExitCode::SUCCESS)
        }
    }
}
