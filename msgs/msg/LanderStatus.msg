# Rigid-body model: a lander's actuators and contact state after a step (the world's view).
std_msgs/Header header
uint16 lander_id
# reaction wheel speeds relative to the body (wheels along body x, y, z), rad/s
float64[3] wheel_speed_rad_s
# motor torque commanded on each wheel this step, N m; bit i of `brakes` set: wheel i braked
float64[3] wheel_torque_nm
uint8 brakes
# thruster firing time this step, s
float64 thrust_s
float64 propellant_kg
float64 mass_kg
# bit i set: spike i touches the ground; `sliding`: at least one touching spike slips
uint8 contacts
bool sliding
bool at_rest
# cumulative: propellant burnt (kg), electrical energy used by the wheels (J), hops launched
float64 propellant_used_kg
float64 wheel_energy_j
uint32 hops
