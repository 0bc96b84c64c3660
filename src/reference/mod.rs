//! Independent reference solutions.
