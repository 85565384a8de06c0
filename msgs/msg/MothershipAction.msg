# Lockstep answer: the mothership to the world for step `step`.
std_msgs/Header header
uint64 step
# true when `mission` is a new command to broadcast to every lander
bool issue_mission
Mission mission
