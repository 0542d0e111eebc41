//! Shared data handling for anopp: the primary constants of manual 2.1
//! Table II (with the NOTES corrections), SI/U.S. unit handling, the
//! 1/3-octave band set, named tables with CSV input/output, n-dimensional
//! gridded tables, and the module interface every ANOPP functional module
//! implements.
//!
//! The crate holds no physics beyond constants; it is what lets the physics
//! crates exchange plain tables with the executive.

pub mod bands;
pub mod constants;
pub mod csvio;
pub mod error;
pub mod fill;
pub mod flight_path;
pub mod grid;
pub mod limits;
pub mod module;
pub mod modules;
pub mod params;
pub mod schema;
pub mod source_variables;
pub mod table;
pub mod units;
pub mod value;
pub mod vmath;

pub use error::{Error, ErrorKind, Result};
pub use flight_path::{FlightPath, FlightPoint};
pub use grid::Grid;
pub use module::{Context, Module, ParamKind, ParamSpec, Params, Severity, TableSlot};
pub use source_variables::{SourceState, SourceVariables};
pub use table::{Column, ColumnData, Labels, LabelsBuilder, Table};
pub use units::{Dim, UnitSystem};
pub use value::{Location, Value};
