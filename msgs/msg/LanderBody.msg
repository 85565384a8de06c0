# Rigid-body model: a lander's own state from its sensors and navigation at the start of a step.
# Positions and velocities in the `map` frame (the site's tangent-plane chart, z along the local
# vertical), relative to the rotating terrain.
geometry_msgs/Point position
geometry_msgs/Vector3 velocity
# map_from_body
geometry_msgs/Quaternion orientation
# gyro: body rates relative to the terrain, body axes, rad/s
geometry_msgs/Vector3 angular_velocity
# accelerometer: non-gravitational specific force, body axes, m/s^2
geometry_msgs/Vector3 specific_force
# reaction wheel speeds relative to the body (wheels along body x, y, z), rad/s
float64[3] wheel_speed_rad_s
float64 propellant_kg
float64 mass_kg
# bit i set: spike i touches the ground
uint8 contacts
# effective gravity (gravity + centrifugal) at the lander from the onboard model, map frame, m/s^2
geometry_msgs/Vector3 gravity
# local escape speed from the onboard model, m/s
float64 escape_speed_m_s
