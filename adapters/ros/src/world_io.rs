//! The world node's ROS side: every topic it writes or reads, each publisher paired with its
//! recording channel and created in the order the channels are numbered; writing what
//! [`hopswarm_views::outbox`] returns; the shutdown ticks; the answers forwarded into one queue.

use crate::events::Events;
use crate::{qos, QosDesc};
use futures::StreamExt;
use hopswarm_msgs::diagnostic_msgs::DiagnosticArray;
use hopswarm_msgs::lander_msgs::{
    EntityStateSet, ImpactEvent, ImpactStatus, LanderAction, LanderStatus, LanderTick, MothershipAction,
    MothershipTick, SwarmMetrics,
};
use hopswarm_msgs::nav_msgs::Odometry;
use hopswarm_msgs::rosgraph_msgs::Clock;
use hopswarm_msgs::sensor_msgs::Imu;
use hopswarm_msgs::tf2_msgs::TFMessage;
use hopswarm_msgs::visualization_msgs::{Marker, MarkerArray};
use hopswarm_msgs::RosMessage;
use hopswarm_proto::LanderId;
use hopswarm_record::{Background, Channel};
use hopswarm_scenario::Scenario;
use hopswarm_views::outbox::{Msg, Stamped};
use hopswarm_views::world_role::Note;
use hopswarm_views::{convert, names};
use hopswarm_world::World;
use ros2_client::{Gid, Node, Publisher, Subscription};
use std::collections::BTreeMap;
use tokio::sync::mpsc;

/// An answer as it arrives, from the forwarders' one queue; its writer is a DDS GUID.
pub type Inbound = hopswarm_views::world_role::Inbound<Gid>;

/// A publisher paired with its recording channel.
struct Out<M: RosMessage> {
    publisher: Publisher<M>,
    channel: Option<Channel>,
}

fn out<M: RosMessage>(node: &mut Node, rec: &mut Background, topic: &str, q: QosDesc) -> anyhow::Result<Out<M>> {
    Ok(Out { publisher: crate::publisher::<M>(node, topic, q)?, channel: rec.channel::<M>(topic, q)? })
}

impl<M: RosMessage> Out<M> {
    /// Publish and record `m` at sim time `t`.
    fn send(&self, rec: &mut Background, t: u64, m: M) -> anyhow::Result<()> {
        rec.write(self.channel, t, &m)?;
        if let Err(e) = self.publisher.publish(m) {
            tracing::warn!("publish failed: {e:?}");
        }
        Ok(())
    }
}

/// The run's metadata record. No paths, hosts or wall-clock times: the same scenario gives the
/// same recording, byte for byte.
pub fn metadata(scenario: &Scenario) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    m.insert("scenario_name".to_string(), scenario.name.clone());
    m.insert("scenario_toml".to_string(), scenario.to_toml());
    m.insert("seed".to_string(), scenario.seed.to_string());
    m.insert("landers".to_string(), scenario.landers.to_string());
    m.insert("steps".to_string(), scenario.steps.to_string());
    m.insert("hopswarm_version".to_string(), env!("CARGO_PKG_VERSION").to_string());
    m
}

/// The world's endpoints, each publisher paired with its recording channel.
pub struct Endpoints {
    ticks: Vec<Out<LanderTick>>,
    odoms: Vec<Out<Odometry>>,
    imus: Vec<Out<Imu>>,
    statuses: Vec<Out<LanderStatus>>,
    action_channels: Vec<Option<Channel>>,
    ms_tick: Out<MothershipTick>,
    ms_channel: Option<Channel>,
    /// The `SetEntityState` calls applied (recorded only).
    set_channel: Option<Channel>,
    clock: Out<Clock>,
    tf: Out<TFMessage>,
    metrics: Out<SwarmMetrics>,
    markers: Out<MarkerArray>,
    diagnostics: Out<DiagnosticArray>,
    /// The static scene (rigid-body model): `/tf_static` and the terrain's shape, latched,
    /// published and recorded once when stepping starts.
    scene: Option<(Out<TFMessage>, Out<Marker>)>,
    /// The impact (scenario [impact]): the event once (latched), the status and the ejecta.
    impact: Option<(Out<ImpactEvent>, Out<ImpactStatus>, Out<Marker>)>,
}

/// The answer topics the world reads.
pub struct Answers {
    landers: Vec<Subscription<LanderAction>>,
    mothership: Subscription<MothershipAction>,
}

impl Endpoints {
    /// How many landers the world writes ticks to.
    pub fn landers(&self) -> usize {
        self.ticks.len()
    }

    /// Whether lander `i`'s tick reader is matched with the world's writer.
    pub fn lander_matched(&self, node: &Node, i: usize) -> bool {
        self.ticks[i].publisher.get_subscription_count(node) > 0
    }

    /// Whether the mothership's tick reader is matched with the world's writer.
    pub fn mothership_matched(&self, node: &Node) -> bool {
        self.ms_tick.publisher.get_subscription_count(node) > 0
    }

    /// Every topic the world writes or reads, created in the order their recording channels are
    /// numbered, and the answer topics to forward.
    pub async fn create(node: &mut Node, rec: &mut Background, world: &World) -> anyhow::Result<(Endpoints, Answers)> {
        let n = world.lander_count();
        let (mut ticks, mut odoms, mut imus, mut statuses) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let (mut landers, mut action_channels) = (Vec::new(), Vec::new());
        for i in 0..n {
            let id = i as LanderId;
            ticks.push(out::<LanderTick>(node, rec, &names::tick(id), qos::LOCKSTEP)?);
            odoms.push(out::<Odometry>(node, rec, &names::odom(id), qos::TELEMETRY)?);
            if world.rigid().is_some() {
                imus.push(out::<Imu>(node, rec, &names::imu(id), qos::TELEMETRY)?);
                statuses.push(out::<LanderStatus>(node, rec, &names::status(id), qos::TELEMETRY)?);
            }
            landers.push(crate::subscription::<LanderAction>(node, &names::action(id), qos::LOCKSTEP)?);
            action_channels.push(rec.channel::<LanderAction>(&names::action(id), qos::LOCKSTEP)?);
            tokio::task::yield_now().await; // let the spinner drain the status events
        }
        let ms_tick = out::<MothershipTick>(node, rec, names::MOTHERSHIP_TICK, qos::LOCKSTEP)?;
        let mothership = crate::subscription::<MothershipAction>(node, names::MOTHERSHIP_ACTION, qos::LOCKSTEP)?;
        let ms_channel = rec.channel::<MothershipAction>(names::MOTHERSHIP_ACTION, qos::LOCKSTEP)?;
        let set_channel = rec.channel::<EntityStateSet>(names::SET_ENTITY_STATE, qos::SERVICES)?;
        let clock = out::<Clock>(node, rec, names::CLOCK, qos::CLOCK)?;
        let tf = out::<TFMessage>(node, rec, names::TF, qos::TF)?;
        let metrics = out::<SwarmMetrics>(node, rec, names::METRICS, qos::TELEMETRY)?;
        let markers = out::<MarkerArray>(node, rec, names::MARKERS, qos::TELEMETRY)?;
        let diagnostics = out::<DiagnosticArray>(node, rec, names::DIAGNOSTICS, qos::TELEMETRY)?;
        let scene = match world.rigid() {
            Some(_) => Some((
                out::<TFMessage>(node, rec, names::TF_STATIC, qos::TF_STATIC)?,
                out::<Marker>(node, rec, names::ASTEROID_MESH, qos::LATCHED)?,
            )),
            None => None,
        };
        let impact = match world.impact() {
            Some(_) => Some((
                out::<ImpactEvent>(node, rec, names::IMPACT_EVENT, qos::LATCHED)?,
                out::<ImpactStatus>(node, rec, names::IMPACT_STATUS, qos::TELEMETRY)?,
                out::<Marker>(node, rec, names::IMPACT_EJECTA, qos::TELEMETRY)?,
            )),
            None => None,
        };
        let eps = Endpoints {
            ticks,
            odoms,
            imus,
            statuses,
            action_channels,
            ms_tick,
            ms_channel,
            set_channel,
            clock,
            tf,
            metrics,
            markers,
            diagnostics,
            scene,
            impact,
        };
        Ok((eps, Answers { landers, mothership }))
    }

    /// Publish and record one message of the run (answers are recorded only).
    pub fn write(&self, rec: &mut Background, (t, msg): Stamped) -> anyhow::Result<()> {
        let missing = |what: &str| anyhow::anyhow!("no {what} endpoints in this run");
        let lander = |id: LanderId| usize::from(id);
        match msg {
            Msg::Clock(m) => self.clock.send(rec, t, m),
            Msg::Tick(id, m) => self.ticks[lander(id)].send(rec, t, m),
            Msg::MothershipTick(m) => self.ms_tick.send(rec, t, m),
            Msg::Action(id, m) => Ok(rec.write(self.action_channels[lander(id)], t, &m)?),
            Msg::MothershipAction(m) => Ok(rec.write(self.ms_channel, t, &m)?),
            Msg::SetEntityState(m) => Ok(rec.write(self.set_channel, t, &m)?),
            Msg::Tf(m) => self.tf.send(rec, t, m),
            Msg::Odom(id, m) => self.odoms[lander(id)].send(rec, t, m),
            Msg::Imu(id, m) => self.imus[lander(id)].send(rec, t, m),
            Msg::Status(id, m) => self.statuses[lander(id)].send(rec, t, m),
            Msg::Metrics(m) => self.metrics.send(rec, t, m),
            Msg::Markers(m) => self.markers.send(rec, t, m),
            Msg::Diagnostics(m) => self.diagnostics.send(rec, t, m),
            Msg::TfStatic(m) => self.scene.as_ref().ok_or_else(|| missing("scene"))?.0.send(rec, t, m),
            Msg::Mesh(m) => self.scene.as_ref().ok_or_else(|| missing("scene"))?.1.send(rec, t, m),
            Msg::ImpactEvent(m) => self.impact.as_ref().ok_or_else(|| missing("impact"))?.0.send(rec, t, m),
            Msg::ImpactStatus(m) => self.impact.as_ref().ok_or_else(|| missing("impact"))?.1.send(rec, t, m),
            Msg::Ejecta(m) => self.impact.as_ref().ok_or_else(|| missing("impact"))?.2.send(rec, t, m),
        }
    }

    /// [`Endpoints::write`] each of `msgs`, in order.
    pub fn write_all(&self, rec: &mut Background, msgs: Vec<Stamped>) -> anyhow::Result<()> {
        msgs.into_iter().try_for_each(|m| self.write(rec, m))
    }

    /// Tell lander `id` the run is over for it (not recorded).
    pub async fn shutdown_tick(&self, world: &World, id: LanderId) {
        self.send_tick(world, id, |t| t.shutdown = true).await;
    }

    /// Tell every lander and the mothership that the world is paused (not recorded): a hold, a
    /// tick for [`hopswarm_proto::HOLD_STEP`], ends their silence and is not answered. A lander
    /// counted lost gets it too (its requests to rejoin wait for the next step, and it must not
    /// give up meanwhile); one the impact destroyed does not (it was told the run is over).
    pub async fn hold(&self, world: &World) {
        for id in (0..world.lander_count() as LanderId).filter(|&id| !world.destroyed(id)) {
            self.send_tick(world, id, |t| t.step = hopswarm_proto::HOLD_STEP).await;
        }
        self.send_ms_tick(world, |t| t.step = hopswarm_proto::HOLD_STEP).await;
    }

    /// Publish lander `id`'s tick of the world's state as `edit` changes it (not recorded).
    async fn send_tick(&self, world: &World, id: LanderId, edit: impl FnOnce(&mut hopswarm_proto::LanderTick)) {
        let mut tick = world.lander_tick(id);
        edit(&mut tick);
        let _ = self.ticks[usize::from(id)].publisher.async_publish(convert::tick_to_wire(&tick)).await;
    }

    /// Publish the mothership's tick of the world's state as `edit` changes it (not recorded).
    async fn send_ms_tick(&self, world: &World, edit: impl FnOnce(&mut hopswarm_proto::MothershipTick)) {
        let mut tick = world.mothership_tick();
        edit(&mut tick);
        let _ = self.ms_tick.publisher.async_publish(convert::ms_tick_to_wire(&tick)).await;
    }

    /// Do what the world's lockstep said, in order: say its lines, log its records, write its
    /// events, send its shutdown ticks.
    pub async fn act(&self, world: &World, notes: Vec<Note>, events: &mut Events) {
        for note in notes {
            match note {
                Note::Say(line) => crate::console::say(format_args!("{line}")),
                Note::Warn(line) => tracing::warn!(target: "world_node::lockstep", "{line}"),
                Note::Debug(line) => tracing::debug!(target: "world_node::lockstep", "{line}"),
                Note::Event(kind, fields) => events.emit(kind, fields),
                Note::ShutdownTick(id) => self.shutdown_tick(world, id).await,
            }
        }
    }

    /// Tell every node the run is over (also after a signal, so they exit at once).
    pub async fn shutdown(&self, world: &World) {
        for id in world.expected_landers() {
            self.shutdown_tick(world, id).await;
        }
        self.send_ms_tick(world, |t| t.shutdown = true).await;
    }
}

/// Forward every answer into one queue, from the start: each lander says it is ready with a
/// JOIN_STEP answer before its first tick.
pub fn forward(answers: Answers) -> (Vec<tokio::task::JoinHandle<()>>, mpsc::UnboundedReceiver<Inbound>) {
    let (tx, rx) = mpsc::unbounded_channel::<Inbound>();
    let mut forwarders = Vec::new();
    for (i, sub) in answers.landers.into_iter().enumerate() {
        let tx = tx.clone();
        forwarders.push(tokio::spawn(async move {
            let mut s = Box::pin(sub.async_stream());
            while let Some(r) = s.next().await {
                let m = match r {
                    Ok((msg, info)) => Inbound::Lander { id: i as LanderId, msg, writer: info.publisher_gid() },
                    Err(_) => Inbound::LanderUnreadable { id: i as LanderId },
                };
                if tx.send(m).is_err() {
                    break;
                }
            }
        }));
    }
    let ms_sub = answers.mothership;
    forwarders.push(tokio::spawn(async move {
        let mut s = Box::pin(ms_sub.async_stream());
        while let Some(r) = s.next().await {
            if let Ok((msg, _)) = r {
                if tx.send(Inbound::Mothership { msg }).is_err() {
                    break;
                }
            }
        }
    }));
    (forwarders, rx)
}
