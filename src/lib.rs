//! Hydraulic automatic tensioner of an engine timing-chain drive (Feng, Yang, Wang), as a
//! library and as an FMI 2.0 Co-Simulation FMU.
//!
//! Data flows one way:
//! - [`variables`]: the one table of variables and parameters (names, value references, units,
//!   start values with their sources);
//! - [`model`]: the physics, state equations and outputs, knowing nothing of FMI or the rig;
//! - [`solver`]: the stiff integrator with events;
//! - [`simulation`]: model plus integrator, the object both the FMU and the rig drive;
//! - [`rig`]: the sinusoidal test-rig experiments of the paper;
//! - [`fmi2`]: the FMI 2.0 Co-Simulation C API over [`simulation`];
//! - [`paper`]: the published cases of Section 3.2 as rig experiments;
//! - [`model_description`]: `modelDescription.xml` generated from [`variables`] (FMI 2.0;
//!   [`model_description_fmi3`] the FMI 3.0 one, [`terminals_and_icons`] its plunger terminals);
//! - [`param_file`]: parameter sets as JSON files keyed by the FMI names, generated and read.

pub mod bench;
pub mod fmi2;
pub mod fmi3;
pub mod force_driven;
pub mod leakdown;
pub mod model;
pub mod model_description;
pub mod model_description_fmi3;
pub mod paper;
pub mod param_file;
pub mod plant;
pub mod rig;
pub mod simulation;
pub mod solver;
pub mod stroke_record;
pub mod terminals_and_icons;
pub mod variables;

pub use simulation::Simulation;
pub use variables::Params;
