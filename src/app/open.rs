//! Opening configurations and keeping the page URL in step: share links
//! (the configuration and its view) and lesson links, scenario and lesson
//! files, dropped files, the saved session.

use super::error::AppError;
use super::tables::{missing_for, missing_in, Waiting};
use super::{config::LiveConfig, platform, share, Session, TiltlabApp};
use crate::physics::Scenario;

impl TiltlabApp {
    /// Applies a share link's fragment; a malformed one is refused with a
    /// notice and the current configuration stays.
    pub fn open_fragment(&mut self, fragment: &str) {
        let refused = |e: AppError| format!("{e}; kept the current configuration");
        match crate::app::lessons::parse_link(fragment) {
            Ok(Some((id, step))) => {
                if let Err(e) = self.lesson_go(&id, step) {
                    self.live.notice = Some(refused(e));
                }
                return;
            }
            Ok(None) => {}
            Err(e) => {
                self.live.notice = Some(refused(e));
                return;
            }
        }
        // Both parts are read before anything is applied.
        let view = match share::ShareView::from_fragment(fragment) {
            Ok(v) => v,
            Err(e) => {
                self.live.notice = Some(refused(e));
                return;
            }
        };
        let config = LiveConfig::from_fragment(fragment);
        if let Ok(Some(c)) = &config {
            let missing = missing_for(c);
            if (self.live.tables).defer(&missing, Waiting::Fragment(fragment.to_owned())) {
                return;
            }
        }
        // The link's sequences are read and checked against the vehicle they
        // will fly on before anything opens (None: the link has none).
        let mut sequences = None;
        if let (Ok(config), Some(v)) = (&config, &view) {
            let motors = match config {
                Some(c) => c
                    .to_vehicle()
                    .map(|v| v.motors.len())
                    .map_err(AppError::from),
                None => Ok(self.live.vehicle().motors.len()),
            };
            let checked = motors
                .and_then(|n| crate::app::live::read_sequences(&v.sequences, "view.sequences", n));
            match checked {
                Ok(list) => sequences = (!list.is_empty()).then_some(list),
                Err(e) => {
                    self.live.notice = Some(format!("share link: {}", refused(e)));
                    return;
                }
            }
        }
        let opened = match config {
            Ok(Some(config)) if config == self.live.config => true,
            Ok(Some(config)) => self.open_config("share link", Ok(config)),
            Ok(None) => true,
            Err(e) => {
                self.live.notice = Some(refused(e));
                false
            }
        };
        if let (true, Some(v)) = (opened, view) {
            self.apply_view(v, sequences);
        }
    }

    /// A share link's view: flight mode, compared presets, camera, open
    /// sections, and its input sequences, read and checked (None: a link
    /// without any keeps the list).
    fn apply_view(
        &mut self,
        v: share::ShareView,
        sequences: Option<Vec<crate::physics::sequences::Sequence>>,
    ) {
        let live = &mut self.live;
        let result = live
            .compare_presets(&v.compare)
            .and_then(|()| live.set_stabilised(v.stabilised))
            .and_then(|()| match sequences {
                Some(list) => live.set_sequences(list),
                None => Ok(()),
            });
        if let Err(e) = result {
            self.live.notice = Some(format!("share link: {e}"));
        }
        if let Some(c) = v.camera {
            self.camera = c;
        }
        self.sections.set_open(&v.open_panels);
    }

    /// What a share link carries beside the configuration, as things are now.
    pub fn share_view(&self) -> share::ShareView {
        share::ShareView {
            stabilised: self.live.stabilised(),
            compare: self.live.ghosts.iter().filter_map(|g| g.preset).collect(),
            camera: Some(self.camera),
            open_panels: self.sections.open_now(),
            sequences: crate::formats::scenario::SequenceTables::from_sequences(
                &self.live.sequences,
            ),
        }
    }

    /// Opens lesson `id` at `step` (1-based), closing the welcome.
    pub fn lesson_go(&mut self, id: &str, step: usize) -> Result<(), AppError> {
        let step = step
            .checked_sub(1)
            .ok_or_else(|| AppError::field("lesson step", "steps are numbered from 1"))?;
        self.lessons
            .go(id, step, &mut self.live, &mut self.sections)?;
        self.help.open = false;
        Ok(())
    }

    /// Opens a dropped or chosen lesson file (TOML with `[[step]]`).
    pub fn open_lesson_text(&mut self, name: &str, text: &str) {
        match crate::studies::lessons::Lesson::from_toml(text).and_then(|l| l.check().map(|()| l)) {
            Ok(lesson) => {
                let id = lesson.id.clone();
                self.lessons.add(lesson);
                if let Err(e) = self.lessons.go(&id, 0, &mut self.live, &mut self.sections) {
                    self.live.notice = Some(format!("{name}: {e}"));
                }
            }
            Err(e) => self.live.notice = Some(format!("{name}: {e}")),
        }
    }

    /// Opens a dropped or chosen scenario file.
    pub fn open_scenario_text(&mut self, name: &str, text: &str) {
        let waiting = Waiting::Scenario {
            name: name.to_owned(),
            text: text.to_owned(),
        };
        if self.live.tables.defer(&missing_in(text), waiting) {
            return;
        }
        let scenario = crate::formats::scenario::ScenarioFile::from_toml(text)
            .and_then(|f| f.to_scenario(None))
            .map_err(AppError::from);
        self.open_scenario(name, scenario);
    }

    /// Opens a scenario (from a file, a paste or a PX4 import) as the configuration.
    /// Its input sequences, when it has any, replace the list.
    pub fn open_scenario(&mut self, source: &str, scenario: Result<Scenario, AppError>) {
        let sequences = scenario
            .as_ref()
            .map(|sc| sc.run.sequences.clone())
            .unwrap_or_default();
        let config = scenario.and_then(|sc| LiveConfig::from_scenario(&sc));
        if self.open_config(source, config) && !sequences.is_empty() {
            if let Err(e) = self.live.set_sequences(sequences) {
                self.live.notice = Some(format!("{source}: {e}; kept the list of sequences"));
            }
        }
    }

    /// The one way a configuration is replaced (share link, scenario file,
    /// PX4 import, saved session): checked as a whole, then flown from rest
    /// with the time scale, the controller gains and the compared
    /// configurations kept; refused with a notice naming `source`, keeping
    /// the current one.
    /// True when it was opened.
    pub fn open_config(&mut self, source: &str, config: Result<LiveConfig, AppError>) -> bool {
        match config.and_then(|c| self.live.open(c)) {
            Ok(()) => true,
            Err(e) => {
                self.live.notice = Some(format!("{source}: {e}; kept the current configuration"));
                false
            }
        }
    }

    pub(super) fn restore(&mut self, s: Session) {
        // Kept as JSON only where it must wait for a table (not at every start).
        let missing = missing_for(&s.config);
        if !missing.is_empty() {
            if let Ok(json) = serde_json::to_string(&s) {
                if self.live.tables.defer(&missing, Waiting::Session(json)) {
                    return;
                }
            }
        }
        self.welcome_seen = s.welcome_seen;
        self.lessons.progress = s.lessons;
        self.help.open = !s.welcome_seen;
        if let Some(z) = s.ui_scale.filter(|z| z.is_finite()) {
            self.ctx.set_zoom_factor(z.clamp(0.5, 3.0));
        }
        if let Err(e) = self.live.set_gains(s.gains) {
            self.live.notice = Some(format!(
                "saved controller gains refused ({e}); defaults used"
            ));
        }
        match self.live.open(s.config) {
            Ok(()) => {
                self.camera = s.camera;
                self.scene = s.scene;
                let motors = self.live.vehicle().motors.len();
                let listed = crate::app::live::read_sequences(&s.sequences, "sequences", motors)
                    .and_then(|list| self.live.set_sequences(list));
                if let Err(e) = listed {
                    self.live.notice =
                        Some(format!("the saved input sequences were refused ({e})"));
                }
            }
            Err(e) => {
                self.live.notice = Some(format!(
                    "the saved session was refused ({e}); started fresh"
                ))
            }
        }
    }

    /// What is saved: the session now (or the saved one as it was, while
    /// it waits for its propeller tables).
    pub(super) fn session(&self) -> Session {
        if let Some(s) = (self.live.tables.waiting_session())
            .and_then(|json| serde_json::from_str::<Session>(json).ok())
        {
            return s;
        }
        Session {
            config: self.live.config.clone(),
            camera: self.camera,
            scene: self.scene,
            gains: self.live.gains.clone(),
            ui_scale: Some(self.ctx.zoom_factor()),
            welcome_seen: self.welcome_seen,
            lessons: self.lessons.progress.clone(),
            sequences: crate::formats::scenario::SequenceTables::from_sequences(
                &self.live.sequences,
            ),
        }
    }

    /// Saves the session, and notes what was saved.
    pub(super) fn save_session(&mut self, storage: &mut dyn eframe::Storage) {
        let session = self.session();
        let json = serde_json::to_string(&session).ok();
        self.store_session(storage, &session, json);
    }

    /// Writes `session` (whose JSON is `json`) to storage and notes it as saved.
    fn store_session(
        &mut self,
        storage: &mut dyn eframe::Storage,
        session: &Session,
        json: Option<String>,
    ) {
        eframe::set_value(storage, super::STORAGE_KEY, session);
        self.saved_session = json;
    }

    /// Saves the session now if it differs from the one last saved, and
    /// writes it through (a file natively; the browser's storage is written
    /// at once). Called in a frame that wrote a new share link and in every
    /// frame while paused: eframe's own save comes every 2 s, so an edit
    /// (a configuration, gains, input sequences, the camera, a lesson's
    /// progress) would be up to 2 s unsaved, lost to a crash, and missed by
    /// a second tab opened meanwhile. While running, the session can change
    /// every frame (a camera following the vehicle), and the 2 s save is kept.
    pub(super) fn save_if_changed(&mut self, frame: &mut eframe::Frame) {
        let Some(storage) = frame.storage_mut() else {
            return;
        };
        let session = self.session();
        let json = serde_json::to_string(&session).ok();
        if json.is_some() && json != self.saved_session {
            self.store_session(storage, &session, json);
            storage.flush();
        }
    }

    /// Carries out what waited for propeller tables once they have arrived
    /// (a table that could not be fetched is said, naming its file).
    pub(super) fn poll_tables(&mut self) {
        let (ready, errors) = self.live.tables.poll();
        for w in ready {
            match w {
                Waiting::Edit(c) => crate::app::panels::geometry::edit(&mut self.live, c, true),
                Waiting::Open(c) => {
                    self.open_config("the configuration", Ok(c));
                }
                Waiting::Patch(json) => {
                    if let Err(e) = self.live.apply_patch_json(&json) {
                        self.live.notice = Some(format!("setConfig: {e}"));
                    }
                }
                Waiting::Fragment(f) => self.open_fragment(&f),
                Waiting::Scenario { name, text } => self.open_scenario_text(&name, &text),
                Waiting::Session(json) => match serde_json::from_str::<Session>(&json) {
                    Ok(s) => self.restore(s),
                    Err(e) => self.live.notice = Some(format!("the saved session: {e}")),
                },
            }
        }
        if !errors.is_empty() {
            self.live.notice = Some(format!(
                "propeller table not fetched: {}; kept the current configuration",
                errors.join("; ")
            ));
        }
    }

    /// A link that restores the current configuration, flight mode,
    /// compared presets, camera and open sections.
    pub fn share_link(&self) -> String {
        platform::page_link(&self.share_view().fragment(&self.live.config))
    }

    /// Keeps the page URL and the configuration in step: a fragment the app
    /// did not write (a share link opened at start-up or pasted into the
    /// address bar) is opened, or refused with a notice; then the URL is set
    /// to the current configuration. Natively there is no URL: nothing to do.
    ///
    /// Returns whether it wrote a new fragment (the configuration, or the
    /// lesson step, changed since the last frame).
    pub(super) fn update_fragment(&mut self) -> bool {
        let Some(hash) = platform::read_fragment() else {
            return false;
        };
        if !hash.is_empty() && self.seen_hash.as_deref() != Some(hash.as_str()) {
            self.open_fragment(&hash);
            // Whatever came of it, the URL shows the configuration now in use.
            self.shared_fragment = None;
        }
        // In a lesson the URL is the lesson's link (a reload or a copied
        // address opens the same step); else the configuration's.
        let fragment = match self.lessons.current() {
            Some((l, s, _)) => format!("lesson={}&step={}", l.id, s + 1),
            None => self.live.config.to_fragment(),
        };
        let changed = self.shared_fragment.as_deref() != Some(fragment.as_str());
        if changed {
            if let Err(e) = platform::write_fragment(&fragment) {
                self.live.notice = Some(e.to_string());
            }
            self.shared_fragment = Some(fragment);
        }
        // As the browser holds it (it may re-encode what was written).
        self.seen_hash = platform::read_fragment();
        changed
    }

    /// Reads files dropped on the window (asynchronously on the web) and
    /// opens them: a `.csv` as a flight log or bench table, a TOML with
    /// `[[step]]` as a lesson, else as a scenario.
    pub(super) fn take_dropped_files(&mut self, ctx: &egui::Context) {
        for f in ctx.input(|i| i.raw.dropped_files.clone()) {
            let name = f
                .path()
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "dropped file".into());
            platform::read_dropped(f, name, &self.dropped, ctx);
        }
        let ready: Vec<_> = self
            .dropped
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default();
        for (name, bytes) in ready {
            match bytes.and_then(|b| {
                String::from_utf8(b).map_err(|_| AppError::Platform("not UTF-8 text".into()))
            }) {
                Ok(text) if name.to_ascii_lowercase().ends_with(".csv") => {
                    if let Err(e) = self.validation.open_csv(&name, &text) {
                        self.live.notice = Some(e.to_string());
                    }
                }
                Ok(text) if crate::studies::lessons::looks_like_lesson(&text) => {
                    self.open_lesson_text(&name, &text)
                }
                Ok(text) => self.open_scenario_text(&name, &text),
                Err(e) => self.live.notice = Some(format!("{name}: {e}")),
            }
        }
    }
}
