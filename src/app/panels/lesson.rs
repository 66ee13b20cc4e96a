//! The lesson windows: the list of lessons (the start panel, from the menu
//! bar and the welcome) and the open step: its text, the prediction asked
//! before the action runs, "Run it", and the reveal with the run's numbers.

use egui::RichText;
use egui_commonmark::{CommonMarkCache, CommonMarkViewer};

use crate::app::lessons::{Lessons, Phase};
use crate::app::live::LiveSim;
use crate::app::panels::RED;
use crate::app::sections::Sections;
use crate::app::view::camera::OrbitCamera;
use crate::studies::lessons::fill;

/// The colour of a prediction the model agrees with.
const AGREES: egui::Color32 = egui::Color32::from_rgb(120, 200, 140);

/// What the lesson windows may change.
pub struct LessonCtx<'a> {
    pub live: &'a mut LiveSim,
    pub sections: &'a mut Sections,
    pub camera: &'a mut OrbitCamera,
    pub markdown: &'a mut CommonMarkCache,
    /// Where the windows open first (over the 3D view).
    pub at: egui::Pos2,
}

/// The list of lessons.
pub fn list_window(ctx: &egui::Context, lessons: &mut Lessons, c: &mut LessonCtx<'_>) {
    if !lessons.list_open {
        return;
    }
    let mut open = true;
    let mut start = None;
    egui::Window::new("Lessons")
        .default_pos(c.at)
        .default_width(360.0)
        .collapsible(false)
        .open(&mut open)
        .show(ctx, |ui| {
            ui.label(
                RichText::new(
                    "Guided lessons on rotor tilt: each step sets the vehicle, asks what you \
                     expect, flies it and shows the model's numbers. Drop a lesson .toml to add one.",
                )
                .small(),
            );
            ui.separator();
            for (i, l) in lessons.all.iter().enumerate() {
                ui.label(RichText::new(&l.title).strong());
                ui.label(RichText::new(&l.summary).small());
                ui.horizontal_wrapped(|ui| {
                    let reached = lessons.progress.step.get(&l.id).copied();
                    let done = lessons.progress.finished.contains(&l.id);
                    let label = match reached {
                        _ if done => "Again",
                        Some(s) if s > 0 => "Continue",
                        _ => "Start",
                    };
                    if ui.button(format!("{label}: {}", l.title)).clicked() {
                        start = Some((i, if done { 0 } else { reached.unwrap_or(0) }));
                    }
                    let said = match reached {
                        _ if done => "finished".to_owned(),
                        Some(s) => format!("at step {} of {}", s + 1, l.steps.len()),
                        None => format!("{} steps", l.steps.len()),
                    };
                    ui.label(RichText::new(said).weak());
                });
                ui.add_space(4.0);
            }
        });
    if let Some((i, step)) = start {
        let id = lessons.all[i].id.clone();
        match lessons.go(&id, step, c.live, c.sections) {
            Ok(()) => lessons.list_open = false,
            Err(e) => c.live.notice = Some(e.to_string()),
        }
    }
    if !open {
        lessons.list_open = false;
    }
}

/// The open lesson's step.
pub fn step_window(ctx: &egui::Context, lessons: &mut Lessons, c: &mut LessonCtx<'_>) {
    lessons.after_frame(c.live);
    let Some((lesson, s, step)) = lessons.current() else {
        return;
    };
    let (lesson_id, title, steps) = (lesson.id.clone(), lesson.title.clone(), lesson.steps.len());
    let step = step.clone();
    let answer = lessons.answer();
    let phase = lessons.phase;
    let values = lessons.values.clone();
    let mut open = true;
    let mut go_to = None;
    let mut chosen = None;
    let mut run = false;
    egui::Window::new(format!("Lesson: {title}"))
        .id(egui::Id::unique("lesson-step"))
        .default_pos(c.at)
        .default_width(380.0)
        .collapsible(true)
        .open(&mut open)
        .show(ctx, |ui| {
            ui.label(RichText::new(format!("Step {} of {steps}: {}", s + 1, step.title)).strong());
            egui::ScrollArea::vertical()
                .max_height(ui.ctx().content_rect().height() * 0.45)
                .show(ui, |ui| {
                    let text = fill(&step.text, |p| values.get(&p.key).copied());
                    CommonMarkViewer::new().show(ui, c.markdown, &text);
                    if let Some(p) = &step.predict {
                        ui.separator();
                        ui.label(RichText::new(format!("Predict: {}", p.question)).strong());
                        for (k, choice) in p.choices.iter().enumerate() {
                            let mut text = choice.clone();
                            if phase == Phase::Revealed && k == p.answer {
                                text += "  (the model)";
                            }
                            let picked = answer == Some(k);
                            let r = ui.add_enabled(
                                phase == Phase::Ready,
                                egui::RadioButton::new(picked, text),
                            );
                            if r.clicked() {
                                chosen = Some(k);
                            }
                        }
                    }
                    if phase == Phase::Revealed {
                        ui.separator();
                        if let (Some(p), Some(a)) = (&step.predict, answer) {
                            let (said, colour) = if a == p.answer {
                                ("You predicted what the model gives.".to_owned(), AGREES)
                            } else {
                                (format!("The model gives: {}", p.choices[p.answer]), RED)
                            };
                            ui.label(RichText::new(said).color(colour).strong());
                        }
                        if let Some(r) = &step.reveal {
                            let text = fill(r, |p| values.get(&p.key).copied());
                            CommonMarkViewer::new().show(ui, c.markdown, &text);
                        }
                    }
                });
            ui.separator();
            ui.horizontal_wrapped(|ui| {
                let needs_answer = step.predict.is_some() && answer.is_none();
                let label = if step.action.is_some() {
                    "Run it"
                } else {
                    "Show me"
                };
                let can_run = step.action.is_some() || step.predict.is_some();
                if can_run && phase != Phase::Revealed {
                    let r = ui
                        .add_enabled(
                            !needs_answer && phase == Phase::Ready,
                            egui::Button::new(label),
                        )
                        .on_disabled_hover_text("choose what you expect first");
                    if r.clicked() {
                        run = true;
                    }
                    if phase == Phase::Running {
                        ui.label(RichText::new("flying...").weak());
                    } else if needs_answer {
                        ui.label(RichText::new("choose an answer first").weak());
                    }
                }
                if phase == Phase::Revealed
                    && step.action.is_some()
                    && ui.button("Run it again").clicked()
                {
                    run = true;
                }
            });
            ui.horizontal_wrapped(|ui| {
                if s > 0 && ui.button("Back").clicked() {
                    go_to = Some(s - 1);
                }
                if s + 1 < steps {
                    if ui.button("Next").clicked() {
                        go_to = Some(s + 1);
                    }
                } else if ui.button("Finish").clicked() {
                    go_to = Some(usize::MAX);
                }
                if ui.button("All lessons").clicked() {
                    lessons.list_open = true;
                }
            });
        });
    if let Some(k) = chosen {
        lessons.set_answer(k);
    }
    if run {
        lessons.run(c.live, c.camera);
    }
    match go_to {
        Some(usize::MAX) => {
            lessons.close(c.sections);
            lessons.list_open = true;
        }
        Some(n) => {
            if let Err(e) = lessons.go(&lesson_id, n, c.live, c.sections) {
                c.live.notice = Some(e.to_string());
            }
        }
        None => {}
    }
    if !open {
        lessons.close(c.sections);
    }
}
