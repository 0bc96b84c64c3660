//! auxblade: auxiliary conditions for rotor-blade dynamics.
pub mod blade;
pub mod reference;
