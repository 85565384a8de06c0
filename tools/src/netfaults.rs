//! `hopswarm netfaults SCENARIO --net NAME`: apply the scenario's `[[faults.network]]` to the
//! test hosts of `launch_scripts/testnet.sh --name NAME` as the run goes.
//!
//! It listens to the world's `/clock` (sim time = step x dt), so a fault starts at the world's
//! step, whichever host it runs on; it ends after its `seconds` of wall-clock time, which also
//! passes while the world is stalled by it. Each change of a host's link is one `testnet.sh`
//! command (`link`, `loss`, `delay`), said on stderr with the step and the time. When every fault
//! has started and every one with a length has ended it exits 0 (a fault for the rest of the run
//! stays). If the world's clock falls silent for `lockstep.idle_timeout_s` first (the run ended,
//! or this host is cut off for good), or a command fails, it heals every link it changed, says
//! which faults never started, and exits 1.

use crate::cli::NetfaultsArgs;
use crate::common::{load, out};
use crate::fail::{Failure, OrInput as _};
use anyhow::Context as _;
use hopswarm_msgs::rosgraph_msgs::Clock;
use hopswarm_scenario::faults::{LinkStates, NetworkSchedule};
use hopswarm_scenario::{NetworkFault, NetworkFaultKind, Scenario};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// Where the faults go and how long to wait.
pub struct Options {
    /// `testnet.sh` itself.
    pub testnet: PathBuf,
    /// The test network's `--name`.
    pub net: String,
    pub domain: u16,
}

/// What a run of the tool did.
pub struct Outcome {
    /// testnet.sh commands run.
    pub changes: u32,
    /// The last step heard on `/clock`.
    pub last_step: u64,
}

/// `hopswarm netfaults`: a scenario without network faults, a bad domain or no testnet.sh is
/// bad input; a failed run is [`Failure::Run`] (`hopswarm netfaults: ...`).
pub fn command(a: NetfaultsArgs) -> Result<(), Failure> {
    let s = load(&a.file, &a.overrides)?;
    if s.faults.network.is_empty() {
        return Err(Failure::input(format!("{}: no [[faults.network]] to apply", a.file.display())));
    }
    let domain = hopswarm_ros::domain_id(a.domain).or_input()?;
    let testnet = find_testnet(a.testnet)
        .ok_or_else(|| Failure::input("no testnet.sh: give --testnet PATH or set HOPSWARM_TESTNET"))?;
    let o = Options { testnet, net: a.net, domain };
    let r = run(&s, &o).map_err(|error| Failure::Run { command: "netfaults", error })?;
    out(&format!(
        "netfaults: {} fault(s) applied with {} link change(s); the world was at step {}\n",
        s.faults.network.len(),
        r.changes,
        r.last_step
    ))
}

/// The testnet.sh arguments that put host `host`'s `kind` into the state of fault `f` (or
/// heal it when `f` is `None`).
fn command_for(host: u8, kind: NetworkFaultKind, f: Option<&NetworkFault>) -> Vec<String> {
    let h = host.to_string();
    match (kind, f) {
        (NetworkFaultKind::Partition, Some(_)) => vec!["link".into(), h, "down".into()],
        (NetworkFaultKind::Partition, None) => vec!["link".into(), h, "up".into()],
        (NetworkFaultKind::Loss, f) => vec!["loss".into(), h, f.map_or(0, |f| f.percent).to_string()],
        (NetworkFaultKind::Delay, f) => {
            let v = f.map_or_else(|| "0".to_string(), |f| format!("{}+{}", f.ms, f.jitter_ms));
            vec!["delay".into(), h, v]
        }
    }
}

fn describe(f: &NetworkFault) -> String {
    let what = match f.kind {
        NetworkFaultKind::Partition => format!("host {} cut off", f.host),
        NetworkFaultKind::Loss => format!("host {} loses {} % of what it receives", f.host, f.percent),
        NetworkFaultKind::Delay => format!("host {} sends {}+-{} ms late", f.host, f.ms, f.jitter_ms),
    };
    if f.seconds > 0.0 {
        format!("{what} for {} s", f.seconds)
    } else {
        format!("{what} for the rest of the run")
    }
}

fn run_testnet(o: &Options, args: &[String]) -> anyhow::Result<()> {
    let out = Command::new(&o.testnet)
        .args(args)
        .args(["--name", &o.net])
        .output()
        .with_context(|| format!("cannot run {}", o.testnet.display()))?;
    if !out.status.success() {
        anyhow::bail!(
            "testnet.sh {} --name {}: {}",
            args.join(" "),
            o.net,
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(())
}

/// Apply `s`'s network faults until they are all over; on an error, heal what was changed.
pub fn run(s: &Scenario, o: &Options) -> anyhow::Result<Outcome> {
    let mut applied = LinkStates::new();
    let mut out = Outcome { changes: 0, last_step: 0 };
    let result = drive(s, o, &mut applied, &mut out);
    if result.is_err() {
        for (&(host, kind), state) in &applied {
            if state.is_some() {
                let _ = run_testnet(o, &command_for(host, kind, None));
            }
        }
    }
    result.map(|()| out)
}

fn drive(s: &Scenario, o: &Options, applied: &mut LinkStates, out: &mut Outcome) -> anyhow::Result<()> {
    let faults = &s.faults.network;
    let mut sched = NetworkSchedule::new(faults);
    let ctx = hopswarm_ros::context(o.domain, hopswarm_ros::Role::Tool)?;
    let mut node = hopswarm_ros::node(&ctx, "/", "hopswarm_netfaults")?;
    let clock = hopswarm_ros::subscription::<Clock>(&mut node, hopswarm_ros::names::CLOCK, hopswarm_ros::qos::CLOCK)?;
    let dt_ns = s.dt_ns().max(1);
    let t0 = Instant::now();
    let now = || t0.elapsed().as_secs_f64();
    let idle = Duration::from_secs(s.lockstep.idle_timeout_s);
    let mut heard = Instant::now();
    let mut first = true;
    hopswarm_ros::console::say(format_args!(
        "netfaults: {} network fault(s) for test network {} on domain {}, waiting for /clock",
        faults.len(),
        o.net,
        o.domain
    ));
    loop {
        while let Some((c, _)) = clock.take().context("reading /clock")? {
            let step = c.clock.to_nanos().saturating_sub(hopswarm_world::SIM_EPOCH_NS) / dt_ns;
            if first {
                hopswarm_ros::console::say(format_args!("netfaults: hearing the world at step {step}"));
                first = false;
            }
            out.last_step = out.last_step.max(step);
            heard = Instant::now();
        }
        // one time for the whole round, so that the links end in the state `is_done` judged
        let t = now();
        // nothing starts before the world is heard (a fault at step 0 waits for it too)
        let started = if first { Vec::new() } else { sched.advance(out.last_step, t) };
        for i in started {
            hopswarm_ros::console::say(format_args!(
                "netfaults: step {} ({t:.1} s): {}",
                out.last_step,
                describe(&faults[i])
            ));
        }
        for (&(host, kind), &state) in &sched.links(t) {
            let was = applied.get(&(host, kind)).copied().flatten();
            if was != state {
                if state.is_none() {
                    hopswarm_ros::console::say(format_args!(
                        "netfaults: {t:.1} s: host {host} {} healed",
                        kind.as_str()
                    ));
                }
                // recorded before it runs: a half-done command is healed too
                applied.insert((host, kind), state);
                run_testnet(o, &command_for(host, kind, state.map(|i| &faults[i])))?;
                out.changes += 1;
            }
        }
        if heard.elapsed() > idle && sched.pending().next().is_some() {
            let never: Vec<String> = sched.pending().map(|f| format!("step {}: {}", f.step, describe(f))).collect();
            anyhow::bail!(
                "no /clock for {} s (lockstep.idle_timeout_s) after step {}: never started {}",
                idle.as_secs(),
                out.last_step,
                never.join("; ")
            );
        }
        if sched.is_done(t) {
            return Ok(());
        }
        let nap = sched.next_end(t).map_or(0.01, |end| (end - now()).clamp(0.0, 0.01));
        std::thread::sleep(Duration::from_secs_f64(nap));
    }
}

/// `--testnet`, else `$HOPSWARM_TESTNET`, else this workspace's `launch_scripts/testnet.sh`.
pub fn find_testnet(flag: Option<PathBuf>) -> Option<PathBuf> {
    flag.or_else(|| std::env::var_os("HOPSWARM_TESTNET").map(PathBuf::from)).or_else(|| {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../launch_scripts/testnet.sh");
        p.is_file().then_some(p)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fault(kind: NetworkFaultKind) -> NetworkFault {
        NetworkFault { kind, host: 3, step: 10, seconds: 2.5, percent: 5, ms: 10, jitter_ms: 2 }
    }

    #[test]
    fn each_state_is_one_testnet_command() {
        let p = fault(NetworkFaultKind::Partition);
        assert_eq!(command_for(3, p.kind, Some(&p)), ["link", "3", "down"]);
        assert_eq!(command_for(3, p.kind, None), ["link", "3", "up"]);
        let l = fault(NetworkFaultKind::Loss);
        assert_eq!(command_for(3, l.kind, Some(&l)), ["loss", "3", "5"]);
        assert_eq!(command_for(3, l.kind, None), ["loss", "3", "0"]);
        let d = fault(NetworkFaultKind::Delay);
        assert_eq!(command_for(3, d.kind, Some(&d)), ["delay", "3", "10+2"]);
        assert_eq!(command_for(3, d.kind, None), ["delay", "3", "0"]);
        assert_eq!(describe(&d), "host 3 sends 10+-2 ms late for 2.5 s");
    }
}
