//! auxblade: auxiliary conditions for rotor-blade dynamics.
pub mod basis;
pub mod blade;
pub mod recovery;
pub mod reference;
pub mod structural;
