//! The filter side of the navigator (docs/physics.md §10.6): the [`Eskf`] behind
//! [`FilterJob`]s, so that it can run in a task of its own, at a lower priority than the
//! navigation updates. [`FilterStage::run`] is the whole of it: take the previous
//! correction if the loop applied it, then start, or propagate, measure and hand back the
//! correction.

use crate::filter::{Eskf, FilterError, Update};

use super::job::{Feedback, FilterJob, FilterOutcome, FilterSummary, JobKind, Measurement};
use super::{NavigatorConfig, NavigatorConfigError, NavigatorError};
use crate::filter::FilterConfig;

/// The filter behind the jobs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FilterStage {
    cfg: FilterConfig,
    filter: Option<Eskf>,
    /// The last outcome handed back a correction that the loop has not confirmed yet.
    pending_take: bool,
    /// The id of the last job run.
    last_job: Option<u32>,
}

impl FilterStage {
    /// The stage of `cfg`'s filter (the whole configuration validated).
    pub fn new(cfg: &NavigatorConfig) -> Result<Self, NavigatorConfigError> {
        cfg.validate()?;
        Ok(Self {
            cfg: cfg.filter,
            filter: None,
            pending_take: false,
            last_job: None,
        })
    }

    /// Does one job (module doc). Never panics; a refusal is in the outcome.
    pub fn run(&mut self, job: &FilterJob) -> FilterOutcome {
        if job.take_previous {
            self.confirm_applied();
        }
        // An unconfirmed correction stays in x (the loop refused it), as inline.
        self.pending_take = false;
        self.last_job = Some(job.id);
        FilterOutcome {
            id: job.id,
            result: self.work(&job.kind),
        }
    }

    /// The loop applied the correction of the last outcome: take it out of the error state
    /// (done by [`FilterStage::run`] when the next job says so; inline callers confirm at
    /// once).
    pub fn confirm_applied(&mut self) {
        if self.pending_take {
            if let Some(f) = self.filter.as_mut() {
                f.take_correction();
            }
            self.pending_take = false;
        }
    }

    fn work(&mut self, kind: &JobKind) -> Result<super::job::StepResult, NavigatorError> {
        match *kind {
            JobKind::Start { lat_rad, height_m } => {
                let f = Eskf::new(&self.cfg, lat_rad, height_m)
                    .map_err(|_| NavigatorError::Filter(FilterError::Diverged))?;
                let summary = summary(&f);
                self.filter = Some(f);
                Ok(super::job::StepResult {
                    propagated: false,
                    update: None,
                    correction: None,
                    summary,
                })
            }
            JobKind::Step {
                propagation,
                v_n_m_per_s,
                position,
                measurement,
                feedback,
                gap_attitude_var_rad2,
            } => {
                let Some(f) = self.filter.as_mut() else {
                    return Err(NavigatorError::FilterNotRunning);
                };
                if let Some(p) = &propagation {
                    f.propagate(p).map_err(NavigatorError::Filter)?;
                }
                if gap_attitude_var_rad2 > 0.0 {
                    f.add_attitude_variance(gap_attitude_var_rad2)
                        .map_err(NavigatorError::Filter)?;
                }
                let update: Option<Update> = match measurement {
                    Measurement::None => None,
                    Measurement::Velocity {
                        v_ref_n_m_per_s,
                        sigma_m_per_s,
                    } => Some(f.velocity(&v_n_m_per_s, &v_ref_n_m_per_s, sigma_m_per_s)),
                    Measurement::Position { fix, sigma_m } => {
                        Some(f.position(&position, &fix, sigma_m, Some(sigma_m)))
                    }
                }
                .transpose()
                .map_err(NavigatorError::Filter)?;
                let give = match feedback {
                    Feedback::Always => true,
                    Feedback::IfAccepted => update.is_some_and(|u| u.is_accepted()),
                    Feedback::Never => false,
                };
                let correction = give.then(|| f.correction());
                self.pending_take = give;
                Ok(super::job::StepResult {
                    propagated: propagation.is_some(),
                    update,
                    correction,
                    summary: summary(f),
                })
            }
        }
    }

    /// The id of the last job run ([`super::Front::last_issued`] equals it when the two
    /// halves are consistent, e.g. for a checkpoint of both).
    pub fn last_job(&self) -> Option<u32> {
        self.last_job
    }

    /// The filter, once started.
    pub fn filter(&self) -> Option<&Eskf> {
        self.filter.as_ref()
    }
}

fn summary(f: &Eskf) -> FilterSummary {
    FilterSummary {
        sigma_attitude_rad: f.sigma_attitude_rad().into(),
        sigma_drift_s_rad_per_s: f.sigma_drift_s_rad_per_s().into(),
        sigma_bias_s_m_per_s2: f.sigma_bias_s_m_per_s2().into(),
    }
}
