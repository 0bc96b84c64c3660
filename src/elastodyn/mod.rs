//! ElastoDyn's mode shapes from a blade: the blade ElastoDyn expects them
//! on ([`mod@recipe`]), the constrained polynomial of a shape ([`fit`]), and
//! the frequency a polynomial implies ([`rayleigh`]). The request that
//! solves and fits is [`crate::front::elastodyn`].

pub mod fit;
pub mod rayleigh;
pub mod recipe;

pub use fit::{FitError, PolyFit};
pub use rayleigh::Direction;
pub use recipe::{recipe, Dropped};
