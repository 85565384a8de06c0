//! The command line: every subcommand, its flags and their help, and the checks that turn a
//! few of them into the values the subcommands use (bad values are [`Failure::Input`]).

use crate::fail::{Failure, OrInput as _};
use crate::{keys, nsga2, topic};
use clap::{Args, Parser, Subcommand};
use hopswarm_scenario::Overrides;
use std::path::PathBuf;

#[derive(Parser)]
#[command(version, about = "hopswarm command-line tools")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Scenario files.
    #[command(subcommand)]
    Scenario(ScenarioCmd),
    /// DDS Security keystore: enrol the swarm's nodes for secure runs.
    #[command(subcommand)]
    Keys(KeysCmd),
    /// The exact polyhedron gravity of a shape at points read as CSV (`x_m,y_m,z_m`).
    Gravity(GravityArgs),
    /// What a recording holds: duration, steps, topics with types and counts, scenario and seed.
    Info(InfoArgs),
    /// Pictures (PNG): `positions` (Figs 15, 17), `coverage` (Fig 16), `lander` (a rigid-body
    /// lander's trajectory, Euler angles, rates and wheel speeds, Figs 7-10) and `gravity` (the
    /// shape's |g| in its equatorial plane, Fig 2) and `impact` (crater, ejecta, their fate and
    /// the landers' IMU as the seismic wave passes) of recordings; `evolution` (Figs 18-19) of
    /// `hopswarm evolve`'s generations.csv, `pareto` of its pareto.csv (the final fronts), and
    /// `designs` (coverage and minimum degree against the fraction killed).
    Plot(PlotArgs),
    /// Republish a recording on ROS 2 with its /clock, types and QoS (like `ros2 bag play
    /// --clock`), paced in sim time.
    Replay(ReplayArgs),
    /// Write RUN_DIR/report.html (metrics table, pictures, scenario) for a run folder.
    Report(ReportArgs),
    /// Re-run a recording's scenario in-process and compare with the recording bit for bit.
    Resim(ResimArgs),
    /// The crater of an impact (Housen & Holsapple 2011 point-source scaling, the smaller of
    /// the gravity- and strength-regime radii) and its ejecta speeds.
    Crater(CraterArgs),
    /// Drop tests of the contact law: the normal restitution of a lander landing flat on four
    /// spikes and on one, from 0.01 to 1 m/s, for both `[contact] model`s with the scenario's
    /// parameters (default: the built-in defaults), as a markdown table; `--plot` draws it.
    Contact(ContactArgs),
    /// The seismic efficiency fitted to Hayabusa2's SCI (boulders shaken out to 30 m, disturbed
    /// out to 40 m: Honda et al. 2021) for Q from 1 to 5000, the published efficiencies
    /// `impact.seismic_efficiency` can name instead, and the lofting radius against impact energy
    /// from SCI to DART for each, as markdown tables; `--plot` draws the radii.
    Seismic(SeismicArgs),
    /// NSGA-II alone on a test problem with a known front (pymoo's default real-coded
    /// configuration: SBX eta 15 p 0.9, polynomial mutation eta 20 p 1/n, duplicates eliminated).
    Nsga2(Nsga2Args),
    /// The paper's design search (Sec. 7): NSGA-II over N, D, C_cov, C_com on the in-process
    /// twin; writes per-generation CSVs, the Pareto fronts, the best design as a scenario and
    /// a human-versus-evolved table into --out.
    Evolve(EvolveArgs),
    /// Score designs (the landers, degree and force constants of scenario files) against the
    /// human design on the same seeds, as a markdown table.
    Score(ScoreArgs),
    /// Serve the design search's evaluations to `hopswarm evolve --workers ros` (and `score`)
    /// on any host of the ROS domain, until SIGINT or SIGTERM. Give it the searcher's search
    /// flags (--scenario, --model, --kill-fraction, --kill-step): a searcher refuses a worker of
    /// another experiment or another executable.
    Worker(WorkerArgs),
    /// Apply a scenario's [[faults.network]] to test hosts (launch_scripts/testnet.sh) as the
    /// world's /clock reaches their steps. Run it on the world's host, beside the run.
    Netfaults(NetfaultsArgs),
    /// A running swarm's topics without ROS 2, like `ros2 topic`: list, info, echo (YAML), hz.
    #[command(subcommand)]
    Topic(TopicCmd),
    /// Run a scenario with the in-process twin (same cores as the distributed run).
    Sim(SimArgs),
}

// The flags of each subcommand. These structs carry no doc comment: a subcommand's help is its
// `Command` variant's.

#[derive(Args)]
pub struct GravityArgs {
    /// Wavefront OBJ shape (closed, outward-oriented triangles).
    #[arg(long)]
    pub shape: PathBuf,
    /// Length unit of the OBJ file.
    #[arg(long, value_enum)]
    pub units: Units,
    /// Bulk density, kg/m^3.
    #[arg(long, allow_negative_numbers = true)]
    pub density: f64,
    /// Points CSV with header `x_m,y_m,z_m` (default: stdin).
    #[arg(long)]
    pub points: Option<PathBuf>,
    /// Use the fast field (max 1e-4 relative acceleration error 0-100 m above the surface,
    /// exact elsewhere), loaded from the cache ($HOPSWARM_CACHE_DIR, else
    /// $XDG_CACHE_HOME/hopswarm, else ~/.cache/hopswarm) or built and cached there.
    #[arg(long)]
    pub fast: bool,
}

#[derive(Args)]
pub struct InfoArgs {
    pub file: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args)]
pub struct PlotArgs {
    /// One recording (`positions`), several (`coverage`, one line each), one generations.csv
    /// (`evolution`), one pareto.csv of `hopswarm evolve` (`pareto`: the final fronts, the best
    /// design of the finalists.csv beside it), or one CSV
    /// `objectives,killed_percent,design,coverage,min_degree` (`designs`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[arg(long, value_enum)]
    pub kind: PlotKind,
    /// The lander (`lander`).
    #[arg(long, default_value_t = 0)]
    pub lander: u16,
    /// Steps to show (`positions`), e.g. 0,15,30,60,100,200; default: first, middle, last.
    #[arg(long, value_delimiter = ',')]
    pub at: Vec<u64>,
    #[arg(long)]
    pub out: PathBuf,
    /// Image size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "1200x800")]
    pub size: String,
}

#[derive(Args)]
pub struct ReplayArgs {
    pub file: PathBuf,
    /// Sim seconds per wall second.
    #[arg(long, default_value_t = 1.0)]
    pub rate: f64,
    /// Start again at the end, until Ctrl-C.
    #[arg(long = "loop")]
    pub looped: bool,
    /// Only these topics (comma-separated; /clock is always published).
    #[arg(long, value_delimiter = ',')]
    pub topics: Vec<String>,
    /// Start at this many seconds of sim time after the recording's first message.
    #[arg(long)]
    pub from: Option<f64>,
    /// Stop at this many seconds of sim time after the recording's first message.
    #[arg(long)]
    pub to: Option<f64>,
    /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    pub domain: Option<u16>,
    /// Seconds to wait after creating the publishers, for subscribers to discover them.
    #[arg(long, default_value_t = 1.0)]
    pub delay: f64,
}

#[derive(Args)]
pub struct ReportArgs {
    pub run_dir: PathBuf,
    /// The recording (default: RUN_DIR/run.mcap).
    #[arg(long)]
    pub recording: Option<PathBuf>,
}

#[derive(Args)]
pub struct ResimArgs {
    pub file: PathBuf,
    /// Re-run only this lander's planner on its recorded ticks and compare its actions.
    #[arg(long)]
    pub lander: Option<u16>,
    /// With --lander: take the planner's parameters from this scenario (a what-if) and
    /// report the differences.
    #[arg(long, requires = "lander")]
    pub with: Option<PathBuf>,
}

#[derive(Args)]
pub struct ContactArgs {
    /// Scenario whose `[lander]` and `[contact]` tables to drop (default: the built-in defaults).
    pub scenario: Option<PathBuf>,
    #[command(flatten)]
    pub overrides: OverrideArgs,
    /// Also draw the curves to this PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

#[derive(Args)]
pub struct SeismicArgs {
    /// Energies in the radius table, log-spaced from SCI's to DART's (at least 2).
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u64).range(2..=1000))]
    pub points: u64,
    /// Also draw the radii to this PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

#[derive(Args)]
pub struct CraterArgs {
    /// Impactor mass, kg.
    #[arg(long, allow_negative_numbers = true)]
    pub mass: f64,
    /// Impact speed, m/s.
    #[arg(long, allow_negative_numbers = true)]
    pub speed: f64,
    /// Impactor density, kg/m^3.
    #[arg(long, allow_negative_numbers = true)]
    pub impactor_density: f64,
    /// Target bulk density, kg/m^3.
    #[arg(long, allow_negative_numbers = true)]
    pub target_density: f64,
    /// Local gravity, m/s^2.
    #[arg(long, allow_negative_numbers = true)]
    pub gravity: f64,
    /// Target material of Housen & Holsapple's Table 3 (water, rock, weakly-cemented-basalt,
    /// sand, glass-micro-spheres, sand-fly-ash, perlite-sand).
    #[arg(long, default_value = "sand")]
    pub material: String,
    /// Mean ejecta launch elevation above the horizontal, deg (as `impact.ejecta_angle_deg`).
    #[arg(long, allow_negative_numbers = true, default_value_t = hopswarm_scenario::ImpactSpec::default().ejecta_angle_deg)]
    pub angle: f64,
    /// Half-width of the elevation's uniform scatter, deg (as `impact.ejecta_angle_scatter_deg`).
    #[arg(long, allow_negative_numbers = true, default_value_t = hopswarm_scenario::ImpactSpec::default().ejecta_angle_scatter_deg)]
    pub angle_scatter: f64,
    /// beta counts the ejecta faster than this, m/s: 0 (the default) counts everything that
    /// leaves the crater; the body's escape speed counts what leaves the body for good.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub escape_speed: f64,
}

#[derive(Args)]
pub struct Nsga2Args {
    #[arg(long, value_enum)]
    pub problem: nsga2::TestProblem,
    #[arg(long, default_value_t = 100)]
    pub population: usize,
    #[arg(long, default_value_t = 200)]
    pub generations: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads for the evaluations (default: all cores); results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write the final first front here as CSV (`f1,f2[,f3]`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Args)]
pub struct EvolveArgs {
    #[command(flatten)]
    pub search: SearchArgs,
    #[command(flatten)]
    pub pool: PoolArgs,
    #[arg(long, default_value_t = 50)]
    pub population: usize,
    #[arg(long, default_value_t = 40)]
    pub generations: usize,
    /// Probability that a pair of parents is crossed.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.8)]
    pub crossover: f64,
    /// Probability that a child gets one random bit flipped.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.2)]
    pub mutation: f64,
    #[arg(long, value_enum, default_value = "single-point")]
    pub crossover_kind: CrossoverKind,
    /// Independent runs; run r evaluates on scenario seed SEED + r.
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Held-out seeds (SEED+1000 onwards) on which the best design is compared with the
    /// human one.
    #[arg(long, default_value_t = 10)]
    pub compare_seeds: u64,
    /// Output folder (default: runs/evolve-YYYYmmdd-HHMMSS).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue the search whose checkpoint.json is in DIR (written after every generation),
    /// with the same executable and flags; the files go to DIR, the same bytes as a search
    /// never stopped.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
}

#[derive(Args)]
pub struct ScoreArgs {
    /// Scenario files whose designs are scored (their other keys are ignored).
    #[arg(required = true)]
    pub designs: Vec<PathBuf>,
    #[command(flatten)]
    pub search: SearchArgs,
    #[command(flatten)]
    pub pool: PoolArgs,
    /// Seeds, e.g. 1001-1010 or 1,2,3.
    #[arg(long, default_value = "1001-1010")]
    pub seeds: String,
}

#[derive(Args)]
pub struct NetfaultsArgs {
    pub file: PathBuf,
    #[command(flatten)]
    pub overrides: OverrideArgs,
    /// The test network (testnet.sh --name).
    #[arg(long, default_value = "hsnet")]
    pub net: String,
    /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    pub domain: Option<u16>,
    /// testnet.sh (default: $HOPSWARM_TESTNET, else this workspace's launch_scripts/testnet.sh).
    #[arg(long)]
    pub testnet: Option<PathBuf>,
}

#[derive(Args)]
pub struct SimArgs {
    pub file: PathBuf,
    #[command(flatten)]
    pub overrides: OverrideArgs,
    /// Write one CSV line of metrics per step to this file.
    #[arg(long)]
    pub metrics_csv: Option<PathBuf>,
    /// Run the scenario this many times and report the best speed (a benchmark).
    #[arg(long, default_value_t = 1)]
    pub repeat: u32,
}

/// What the design search evaluates on (shared by `evolve` and `score`).
#[derive(Args, Clone, Debug)]
pub struct SearchArgs {
    /// Base scenario; the human design is its landers, degree and force constants (default:
    /// the built-in paper coverage scenario, scenarios/coverage.toml: 40 landers, D 3).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Dynamics model of the evaluations: planar (eq 12) or rigid_body (the full physics, on
    /// the base scenario's terrain).
    #[arg(long, default_value = "planar")]
    pub model: String,
    /// Fraction of the landers killed in every evaluation.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
    pub kill_fraction: f64,
    /// Step at which they are killed (before the swarm settles).
    #[arg(long, default_value_t = 20)]
    pub kill_step: u64,
    /// D_req of the degree objective D_n = mean degree / D_req.
    #[arg(long, allow_negative_numbers = true, default_value_t = 3.0)]
    pub degree_required: f64,
    /// The energy E_n compares with the 40-lander reference's: the whole swarm's, or per lander.
    #[arg(long, value_enum, default_value = "swarm")]
    pub energy: EnergyArg,
    /// How designs are scored: the paper's eqs 14-18 (mean degree, time and energy clipped at the
    /// 40-lander reference), or redundancy (the minimum degree of the survivors, 0 unless they
    /// stay connected; time and energy as 1 / (1 + ratio), ranking beyond the reference).
    #[arg(long, default_value = "paper")]
    pub objectives: String,
    /// Worker threads (default: all cores); results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Where the design search's evaluations run (shared by `evolve` and `score`).
#[derive(Args, Clone, Debug)]
pub struct PoolArgs {
    /// Where evaluations run: local (this process's threads) or ros (`hopswarm worker`
    /// processes on any host of the ROS domain; the files are the same bytes).
    #[arg(long, default_value = "local")]
    pub workers: String,
    /// ROS domain of the workers (default: ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    pub domain: Option<u16>,
    /// With --workers ros: how long evaluations may wait for a worker of this build and
    /// experiment before the search stops, s.
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    pub worker_wait: f64,
}

#[derive(Args)]
pub struct WorkerArgs {
    #[command(flatten)]
    pub search: SearchArgs,
    /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    pub domain: Option<u16>,
    /// The worker's name on the domain (default: HOST-PID).
    #[arg(long)]
    pub name: Option<String>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EnergyArg {
    Swarm,
    PerLander,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum CrossoverKind {
    SinglePoint,
    Uniform,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Units {
    Km,
    M,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum PlotKind {
    Positions,
    Coverage,
    Lander,
    Gravity,
    Evolution,
    Impact,
    Pareto,
    Designs,
}

#[derive(Subcommand)]
pub enum KeysCmd {
    /// Create a keystore: identity and permissions CAs, signed governance, and the enrolment
    /// of the world, the mothership and landers 0..N (one lander per process).
    Init {
        dir: PathBuf,
        /// Enrol landers 0..N as well.
        #[arg(long, default_value_t = 0)]
        landers: u16,
        #[command(flatten)]
        period: PeriodArgs,
    },
    /// Enrol one more node: its own certificate and permissions for exactly its topics.
    Enrol {
        dir: PathBuf,
        #[command(flatten)]
        who: WhoArgs,
        #[command(flatten)]
        period: PeriodArgs,
    },
}

#[derive(Args, Clone, Debug)]
#[group(required = true, multiple = false)]
pub struct WhoArgs {
    /// The world node.
    #[arg(long)]
    pub world: bool,
    /// The mothership node.
    #[arg(long)]
    pub mothership: bool,
    /// Lander K, in its own process.
    #[arg(long)]
    pub lander: Option<u16>,
    /// Landers A-B hosted in one process (`lander_node --ids A-B`).
    #[arg(long)]
    pub landers: Option<String>,
    /// A read-only observer NAME (may read every swarm topic, may write none).
    #[arg(long)]
    pub observer: Option<String>,
}

#[derive(Args, Clone, Debug)]
pub struct PeriodArgs {
    /// Days the enrolment (certificate and permissions) is valid.
    #[arg(long, default_value_t = 365)]
    pub days: u32,
    /// First valid day, YYYY-MM-DD in UTC (default: now).
    #[arg(long)]
    pub start: Option<String>,
}

impl PeriodArgs {
    /// The validity period; `--days` outside 1..=36500 or a bad `--start` is bad input.
    pub fn get(&self) -> Result<keys::Period, Failure> {
        if self.days == 0 || self.days > 36500 {
            return Err(Failure::input(format!("--days {} is out of range (allowed: 1..=36500)", self.days)));
        }
        let start = match &self.start {
            Some(s) => keys::parse_start(s).map_err(Failure::input)?,
            None => chrono::Utc::now(),
        };
        Ok(keys::Period { start, days: self.days })
    }
}

impl WhoArgs {
    /// The enclave named; a bad `--landers` range or `--observer` name is bad input.
    pub fn get(&self) -> Result<hopswarm_ros::security::Enclave, Failure> {
        use hopswarm_ros::security::Enclave;
        Ok(if self.world {
            Enclave::World
        } else if self.mothership {
            Enclave::Mothership
        } else if let Some(k) = self.lander {
            Enclave::Landers(k..=k)
        } else if let Some(r) = &self.landers {
            Enclave::Landers(keys::parse_range(r).map_err(Failure::input)?)
        } else {
            let name = self.observer.clone().unwrap_or_default();
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(Failure::input(format!("--observer {name:?}: a name of letters, digits and _")));
            }
            Enclave::Observer(name)
        })
    }
}

#[derive(Subcommand)]
pub enum TopicCmd {
    /// The topics published or subscribed on the domain.
    List {
        /// Show each topic's type.
        #[arg(short = 't', long)]
        show_types: bool,
        /// Only the number of topics.
        #[arg(short = 'c', long)]
        count_topics: bool,
        #[command(flatten)]
        conn: TopicConn,
    },
    /// A topic's type and its publisher and subscription counts.
    Info {
        topic: String,
        /// Each endpoint with its GID and QoS.
        #[arg(short, long)]
        verbose: bool,
        #[command(flatten)]
        conn: TopicConn,
    },
    /// Print a topic's messages as YAML, each followed by `---`.
    Echo {
        topic: String,
        /// The message type (default: the one its publishers announce).
        message_type: Option<String>,
        /// Print the first message and exit.
        #[arg(long)]
        once: bool,
        /// Print only this field, `.` between sub-fields (e.g. pose.pose.position).
        #[arg(long)]
        field: Option<String>,
        /// Cut sequences and strings after this many elements.
        #[arg(short = 'l', long, default_value_t = 128)]
        truncate_length: usize,
        /// Do not cut sequences and strings.
        #[arg(short = 'f', long)]
        full_length: bool,
        /// Show strings as their length only.
        #[arg(long)]
        no_str: bool,
        /// Stop after this many seconds (exit 1 if nothing arrived).
        #[arg(long)]
        timeout: Option<f64>,
        #[command(flatten)]
        conn: TopicConn,
    },
    /// Print a topic's average rate (wall clock) every second, until Ctrl-C.
    Hz {
        topic: String,
        /// Intervals the statistics are taken over.
        #[arg(short, long, default_value_t = 10_000)]
        window: usize,
        #[command(flatten)]
        conn: TopicConn,
    },
}

#[derive(Args, Clone, Debug)]
pub struct TopicConn {
    /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    pub domain: Option<u16>,
    /// Secure swarm: the keystore (with --observer: its observer enclave).
    #[arg(long, requires = "observer")]
    pub keystore: Option<PathBuf>,
    /// The observer enclave to join a secure swarm with (`hopswarm keys enrol DIR --observer NAME`).
    #[arg(long, requires = "keystore")]
    pub observer: Option<String>,
    /// The longest wait for the topics to be discovered, s.
    #[arg(long, default_value_t = 5.0)]
    pub spin_time: f64,
}

impl TopicConn {
    /// How to reach the swarm; a `--spin-time` out of 0..=600 s, a bad domain or an observer
    /// that is not enrolled (or out of its validity) is bad input, as for a node.
    pub fn get(&self) -> Result<topic::Connection, Failure> {
        if !(self.spin_time.is_finite() && (0.0..=600.0).contains(&self.spin_time)) {
            return Err(Failure::input(format!(
                "--spin-time {} is out of range (allowed: 0 <= x <= 600 s)",
                self.spin_time
            )));
        }
        let enclave = match (&self.keystore, &self.observer) {
            (Some(k), Some(name)) => {
                hopswarm_ros::security::enclave_dir(Some(k), &hopswarm_ros::security::Enclave::Observer(name.clone()))
                    .or_input()?
            }
            _ => None,
        };
        Ok(topic::Connection {
            domain: hopswarm_ros::domain_id(self.domain).or_input()?,
            enclave,
            spin_time_s: self.spin_time,
        })
    }
}

#[derive(Subcommand)]
pub enum ScenarioCmd {
    /// Validate a scenario file.
    Check { file: PathBuf },
    /// Write the canonical scenario with overrides applied.
    Resolve {
        file: PathBuf,
        #[command(flatten)]
        overrides: OverrideArgs,
        /// Output file (default: stdout).
        #[arg(short, long)]
        out: Option<PathBuf>,
    },
    /// The scenario keys renamed since recordings were first made, one `old new` pair a line
    /// (an old name is refused in a file; a recording's scenario text is read with either).
    Renamed,
    /// The lander processes a host of the launcher starts for a scenario: one `ENCLAVE FIRST LAST`
    /// line each (its enclave and log name, its first and last lander id).
    Hosting {
        file: PathBuf,
        /// The part of the swarm on this host: all, world, mothership or landers.
        #[arg(long, default_value = "all")]
        role: String,
        /// The landers on this host, `A-B` or one id (default: all of them).
        #[arg(long)]
        ids: Option<String>,
        /// Landers in each process (default: one each up to 64 landers, else 4 processes; a
        /// secure swarm at most 10 processes).
        #[arg(long)]
        per_process: Option<u16>,
        /// A secure swarm (`swarm.sh --keystore`).
        #[arg(long)]
        secure: bool,
    },
}

#[derive(Args, Clone, Debug, Default)]
pub struct OverrideArgs {
    /// Number of landers.
    #[arg(long)]
    pub landers: Option<u16>,
    /// Number of steps.
    #[arg(long)]
    pub steps: Option<u64>,
    /// Master seed.
    #[arg(long)]
    pub seed: Option<u64>,
}

impl OverrideArgs {
    pub fn get(&self) -> Overrides {
        Overrides { landers: self.landers, steps: self.steps, seed: self.seed }
    }
}
