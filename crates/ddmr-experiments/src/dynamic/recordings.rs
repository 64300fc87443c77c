//! Recordings of the dynamic-worlds runs: one animated HTML page and/or
//! one MCAP file per run, written as the runs finish.

use std::path::PathBuf;

use ddmr_navigation::{NavigationRecord, Prediction};
use ddmr_recording::Recording;

use crate::ExperimentError;
use crate::dynamic::DynamicWorld;

/// Which recordings to write, and where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Recordings {
    /// The directory the files go to (created when missing).
    pub dir: PathBuf,
    /// Write the animated HTML page of every run.
    pub html: bool,
    /// Write the MCAP file of every run.
    pub mcap: bool,
}

impl Recordings {
    /// The file stem of a run: `{world}-{planner}-{follower}-{prediction}`.
    pub fn stem(world: &str, planner: &str, follower: &str, prediction: &str) -> String {
        format!("{world}-{planner}-{follower}-{prediction}")
    }

    /// Writes the recordings of one run.
    ///
    /// # Errors
    /// [`ExperimentError::Io`] if the directory cannot be made,
    /// [`ExperimentError::Recording`] if a file cannot be written.
    pub(crate) fn write(
        &self,
        w: &DynamicWorld,
        ids: [&str; 3],
        prediction: Prediction,
        rec: &NavigationRecord,
    ) -> Result<(), ExperimentError> {
        if !self.html && !self.mcap {
            return Ok(());
        }
        std::fs::create_dir_all(&self.dir).map_err(|source| ExperimentError::Io {
            path: self.dir.display().to_string(),
            source,
        })?;
        let [planner, follower, predicted] = ids;
        let stem = Self::stem(&w.name, planner, follower, predicted);
        let s = &w.scenario;
        let recording = Recording::new(s.world(), rec)?
            .with_goal(s.goal())
            .with_prediction(prediction)
            .with_title(format!("{}: {planner}, {follower}, {predicted} prediction", w.name));
        if self.html {
            recording.write_html(self.dir.join(format!("{stem}.html")))?;
        }
        if self.mcap {
            recording.write_mcap(self.dir.join(format!("{stem}.mcap")))?;
        }
        Ok(())
    }
}
