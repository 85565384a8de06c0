//! The world's `simulation_interfaces` services over ROS 2: one server per service under the
//! world node's name (`/world/get_simulator_features`, ...), each request forwarded with its way
//! back into one queue, which the world loop answers between steps
//! ([`hopswarm_views::sim_control`] decides every answer).
//!
//! The servers use the request/reply convention of `rmw_cyclonedds_cpp` (ros2/rmw_cyclonedds,
//! `jazzy`, `rmw_node.cpp`: topics `rq/<service>Request` and `rr/<service>Reply`, types
//! `pkg::srv::dds_::Type_Request_` and `_Response_`, each payload led by a 16-byte request
//! header, the client's writer id and a sequence number, echoed in the reply), so that a ROS 2
//! client on Cyclone DDS (rclcpp, rclpy, `ros2 service call`) reaches them. A request that does
//! not deserialise is refused and counted, with a warning; the server goes on.

use crate::console::say;
use hopswarm_msgs::simulation_interfaces::{
    GetEntitiesRequest, GetEntitiesResponse, GetEntitiesStatesRequest, GetEntitiesStatesResponse,
    GetEntityStateRequest, GetEntityStateResponse, GetSimulationStateRequest, GetSimulationStateResponse,
    GetSimulatorFeaturesRequest, GetSimulatorFeaturesResponse, Result as SimResult, SetEntityStateRequest,
    SetEntityStateResponse, SetSimulationStateRequest, SetSimulationStateResponse, SimulationState,
    StepSimulationRequest, StepSimulationResponse,
};
use hopswarm_msgs::RosService;
use hopswarm_views::outbox::{Msg, Stamped};
use hopswarm_views::sim_control::{self, Run, SimControl, StepCall};
use hopswarm_world::World;
use ros2_client::{Name, Node, ServiceMapping, ServiceTypeName};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use tokio::sync::{mpsc, oneshot};

/// Where the answer to one call goes.
pub type Responder<R> = oneshot::Sender<R>;

/// One service call, with the way back to its caller.
#[derive(Debug)]
pub enum Call {
    Features(Responder<GetSimulatorFeaturesResponse>),
    GetState(Responder<GetSimulationStateResponse>),
    SetState(SetSimulationStateRequest, Responder<SetSimulationStateResponse>),
    Step(StepSimulationRequest, Responder<StepSimulationResponse>),
    Entities(GetEntitiesRequest, Responder<GetEntitiesResponse>),
    EntityState(GetEntityStateRequest, Responder<GetEntityStateResponse>),
    EntitiesStates(GetEntitiesStatesRequest, Responder<GetEntitiesStatesResponse>),
    SetEntityState(SetEntityStateRequest, Responder<SetEntityStateResponse>),
}

impl Call {
    /// Answer the call of a run that is over: `RESULT_INCORRECT_STATE`, the state
    /// `STATE_QUITTING` (the features as ever).
    fn refuse(self, world: &World) {
        let over =
            || SimResult::err(SimResult::RESULT_INCORRECT_STATE, format!("the run is over (step {})", world.step()));
        let _ = match self {
            Call::Features(k) => k.send(SimControl::features()).map_err(drop),
            Call::GetState(k) => {
                let state = SimulationState { state: SimulationState::STATE_QUITTING };
                k.send(GetSimulationStateResponse { state, result: SimResult::ok() }).map_err(drop)
            }
            Call::SetState(_, k) => k.send(SetSimulationStateResponse { result: over() }).map_err(drop),
            Call::Step(_, k) => k.send(StepSimulationResponse { result: over() }).map_err(drop),
            Call::Entities(_, k) => k.send(GetEntitiesResponse { result: over(), ..Default::default() }).map_err(drop),
            Call::EntityState(_, k) => {
                k.send(GetEntityStateResponse { result: over(), ..Default::default() }).map_err(drop)
            }
            Call::EntitiesStates(_, k) => {
                k.send(GetEntitiesStatesResponse { result: over(), ..Default::default() }).map_err(drop)
            }
            Call::SetEntityState(_, k) => k.send(SetEntityStateResponse { result: over() }).map_err(drop),
        };
    }
}

/// The world's services, by name under the world node (`/world/<name>`).
pub const SERVICES: [(&str, &str); 8] = [
    ("get_simulator_features", "simulation_interfaces/srv/GetSimulatorFeatures"),
    ("get_simulation_state", "simulation_interfaces/srv/GetSimulationState"),
    ("set_simulation_state", "simulation_interfaces/srv/SetSimulationState"),
    ("step_simulation", "simulation_interfaces/srv/StepSimulation"),
    ("get_entities", "simulation_interfaces/srv/GetEntities"),
    ("get_entity_state", "simulation_interfaces/srv/GetEntityState"),
    ("get_entities_states", "simulation_interfaces/srv/GetEntitiesStates"),
    ("set_entity_state", "simulation_interfaces/srv/SetEntityState"),
];

/// A wire type as ros2-client's services want it (its `Message` trait), serialised as itself.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(transparent)]
struct Wire<T>(T);

impl<T: Serialize + serde::de::DeserializeOwned> ros2_client::Message for Wire<T> {}

/// The world's services: the servers, the calls they forward, the run state the calls set, and
/// the `StepSimulation` call waiting for its steps.
pub struct SimServer {
    pub control: SimControl,
    /// `None`: no servers (a secure run).
    calls: Option<mpsc::UnboundedReceiver<Call>>,
    stepping: Option<Responder<StepSimulationResponse>>,
    /// Stepping has begun (the scene is written): states may be set.
    started: bool,
    tasks: Vec<tokio::task::JoinHandle<()>>,
    refused: Arc<AtomicU64>,
}

impl SimServer {
    /// Serve every service of [`SERVICES`] under `node`'s name, playing, or paused at step 0.
    pub fn start(node: &mut Node, world: &World, start_paused: bool) -> anyhow::Result<SimServer> {
        let (tasks, calls, refused) = serve(node)?;
        Ok(SimServer {
            control: SimControl::new(world, start_paused),
            calls: Some(calls),
            stepping: None,
            started: false,
            tasks,
            refused,
        })
    }

    /// No servers, playing: a secure run, where no enrolment may call the services yet.
    pub fn off(world: &World) -> SimServer {
        let (control, refused) = (SimControl::new(world, false), Arc::new(AtomicU64::new(0)));
        SimServer { control, calls: None, stepping: None, started: false, tasks: Vec::new(), refused }
    }

    /// Requests that did not deserialise, so far.
    pub fn refused(&self) -> u64 {
        self.refused.load(Ordering::Relaxed)
    }

    /// The next call (`None` once every server is gone; never without servers).
    pub async fn next(&mut self) -> Option<Call> {
        let Some(calls) = &mut self.calls else { return std::future::pending().await };
        let call = calls.recv().await;
        if call.is_none() {
            self.calls = None; // every server is gone: wait for nothing from now on
        }
        call
    }

    /// Stepping begins (the static scene is written): from now on states may be set.
    pub fn started(&mut self) {
        self.started = true;
    }

    /// Answer every call that came in since the last look, in order; what they changed, to
    /// record.
    pub fn answer_waiting(&mut self, world: &mut World) -> Vec<Stamped> {
        let mut record = Vec::new();
        while let Some(call) = self.calls.as_mut().and_then(|c| c.try_recv().ok()) {
            record.extend(self.answer(world, call));
        }
        record
    }

    /// Answer `call` (a `StepSimulation` that is accepted is answered once its steps are done);
    /// a state it set, to record.
    pub fn answer(&mut self, world: &mut World, call: Call) -> Option<Stamped> {
        let before = (self.control.run(), self.control.quitting());
        match call {
            Call::Features(k) => drop(k.send(SimControl::features())),
            Call::GetState(k) => drop(k.send(self.control.state())),
            Call::SetState(q, k) => drop(k.send(self.control.set_state(world, q.state))),
            Call::Step(q, k) => match self.control.step(world, q.steps) {
                StepCall::Now(r) => drop(k.send(r)),
                StepCall::Later => self.stepping = Some(k),
            },
            Call::Entities(q, k) => drop(k.send(SimControl::entities(world, &q.filters))),
            Call::EntityState(q, k) => drop(k.send(self.control.entity_state(world, &q.entity))),
            Call::EntitiesStates(q, k) => drop(k.send(self.control.entities_states(world, &q.filters))),
            Call::SetEntityState(q, k) => {
                let not_now = |why: &str| SetEntityStateResponse {
                    result: SimResult::err(SimResult::RESULT_INCORRECT_STATE, why.to_string()),
                };
                let r = if !self.started {
                    not_now("the run has not started (every node has not joined yet)")
                } else if world.is_done() || self.control.quitting() {
                    not_now("the run is over: no step follows")
                } else {
                    sim_control::set_entity_state(world, &q)
                };
                let applied = r.result.result == SimResult::RESULT_OK;
                let _ = k.send(r);
                if applied {
                    say(format_args!("{} set at step {} (SetEntityState)", q.entity, world.step()));
                    return Some((world.time_ns(), Msg::SetEntityState(q.into())));
                }
            }
        }
        let k = world.step();
        match (before, (self.control.run(), self.control.quitting())) {
            ((_, false), (_, true)) => say(format_args!("quitting at step {k} (SetSimulationState)")),
            ((Run::Playing, _), (Run::Paused, _)) => say(format_args!("paused at step {k} (SetSimulationState)")),
            ((Run::Paused, _), (Run::Playing, _)) => say(format_args!("playing from step {k} (SetSimulationState)")),
            _ => {}
        }
        None
    }

    /// A step was integrated: the `StepSimulation` it completes is answered.
    pub fn stepped(&mut self, world: &World) {
        if let Some(r) = self.control.stepped(world) {
            if let Some(k) = self.stepping.take() {
                let _ = k.send(r);
            }
        }
    }

    /// The run is over: a `StepSimulation` still waiting is answered with the failure, and the
    /// servers stop (before the node and its participant go).
    pub async fn stop(mut self, world: &World) {
        if let (Some(r), Some(k)) = (self.control.abandon(world), self.stepping.take()) {
            let _ = k.send(r);
        }
        // the calls still queued: the run is over
        while let Some(call) = self.calls.as_mut().and_then(|c| c.try_recv().ok()) {
            call.refuse(world);
        }
        // let the last answers go out
        tokio::time::sleep(std::time::Duration::from_millis(100)).await;
        for t in self.tasks.drain(..) {
            t.abort();
            let _ = t.await;
        }
    }
}

impl Drop for SimServer {
    fn drop(&mut self) {
        for t in &self.tasks {
            t.abort();
        }
    }
}

/// Serve every service of [`SERVICES`] on `node`, forwarding the calls to one queue.
#[allow(clippy::type_complexity)]
fn serve(
    node: &mut Node,
) -> anyhow::Result<(Vec<tokio::task::JoinHandle<()>>, mpsc::UnboundedReceiver<Call>, Arc<AtomicU64>)> {
    let (tx, rx) = mpsc::unbounded_channel();
    let refused = Arc::new(AtomicU64::new(0));
    let ns = node.fully_qualified_name(); // `/world`: the services are private to the world node
    let mut tasks = Vec::new();
    let mut add = |task: anyhow::Result<tokio::task::JoinHandle<()>>| -> anyhow::Result<()> {
        tasks.push(task?);
        Ok(())
    };
    let r = &refused;
    add(server::<GetSimulatorFeaturesRequest>(node, &ns, SERVICES[0].0, &tx, r, |_, k| Call::Features(k)))?;
    add(server::<GetSimulationStateRequest>(node, &ns, SERVICES[1].0, &tx, r, |_, k| Call::GetState(k)))?;
    add(server::<SetSimulationStateRequest>(node, &ns, SERVICES[2].0, &tx, r, Call::SetState))?;
    add(server::<StepSimulationRequest>(node, &ns, SERVICES[3].0, &tx, r, Call::Step))?;
    add(server::<GetEntitiesRequest>(node, &ns, SERVICES[4].0, &tx, r, Call::Entities))?;
    add(server::<GetEntityStateRequest>(node, &ns, SERVICES[5].0, &tx, r, Call::EntityState))?;
    add(server::<GetEntitiesStatesRequest>(node, &ns, SERVICES[6].0, &tx, r, Call::EntitiesStates))?;
    add(server::<SetEntityStateRequest>(node, &ns, SERVICES[7].0, &tx, r, Call::SetEntityState))?;
    Ok((tasks, rx, refused))
}

/// The service QoS of rclcpp and rclpy.
fn service_qos() -> ros2_client::QosProfile {
    crate::qos::profile(&crate::qos::SERVICES)
}

/// One server of `Q` at `ns/name`: each request becomes `wrap(request, responder)` on `tx`, and
/// the answer that comes back goes to the caller. Requests of one service are answered in turn.
fn server<Q>(
    node: &mut Node,
    ns: &str,
    name: &str,
    tx: &mpsc::UnboundedSender<Call>,
    refused: &Arc<AtomicU64>,
    wrap: fn(Q, Responder<Q::Response>) -> Call,
) -> anyhow::Result<tokio::task::JoinHandle<()>>
where
    Q: RosService + Send + Sync,
    Q::Response: Send + Sync,
{
    use anyhow::Context as _;
    let service = Name::new(ns, name).map_err(|e| anyhow::anyhow!("bad service name {ns}/{name}: {e:?}"))?;
    let ty = ServiceTypeName::new(<Q as RosService>::PACKAGE, <Q as RosService>::TYPE_NAME);
    let server = node
        .create_server::<Wire<Q>, Wire<Q::Response>>(
            ServiceMapping::Cyclone,
            &service,
            &ty,
            service_qos(),
            service_qos(),
        )
        .with_context(|| format!("cannot serve {ns}/{name}"))?;
    let (tx, refused, full) = (tx.clone(), refused.clone(), format!("{ns}/{name}"));
    Ok(tokio::spawn(async move {
        loop {
            let (id, Wire(request)) = match server.async_receive_request().await {
                Ok(r) => r,
                Err(e) => {
                    let n = refused.fetch_add(1, Ordering::Relaxed) + 1;
                    tracing::warn!(target: "world_node::services", "{full}: unreadable request refused ({e:?}), {n} so far");
                    // (a reader that keeps failing must not spin)
                    tokio::time::sleep(std::time::Duration::from_millis(10)).await;
                    continue;
                }
            };
            let (back, answer) = oneshot::channel();
            if tx.send(wrap(request, back)).is_err() {
                break; // the world loop is over
            }
            let Ok(response) = answer.await else { break };
            if let Err(e) = server.async_send_response(id, Wire(response)).await {
                tracing::warn!(target: "world_node::services", "{full}: the response could not be sent: {e:?}");
            }
        }
    }))
}
