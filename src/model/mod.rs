//! The physics being simulated, as plain values: mesh and sections, supports, road, vehicles, travel, the scenario. No file is read here.

pub mod contact_kinematics;
pub mod damage;
pub mod damping_ratio;
pub mod direction;
pub mod dof_map;
pub mod en1991_damping;
pub mod hermite;
pub mod mesh;
pub mod method_choice;
pub mod road;
pub mod road_synthesis;
pub mod run_params;
pub mod scenario;
pub mod support;
pub mod traffic;
pub mod vehicle;
pub mod weighting;
