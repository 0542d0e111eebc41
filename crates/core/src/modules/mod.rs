//! The deck adapter of the one module the core owns: LOAD (a CSV file into
//! the data base), beside the physics crates' `src/modules/<code>.rs`.

pub mod load;
