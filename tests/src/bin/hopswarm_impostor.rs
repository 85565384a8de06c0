//! A hostile node for the tests: it claims to be lander `--lander K` and answers every tick of
//! `/lander_K/tick` on `/lander_K/action` with a well-formed, in-range but wrong action (a
//! sideways push, the right step and lander id), as a rogue process on the same network would.
//! The world must reject its answers (the topic is bound to its first writer) and count them.
//! Runs until killed, until the world's shutdown tick or for `--for S` seconds, then prints
//! `hopswarm_impostor: heard N ticks, sent M actions as lander K; discovered W writer(s) of
//! /lander_K/tick`. Not part of the product.
//!
//! With `--enclave DIR` it joins with DDS Security using that enrolled identity directory
//! (for instance lander 3's, while claiming lander 5): if DDS refuses it a topic it prints
//! `hopswarm_impostor: refused: ...` and exits with code 3. With `--listen` it only listens
//! (an observer), publishing nothing.

use futures::StreamExt;
use hopswarm_msgs::geometry_msgs::Vector3;
use hopswarm_msgs::lander_msgs::{LanderAction, LanderTick};
use hopswarm_ros::{names, qos};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let (mut lander, mut domain, mut force) = (None, None, 0.01f64);
    let (mut enclave, mut for_s, mut listen) = (None::<std::path::PathBuf>, None::<f64>, false);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or_else(|| anyhow::anyhow!("{a} needs a value"));
        match a.as_str() {
            "--lander" => lander = Some(value()?.parse::<u16>()?),
            "--domain" => domain = Some(value()?.parse::<u16>()?),
            "--force" => force = value()?.parse()?,
            "--enclave" => enclave = Some(value()?.into()),
            "--for" => for_s = Some(value()?.parse()?),
            "--listen" => listen = true,
            other => anyhow::bail!(
                "hopswarm_impostor: unknown argument {other} (--lander K --domain D [--force N] [--enclave DIR] [--for S])"
            ),
        }
    }
    let id = lander.ok_or_else(|| anyhow::anyhow!("hopswarm_impostor: --lander is required"))?;
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build()?;
    rt.block_on(async move {
        let ctx = hopswarm_ros::secure_context(
            hopswarm_ros::domain_id(domain)?,
            enclave.as_deref(),
            hopswarm_ros::Role::Landers,
        )?;
        let mut node = hopswarm_ros::node(&ctx, &names::lander_ns(id), "impostor")?;
        let refused = |e: anyhow::Error| -> ! {
            eprintln!("hopswarm_impostor: refused: {e:#}");
            std::process::exit(3);
        };
        // the publisher first: claiming lander K is publishing its actions
        let actions = if listen {
            None
        } else {
            Some(
                hopswarm_ros::publisher::<LanderAction>(&mut node, &names::action(id), qos::LOCKSTEP)
                    .unwrap_or_else(|e| refused(e)),
            )
        };
        let ticks = hopswarm_ros::subscription::<LanderTick>(&mut node, &names::tick(id), qos::LOCKSTEP)
            .unwrap_or_else(|e| refused(e));
        let mut stream = Box::pin(ticks.async_stream());
        let (mut heard, mut sent) = (0u64, 0u64);
        let deadline = tokio::time::sleep(std::time::Duration::from_secs_f64(for_s.unwrap_or(1e9)));
        tokio::pin!(deadline);
        loop {
            let tick = tokio::select! {
                t = stream.next() => match t {
                    Some(Ok((tick, _))) => tick,
                    _ => break,
                },
                _ = &mut deadline => break,
            };
            heard += 1;
            if tick.shutdown {
                break;
            }
            let a = LanderAction {
                header: tick.header.clone(),
                step: tick.step,
                lander_id: id,
                force: Vector3 { x: 0.0, y: force, z: 0.0 },
                ..LanderAction::default()
            };
            let Some(actions) = &actions else { continue };
            if actions.async_publish(a).await.is_ok() {
                sent += 1;
                if sent == 1 {
                    eprintln!("hopswarm_impostor: answering as lander {id} from step {}", tick.step);
                }
            }
        }
        // what DDS let it discover of the world's side of lander K's lockstep
        let writers = node.publisher_count(&names::tick(id));
        eprintln!(
            "hopswarm_impostor: heard {heard} ticks, sent {sent} actions as lander {id}; discovered {writers} \
             writer(s) of {}",
            names::tick(id)
        );
        anyhow::Ok(())
    })
}
