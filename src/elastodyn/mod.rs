//! ElastoDyn's mode shapes from a blade: the blade ElastoDyn expects them
//! on ([`mod@recipe`]), the constrained polynomial of a shape ([`fit`]), and
//! the frequency a polynomial implies ([`rayleigh`]), and the mode-shape
//! lines of an ElastoDyn file read and rewritten ([`deck`]). The request that
//! solves and fits is [`crate::front::elastodyn`].

pub mod deck;
pub mod fit;
pub mod rayleigh;
pub mod recipe;

pub use deck::{DeckError, DeckShape};
pub use fit::{FitError, PolyFit};
pub use rayleigh::Direction;
pub use recipe::{recipe, Dropped};
