# One laser-rangefinder return: the nearest point of an obstacle (or wall) within R_s,
# as an offset from the lander in the map frame, metres.
uint8 KIND_OBSTACLE=0
uint8 KIND_WALL=1
uint8 kind
geometry_msgs/Vector3 offset
