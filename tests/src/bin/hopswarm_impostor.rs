//! A hostile node for the tests: it claims to be lander `--lander K` and answers every tick of
//! `/lander_K/tick` on `/lander_K/action` with a well-formed, in-range but wrong action (a
//! sideways push, the right step and lander id), as a rogue process on the same network would.
//! The world must reject its answers (the topic is bound to its first writer) and count them.
//! Runs until killed or until the world's shutdown tick. Not part of the product.

use futures::StreamExt;
use hopswarm_msgs::geometry_msgs::Vector3;
use hopswarm_msgs::lander_msgs::{LanderAction, LanderTick};
use hopswarm_ros::{names, qos};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let (mut lander, mut domain, mut force) = (None, None, 0.01f64);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or_else(|| anyhow::anyhow!("{a} needs a value"));
        match a.as_str() {
            "--lander" => lander = Some(value()?.parse::<u16>()?),
            "--domain" => domain = Some(value()?.parse::<u16>()?),
            "--force" => force = value()?.parse()?,
            other => anyhow::bail!("hopswarm_impostor: unknown argument {other} (--lander K --domain D [--force N])"),
        }
    }
    let id = lander.ok_or_else(|| anyhow::anyhow!("hopswarm_impostor: --lander is required"))?;
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build()?;
    rt.block_on(async move {
        let ctx = hopswarm_ros::context(hopswarm_ros::domain_id(domain)?)?;
        let mut node = hopswarm_ros::node(&ctx, &names::lander_ns(id), "impostor")?;
        let ticks = hopswarm_ros::subscription::<LanderTick>(&mut node, &names::tick(id), qos::LOCKSTEP)?;
        let actions = hopswarm_ros::publisher::<LanderAction>(&mut node, &names::action(id), qos::LOCKSTEP)?;
        let mut stream = Box::pin(ticks.async_stream());
        let mut sent = 0u64;
        while let Some(Ok((tick, _))) = stream.next().await {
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
            if actions.async_publish(a).await.is_ok() {
                sent += 1;
                if sent == 1 {
                    eprintln!("hopswarm_impostor: answering as lander {id} from step {}", tick.step);
                }
            }
        }
        eprintln!("hopswarm_impostor: sent {sent} actions as lander {id}");
        anyhow::Ok(())
    })
}
