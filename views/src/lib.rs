//! Pure views of the cores for the wire, with no I/O and no middleware: the conversions between
//! the cores' domain types and the `lander_msgs` wire types, the ROS names users see, the
//! world's standard ROS messages (`/tf`, odometry, IMU, markers, diagnostics, the impact
//! topics), `summary.json`, the lander's and the mothership's answers to their ticks, and the
//! world's side of the lockstep and of the `simulation_interfaces` services. The nodes publish and write what these functions return.

pub mod convert;
pub mod names;
pub mod outbox;
pub mod roles;
pub mod sim_control;
pub mod summary;
pub mod world;
pub mod world_role;
