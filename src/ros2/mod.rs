//! ROS 2 adapter (cargo feature `ros2`): `tiltpad ros2` runs the time-domain model as a node.
//!
//! Topics (namespace `ns`, default `/tiltpad`; SI units, REP 103; frame `tiltpad_bearing`: origin at
//! the bearing centre, x and y as in the bearing file, z along the shaft):
//!
//! | topic | type | content |
//! |---|---|---|
//! | `ns/pads` | sensor_msgs/JointState | one joint per pad `pad_k`: tilt [rad], tilt rate [rad/s], effort = the pad's radial film load [N] (what its pivot carries) |
//! | `ns/journal/position` | geometry_msgs/PointStamped | journal centre [m] |
//! | `ns/journal/velocity` | geometry_msgs/Vector3Stamped | journal velocity [m/s] |
//! | `ns/bearing_force` | geometry_msgs/WrenchStamped | film force on the journal [N] |
//! | `/diagnostics` | diagnostic_msgs/DiagnosticArray | OK / WARN (film near the stop limit, behind real time) / ERROR (stopped), with minimum film, maximum pressure, power loss and inlet/side/outlet flow |
//! | `/clock` | rosgraph_msgs/Clock | simulated time (for `use_sim_time` nodes) |
//! | `ns/cmd/speed` (sub) | std_msgs/Float64 | shaft speed [rad/s] |
//! | `ns/cmd/external_force`, `ns/cmd/static_load` (sub) | geometry_msgs/Vector3 | force on the journal [N] (x, y; z = 0) |
//!
//! QoS: state topics reliable + transient-local, keep last 10 (every subscriber profile matches,
//! sensor-data included, and late joiners get the latest state); `/diagnostics` and commands
//! reliable + volatile, keep last 10; `/clock` reliable + volatile, keep last 1.

pub mod messages;
mod node;

pub use node::{Options, Pace, Summary, run};
