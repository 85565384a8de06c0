"""Standard ROS 2 message types as IDL structs for Cyclone DDS (PyPI `cyclonedds`), written from
the Jazzy `.msg` texts the way rosidl generates them for DDS (module `pkg::msg::dds_`, struct
`Name_`), independently of the Rust definitions. Shared by the Cyclone DDS test peers
(`cyclone_peer.py`, `sim_client.py`).
"""

# No `from __future__ import annotations`: cyclonedds.idl resolves string annotations such as
# "types.int32" against the wrong `types` module.
from dataclasses import dataclass

from cyclonedds.idl import IdlStruct
from cyclonedds.idl import types


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: types.int32
    nanosec: types.uint32


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: types.float64
    y: types.float64
    z: types.float64


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: types.float64
    y: types.float64
    z: types.float64


@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: types.float64
    y: types.float64
    z: types.float64
    w: types.float64


@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point
    orientation: Quaternion


@dataclass
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3
    angular: Vector3


@dataclass
class Accel(IdlStruct, typename="geometry_msgs::msg::dds_::Accel_"):
    linear: Vector3
    angular: Vector3
