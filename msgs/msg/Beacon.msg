# A lander's radio beacon, as broadcast in its action for step k and delivered by the
# world's channel model (range R_c) in the tick for step k+1. Positions in the map frame, metres.
uint16 lander_id
geometry_msgs/Point position
float64 heading_rad
uint16 degree
