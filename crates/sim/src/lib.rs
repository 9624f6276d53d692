//! Closed-loop evaluation of the on-board laws on the free-floating space manipulator
//! (Section IV of the paper): the desired trajectory (40)–(41), the true plant (the full
//! ffsms model with panel and slosh and every parameter off by up to ±20 %), joint
//! measurement noise, the sampled-data loop with zero-order-held torques, the metrics of the
//! four criteria, Monte Carlo statistics, reports and SVG plots like Figs. 3–4.
//!
//! * [`trajectory`] — (40)–(41).
//! * [`scenario`] — `designs/scenario.ron`.
//! * [`plant`] — plant description → ffsms parameters, perturbation.
//! * [`law`] — controller file → runtime law.
//! * [`closed_loop`] — one run; [`record`], [`metrics`]: what it measures.
//! * [`run`] — a run set up from a scenario and a controller file (`xtask simulate`).
//! * [`study`] — the trade-off study over the designs (`xtask evaluate`), [`monte_carlo`];
//!   [`campaign`]: its Monte Carlo split into shards over machines, and their merge.
//! * [`analysis`] — the frequency-domain views of an H∞ controller file (`xtask analyze`).
//! * [`report`], [`plot`]: `reports/<run>/`.
//! * [`sweep`] — the trade-off sweep over a design's weights (`xtask sweep`).

#![warn(missing_docs)]

pub mod analysis;
pub mod campaign;
pub mod closed_loop;
pub mod complexity;
mod error;
pub mod law;
pub mod metrics;
pub mod monte_carlo;
pub mod noise;
pub mod plant;
pub mod plot;
pub mod record;
pub mod report;
pub mod run;
pub mod scenario;
pub mod spatial;
pub mod study;
pub mod sweep;
pub use ffsms::trajectory;

pub use error::SimError;
