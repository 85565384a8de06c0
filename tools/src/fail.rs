//! How a subcommand fails, and what the program then says and exits with: the one place where
//! a failure becomes a line on stderr and an exit code.

use std::fmt::Display;
use std::process::ExitCode;

/// Why a subcommand did not succeed.
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// Bad input (arguments, files, their contents): said as `hopswarm: MESSAGE`, exit 2.
    #[error("{0}")]
    Input(String),
    /// A runtime failure: said as `hopswarm: ERROR` with its causes, exit 1.
    #[error("{0:#}")]
    Runtime(anyhow::Error),
    /// The subcommand ran and its answer is a failure (a re-simulation differs from the
    /// recording): said as `hopswarm: MESSAGE`, exit 1.
    #[error("{0}")]
    Differs(String),
    /// The run of subcommand `command` failed: said as `hopswarm COMMAND: ERROR` with its
    /// causes, exit 1.
    #[error("{command}: {error:#}")]
    Run { command: &'static str, error: anyhow::Error },
    /// Stdout is closed (`| head`): nothing said, exit 0.
    #[error("stdout is closed")]
    Quiet,
}

impl Failure {
    /// Bad input said as `msg`.
    pub fn input(msg: impl Display) -> Failure {
        Failure::Input(msg.to_string())
    }

    /// A runtime failure said as `msg`.
    pub fn runtime_msg(msg: impl Display) -> Failure {
        Failure::Runtime(anyhow::anyhow!("{msg}"))
    }

    /// A runtime failure; a [`Failure`] carried in an [`anyhow::Error`] (e.g. [`Failure::Quiet`]
    /// from [`crate::common::out`] inside a subcommand) is that failure again.
    pub fn runtime(e: impl Into<anyhow::Error>) -> Failure {
        let e: anyhow::Error = e.into();
        match e.downcast::<Failure>() {
            Ok(f) => f,
            Err(e) => Failure::Runtime(e),
        }
    }

    /// Say the failure's line on stderr (none for [`Failure::Quiet`]) and give its exit code.
    pub fn report(&self) -> ExitCode {
        match self {
            Failure::Quiet => return ExitCode::SUCCESS,
            Failure::Run { command, error } => eprintln!("hopswarm {command}: {error:#}"),
            Failure::Input(_) | Failure::Runtime(_) | Failure::Differs(_) => hopswarm_ros::console::say(self),
        }
        ExitCode::from(match self {
            Failure::Input(_) => 2,
            _ => 1,
        })
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Failure {
        Failure::runtime(e)
    }
}

/// A `Result` whose error is bad input.
pub trait OrInput<T> {
    /// The error as [`Failure::Input`], said with its causes (`{:#}`, as anyhow chains show).
    fn or_input(self) -> Result<T, Failure>;
}

impl<T, E: Display> OrInput<T> for Result<T, E> {
    fn or_input(self) -> Result<T, Failure> {
        self.map_err(|e| Failure::Input(format!("{e:#}")))
    }
}
