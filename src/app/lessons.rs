//! The lesson player: which lesson and step is open, the student's answers,
//! what entering a step sets (configuration, flight mode, compared presets,
//! sections open and locked), running its action, and the reveal's numbers,
//! taken from the run just flown (the manoeuvre's result) or from the core
//! (the cost of tilt). The windows are in [`crate::app::panels::lesson`].

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::app::config::LiveConfig;
use crate::app::error::AppError;
use crate::app::live::LiveSim;
use crate::app::live::ManoeuvreResult;
use crate::app::sections::Sections;
use crate::app::view::camera::OrbitCamera;
use crate::physics::moments::{tilt_cost, TiltCost};
use crate::studies::lessons::{CameraView, FlightMode, Lesson, Placeholder, Step};

/// Where a student is in each lesson (kept with the session).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Progress {
    /// Lesson id -> the step reached (0-based).
    pub step: BTreeMap<String, usize>,
    /// Lesson id -> step -> the choice made (0-based).
    pub answers: BTreeMap<String, BTreeMap<usize, usize>>,
    /// Lesson ids finished (the last step reached).
    pub finished: Vec<String>,
}

/// Where the open step stands.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Reading, answering; the action has not run.
    #[default]
    Ready,
    /// The action's manoeuvre (or input sequences) is flying.
    Running,
    /// The reveal is shown.
    Revealed,
}

/// The lessons and the one open.
#[derive(Clone, Debug)]
pub struct Lessons {
    /// The shipped lessons, then any dropped or opened ones.
    pub all: Vec<Lesson>,
    /// The open lesson's index in `all` and its step (0-based).
    pub open: Option<(usize, usize)>,
    pub phase: Phase,
    pub progress: Progress,
    /// The lesson list window is shown.
    pub list_open: bool,
    /// The reveal's values, once revealed (placeholder key -> value).
    pub values: BTreeMap<String, f64>,
}

impl Default for Lessons {
    fn default() -> Self {
        Self {
            all: crate::studies::lessons::shipped()
                .into_iter()
                .filter_map(Result::ok)
                .collect(),
            open: None,
            phase: Phase::Ready,
            progress: Progress::default(),
            list_open: false,
            values: BTreeMap::new(),
        }
    }
}

/// What `window.tiltlab.lesson()` gives: the open lesson, its step (1-based),
/// how many steps, the answers given (step, 1-based -> choice, 0-based), the
/// phase and the reveal's values, and every lesson's id and title.
#[derive(Clone, Debug, Default, Serialize)]
pub struct LessonState {
    pub id: Option<String>,
    pub step: usize,
    pub steps: usize,
    pub answered: BTreeMap<usize, usize>,
    pub phase: Phase,
    pub values: BTreeMap<String, f64>,
    /// Every lesson's id, in the list's order.
    pub lessons: Vec<String>,
    /// Their titles, in the same order.
    pub titles: Vec<String>,
}

/// The value of placeholder `p` from a finished manoeuvre's result, the
/// peak rates of the input sequences just flown and the vehicle's cost of tilt.
pub fn value(
    p: &Placeholder,
    result: Option<&ManoeuvreResult>,
    sequence_peaks_rad_s: Option<[f64; 3]>,
    cost: Option<&TiltCost>,
) -> Option<f64> {
    let preset_peak = |r: &ManoeuvreResult| {
        r.presets
            .iter()
            .find(|x| Some(x.preset) == p.preset)
            .and_then(|x| x.peak_rate_rad_s)
    };
    match p.quantity.name {
        "peak_rate_rad_s" => result.map(|r| r.peak_rate_rad_s),
        "peak_rate_deg_s" => result.map(|r| r.peak_rate_rad_s.to_degrees()),
        "peak_cross_rate_rad_s" => result.map(|r| r.peak_cross_rate_rad_s),
        "peak_gyroscopic_n_m" => result.map(|r| r.peak_gyroscopic_n_m),
        "preset_peak_rad_s" => result.and_then(preset_peak),
        "ratio_to_preset" => result.and_then(|r| preset_peak(r).map(|n| r.peak_rate_rad_s / n)),
        "sequence_peak_roll_rate_rad_s" => sequence_peaks_rad_s.map(|w| w[0]),
        "sequence_peak_pitch_rate_rad_s" => sequence_peaks_rad_s.map(|w| w[1]),
        "sequence_peak_yaw_rate_rad_s" => sequence_peaks_rad_s.map(|w| w[2]),
        "lift_lost_n" => cost.map(|c| c.lift_lost_n),
        "hover_power_w" => cost.map(|c| c.hover_power_w),
        "untilted_hover_power_w" => cost.map(|c| c.untilted_hover_power_w),
        "extra_power_w" => cost.map(|c| c.extra_power_w),
        "extra_power_pct" => cost.map(|c| 100.0 * c.extra_power_w / c.untilted_hover_power_w),
        _ => None,
    }
}

/// Reads `#lesson=ID&step=N` (N from 1; none: the first step). `Ok(None)`
/// when the fragment is not a lesson link.
pub fn parse_link(fragment: &str) -> Result<Option<(String, usize)>, AppError> {
    let f = fragment.strip_prefix('#').unwrap_or(fragment);
    let Some(rest) = f.strip_prefix("lesson=") else {
        return Ok(None);
    };
    let (id, step) = match rest.split_once('&') {
        Some((id, s)) => {
            let n = s.strip_prefix("step=").ok_or_else(|| {
                AppError::field("lesson link", "expected `&step=N` after the lesson")
            })?;
            let n: usize = n.parse().ok().filter(|n| *n >= 1).ok_or_else(|| {
                AppError::field(
                    "lesson link: step",
                    format!(
                        "`{}` is not a step number (1, 2, ...)",
                        n.chars().take(12).collect::<String>()
                    ),
                )
            })?;
            (id, n)
        }
        None => (rest, 1),
    };
    if id.is_empty() || id.len() > 40 || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')
    {
        return Err(AppError::field(
            "lesson link: lesson",
            format!(
                "`{}` is not a lesson id",
                id.chars().take(40).collect::<String>()
            ),
        ));
    }
    Ok(Some((id.to_owned(), step)))
}

impl Lessons {
    /// The open lesson and step.
    pub fn current(&self) -> Option<(&Lesson, usize, &Step)> {
        let (l, s) = self.open?;
        let lesson = self.all.get(l)?;
        Some((lesson, s, lesson.steps.get(s)?))
    }

    /// The lesson with this id.
    pub fn find(&self, id: &str) -> Option<usize> {
        self.all.iter().position(|l| l.id == id)
    }

    /// Adds (or replaces, by id) a lesson read from a file, and opens it.
    pub fn add(&mut self, lesson: Lesson) -> usize {
        match self.find(&lesson.id) {
            Some(i) => {
                self.all[i] = lesson;
                i
            }
            None => {
                self.all.push(lesson);
                self.all.len() - 1
            }
        }
    }

    /// The answer given to the open step.
    pub fn answer(&self) -> Option<usize> {
        let (lesson, s, _) = self.current()?;
        self.progress.answers.get(&lesson.id)?.get(&s).copied()
    }

    /// Records the answer to the open step.
    pub fn set_answer(&mut self, choice: usize) {
        if let Some((lesson, s, _)) = self.current() {
            let id = lesson.id.clone();
            self.progress
                .answers
                .entry(id)
                .or_default()
                .insert(s, choice);
        }
    }

    /// Opens lesson `id` at `step` (0-based): sets what the step sets. An
    /// unknown lesson or step is an error naming it, and nothing changes.
    pub fn go(
        &mut self,
        id: &str,
        step: usize,
        live: &mut LiveSim,
        sections: &mut Sections,
    ) -> Result<(), AppError> {
        let l = self.find(id).ok_or_else(|| {
            AppError::field(
                "lesson",
                format!(
                    "no lesson `{}` (known: {})",
                    id.chars().take(40).collect::<String>(),
                    self.all
                        .iter()
                        .map(|l| l.id.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })?;
        let steps = self.all[l].steps.len();
        if step >= steps {
            return Err(AppError::field(
                "lesson step",
                format!(
                    "{} has steps 1 to {steps}, not {}",
                    self.all[l].id,
                    step + 1
                ),
            ));
        }
        let s = self.all[l].steps[step].clone();
        apply_step(&s, live, sections)?;
        self.open = Some((l, step));
        self.phase = Phase::Ready;
        self.values.clear();
        let id = self.all[l].id.clone();
        self.progress.step.insert(id.clone(), step);
        if step + 1 == steps && !self.progress.finished.contains(&id) {
            self.progress.finished.push(id);
        }
        if s.action.is_none() && s.predict.is_none() && s.reveal.is_some() {
            self.reveal(live);
        }
        Ok(())
    }

    /// Closes the lesson (the sections it locked are unlocked).
    pub fn close(&mut self, sections: &mut Sections) {
        self.open = None;
        self.phase = Phase::Ready;
        sections.set_locked(&[]);
    }

    /// Runs the open step's action: its camera and time scale, then its
    /// manoeuvre (the reveal waits for its result); without one, reveals.
    pub fn run(&mut self, live: &mut LiveSim, camera: &mut OrbitCamera) {
        let Some((_, _, step)) = self.current() else {
            return;
        };
        let action = step.action.clone().unwrap_or_default();
        if let Some(view) = action.camera {
            *camera = camera_for(view);
        }
        if let Some(ts) = action.time_scale {
            live.time_scale = ts;
        }
        if let Some(t) = &action.sequences {
            let listed = crate::app::live::read_sequences(
                t,
                "action.sequences",
                live.vehicle().motors.len(),
            )
            .and_then(|list| live.set_sequences(list));
            match listed {
                Ok(()) => {
                    live.fly_sequences();
                    self.phase = if live.sequence_play().is_some() {
                        Phase::Running
                    } else {
                        Phase::Ready
                    };
                }
                Err(e) => live.notice = Some(format!("this step's sequences: {e}")),
            }
            return;
        }
        match action.manoeuvre {
            Some(m) => {
                live.result = None;
                live.start_manoeuvre(m);
                live.paused = false;
                self.phase = if live.manoeuvre().is_some() {
                    Phase::Running
                } else {
                    Phase::Ready
                };
            }
            None => self.reveal(live),
        }
    }

    /// Each frame: a running step reveals once its manoeuvre has its result.
    pub fn after_frame(&mut self, live: &LiveSim) {
        let sequences_done = live.sequence_play().is_none()
            && self
                .current()
                .and_then(|(_, _, s)| s.action.as_ref())
                .is_some_and(|a| a.sequences.is_some());
        if self.phase == Phase::Running && (live.result.is_some() || sequences_done) {
            self.reveal(live);
        }
    }

    /// Fills the reveal's values from the run just flown and the core.
    fn reveal(&mut self, live: &LiveSim) {
        let Some((_, _, step)) = self.current() else {
            return;
        };
        let text = format!("{}\n{}", step.text, step.reveal.clone().unwrap_or_default());
        let cost = tilt_cost(live.vehicle(), live.environment()).ok();
        self.values = crate::studies::lessons::placeholders(&text)
            .unwrap_or_default()
            .iter()
            .filter_map(|p| {
                value(
                    p,
                    live.result.as_ref(),
                    live.sequence_peaks_rad_s,
                    cost.as_ref(),
                )
                .map(|v| (p.key.clone(), v))
            })
            .collect();
        self.phase = Phase::Revealed;
    }

    /// The state `window.tiltlab.lesson()` gives.
    pub fn state(&self) -> LessonState {
        let lessons = self.all.iter().map(|l| l.id.clone()).collect();
        let titles = self.all.iter().map(|l| l.title.clone()).collect();
        match self.current() {
            Some((lesson, s, _)) => LessonState {
                id: Some(lesson.id.clone()),
                step: s + 1,
                steps: lesson.steps.len(),
                answered: self
                    .progress
                    .answers
                    .get(&lesson.id)
                    .map(|a| a.iter().map(|(k, v)| (k + 1, *v)).collect())
                    .unwrap_or_default(),
                phase: self.phase,
                values: self.values.clone(),
                lessons,
                titles,
            },
            None => LessonState {
                lessons,
                titles,
                ..LessonState::default()
            },
        }
    }
}

/// What entering a step sets: a preset (or a scenario's vehicle) from its
/// trim, the flight mode, the compared presets, the sections open and locked.
fn apply_step(s: &Step, live: &mut LiveSim, sections: &mut Sections) -> Result<(), AppError> {
    // A manoeuvre held from the step before gives back what it changed first.
    if live.manoeuvre().is_some() {
        live.keep_flying();
    }
    if let Some(p) = s.preset {
        live.set_config(LiveConfig::preset(p))?;
        live.back_to_trim();
    }
    if let Some(text) = &s.scenario {
        let sc = crate::studies::lessons::step_scenario(text)
            .map_err(|e| AppError::from(e).context("the step's scenario"))?;
        live.set_config(LiveConfig::from_scenario(&sc)?)?;
        live.back_to_trim();
        if !sc.run.sequences.is_empty() {
            live.set_sequences(sc.run.sequences.clone())?;
        }
    }
    live.result = None;
    live.compare_presets(&s.compare)?;
    if let Some(mode) = s.flight_mode {
        live.set_stabilised(mode == FlightMode::Stabilised)?;
    }
    if !s.open.is_empty() {
        sections.set_open(&s.open);
    }
    sections.set_locked(&s.lock);
    Ok(())
}

/// The camera for a lesson's view, following the vehicle.
pub fn camera_for(view: CameraView) -> OrbitCamera {
    let base = OrbitCamera::default();
    let (yaw_rad, pitch_rad) = match view {
        CameraView::Default => (base.yaw_rad, base.pitch_rad),
        CameraView::Top => (0.0, 1.45),
        CameraView::Behind => (0.0, 0.12),
        CameraView::Side => (std::f32::consts::FRAC_PI_2, 0.12),
    };
    OrbitCamera {
        yaw_rad,
        pitch_rad,
        follow: true,
        ..base
    }
}
