//! `hopswarm`: command-line tools around the simulation.
//!
//! - `hopswarm scenario check FILE` validates a scenario;
//! - `hopswarm scenario resolve FILE [--landers N] [--steps K] [--seed S] [-o OUT]` writes the
//!   canonical scenario with the overrides applied (what the launcher hands to every process);
//! - `hopswarm scenario renamed` lists the scenario keys renamed since recordings were first made;
//! - `hopswarm sim FILE` runs the in-process twin and prints the final metrics;
//! - `hopswarm info RUN.mcap` says what a recording holds, like `ros2 bag info`;
//! - `hopswarm resim RUN.mcap` re-runs the recorded scenario in-process and compares bit for bit;
//! - `hopswarm plot RUN.mcap --kind positions|coverage|lander|gravity|impact --out FILE.png`
//!   draws it;
//! - `hopswarm replay RUN.mcap [--rate R] [--loop] [--topics ...] [--from T] [--to T]`
//!   republishes a recording on ROS 2 with its /clock;
//! - `hopswarm topic list | info TOPIC | echo TOPIC | hz TOPIC [--domain D]` looks at a running
//!   swarm's topics like `ros2 topic` (YAML for echo, `--once`, `--field`);
//! - `hopswarm report RUN_DIR` writes an HTML page of a run (the launcher does it after each run).
//!
//! - `hopswarm keys init DIR [--landers N]` and `hopswarm keys enrol DIR --lander K` (or
//!   `--world`, `--mothership`, `--landers A-B`, `--observer NAME`) make a DDS Security keystore
//!   for secure runs (`swarm.sh --keystore DIR`);
//!
//! - `hopswarm evolve [--out DIR]` runs the paper's design search (NSGA-II, Sec. 7) and
//!   `hopswarm score DESIGN.toml...` scores designs against the human one on the same seeds;
//!   with `--workers ros` their evaluations run on `hopswarm worker` processes on the ROS domain;
//! - `hopswarm crater --mass KG --speed M_S --impactor-density --target-density --gravity
//!   [--material NAME]` prints an impact's crater diameter and regime;
//! - `hopswarm nsga2 --problem zdt1|zdt2|zdt3|dtlz2` runs NSGA-II alone on a test problem;
//! - `hopswarm gravity --shape FILE.obj --units km|m --density D [--fast] [--points FILE.csv]`
//!   evaluates the exact polyhedron field (or the cached fast field) at points.
//!
//! Exit codes: 0 success, 1 runtime failure, 2 bad input (a one-line message on stderr).
//!
//! Each subcommand is one module's `command` (`evolve::score_command` for `score`): [`cli`]
//! holds their flags, and [`fail::Failure`] is how any of them fails, said and turned into the
//! exit code in `main` only.

mod checkpoint;
mod cli;
mod common;
mod contact;
mod crater;
mod evolve;
mod fail;
mod gravity;
mod info;
mod keys;
mod netfaults;
mod nsga2;
mod plot;
mod plot_evolve;
mod plot_impact;
mod plot_lander;
mod replay;
mod report;
mod resim;
mod resim_lander;
mod scenario_cmd;
mod seismic;
mod sim;
mod topic;
mod workers;

use clap::Parser as _;
use cli::{Cli, Command};
use fail::Failure;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = hopswarm_ros::console::init(None).map_err(Failure::runtime).and_then(|()| run(cli.command));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => failure.report(),
    }
}

/// Run one subcommand.
fn run(command: Command) -> Result<(), Failure> {
    match command {
        Command::Scenario(cmd) => scenario_cmd::command(cmd),
        Command::Keys(cmd) => keys::command(cmd),
        Command::Gravity(a) => gravity::command(a),
        Command::Info(a) => info::command(a),
        Command::Plot(a) => plot::command(a),
        Command::Replay(a) => replay::command(a),
        Command::Report(a) => report::command(a),
        Command::Resim(a) => resim::command(a),
        Command::Crater(a) => crater::command(a),
        Command::Contact(a) => contact::command(a),
        Command::Seismic(a) => seismic::command(a),
        Command::Nsga2(a) => nsga2::command(a),
        Command::Evolve(a) => evolve::command(a),
        Command::Score(a) => evolve::score_command(a),
        Command::Worker(a) => workers::command(a),
        Command::Netfaults(a) => netfaults::command(a),
        Command::Topic(cmd) => topic::command(cmd),
        Command::Sim(a) => sim::command(a),
    }
}
