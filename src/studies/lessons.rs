//! Guided lessons (`assets/lessons/*.toml`): a title, then steps. A step has
//! text (Markdown), a configuration (a preset, flight mode, compared presets),
//! which side-panel sections are open and which are locked, an optional
//! action (one of the paper's manoeuvres or input sequences, a camera view, a time scale), an
//! optional prediction asked before the action runs, and a reveal whose
//! numbers come from the run just flown through placeholders such as
//! `{peak_rate_rad_s}` or `{ratio_to_preset:normal}`, never typed in.
//!
//! [`Lesson::from_toml`] reads one and [`Lesson::check`] checks it: the keys
//! and the section names, every configuration trims, every placeholder names
//! a quantity the step can give, the choices are well formed. Errors name the
//! step and the key (`step[2].reveal`).

use serde::{Deserialize, Serialize};

use crate::formats::FormatError;
use crate::physics::presets::Preset;
use crate::physics::trim::trim;
use crate::physics::Environment;
use crate::studies::experiments::Experiment;
pub use crate::studies::quantities::{Quantity, QUANTITIES};

/// The side panel's sections, by the names a lesson (and a share link) opens.
pub const SECTION_NAMES: [&str; 16] = [
    "Flight mode",
    "Manoeuvres (paper, from trim)",
    "Motor speeds",
    "Tilts and spins",
    "Frame geometry (top view)",
    "Propellers (CT, CP)",
    "Vehicle",
    "Control effectiveness",
    "Why it turns (moment parts)",
    "Mixer (moment to motor speeds)",
    "Input sequences",
    "Compare configurations",
    "Tilt sweep",
    "Validation replay (flight log)",
    "View",
    "Share and keep",
];

/// The lessons shipped with the app: (file name, text).
pub const SHIPPED: [(&str, &str); 6] = [
    (
        "plain-quad-yaw.toml",
        include_str!("../../assets/lessons/plain-quad-yaw.toml"),
    ),
    (
        "vtail-yaw.toml",
        include_str!("../../assets/lessons/vtail-yaw.toml"),
    ),
    (
        "dihedral.toml",
        include_str!("../../assets/lessons/dihedral.toml"),
    ),
    (
        "cost-of-tilt.toml",
        include_str!("../../assets/lessons/cost-of-tilt.toml"),
    ),
    (
        "gyroscopic.toml",
        include_str!("../../assets/lessons/gyroscopic.toml"),
    ),
    (
        "vtail-controller.toml",
        include_str!("../../assets/lessons/vtail-controller.toml"),
    ),
];

/// One lesson.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    /// Its key in links (`#lesson=vtail-yaw`): letters, digits and `-`.
    pub id: String,
    pub title: String,
    /// One line for the lesson list.
    pub summary: String,
    #[serde(rename = "step")]
    pub steps: Vec<Step>,
}

/// How the vehicle flies during a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlightMode {
    /// The motor speeds as set (the paper's experiments).
    OpenLoop,
    /// The stabilising controller holds attitude and height.
    Stabilised,
}

/// Where the camera looks from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CameraView {
    /// The app's default, from behind and above.
    Default,
    /// From straight above (yaw shows best).
    Top,
    /// From behind, level (roll shows best).
    Behind,
    /// From the side, level (pitch shows best).
    Side,
}

/// One step of a lesson.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    pub title: String,
    /// Markdown.
    pub text: String,
    /// The configuration to fly (from its own trim); none keeps the current one.
    #[serde(default)]
    pub preset: Option<Preset>,
    /// Or a scenario's vehicle, options and input sequences: a scenario file's
    /// text (README, "Scenario files"), flown from its trim.
    #[serde(default)]
    pub scenario: Option<String>,
    #[serde(default)]
    pub flight_mode: Option<FlightMode>,
    /// Presets flown beside it as ghosts (none: the ghosts are removed).
    #[serde(default)]
    pub compare: Vec<Preset>,
    /// Sections open during the step (the others closed); none leaves them.
    #[serde(default)]
    pub open: Vec<String>,
    /// Sections shown but locked (their controls cannot be changed).
    #[serde(default)]
    pub lock: Vec<String>,
    #[serde(default)]
    pub action: Option<Action>,
    /// Asked before the action runs.
    #[serde(default)]
    pub predict: Option<Predict>,
    /// Shown after the action (Markdown, with placeholders).
    #[serde(default)]
    pub reveal: Option<String>,
}

/// What a step does when the student presses "Run it".
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Action {
    /// One of the paper's manoeuvres, flown from trim.
    #[serde(default)]
    pub manoeuvre: Option<Experiment>,
    #[serde(default)]
    pub camera: Option<CameraView>,
    /// Simulated seconds per wall second (0.05 to 4).
    #[serde(default)]
    pub time_scale: Option<f64>,
    /// Input sequences flown from trim (the scenario file's tables:
    /// `[step.action.sequences]` with `doublets = [{axis = "yaw", ...}]`).
    #[serde(default)]
    pub sequences: Option<crate::formats::scenario::SequenceTables>,
}

/// A question asked before the action runs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Predict {
    pub question: String,
    pub choices: Vec<String>,
    /// The choice the model gives (0-based).
    pub answer: usize,
}

/// A placeholder found in a reveal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Placeholder {
    /// `ratio_to_preset:normal`, as written.
    pub key: String,
    pub quantity: Quantity,
    pub preset: Option<Preset>,
}

/// The placeholders of `text` (each `{...}`), or what is wrong with one.
pub fn placeholders(text: &str) -> Result<Vec<Placeholder>, String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(open) = rest.find('{') {
        let after = &rest[open + 1..];
        let close = after
            .find('}')
            .ok_or_else(|| format!("a '{{' without its '}}' near \"{}\"", clip(&rest[open..])))?;
        let key = &after[..close];
        let (name, arg) = match key.split_once(':') {
            Some((n, a)) => (n, Some(a)),
            None => (key, None),
        };
        let quantity = QUANTITIES
            .iter()
            .find(|q| q.name == name)
            .copied()
            .ok_or_else(|| {
                format!(
                    "unknown placeholder {{{}}} (known: {})",
                    clip(key),
                    QUANTITIES.map(|q| q.name).join(", ")
                )
            })?;
        let preset = match (quantity.takes_preset, arg) {
            (true, Some(a)) => Some(a.parse::<Preset>().map_err(|e| format!("{{{key}}}: {e}"))?),
            (true, None) => return Err(format!("{{{name}}} needs a preset: {{{name}:normal}}")),
            (false, Some(_)) => return Err(format!("{{{name}}} takes no argument")),
            (false, None) => None,
        };
        out.push(Placeholder {
            key: key.to_owned(),
            quantity,
            preset,
        });
        rest = &after[close + 1..];
    }
    Ok(out)
}

fn clip(s: &str) -> String {
    s.chars().take(30).collect()
}

/// `text` with each placeholder replaced by its value from `value` (by key),
/// or "(not flown yet)" where it has none.
pub fn fill(text: &str, value: impl Fn(&Placeholder) -> Option<f64>) -> String {
    let Ok(found) = placeholders(text) else {
        return text.to_owned();
    };
    let mut out = text.to_owned();
    for p in found {
        let shown = match value(&p) {
            Some(v) if v.is_finite() => format!("{v:.*}", p.quantity.decimals),
            _ => "(not flown yet)".to_owned(),
        };
        out = out.replacen(&format!("{{{}}}", p.key), &shown, 1);
    }
    out
}

impl Lesson {
    /// Parses a lesson's TOML; errors name the key path (`step[1].predict.answer`).
    pub fn from_toml(text: &str) -> Result<Self, FormatError> {
        let lesson: Self = crate::formats::text::from_toml(text, "lesson")?;
        lesson.check_form()?;
        Ok(lesson)
    }

    /// The checks that need no flight: ids, section names, choices, placeholders.
    fn check_form(&self) -> Result<(), FormatError> {
        let id_ok = !self.id.is_empty()
            && self.id.len() <= 40
            && self
                .id
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-');
        if !id_ok {
            return Err(FormatError::key(
                "id",
                format!("\"{}\": 1 to 40 letters, digits or '-'", clip(&self.id)),
            ));
        }
        if self.steps.is_empty() {
            return Err(FormatError::key(
                "step",
                "a lesson needs at least one [[step]]",
            ));
        }
        for (i, s) in self.steps.iter().enumerate() {
            let at = |k: &str| format!("step[{i}].{k}");
            for (key, names) in [("open", &s.open), ("lock", &s.lock)] {
                if let Some(bad) = names.iter().find(|n| !SECTION_NAMES.contains(&n.as_str())) {
                    return Err(FormatError::key(
                        at(key),
                        format!(
                            "no section \"{}\" (known: {})",
                            clip(bad),
                            SECTION_NAMES.join(", ")
                        ),
                    ));
                }
            }
            if let Some(p) = &s.predict {
                if p.choices.len() < 2 || p.choices.iter().any(|c| c.trim().is_empty()) {
                    return Err(FormatError::key(
                        at("predict.choices"),
                        "at least two choices, none empty",
                    ));
                }
                if p.answer >= p.choices.len() {
                    return Err(FormatError::key(
                        at("predict.answer"),
                        format!(
                            "{} is not a choice (0 to {})",
                            p.answer,
                            p.choices.len() - 1
                        ),
                    ));
                }
                if s.reveal.is_none() {
                    return Err(FormatError::key(
                        at("reveal"),
                        "a prediction needs a reveal",
                    ));
                }
            }
            let flies = s.action.as_ref().and_then(|a| a.manoeuvre).is_some();
            if let Some(ts) = s.action.as_ref().and_then(|a| a.time_scale) {
                if !(0.05..=4.0).contains(&ts) {
                    return Err(FormatError::key(
                        at("action.time_scale"),
                        format!("{ts} is outside 0.05 to 4"),
                    ));
                }
            }
            if let Some(t) = s.action.as_ref().and_then(|a| a.sequences.as_ref()) {
                if flies {
                    return Err(FormatError::key(
                        at("action.sequences"),
                        "a step flies a manoeuvre or input sequences, not both",
                    ));
                }
                // The app's vehicles have four motors and step 1 ms.
                let list = t.to_sequences(&at("action.sequences"), 4, 0.001)?;
                if list.is_empty() {
                    return Err(FormatError::key(
                        at("action.sequences"),
                        "no sequences listed",
                    ));
                }
            }
            if let Some(m) = s.action.as_ref().and_then(|a| a.manoeuvre) {
                if m == Experiment::Hover {
                    return Err(FormatError::key(
                        at("action.manoeuvre"),
                        "hover has no input to watch: yaw, pitch, roll or disturbance",
                    ));
                }
            }
            for text in [Some(&s.text), s.reveal.as_ref()].into_iter().flatten() {
                let key = if std::ptr::eq(text, &s.text) {
                    "text"
                } else {
                    "reveal"
                };
                let found = placeholders(text).map_err(|e| FormatError::key(at(key), e))?;
                let sequences = s.action.as_ref().is_some_and(|a| a.sequences.is_some());
                if let Some(p) = found
                    .iter()
                    .find(|p| p.quantity.needs_sequences && !sequences)
                {
                    return Err(FormatError::key(
                        at(key),
                        format!(
                            "{{{}}} needs the step to fly input sequences (action.sequences)",
                            p.key
                        ),
                    ));
                }
                if let Some(p) = found.iter().find(|p| p.quantity.needs_manoeuvre && !flies) {
                    return Err(FormatError::key(
                        at(key),
                        format!(
                            "{{{}}} needs the step to fly a manoeuvre (action.manoeuvre)",
                            p.key
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Every check: [`Lesson::from_toml`]'s, and every step's configuration trims.
    pub fn check(&self) -> Result<(), FormatError> {
        self.check_form()?;
        let prop = crate::formats::propeller_csv::apc_9x45mr();
        let env = Environment::default();
        for (i, s) in self.steps.iter().enumerate() {
            if let Some(text) = &s.scenario {
                let at = format!("step[{i}].scenario");
                if s.preset.is_some() {
                    return Err(FormatError::key(
                        at,
                        "a step flies a preset or a scenario, not both",
                    ));
                }
                let sc =
                    step_scenario(text).map_err(|e| FormatError::key(at.clone(), e.to_string()))?;
                crate::physics::presets::paper_layout_arm_m(&sc.vehicle)
                    .map_err(|e| FormatError::key(at.clone(), e.to_string()))?;
                trim(&sc.vehicle, &sc.environment).map_err(|e| {
                    FormatError::key(at.clone(), format!("its vehicle does not trim: {e}"))
                })?;
            }
            for p in s.preset.iter().chain(&s.compare) {
                trim(&p.vehicle(&prop), &env).map_err(|e| {
                    FormatError::key(
                        format!("step[{i}].preset"),
                        format!("{p} does not trim: {e}"),
                    )
                })?;
            }
        }
        Ok(())
    }
}

/// The scenario a step's `scenario` text describes (files cannot be named:
/// a lesson plays in the browser too), checked as a scenario file is.
pub fn step_scenario(text: &str) -> Result<crate::physics::Scenario, FormatError> {
    crate::formats::scenario::ScenarioFile::from_toml(text).and_then(|f| f.to_scenario(None))
}

/// Whether a TOML text is a lesson (it has a `[[step]]` table) rather than a scenario.
pub fn looks_like_lesson(text: &str) -> bool {
    text.lines().any(|l| l.trim() == "[[step]]")
}

/// The shipped lessons, parsed (a shipped one that does not parse is a bug
/// the tests catch; it is left out here with its error).
pub fn shipped() -> Vec<Result<Lesson, FormatError>> {
    SHIPPED
        .iter()
        .map(|(file, text)| Lesson::from_toml(text).map_err(|e| e.in_file(*file)))
        .collect()
}
