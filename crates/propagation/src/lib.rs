//! Propagation physics of anopp: atmospheric absorption (ABS, manual 3.1),
//! ground reflection (GRA, 3.2), geometry (GEO, 2.2), propagation (PRO,
//! 5.1), suppression (SUP, 5.2), and their deck modules. Each physics
//! module is plain functions on plain numbers; `modules::<code>` turns them
//! into tables for the data base.

pub mod absorption;
pub mod chain;
pub mod geo;
pub mod ground;
pub mod ground_cache;
mod ground_memo;
pub mod ground_table;
pub mod lateral;
pub mod modules;
pub mod pro;
pub mod shielding;
pub mod source_range;
pub mod source_table;
pub mod subbands;
pub mod sup;
pub mod tones;
pub mod vmath;

pub use modules::abs::Abs;
pub use modules::geo::Geo;
pub use modules::gra::Gra;
pub use modules::pro::Pro;
pub use modules::sup::Sup;
