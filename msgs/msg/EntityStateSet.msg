# A simulation_interfaces SetEntityState call the world applied between two steps, recorded on
# /world/set_entity_state at the sim time it took effect (before that step's ticks); resim
# applies it again there. The fields are the request's (simulation_interfaces/srv/SetEntityState).

string entity                             # lander_NNN
simulation_interfaces/EntityState state   # frame map; the header's stamp is ignored
bool set_pose
bool set_twist
bool set_acceleration                     # ignored: accelerations are not set
