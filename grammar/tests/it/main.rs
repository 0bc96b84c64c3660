//! The grammar crate's integration tests, one binary (linking one test
//! binary per file dominated test time on 2 cores).

mod errors;
mod generated;
mod golden;
mod parser;
mod props;
mod scaling;
