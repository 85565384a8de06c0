# Lockstep answer: lander `lander_id` to the world for step `step`.
std_msgs/Header header
uint64 step
uint16 lander_id
# planar model: the planner's net virtual force, map frame, newtons (eq 11)
geometry_msgs/Vector3 force
# the beacon this lander broadcasts this step
Beacon beacon
# status for the mothership
LanderReport report
