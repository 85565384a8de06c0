cmake_minimum_required(VERSION 3.8)
project(lander_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)
find_package(simulation_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Beacon.msg"
  "msg/DataRecord.msg"
  "msg/EntityStateSet.msg"
  "msg/EvaluationReply.msg"
  "msg/EvaluationRequest.msg"
  "msg/EvaluationWorker.msg"
  "msg/ImpactEvent.msg"
  "msg/ImpactStatus.msg"
  "msg/LanderAction.msg"
  "msg/LanderBody.msg"
  "msg/LanderReport.msg"
  "msg/LanderStatus.msg"
  "msg/LanderTick.msg"
  "msg/Mission.msg"
  "msg/MothershipAction.msg"
  "msg/MothershipTick.msg"
  "msg/RangeReading.msg"
  "msg/SwarmMetrics.msg"
  DEPENDENCIES builtin_interfaces geometry_msgs std_msgs simulation_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
