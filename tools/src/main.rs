//! `hopswarm`: command-line tools around the simulation.
//!
//! - `hopswarm scenario check FILE` validates a scenario;
//! - `hopswarm scenario resolve FILE [--landers N] [--steps K] [--seed S] [-o OUT]` writes the
//!   canonical scenario with the overrides applied (what the launcher hands to every process);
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
//! - `hopswarm crater --mass KG --speed M_S --impactor-density --target-density --gravity
//!   [--material NAME]` prints an impact's crater diameter and regime;
//! - `hopswarm nsga2 --problem zdt1|zdt2|zdt3|dtlz2` runs NSGA-II alone on a test problem;
//! - `hopswarm gravity --shape FILE.obj --units km|m --density D [--fast] [--points FILE.csv]`
//!   evaluates the exact polyhedron field (or the cached fast field) at points.
//!
//! Exit codes: 0 success, 1 runtime failure, 2 bad input (a one-line message on stderr).

mod evolve;
mod gravity;
mod info;
mod keys;
mod netfaults;
mod nsga2;
mod plot;
mod plot_impact;
mod plot_lander;
mod replay;
mod report;
mod resim;
mod resim_lander;
mod topic;

use clap::{Args, Parser, Subcommand};
use hopswarm_scenario::{Overrides, Scenario};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Parser)]
#[command(version, about = "hopswarm command-line tools")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Scenario files.
    #[command(subcommand)]
    Scenario(ScenarioCmd),
    /// DDS Security keystore: enrol the swarm's nodes for secure runs.
    #[command(subcommand)]
    Keys(KeysCmd),
    /// The exact polyhedron gravity of a shape at points read as CSV (`x_m,y_m,z_m`).
    Gravity {
        /// Wavefront OBJ shape (closed, outward-oriented triangles).
        #[arg(long)]
        shape: PathBuf,
        /// Length unit of the OBJ file.
        #[arg(long, value_enum)]
        units: Units,
        /// Bulk density, kg/m^3.
        #[arg(long, allow_negative_numbers = true)]
        density: f64,
        /// Points CSV with header `x_m,y_m,z_m` (default: stdin).
        #[arg(long)]
        points: Option<PathBuf>,
        /// Use the fast field (max 1e-4 relative acceleration error 0-100 m above the surface,
        /// exact elsewhere), loaded from the cache ($HOPSWARM_CACHE_DIR, else
        /// $XDG_CACHE_HOME/hopswarm, else ~/.cache/hopswarm) or built and cached there.
        #[arg(long)]
        fast: bool,
    },
    /// What a recording holds: duration, steps, topics with types and counts, scenario and seed.
    Info {
        file: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Pictures (PNG): `positions` (Figs 15, 17), `coverage` (Fig 16), `lander` (a rigid-body
    /// lander's trajectory, Euler angles, rates and wheel speeds, Figs 7-10) and `gravity` (the
    /// shape's |g| in its equatorial plane, Fig 2) and `impact` (crater, ejecta, their fate and
    /// the landers' IMU as the seismic wave passes) of recordings; `evolution` (Figs 18-19) of
    /// `hopswarm evolve`'s generations.csv.
    Plot {
        /// One recording (`positions`), several (`coverage`, one line each), or one
        /// generations.csv (`evolution`).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        #[arg(long, value_enum)]
        kind: PlotKind,
        /// The lander (`lander`).
        #[arg(long, default_value_t = 0)]
        lander: u16,
        /// Steps to show (`positions`), e.g. 0,15,30,60,100,200; default: first, middle, last.
        #[arg(long, value_delimiter = ',')]
        at: Vec<u64>,
        #[arg(long)]
        out: PathBuf,
        /// Image size in pixels, WIDTHxHEIGHT.
        #[arg(long, default_value = "1200x800")]
        size: String,
    },
    /// Republish a recording on ROS 2 with its /clock, types and QoS (like `ros2 bag play
    /// --clock`), paced in sim time.
    Replay {
        file: PathBuf,
        /// Sim seconds per wall second.
        #[arg(long, default_value_t = 1.0)]
        rate: f64,
        /// Start again at the end, until Ctrl-C.
        #[arg(long = "loop")]
        looped: bool,
        /// Only these topics (comma-separated; /clock is always published).
        #[arg(long, value_delimiter = ',')]
        topics: Vec<String>,
        /// Start at this many seconds of sim time after the recording's first message.
        #[arg(long)]
        from: Option<f64>,
        /// Stop at this many seconds of sim time after the recording's first message.
        #[arg(long)]
        to: Option<f64>,
        /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
        #[arg(long)]
        domain: Option<u16>,
        /// Seconds to wait after creating the publishers, for subscribers to discover them.
        #[arg(long, default_value_t = 1.0)]
        delay: f64,
    },
    /// Write RUN_DIR/report.html (metrics table, pictures, scenario) for a run folder.
    Report {
        run_dir: PathBuf,
        /// The recording (default: RUN_DIR/run.mcap).
        #[arg(long)]
        recording: Option<PathBuf>,
    },
    /// Re-run a recording's scenario in-process and compare with the recording bit for bit.
    Resim {
        file: PathBuf,
        /// Re-run only this lander's planner on its recorded ticks and compare its actions.
        #[arg(long)]
        lander: Option<u16>,
        /// With --lander: take the planner's parameters from this scenario (a what-if) and
        /// report the differences.
        #[arg(long, requires = "lander")]
        with: Option<PathBuf>,
    },
    /// The crater of an impact (Housen & Holsapple 2011 point-source scaling, the smaller of
    /// the gravity- and strength-regime radii) and its ejecta speeds.
    Crater {
        /// Impactor mass, kg.
        #[arg(long, allow_negative_numbers = true)]
        mass: f64,
        /// Impact speed, m/s.
        #[arg(long, allow_negative_numbers = true)]
        speed: f64,
        /// Impactor density, kg/m^3.
        #[arg(long, allow_negative_numbers = true)]
        impactor_density: f64,
        /// Target bulk density, kg/m^3.
        #[arg(long, allow_negative_numbers = true)]
        target_density: f64,
        /// Local gravity, m/s^2.
        #[arg(long, allow_negative_numbers = true)]
        gravity: f64,
        /// Target material of Housen & Holsapple's Table 3 (water, rock, weakly-cemented-basalt,
        /// sand, glass-micro-spheres, sand-fly-ash, perlite-sand).
        #[arg(long, default_value = "sand")]
        material: String,
    },
    /// NSGA-II alone on a test problem with a known front (pymoo's default real-coded
    /// configuration: SBX eta 15 p 0.9, polynomial mutation eta 20 p 1/n, duplicates eliminated).
    Nsga2 {
        #[arg(long, value_enum)]
        problem: nsga2::TestProblem,
        #[arg(long, default_value_t = 100)]
        population: usize,
        #[arg(long, default_value_t = 200)]
        generations: usize,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Worker threads for the evaluations (default: all cores); results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Write the final first front here as CSV (`f1,f2[,f3]`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The paper's design search (Sec. 7): NSGA-II over N, D, C_cov, C_com on the in-process
    /// twin; writes per-generation CSVs, the Pareto fronts, the best design as a scenario and
    /// a human-versus-evolved table into --out.
    Evolve {
        #[command(flatten)]
        search: SearchArgs,
        #[arg(long, default_value_t = 50)]
        population: usize,
        #[arg(long, default_value_t = 40)]
        generations: usize,
        /// Probability that a pair of parents is crossed.
        #[arg(long, allow_negative_numbers = true, default_value_t = 0.8)]
        crossover: f64,
        /// Probability that a child gets one random bit flipped.
        #[arg(long, allow_negative_numbers = true, default_value_t = 0.2)]
        mutation: f64,
        #[arg(long, value_enum, default_value = "single-point")]
        crossover_kind: CrossoverKind,
        /// Independent runs; run r evaluates on scenario seed SEED + r.
        #[arg(long, default_value_t = 5)]
        runs: usize,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Held-out seeds (SEED+1000 onwards) on which the best design is compared with the
        /// human one.
        #[arg(long, default_value_t = 10)]
        compare_seeds: u64,
        /// Output folder (default: runs/evolve-YYYYmmdd-HHMMSS).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Score designs (the landers, degree and force constants of scenario files) against the
    /// human design on the same seeds, as a markdown table.
    Score {
        /// Scenario files whose designs are scored (their other keys are ignored).
        #[arg(required = true)]
        designs: Vec<PathBuf>,
        #[command(flatten)]
        search: SearchArgs,
        /// Seeds, e.g. 1001-1010 or 1,2,3.
        #[arg(long, default_value = "1001-1010")]
        seeds: String,
    },
    /// Apply a scenario's [[faults.network]] to test hosts (launch_scripts/testnet.sh) as the
    /// world's /clock reaches their steps. Run it on the world's host, beside the run.
    Netfaults {
        file: PathBuf,
        #[command(flatten)]
        overrides: OverrideArgs,
        /// The test network (testnet.sh --name).
        #[arg(long, default_value = "hsnet")]
        net: String,
        /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
        #[arg(long)]
        domain: Option<u16>,
        /// testnet.sh (default: $HOPSWARM_TESTNET, else this workspace's launch_scripts/testnet.sh).
        #[arg(long)]
        testnet: Option<PathBuf>,
    },
    /// A running swarm's topics without ROS 2, like `ros2 topic`: list, info, echo (YAML), hz.
    #[command(subcommand)]
    Topic(TopicCmd),
    /// Run a scenario with the in-process twin (same cores as the distributed run).
    Sim {
        file: PathBuf,
        #[command(flatten)]
        overrides: OverrideArgs,
        /// Write one CSV line of metrics per step to this file.
        #[arg(long)]
        metrics_csv: Option<PathBuf>,
        /// Run the scenario this many times and report the best speed (a benchmark).
        #[arg(long, default_value_t = 1)]
        repeat: u32,
    },
}

/// What the design search evaluates on (shared by `evolve` and `score`).
#[derive(Args, Clone, Debug)]
struct SearchArgs {
    /// Base scenario; the human design is its landers, degree and force constants (default:
    /// the built-in paper coverage scenario, scenarios/coverage.toml: 40 landers, D 3).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Dynamics model of the evaluations: planar (eq 12) or rigid_body (the full physics, on
    /// the base scenario's terrain).
    #[arg(long, default_value = "planar")]
    model: String,
    /// Fraction of the landers killed in every evaluation.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
    kill_fraction: f64,
    /// Step at which they are killed (before the swarm settles).
    #[arg(long, default_value_t = 20)]
    kill_step: u64,
    /// D_req of the degree objective D_n = mean degree / D_req.
    #[arg(long, allow_negative_numbers = true, default_value_t = 3.0)]
    degree_required: f64,
    /// The energy E_n compares with the 40-lander reference's: the whole swarm's, or per lander.
    #[arg(long, value_enum, default_value = "swarm")]
    energy: EnergyArg,
    /// Worker threads (default: all cores); results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum EnergyArg {
    Swarm,
    PerLander,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum CrossoverKind {
    SinglePoint,
    Uniform,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum Units {
    Km,
    M,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum PlotKind {
    Positions,
    Coverage,
    Lander,
    Gravity,
    Evolution,
    Impact,
}

#[derive(Subcommand)]
enum KeysCmd {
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
struct WhoArgs {
    /// The world node.
    #[arg(long)]
    world: bool,
    /// The mothership node.
    #[arg(long)]
    mothership: bool,
    /// Lander K, in its own process.
    #[arg(long)]
    lander: Option<u16>,
    /// Landers A-B hosted in one process (`lander_node --ids A-B`).
    #[arg(long)]
    landers: Option<String>,
    /// A read-only observer NAME (may read every swarm topic, may write none).
    #[arg(long)]
    observer: Option<String>,
}

#[derive(Args, Clone, Debug)]
struct PeriodArgs {
    /// Days the enrolment (certificate and permissions) is valid.
    #[arg(long, default_value_t = 365)]
    days: u32,
    /// First valid day, YYYY-MM-DD in UTC (default: now).
    #[arg(long)]
    start: Option<String>,
}

impl PeriodArgs {
    fn get(&self) -> keys::Period {
        if self.days == 0 || self.days > 36500 {
            bad_input(format!("--days {} is out of range (allowed: 1..=36500)", self.days));
        }
        let start = match &self.start {
            Some(s) => keys::parse_start(s).unwrap_or_else(|e| bad_input(e)),
            None => chrono::Utc::now(),
        };
        keys::Period { start, days: self.days }
    }
}

impl WhoArgs {
    fn get(&self) -> hopswarm_ros::security::Enclave {
        use hopswarm_ros::security::Enclave;
        if self.world {
            Enclave::World
        } else if self.mothership {
            Enclave::Mothership
        } else if let Some(k) = self.lander {
            Enclave::Landers(k..=k)
        } else if let Some(r) = &self.landers {
            Enclave::Landers(keys::parse_range(r).unwrap_or_else(|e| bad_input(e)))
        } else {
            let name = self.observer.clone().unwrap_or_default();
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                bad_input(format!("--observer {name:?}: a name of letters, digits and _"));
            }
            Enclave::Observer(name)
        }
    }
}

#[derive(Subcommand)]
enum TopicCmd {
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
struct TopicConn {
    /// ROS domain id (default: ROS_DOMAIN_ID, else 0).
    #[arg(long)]
    domain: Option<u16>,
    /// Secure swarm: the keystore (with --observer: its observer enclave).
    #[arg(long, requires = "observer")]
    keystore: Option<PathBuf>,
    /// The observer enclave to join a secure swarm with (`hopswarm keys enrol DIR --observer NAME`).
    #[arg(long, requires = "keystore")]
    observer: Option<String>,
    /// The longest wait for the topics to be discovered, s.
    #[arg(long, default_value_t = 5.0)]
    spin_time: f64,
}

impl TopicConn {
    fn get(&self) -> topic::Connection {
        if !(self.spin_time.is_finite() && (0.0..=600.0).contains(&self.spin_time)) {
            bad_input(format!("--spin-time {} is out of range (allowed: 0 <= x <= 600 s)", self.spin_time));
        }
        // an observer that is not enrolled (or out of its validity) is bad input, as for a node
        let enclave = match (&self.keystore, &self.observer) {
            (Some(k), Some(name)) => {
                hopswarm_ros::security::enclave_dir(Some(k), &hopswarm_ros::security::Enclave::Observer(name.clone()))
                    .unwrap_or_else(|e| bad_input(format!("{e:#}")))
            }
            _ => None,
        };
        topic::Connection {
            domain: hopswarm_ros::domain_id(self.domain).unwrap_or_else(|e| bad_input(format!("{e:#}"))),
            enclave,
            spin_time_s: self.spin_time,
        }
    }
}

fn topic_verb(cmd: TopicCmd) -> (topic::Connection, topic::Verb) {
    match cmd {
        TopicCmd::List { show_types, count_topics, conn } => {
            (conn.get(), topic::Verb::List { show_types, count_topics })
        }
        TopicCmd::Info { topic, verbose, conn } => (conn.get(), topic::Verb::Info { topic, verbose }),
        TopicCmd::Echo { topic, message_type, once, field, truncate_length, full_length, no_str, timeout, conn } => {
            if let Some(t) = timeout {
                if !(t.is_finite() && t > 0.0 && t <= 86_400.0) {
                    bad_input(format!("--timeout {t} is out of range (allowed: 0 < x <= 86400 s)"));
                }
            }
            if field.as_deref().is_some_and(|f| f.split('.').all(str::is_empty)) {
                bad_input(format!("Invalid field value '{}'", field.unwrap_or_default()));
            }
            let message_type = message_type.map(|t| hopswarm_ros::names::full_type_name(&t));
            if let Some(t) = &message_type {
                if hopswarm_msgs::schema::lookup(t).is_none() {
                    bad_input(format!(
                        "{t} is not a message type hopswarm knows (`hopswarm topic list -t` shows the types)"
                    ));
                }
            }
            let options =
                hopswarm_msgs::yaml::EchoOptions { truncate_length: (!full_length).then_some(truncate_length), no_str };
            let args = topic::EchoArgs { topic, msg_type: message_type, once, field, options, timeout_s: timeout };
            (conn.get(), topic::Verb::Echo(args))
        }
        TopicCmd::Hz { topic, window, conn } => {
            if window == 0 {
                bad_input("--window 0: at least one interval is needed");
            }
            (conn.get(), topic::Verb::Hz { topic, window })
        }
    }
}

#[derive(Subcommand)]
enum ScenarioCmd {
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
}

#[derive(Args, Clone, Debug, Default)]
struct OverrideArgs {
    /// Number of landers.
    #[arg(long)]
    landers: Option<u16>,
    /// Number of steps.
    #[arg(long)]
    steps: Option<u64>,
    /// Master seed.
    #[arg(long)]
    seed: Option<u64>,
}

impl OverrideArgs {
    fn get(&self) -> Overrides {
        Overrides { landers: self.landers, steps: self.steps, seed: self.seed }
    }
}

fn bad_input(msg: impl std::fmt::Display) -> ! {
    hopswarm_ros::console::say(msg);
    std::process::exit(2);
}

/// Write results to stdout; a closed pipe (`| head`) ends the program quietly.
fn out(text: &str) {
    use std::io::Write as _;
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("hopswarm: cannot write to stdout: {e}");
        std::process::exit(1);
    }
}

fn load(path: &Path, o: &OverrideArgs) -> Scenario {
    let file = path.display().to_string();
    let text =
        std::fs::read_to_string(path).unwrap_or_else(|e| bad_input(format!("{file}: cannot read scenario: {e}")));
    let s = Scenario::from_toml(&text, &file).unwrap_or_else(|e| bad_input(e));
    let s = s.with_overrides(&o.get(), &file).unwrap_or_else(|e| bad_input(e));
    hopswarm_scenario::layout::Layout::generate(&s, &file).unwrap_or_else(|e| bad_input(e));
    if s.dynamics.model == hopswarm_scenario::Model::RigidBody {
        // the shape file must exist and be a valid closed mesh
        hopswarm_terrain_io::load_mesh(&s, path).unwrap_or_else(|e| bad_input(format!("{e:#}")));
    }
    s
}

/// The in-process twin of scenario `s` read from `path`, on the same terrain (and fast-field
/// cache) as the world node.
fn twin(s: &Scenario, path: &Path) -> hopswarm_sim::Sim {
    hopswarm_sim::Sim::with_world(
        hopswarm_terrain_io::load_world(s, path).unwrap_or_else(|e| bad_input(format!("{e:#}"))),
    )
}

/// The base scenario of a design search and its terrain (loaded once for all evaluations).
fn search_base(a: &SearchArgs) -> (Scenario, hopswarm_terrain_io::TerrainSource) {
    let (mut s, path) = match &a.scenario {
        Some(p) => (load(p, &OverrideArgs::default()), p.clone()),
        None => (
            Scenario::from_toml(evolve::BUILTIN_SCENARIO, "scenarios/coverage.toml (built in)")
                .unwrap_or_else(|e| bad_input(e)),
            PathBuf::from("scenarios/coverage.toml"),
        ),
    };
    s.dynamics.model = match a.model.as_str() {
        "planar" => hopswarm_scenario::Model::Planar,
        "rigid_body" => hopswarm_scenario::Model::RigidBody,
        other => bad_input(format!("--model {other:?} is not a model (allowed: planar, rigid_body)")),
    };
    if !(0.0..=1.0).contains(&a.kill_fraction) {
        bad_input(format!("--kill-fraction {} is out of range (allowed: 0 <= x <= 1)", a.kill_fraction));
    }
    if a.kill_step >= s.steps {
        bad_input(format!(
            "--kill-step {} is out of range (allowed: 0..{}, before the last step)",
            a.kill_step, s.steps
        ));
    }
    if !(a.degree_required.is_finite() && a.degree_required > 0.0 && a.degree_required <= 127.0) {
        bad_input(format!("--degree-required {} is out of range (allowed: 0 < x <= 127)", a.degree_required));
    }
    let terrain = hopswarm_terrain_io::TerrainSource::load(&s, &path).unwrap_or_else(|e| bad_input(format!("{e:#}")));
    (s, terrain)
}

fn search_config(a: &SearchArgs) -> hopswarm_design::EvolveConfig {
    hopswarm_design::EvolveConfig {
        kill_fraction: a.kill_fraction,
        kill_step: a.kill_step,
        degree_required: a.degree_required,
        energy: match a.energy {
            EnergyArg::Swarm => hopswarm_design::EnergyMeasure::Swarm,
            EnergyArg::PerLander => hopswarm_design::EnergyMeasure::PerLander,
        },
        ..hopswarm_design::EvolveConfig::paper()
    }
}

/// `A-B` (inclusive) or `a,b,c`.
fn parse_seeds(text: &str) -> Result<Vec<u64>, String> {
    let seeds: Vec<u64> = if let Some((a, b)) = text.split_once('-') {
        let (a, b) =
            (a.trim().parse::<u64>().map_err(|e| e.to_string())?, b.trim().parse::<u64>().map_err(|e| e.to_string())?);
        if b < a || b - a >= 100_000 {
            return Err("expected A-B with A <= B and at most 100000 seeds".into());
        }
        (a..=b).collect()
    } else {
        text.split(',').map(|t| t.trim().parse::<u64>().map_err(|e| e.to_string())).collect::<Result<_, _>>()?
    };
    if seeds.is_empty() {
        return Err("no seeds".into());
    }
    Ok(seeds)
}

/// The current UTC time as YYYYmmdd-HHMMSS.
fn utc_stamp() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    // civil from days (Howard Hinnant's algorithm)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}{m:02}{d:02}-{:02}{:02}{:02}", rem / 3600, rem % 3600 / 60, rem % 60)
}

/// Progress of a long task: a bar on a terminal, otherwise a line per tenth once it ran a second.
fn progress(label: &str, unit: &str, total: u64) -> hopswarm_ros::console::Progress {
    hopswarm_ros::console::Progress::new(label, unit, total, hopswarm_ros::console::Cadence::LongTenths, true)
}

/// Run `f` on a rayon pool of `threads` workers (default: the global pool, one per core).
fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> T {
    match threads {
        None => f(),
        Some(0) => bad_input("--threads 0: at least one thread is needed"),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap_or_else(|e| bad_input(format!("--threads {n}: {e}")))
            .install(f),
    }
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    hopswarm_ros::console::init(None)?;
    match cli.command {
        Command::Gravity { shape, units, density, points, fast } => {
            if !(density.is_finite() && density > 0.0 && density <= 1e5) {
                bad_input(format!("--density {density} is out of range (allowed: 0 < x <= 100000 kg/m^3)"));
            }
            let scale = match units {
                Units::Km => 1000.0,
                Units::M => 1.0,
            };
            gravity::run(&shape, scale, density, points.as_deref(), fast)
                .unwrap_or_else(|e| bad_input(format!("{e:#}")));
        }
        Command::Info { file, json } => {
            let info = info::read(&file).unwrap_or_else(|e| bad_input(format!("{e:#}")));
            if json {
                let topics: serde_json::Map<String, serde_json::Value> = info
                    .topics
                    .iter()
                    .map(|(k, t)| (k.clone(), serde_json::json!({"type": t.ros_type, "count": t.count})))
                    .collect();
                let v = serde_json::json!({
                    "complete": info.complete, "messages": info.messages, "steps": info.steps,
                    "start_ns": info.start_ns, "end_ns": info.end_ns, "topics": topics, "metadata": info.metadata,
                });
                out(&format!("{}\n", serde_json::to_string_pretty(&v)?));
            } else {
                out(&info::render(&file, &info));
            }
        }
        Command::Plot { files, kind, lander, at, out: png, size } => {
            let (w, h) = size
                .split_once('x')
                .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)))
                .filter(|&(w, h)| (200..=8000).contains(&w) && (200..=8000).contains(&h))
                .unwrap_or_else(|| bad_input(format!("--size {size}: expected WIDTHxHEIGHT, each 200..=8000")));
            let single = |what: &str| {
                if files.len() != 1 {
                    bad_input(format!("--kind {what} takes exactly one file"));
                }
                &files[0]
            };
            let drawn = match kind {
                PlotKind::Evolution => Some(plot::evolution(single("evolution"), &png, (w, h))),
                PlotKind::Lander => Some(
                    plot_lander::load(single("lander"), lander)
                        .and_then(|series| plot_lander::lander(&series, &png, (w, h))),
                ),
                PlotKind::Gravity => Some(plot_lander::gravity(single("gravity"), &png, (w, h))),
                PlotKind::Impact => {
                    Some(plot_impact::load(single("impact")).and_then(|run| plot_impact::impact(&run, &png, (w, h))))
                }
                PlotKind::Positions | PlotKind::Coverage => None,
            };
            if let Some(result) = drawn {
                result.unwrap_or_else(|e| bad_input(format!("{e:#}")));
                out(&format!("{}\n", png.display()));
                return Ok(());
            }
            let runs: Vec<plot::Run> =
                files.iter().map(|f| plot::load(f).unwrap_or_else(|e| bad_input(format!("{e:#}")))).collect();
            match kind {
                PlotKind::Positions => {
                    if runs.len() != 1 {
                        bad_input("--kind positions takes exactly one recording");
                    }
                    let last = runs[0].positions.len() as u64 - 1;
                    let steps = if at.is_empty() { vec![0, last / 2, last] } else { at };
                    plot::positions(&runs[0], &steps, &png, (w, h)).unwrap_or_else(|e| bad_input(format!("{e:#}")));
                }
                PlotKind::Coverage => plot::coverage(&runs, &png, (w, h))?,
                PlotKind::Evolution | PlotKind::Lander | PlotKind::Gravity | PlotKind::Impact => {
                    unreachable!("handled above")
                }
            }
            out(&format!("{}\n", png.display()));
        }
        Command::Replay { file, rate, looped, topics, from, to, domain, delay } => {
            if !(rate.is_finite() && rate > 0.0 && rate <= 1e6) {
                bad_input(format!("--rate {rate} is out of range (allowed: 0 < x <= 1e6)"));
            }
            if !(delay.is_finite() && (0.0..=600.0).contains(&delay)) {
                bad_input(format!("--delay {delay} is out of range (allowed: 0 <= x <= 600 s)"));
            }
            let rec = info::Recording::open(&file).unwrap_or_else(|e| bad_input(format!("{e:#}")));
            let duration = (rec.info.end_ns - rec.info.start_ns) as f64 * 1e-9;
            for (flag, v) in [("--from", from), ("--to", to)] {
                if let Some(v) = v {
                    if !(v.is_finite() && (0.0..=duration).contains(&v)) {
                        bad_input(format!(
                            "{flag} {v} is out of range (allowed: 0 <= x <= {duration} s, the recording's length)"
                        ));
                    }
                }
            }
            if let (Some(a), Some(b)) = (from, to) {
                if a >= b {
                    bad_input(format!("--from {a} must be before --to {b}"));
                }
            }
            let domain = hopswarm_ros::domain_id(domain).unwrap_or_else(|e| bad_input(format!("{e:#}")));
            let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
            let flag = stop.clone();
            ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::Relaxed))?;
            let opts = replay::Options { rate, looped, topics, from_s: from, to_s: to, domain, delay_s: delay };
            let o = replay::run(&rec, &opts, stop).unwrap_or_else(|e| bad_input(format!("{e:#}")));
            out(&format!(
                "{}: replayed {} messages in {} pass(es) on domain {domain}, {:.2}x sim time (asked {rate}x), \
                 latest message {:.1} ms late\n",
                file.display(),
                o.messages,
                o.passes,
                o.achieved_rate,
                o.max_lag_s * 1e3
            ));
        }
        Command::Report { run_dir, recording } => {
            let rec = recording.unwrap_or_else(|| run_dir.join("run.mcap"));
            let page = report::write(&run_dir, &rec).unwrap_or_else(|e| bad_input(format!("{e:#}")));
            out(&format!("{}\n", page.display()));
        }
        Command::Resim { file, lander: Some(k), with } => {
            let r = resim_lander::run(&file, k, with.as_deref()).unwrap_or_else(|e| bad_input(format!("{e:#}")));
            match (&with, &r.first_difference) {
                (None, None) => out(&format!(
                    "{}: lander {k}: {} recorded actions re-computed from its ticks: identical, bit for bit\n",
                    file.display(),
                    r.ticks
                )),
                (None, Some((step, field, rec, mine))) => {
                    eprintln!(
                        "hopswarm: {}: lander {k} differs at step {step}, {field}: recorded {rec}, re-computed {mine}",
                        file.display()
                    );
                    std::process::exit(1);
                }
                (Some(w), first) => out(&format!(
                    "{}: lander {k} with the planner of {}: {} of {} actions differ; largest force change {:.6} N{}\n",
                    file.display(),
                    w.display(),
                    r.steps_differing,
                    r.ticks,
                    r.max_force_change_n,
                    first.as_ref().map(|(s, f, _, _)| format!("; first at step {s} ({f})")).unwrap_or_default()
                )),
            }
        }
        Command::Resim { file, .. } => {
            let r = resim::run(&file).unwrap_or_else(|e| bad_input(format!("{e:#}")));
            match r.mismatch {
                None => out(&format!(
                    "{}: {} steps of {} landers re-simulated in-process: identical, bit for bit\n",
                    file.display(),
                    r.steps,
                    r.landers
                )),
                Some(m) => {
                    eprintln!(
                        "hopswarm: {}: differs at step {}, {}: recorded {}, re-simulated {}",
                        file.display(),
                        m.step,
                        m.what,
                        m.recorded,
                        m.resimulated
                    );
                    std::process::exit(1);
                }
            }
        }
        Command::Keys(KeysCmd::Init { dir, landers, period }) => {
            if landers > 999 {
                bad_input(format!("--landers {landers} is out of range (allowed: 0..=999)"));
            }
            let enclaves = keys::swarm_enclaves(landers);
            keys::init(&dir, period.get(), &enclaves).unwrap_or_else(|e| bad_input(format!("{e:#}")));
            out(&format!(
                "keystore {}: CAs created, enrolled world, mothership{}\n",
                dir.display(),
                if landers > 0 { format!(" and landers 0..={}", landers - 1) } else { String::new() }
            ));
        }
        Command::Keys(KeysCmd::Enrol { dir, who, period }) => {
            let enclave = who.get();
            keys::enrol(&dir, &enclave, period.get()).unwrap_or_else(|e| bad_input(format!("{e:#}")));
            out(&format!("keystore {}: enrolled {enclave}\n", dir.display()));
        }
        Command::Scenario(ScenarioCmd::Check { file }) => {
            let s = load(&file, &OverrideArgs::default());
            println!(
                "{}: ok (`{}`, {} landers, {} steps, seed {})",
                file.display(),
                s.name,
                s.landers,
                s.steps,
                s.seed
            );
        }
        Command::Scenario(ScenarioCmd::Resolve { file, overrides, out }) => {
            let mut s = load(&file, &overrides);
            if !s.terrain.shape_file.is_empty() {
                // the resolved copy lives elsewhere (a run folder): make the shape file absolute
                let p = hopswarm_terrain_io::shape_path(&s, &file);
                let abs = std::fs::canonicalize(&p).or_else(|_| std::path::absolute(&p)).unwrap_or(p);
                s.terrain.shape_file = abs.display().to_string();
            }
            let text = format!(
                "# Resolved from {} by `hopswarm scenario resolve`: every key spelled out.\n{}",
                file.display(),
                s.to_toml()
            );
            match out {
                Some(p) => {
                    std::fs::write(&p, text).map_err(|e| anyhow::anyhow!("cannot write {}: {e}", p.display()))?
                }
                None => print!("{text}"),
            }
        }
        Command::Crater { mass, speed, impactor_density, target_density, gravity, material } => {
            let material =
                hopswarm_impact::material(&material).unwrap_or_else(|e| bad_input(format!("--material: {e}")));
            let imp = hopswarm_impact::Impactor { mass_kg: mass, speed_m_s: speed, density_kg_m3: impactor_density };
            let c = hopswarm_impact::crater(imp, target_density, gravity, material).unwrap_or_else(|e| bad_input(e));
            let e = hopswarm_impact::Ejecta::of(c);
            let r = c.radius_m;
            let fmt = |v: Option<f64>| v.map_or("none".to_string(), |x| format!("{:.3} m", 2.0 * x));
            out(&format!(
                "crater diameter {:.3} m ({} regime)\n\
                 material {}: gravity-regime diameter {}, strength-regime diameter {}\n\
                 impactor radius {:.4} m, kinetic energy {:.4e} J\n\
                 ejecta launch speed at R/4 {:.4} m/s, R/2 {:.4} m/s, rim {:.4} m/s (capped at {:.1} m/s); \
                 launched mass {:.4e} kg\n",
                2.0 * r,
                c.regime.name(),
                material.name,
                fmt(c.gravity_radius_m),
                fmt(c.strength_radius_m),
                imp.radius_m(),
                imp.kinetic_energy_j(),
                e.speed_m_s(r / 4.0),
                e.speed_m_s(r / 2.0),
                e.speed_m_s(r),
                e.cap_fraction * speed,
                e.total_mass_kg()
            ));
        }
        Command::Nsga2 { problem, population, generations, seed, threads, out: csv } => {
            let outcome = with_threads(threads, || nsga2::run(problem, population, generations, seed))
                .unwrap_or_else(|e| bad_input(format!("{e:#}")));
            if let Some(path) = &csv {
                nsga2::write_front(path, &outcome.front)?;
            }
            out(&format!(
                "{}: population {population}, {generations} generations, {} evaluations in {:.3} s; \
                 hypervolume {:.6} (reference point 1.1)\n",
                format!("{problem:?}").to_lowercase(),
                outcome.evaluations,
                outcome.seconds,
                nsga2::hv(&outcome.front)
            ));
        }
        Command::Evolve {
            search,
            population,
            generations,
            crossover,
            mutation,
            crossover_kind,
            runs,
            seed,
            compare_seeds,
            out: dir,
        } => {
            for (flag, v) in [("--crossover", crossover), ("--mutation", mutation)] {
                if !(0.0..=1.0).contains(&v) {
                    bad_input(format!("{flag} {v} is out of range (allowed: 0 <= x <= 1, a probability)"));
                }
            }
            if population < 2 {
                bad_input(format!("--population {population} is out of range (allowed: >= 2)"));
            }
            if runs == 0 {
                bad_input("--runs 0 is out of range (allowed: >= 1)");
            }
            let (base, terrain) = search_base(&search);
            let mut cfg = search_config(&search);
            cfg.population = population;
            cfg.generations = generations;
            cfg.crossover_prob = crossover;
            cfg.mutation_prob = mutation;
            cfg.crossover = match crossover_kind {
                CrossoverKind::SinglePoint => hopswarm_evolve::BinaryCrossover::SinglePoint,
                CrossoverKind::Uniform => hopswarm_evolve::BinaryCrossover::Uniform,
            };
            cfg.runs = runs;
            cfg.seed = seed;
            let dir = dir.unwrap_or_else(|| PathBuf::from(format!("runs/evolve-{}", utc_stamp())));
            std::fs::create_dir_all(&dir)
                .unwrap_or_else(|e| bad_input(format!("{}: cannot create the output folder: {e}", dir.display())));
            let human = hopswarm_design::Design::of(&base);
            let total = (runs * population * (generations + 1)) as u64;
            eprintln!(
                "hopswarm evolve: {runs} runs x population {population} x {generations} generations \
                 ({total} evaluations, {} model, {} threads) into {}",
                search.model,
                search.threads.unwrap_or_else(rayon::current_num_threads),
                dir.display()
            );
            let bar = std::sync::Mutex::new(progress("evolve", "evaluations", total));
            let t0 = Instant::now();
            let outcome = with_threads(search.threads, || evolve::run(&base, &human, &cfg, &terrain, Some(&bar)))
                .unwrap_or_else(|e| bad_input(format!("{e:#}")));
            let wall = t0.elapsed().as_secs_f64();
            bar.into_inner().unwrap_or_else(|p| p.into_inner()).finish("");
            evolve::write_outputs(&dir, &base, &cfg, &outcome)?;
            plot::evolution(&dir.join("generations.csv"), &dir.join("evolution.png"), (1400, 600))?;
            let best = outcome.best().clone();
            let seeds: Vec<u64> = (0..compare_seeds).map(|k| seed + 1000 + k).collect();
            let named = vec![("human".to_string(), human), ("evolved".to_string(), best.design)];
            let table = with_threads(search.threads, || evolve::compare(&base, &human, &named, &seeds, &cfg, &terrain))
                .unwrap_or_else(|e| bad_input(format!("{e:#}")));
            let evaluations: u64 = outcome.runs.iter().map(|r| r.history.last().map_or(0, |g| g.evaluations)).sum();
            let md = format!(
                "Human versus evolved design on held-out seeds {}..={} ({} % killed at step {}, D_req {}):\n\n{table}",
                seed + 1000,
                seed + 999 + compare_seeds,
                cfg.kill_fraction * 100.0,
                cfg.kill_step,
                cfg.degree_required
            );
            std::fs::write(dir.join("comparison.md"), &md)?;
            let summary = serde_json::json!({
                "runs": runs, "population": population, "generations": generations,
                "crossover": crossover, "mutation": mutation, "seed": seed,
                "model": search.model, "threads": search.threads.unwrap_or_else(rayon::current_num_threads),
                "evaluations": evaluations, "wall_s": wall, "evaluations_per_s": evaluations as f64 / wall,
                "best": {"genome": best.genome.to_string(), "landers": best.design.landers,
                         "required_degree": best.design.degree, "c_cov": best.design.c_cov, "c_com": best.design.c_com,
                         "area": best.fitness.area, "degree": best.fitness.degree, "time": best.fitness.time,
                         "energy": best.fitness.energy, "overall": best.overall},
            });
            std::fs::write(dir.join("summary.json"), serde_json::to_string_pretty(&summary)? + "\n")?;
            out(&format!(
                "evolve: {evaluations} evaluations in {wall:.1} s ({:.0} evaluations/s)\n\
                 best design: {} (genome {}), eq (18) {:.4} mean over seeds {}..={}\n\n{md}\n\
                 files: {}/{{generations.csv,generations_by_run.csv,pareto.csv,finalists.csv,best.toml,comparison.md,summary.json,evolution.png}}\n",
                evaluations as f64 / wall,
                best.design,
                best.genome,
                best.overall,
                seed,
                seed + runs as u64 - 1,
                dir.display()
            ));
        }
        Command::Score { designs, search, seeds } => {
            let seeds = parse_seeds(&seeds).unwrap_or_else(|e| bad_input(format!("--seeds {seeds}: {e}")));
            let (base, terrain) = search_base(&search);
            let cfg = search_config(&search);
            let human = hopswarm_design::Design::of(&base);
            let mut named = vec![("human".to_string(), human)];
            for f in &designs {
                let s = load(f, &OverrideArgs::default());
                named.push((f.display().to_string(), hopswarm_design::Design::of(&s)));
            }
            let table = with_threads(search.threads, || evolve::compare(&base, &human, &named, &seeds, &cfg, &terrain))
                .unwrap_or_else(|e| bad_input(format!("{e:#}")));
            out(&table);
        }
        Command::Netfaults { file, overrides, net, domain, testnet } => {
            let s = load(&file, &overrides);
            if s.faults.network.is_empty() {
                bad_input(format!("{}: no [[faults.network]] to apply", file.display()));
            }
            let domain = hopswarm_ros::domain_id(domain).unwrap_or_else(|e| bad_input(format!("{e:#}")));
            let testnet = netfaults::find_testnet(testnet)
                .unwrap_or_else(|| bad_input("no testnet.sh: give --testnet PATH or set HOPSWARM_TESTNET"));
            let o = netfaults::Options { testnet, net, domain };
            match netfaults::run(&s, &o) {
                Ok(r) => out(&format!(
                    "netfaults: {} fault(s) applied with {} link change(s); the world was at step {}\n",
                    s.faults.network.len(),
                    r.changes,
                    r.last_step
                )),
                Err(e) => {
                    eprintln!("hopswarm netfaults: {e:#}");
                    std::process::exit(1);
                }
            }
        }
        Command::Topic(cmd) => {
            let (conn, verb) = topic_verb(cmd);
            if let Err(e) = topic::run(&conn, verb) {
                hopswarm_ros::console::say(format_args!("{e:#}"));
                std::process::exit(1);
            }
        }
        Command::Sim { file, overrides, metrics_csv, repeat } => {
            let s = load(&file, &overrides);
            if repeat > 1 {
                // benchmark: with per-step ground-truth metrics (as the world node computes
                // them) and on the fast path (metrics at the end only), best of `repeat`
                let name = file.display().to_string();
                let (mut full, mut fast) = (f64::INFINITY, f64::INFINITY);
                for _ in 0..repeat {
                    let _ = &name;
                    let mut sim = twin(&s, &file);
                    let t0 = Instant::now();
                    sim.run(|_, _| {});
                    full = full.min(t0.elapsed().as_secs_f64());
                    let mut sim = twin(&s, &file);
                    let t0 = Instant::now();
                    sim.run_fast();
                    fast = fast.min(t0.elapsed().as_secs_f64());
                }
                let n = s.steps as f64;
                println!(
                    "{}: {} landers, {} steps, {repeat} runs: best {:.0} steps/s with per-step metrics, \
                     {:.0} steps/s fast path",
                    s.name,
                    s.landers,
                    s.steps,
                    n / full,
                    n / fast
                );
                return Ok(());
            }
            let mut sim = twin(&s, &file);
            let mut bar = progress("sim", "steps", s.steps);
            let mut csv = String::from("step,coverage,mean_degree,min_degree,components,settled,hops\n");
            let t0 = Instant::now();
            let last = sim.run(|_, o| {
                let m = &o.metrics;
                if metrics_csv.is_some() {
                    csv.push_str(&format!(
                        "{},{},{},{},{},{},{}\n",
                        m.step, m.coverage, m.mean_degree, m.min_degree, m.components, m.landers_settled, m.hops
                    ));
                }
                bar.set(m.step + 1, "");
            });
            let dt = t0.elapsed().as_secs_f64();
            bar.finish("");
            if let Some(p) = metrics_csv {
                std::fs::write(&p, csv).map_err(|e| anyhow::anyhow!("cannot write {}: {e}", p.display()))?;
            }
            if let Some(m) = last {
                println!(
                    "{}: {} steps in {:.3} s ({:.0} steps/s); coverage {:.4} mean degree {:.2} min degree {} components {}",
                    s.name,
                    s.steps,
                    dt,
                    s.steps as f64 / dt,
                    m.coverage,
                    m.mean_degree,
                    m.min_degree,
                    m.components
                );
            }
            if let Some(imp) = sim.world().impact() {
                println!("{}", impact_line(imp));
            }
            if let Some(sci) = sim.world().science() {
                let d = &sci.delivered;
                let made: u32 = (0..s.landers)
                    .map(|id| match sim.onboard(id) {
                        hopswarm_onboard::Onboard::Rigid(l) => l.payload.made,
                        hopswarm_onboard::Onboard::Planar(_) => 0,
                    })
                    .sum();
                println!(
                    "science: {made} records made; delivered to the mothership {} ({} camera, {} seismic, {} relayed), \
                     {} bytes, {} ejecta detections, from {} landers, camera sectors {:?}; mothership phase {}",
                    d.records,
                    d.camera_records,
                    d.seismic_records,
                    d.relayed,
                    d.bytes,
                    d.detections,
                    d.origins.iter().filter(|o| **o).count(),
                    d.sectors(),
                    sim.mothership().phase().as_str()
                );
            }
        }
    }
    Ok(())
}

/// One line on the impact: crater, ejecta by outcome, landers lost and lofted.
fn impact_line(imp: &hopswarm_world::Impact) -> String {
    let t = imp.tally();
    let (hit, lofted, escaped) = imp.fate_lists();
    format!(
        "impact at step {}: crater {:.2} m across, {:.2} m deep ({} regime, g {:.3e} m/s^2); lofting radius {:.1} m, \
         safe radius {:.1} m; tracers {} in flight, {} landed, {} escaped, {} absorbed ({:.4e} kg launched); \
         landers lost {:?} (crater or hit), escaped {:?}, lofted {:?}",
        imp.step,
        2.0 * imp.crater.radius_m,
        imp.depth_m,
        imp.crater.regime.name(),
        imp.gravity_m_s2,
        imp.lofting_radius_m,
        imp.safe_radius_m,
        t.in_flight.count,
        t.landed.count,
        t.escaped.count,
        t.absorbed.count,
        t.total_mass_kg(),
        hit,
        escaped,
        lofted
    )
}
