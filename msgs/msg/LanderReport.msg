# What a lander tells the mothership about itself (through the world's channel).
uint16 lander_id
uint64 step
geometry_msgs/Point position
uint16 degree
bool settled
