#!/usr/bin/env python3
"""An independent simulation_interfaces client on Eclipse Cyclone DDS (PyPI `cyclonedds`).

Usage: sim_client.py DOMAIN OUT.json [--node /world] [--timeout S] CALL [CALL ...]

Calls the world's `simulation_interfaces` services (ros-simulation/simulation_interfaces
2.1.0) the way a ROS 2 client on `rmw_cyclonedds_cpp` does (ros2/rmw_cyclonedds, jazzy,
rmw_node.cpp), with IDL types written here from the `.srv` texts, independently of the Rust
definitions:

  * a service `/world/step_simulation` is the topic pair `rq/world/step_simulationRequest`
    (the client writes) and `rr/world/step_simulationReply` (the client reads), of types
    `simulation_interfaces::srv::dds_::StepSimulation_Request_` and `..._Response_`;
  * each request starts with `cdds_request_header_t` {uint64 guid; int64 seq} (serdata.hpp),
    then the request's fields; the server echoes the header in its reply, and the client
    takes the reply whose header is its own;
  * QoS `rmw_qos_profile_services_default`: reliable, volatile, keep last 10; XCDR1 (plain
    CDR, as rmw_cyclonedds writes).

A request is sent once the client's writer and reader have both matched the server's. A first
call that changes nothing (features, state, entities, entity, states, sphere) is repeated every
2 s until it is answered: the server may not yet have matched the reply reader when the
client's endpoints matched its own.

CALLs, in order:
  features                      GetSimulatorFeatures
  state                         GetSimulationState
  set:STATE                     SetSimulationState (playing, paused, stopped, quitting, or a number)
  step:N                        StepSimulation of N steps
  entities:REGEX[:CATEGORY]     GetEntities with a name filter (and one category)
  sphere:X,Y,Z,R                GetEntities with TYPE_SPHERE bounds
  entity:NAME                   GetEntityState
  states:REGEX                  GetEntitiesStates
  pose:NAME:X,Y,Z,QX,QY,QZ,QW   SetEntityState of the pose (frame map)
  twist:NAME:VX,VY,VZ,WX,WY,WZ  SetEntityState of the twist
  latency:N                     N calls of StepSimulation(1); only their round trips are kept
  poll:S[:REGEX]                GetEntitiesStates (of the entities REGEX names, default all), call
                                after call, for S seconds or until a call gets no answer within
                                2 s (the run ended)
  sleep:S                       wait S seconds

OUT.json: {"calls": [{"call": "...", "ms": round trip, "response": {...}}, ...]}; a latency
call reports {"call": "latency:N", "ms": [...], "results": [codes...]}.

Exit status: 0 when every call was answered (whatever the answer), 1 when one was not within
--timeout, 2 on bad usage.
"""

# No `from __future__ import annotations`: cyclonedds.idl resolves string annotations against
# the wrong `types` module.
import argparse
import dataclasses
import json
import os
import struct
import sys
import time
from dataclasses import dataclass

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl import types
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from ros_idl import Accel, Header, Point, Pose, Quaternion, Time, Twist, Vector3

# --- IDL types, as rosidl generates them for DDS (module pkg::msg::dds_, struct Name_); the
# standard ones are in ros_idl.py ---


@dataclass
class Result(IdlStruct, typename="simulation_interfaces::msg::dds_::Result_"):
    result: types.uint8
    error_message: str


@dataclass
class SimulationState(IdlStruct, typename="simulation_interfaces::msg::dds_::SimulationState_"):
    state: types.uint8


@dataclass
class SimulatorFeatures(IdlStruct, typename="simulation_interfaces::msg::dds_::SimulatorFeatures_"):
    features: types.sequence[types.uint16]
    spawn_formats: types.sequence[str]
    custom_info: str


@dataclass
class EntityCategory(IdlStruct, typename="simulation_interfaces::msg::dds_::EntityCategory_"):
    category: types.uint8


@dataclass
class TagsFilter(IdlStruct, typename="simulation_interfaces::msg::dds_::TagsFilter_"):
    tags: types.sequence[str]
    filter_mode: types.uint8


@dataclass
class Bounds(IdlStruct, typename="simulation_interfaces::msg::dds_::Bounds_"):
    type: types.uint8
    points: types.sequence[Vector3]


@dataclass
class EntityFilters(IdlStruct, typename="simulation_interfaces::msg::dds_::EntityFilters_"):
    filter: str
    categories: types.sequence[EntityCategory]
    tags: TagsFilter
    bounds: Bounds


@dataclass
class EntityState(IdlStruct, typename="simulation_interfaces::msg::dds_::EntityState_"):
    header: Header
    pose: Pose
    twist: Twist
    acceleration: Accel


# Requests and responses: the rmw_cyclonedds request header, then the .srv half's fields (an
# empty half has rosidl's placeholder member).
SRV = "simulation_interfaces::srv::dds_::"


@dataclass
class GetSimulatorFeaturesRequest(IdlStruct, typename=SRV + "GetSimulatorFeatures_Request_"):
    guid: types.uint64
    seq: types.int64
    structure_needs_at_least_one_member: types.uint8


@dataclass
class GetSimulatorFeaturesResponse(IdlStruct, typename=SRV + "GetSimulatorFeatures_Response_"):
    guid: types.uint64
    seq: types.int64
    features: SimulatorFeatures


@dataclass
class GetSimulationStateRequest(IdlStruct, typename=SRV + "GetSimulationState_Request_"):
    guid: types.uint64
    seq: types.int64
    structure_needs_at_least_one_member: types.uint8


@dataclass
class GetSimulationStateResponse(IdlStruct, typename=SRV + "GetSimulationState_Response_"):
    guid: types.uint64
    seq: types.int64
    state: SimulationState
    result: Result


@dataclass
class SetSimulationStateRequest(IdlStruct, typename=SRV + "SetSimulationState_Request_"):
    guid: types.uint64
    seq: types.int64
    state: SimulationState


@dataclass
class SetSimulationStateResponse(IdlStruct, typename=SRV + "SetSimulationState_Response_"):
    guid: types.uint64
    seq: types.int64
    result: Result


@dataclass
class StepSimulationRequest(IdlStruct, typename=SRV + "StepSimulation_Request_"):
    guid: types.uint64
    seq: types.int64
    steps: types.uint64


@dataclass
class StepSimulationResponse(IdlStruct, typename=SRV + "StepSimulation_Response_"):
    guid: types.uint64
    seq: types.int64
    result: Result


@dataclass
class GetEntitiesRequest(IdlStruct, typename=SRV + "GetEntities_Request_"):
    guid: types.uint64
    seq: types.int64
    filters: EntityFilters


@dataclass
class GetEntitiesResponse(IdlStruct, typename=SRV + "GetEntities_Response_"):
    guid: types.uint64
    seq: types.int64
    result: Result
    entities: types.sequence[str]


@dataclass
class GetEntityStateRequest(IdlStruct, typename=SRV + "GetEntityState_Request_"):
    guid: types.uint64
    seq: types.int64
    entity: str


@dataclass
class GetEntityStateResponse(IdlStruct, typename=SRV + "GetEntityState_Response_"):
    guid: types.uint64
    seq: types.int64
    result: Result
    state: EntityState


@dataclass
class SetEntityStateRequest(IdlStruct, typename=SRV + "SetEntityState_Request_"):
    guid: types.uint64
    seq: types.int64
    entity: str
    state: EntityState
    set_pose: bool
    set_twist: bool
    set_acceleration: bool


@dataclass
class SetEntityStateResponse(IdlStruct, typename=SRV + "SetEntityState_Response_"):
    guid: types.uint64
    seq: types.int64
    result: Result


@dataclass
class GetEntitiesStatesRequest(IdlStruct, typename=SRV + "GetEntitiesStates_Request_"):
    guid: types.uint64
    seq: types.int64
    filters: EntityFilters


@dataclass
class GetEntitiesStatesResponse(IdlStruct, typename=SRV + "GetEntitiesStates_Response_"):
    guid: types.uint64
    seq: types.int64
    result: Result
    entities: types.sequence[str]
    states: types.sequence[EntityState]


STATES = {"stopped": 0, "playing": 1, "paused": 2, "quitting": 3}


def plain(value):
    """A decoded IDL value as JSON (floats as their bits too, so nothing is lost)."""
    if dataclasses.is_dataclass(value):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value) if f.name not in ("guid", "seq")}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, float):
        return {"value": value, "bits": int.from_bytes(struct.pack("<d", value), "little")}
    return value


class Service:
    """One service as rmw_cyclonedds's client sees it."""

    def __init__(self, dp, node, name, request_type, response_type, guid):
        qos = Qos(
            Policy.Reliability.Reliable(duration(seconds=1)),
            Policy.Durability.Volatile,
            Policy.History.KeepLast(10),
            Policy.DataRepresentation(use_cdrv0_representation=True),
        )
        base = f"{node.strip('/')}/{name}"
        self.request_type = request_type
        self.writer = DataWriter(dp, Topic(dp, f"rq/{base}Request", request_type, qos=qos), qos=qos)
        self.reader = DataReader(dp, Topic(dp, f"rr/{base}Reply", response_type, qos=qos), qos=qos)
        self.guid = guid
        self.seq = 0

    def matched(self):
        return bool(self.writer.get_matched_subscriptions()) and bool(self.reader.get_matched_publications())

    def call(self, deadline, repeat_every=None, **fields):
        while not self.matched():
            if time.monotonic() > deadline:
                return None
            time.sleep(0.02)
        self.seq += 1
        request = self.request_type(guid=self.guid, seq=self.seq, **fields)
        sent = time.monotonic()
        self.writer.write(request)
        while time.monotonic() < deadline:
            for reply in self.reader.take(N=16):
                # (an InvalidSample, a writer gone, has no header)
                if getattr(reply, "guid", None) == self.guid and reply.seq == self.seq:
                    return reply, (time.monotonic() - sent) * 1e3
            if repeat_every is not None and time.monotonic() - sent > repeat_every:
                self.writer.write(request)
                sent = time.monotonic()
            time.sleep(0.0005)
        return None


def filters(regex="", category=None, sphere=None):
    bounds = Bounds(type=0, points=[])
    if sphere is not None:
        x, y, z, r = sphere
        bounds = Bounds(type=3, points=[Vector3(x, y, z), Vector3(r, 0.0, 0.0)])
    cats = [] if category is None else [EntityCategory(category)]
    return EntityFilters(filter=regex, categories=cats, tags=TagsFilter(tags=[], filter_mode=0), bounds=bounds)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("domain", type=int)
    ap.add_argument("out")
    ap.add_argument("--node", default="/world")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("calls", nargs="+")
    a = ap.parse_args()
    dp = DomainParticipant(a.domain)
    guid = int.from_bytes(os.urandom(8), "little") >> 1
    kinds = {
        "features": ("get_simulator_features", GetSimulatorFeaturesRequest, GetSimulatorFeaturesResponse),
        "state": ("get_simulation_state", GetSimulationStateRequest, GetSimulationStateResponse),
        "set": ("set_simulation_state", SetSimulationStateRequest, SetSimulationStateResponse),
        "step": ("step_simulation", StepSimulationRequest, StepSimulationResponse),
        "entities": ("get_entities", GetEntitiesRequest, GetEntitiesResponse),
        "entity": ("get_entity_state", GetEntityStateRequest, GetEntityStateResponse),
        "states": ("get_entities_states", GetEntitiesStatesRequest, GetEntitiesStatesResponse),
        "pose": ("set_entity_state", SetEntityStateRequest, SetEntityStateResponse),
    }
    services = {k: Service(dp, a.node, name, rq, rs, guid) for k, (name, rq, rs) in kinds.items()}
    services["sphere"] = services["entities"]
    services["twist"] = services["pose"]
    report, first = [], True
    deadline = time.monotonic() + a.timeout
    for call in a.calls:
        kind, _, arg = call.partition(":")
        if kind == "sleep":
            time.sleep(float(arg))
            continue
        if kind == "latency":
            times, codes = [], []
            for _ in range(int(arg)):
                got = services["step"].call(deadline, steps=1)
                if got is None:
                    print(f"sim_client: {call}: no answer within {a.timeout} s", file=sys.stderr)
                    return finish(a.out, report, 1)
                times.append(got[1])
                codes.append(got[0].result.result)
            report.append({"call": call, "ms": times, "results": codes})
            continue
        if kind == "poll":
            seconds, _, regex = arg.partition(":")
            times, end = [], time.monotonic() + float(seconds)
            while time.monotonic() < end:
                got = services["states"].call(min(deadline, time.monotonic() + 2.0), filters=filters(regex))
                if got is None:
                    break
                times.append(got[1])
            report.append({"call": call, "ms": times})
            continue
        if kind not in services:
            print(f"sim_client: unknown call {call!r}", file=sys.stderr)
            return 2
        fields = {}
        if kind in ("features", "state"):
            fields = {"structure_needs_at_least_one_member": 0}
        elif kind == "set":
            fields = {"state": SimulationState(STATES[arg] if arg in STATES else int(arg))}
        elif kind == "step":
            fields = {"steps": int(arg)}
        elif kind == "entities":
            regex, _, cat = arg.partition(":")
            fields = {"filters": filters(regex, int(cat) if cat else None)}
        elif kind == "sphere":
            fields = {"filters": filters(sphere=[float(v) for v in arg.split(",")])}
        elif kind == "entity":
            fields = {"entity": arg}
        elif kind == "states":
            fields = {"filters": filters(arg)}
        elif kind in ("pose", "twist"):
            name, _, values = arg.partition(":")
            v = [float(x) for x in values.split(",")]
            zero = Vector3(0.0, 0.0, 0.0)
            pose = Pose(Point(0.0, 0.0, 0.0), Quaternion(0.0, 0.0, 0.0, 1.0))
            twist = Twist(zero, zero)
            if kind == "pose":
                pose = Pose(Point(*v[:3]), Quaternion(*v[3:7]))
            else:
                twist = Twist(Vector3(*v[:3]), Vector3(*v[3:6]))
            state = EntityState(Header(Time(0, 0), "map"), pose, twist, Accel(zero, zero))
            fields = {
                "entity": name,
                "state": state,
                "set_pose": kind == "pose",
                "set_twist": kind == "twist",
                "set_acceleration": False,
            }
        # only a first call that changes nothing is repeated
        repeat = 2.0 if first and kind in ("features", "state", "entities", "entity", "states", "sphere") else None
        got = services[kind].call(deadline, repeat_every=repeat, **fields)
        first = False
        if got is None:
            print(f"sim_client: {call}: no answer within {a.timeout} s", file=sys.stderr)
            return finish(a.out, report, 1)
        reply, ms = got
        report.append({"call": call, "ms": ms, "response": plain(reply)})
        print(f"sim_client: {call}: {json.dumps(plain(reply))[:200]} ({ms:.1f} ms)", file=sys.stderr)
    return finish(a.out, report, 0)


def finish(out, report, code):
    with open(out, "w", encoding="utf-8") as f:
        json.dump({"calls": report}, f, indent=1)
    return code


if __name__ == "__main__":
    sys.exit(main())
