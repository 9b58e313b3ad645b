//! `lacs-network`: robot networks with communication delays (Chapters 6–7).
#![warn(missing_docs)]

pub mod conditions;
pub mod error;
pub mod graph;

pub use error::NetworkError;
pub use graph::{Digraph, Edge, GraphInfo};
pub mod linear;
pub mod links;
pub mod metrics;
pub mod network_loop;
pub mod reference;
pub mod run;
pub mod testbed;
