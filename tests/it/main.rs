//! The library's integration tests, one binary (linking one test binary per
//! file dominated test time on 2 cores). `no_default_features` also runs
//! without the text front end:
//! `cargo test -p auxblade --no-default-features --test it`.

#[cfg(feature = "text")]
mod allocation;
#[cfg(feature = "text")]
mod artefacts;
/// The axial field of a blade that stretches.
#[cfg(feature = "text")]
mod axial_field;
#[cfg(feature = "text")]
mod blade_model;
#[cfg(feature = "text")]
mod certtest;
#[cfg(feature = "text")]
mod common;
#[cfg(feature = "text")]
mod components;
/// Structural damping as ElastoDyn applies it.
#[cfg(feature = "text")]
mod damping;
#[cfg(feature = "text")]
mod eigen_methods;
/// ElastoDyn's blade mode shapes.
#[cfg(feature = "text")]
mod elastodyn;
#[cfg(feature = "text")]
mod error_estimate;
#[cfg(feature = "text")]
mod floquet;
/// Distributed loads on field quantities: foundations and added mass.
#[cfg(feature = "text")]
mod foundation;
/// Joints anywhere on the blade.
#[cfg(feature = "text")]
mod joints;
#[cfg(feature = "text")]
mod macro_vs_text;
mod no_default_features;
#[cfg(feature = "text")]
mod paper_figures;
#[cfg(feature = "text")]
mod paper_rows;
#[cfg(feature = "text")]
mod paper_table1;
#[cfg(feature = "text")]
mod point_mass;
/// Real blades through the BModes and ElastoDyn readers.
#[cfg(feature = "text")]
mod real_blades;
#[cfg(feature = "text")]
mod reference;
/// Time, frequency and periodic response.
#[cfg(feature = "text")]
mod response;
#[cfg(feature = "text")]
mod robustness_input;
#[cfg(feature = "text")]
mod robustness_numeric;
/// Rotors of identical blades on a hub.
#[cfg(feature = "text")]
mod rotor;
#[cfg(feature = "text")]
mod shapes;
#[cfg(feature = "text")]
mod stiff_springs;
/// Tilts of the fixed frame and rows in `psi`: swashplates and gimbals.
#[cfg(feature = "text")]
mod swashplate;
#[cfg(feature = "text")]
mod sweep;
/// Pretwist and cg offsets against the FE reference.
/// The tip body and the tension-centre offset.
#[cfg(feature = "text")]
mod tip_body;
mod tower;
#[cfg(feature = "text")]
mod twist;
// WindIO and BeamDyn 6×6 sections.
#[cfg(feature = "text")]
mod windio;
