//! `window.tiltlab.controls()`: the controls of the last frame, for the
//! browser tests that press every one of them.
//!
//! egui (0.37) builds an AccessKit tree of every widget when asked to
//! (`Context::enable_accesskit`) and hands it back in
//! `PlatformOutput::accesskit_update`, which eframe's web runner ignores. A
//! plugin keeps the last one; `controls()` turns it into a list of controls
//! with their role, label, state and rect. Nothing is built until the first
//! `controls()` call, so a visitor who never calls it pays nothing per frame.
//!
//! Node bounds are in egui points (the tree's root carries the scale to
//! physical pixels); one point is `zoom_factor` CSS pixels of the canvas.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use egui::accesskit::{self, Action, Node, NodeId, Role, Toggled};

#[derive(Default)]
struct Shared {
    /// Set by the first `controls()` call: build the tree from then on.
    wanted: bool,
    /// The last frame's tree and CSS pixels per egui point.
    last: Option<(accesskit::TreeUpdate, f32)>,
    /// Passes that produced a tree.
    trees: u64,
}

/// The plugin that keeps the last AccessKit tree (registered at start-up).
pub struct ControlsPlugin {
    shared: Arc<Mutex<Shared>>,
}

/// The embedding API's side: asks for trees and reads the last one.
#[derive(Clone)]
pub struct Controls {
    shared: Arc<Mutex<Shared>>,
    ctx: Arc<Mutex<Option<egui::Context>>>,
}

impl Controls {
    pub fn new() -> Self {
        Self {
            shared: Default::default(),
            ctx: Default::default(),
        }
    }

    /// Registers the plugin on the app's context (in eframe's app creator).
    pub fn install(&self, ctx: &egui::Context) {
        ctx.add_plugin(ControlsPlugin {
            shared: self.shared.clone(),
        });
        if let Ok(mut c) = self.ctx.lock() {
            *c = Some(ctx.clone());
        }
    }

    /// The controls of the last frame as JSON:
    /// `{"trees": n, "controls": [{id, role, label, path, context, index, rect, ...}]}`,
    /// `controls` empty until the first tree after the first call.
    pub fn json(&self) -> String {
        let ctx = self.ctx.lock().ok().and_then(|c| c.clone());
        let Ok(mut s) = self.shared.lock() else {
            return r#"{"trees":0,"controls":[]}"#.into();
        };
        if !s.wanted {
            s.wanted = true;
            if let Some(ctx) = &ctx {
                ctx.enable_accesskit();
            }
        }
        if let Some(ctx) = &ctx {
            ctx.request_repaint();
        }
        let controls = s
            .last
            .as_ref()
            .map(|(tree, css)| list(tree, *css))
            .unwrap_or_default();
        serde_json::json!({ "trees": s.trees, "controls": controls }).to_string()
    }
}

impl egui::Plugin for ControlsPlugin {
    fn debug_name(&self) -> &'static str {
        "tiltlab-controls"
    }

    fn output_hook(&mut self, ctx: &egui::Context, output: &mut egui::FullOutput) {
        let Ok(mut s) = self.shared.lock() else {
            return;
        };
        if !s.wanted {
            return;
        }
        // eframe's web runner does not read the update; take it.
        if let Some(tree) = output.platform_output.accesskit_update.take() {
            s.last = Some((tree, ctx.zoom_factor()));
            s.trees += 1;
        }
    }
}

/// The walker's name for a role, or None for what is not a control.
fn role_name(node: &Node) -> Option<&'static str> {
    let interactive = node.supports_action(Action::Click) || node.supports_action(Action::Focus);
    Some(match node.role() {
        Role::Button if node.toggled().is_some() => "selectable",
        Role::Button => "button",
        Role::CheckBox => "checkbox",
        Role::RadioButton => "radio",
        Role::Slider => "slider",
        Role::SpinButton => "drag_value",
        Role::TextInput
        | Role::MultilineTextInput
        | Role::SearchInput
        | Role::PasswordInput
        | Role::NumberInput
        | Role::EmailInput
        | Role::UrlInput
        | Role::PhoneNumberInput
        | Role::DateInput
        | Role::TimeInput => "text_field",
        Role::ComboBox => "combo_box",
        Role::DisclosureTriangle => "collapsing_header",
        Role::ListBoxOption | Role::MenuItem | Role::MenuItemRadio | Role::MenuItemCheckBox => {
            "option"
        }
        Role::Link => "link",
        Role::Splitter => "splitter",
        Role::ScrollBar => "scroll_bar",
        Role::ColorWell => "color",
        Role::Tab => "tab",
        // Plain interactive areas without widget info (plots, the 3D view, stick pads).
        Role::Unknown | Role::GenericContainer | Role::Canvas | Role::Image if interactive => {
            "area"
        }
        _ => return None,
    })
}

/// A node's name: its own label, or the text of what labels it.
fn name(nodes: &HashMap<NodeId, &Node>, node: &Node) -> String {
    if let Some(l) = node.label().filter(|l| !l.is_empty()) {
        return l.to_owned();
    }
    let by: Vec<String> = node
        .labelled_by()
        .iter()
        .filter_map(|id| nodes.get(id))
        .filter_map(|n| n.label().or(n.value()).map(str::to_owned))
        .collect();
    by.join(" ")
}

fn list(tree: &accesskit::TreeUpdate, css_per_point: f32) -> Vec<serde_json::Value> {
    let nodes: HashMap<NodeId, &Node> = tree.nodes.iter().map(|(id, n)| (*id, n)).collect();
    let Some(root) = tree.tree.as_ref().map(|t| t.root) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut path: Vec<String> = Vec::new();
    walk(
        &nodes,
        root,
        &mut path,
        None,
        css_per_point as f64,
        &mut out,
        0,
    );
    // A control is known by role, section path and label; where that is not
    // unique (unlabelled controls, or one label used in several rows), also
    // by the label of its row, then by its order.
    let base = |c: &serde_json::Value| {
        format!(
            "{}|{}|{}",
            c["role"].as_str().unwrap_or(""),
            c["path"],
            c["label"].as_str().unwrap_or("")
        )
    };
    let mut count: HashMap<String, usize> = HashMap::new();
    for c in &out {
        *count.entry(base(c)).or_insert(0) += 1;
    }
    let mut seen: HashMap<String, usize> = HashMap::new();
    for c in &mut out {
        let b = base(c);
        if count[&b] < 2 {
            c["context"] = "".into();
        }
        let n = seen.entry(format!("{b}|{}", c["context"])).or_insert(0);
        c["index"] = (*n).into();
        *n += 1;
    }
    out
}

/// Depth first in tree (layout) order. `path` holds the labels of the open
/// collapsing sections around the node; a section's body is the container
/// that follows its header among the header's siblings.
#[allow(clippy::too_many_arguments)]
fn walk(
    nodes: &HashMap<NodeId, &Node>,
    id: NodeId,
    path: &mut Vec<String>,
    context: Option<&str>,
    css: f64,
    out: &mut Vec<serde_json::Value>,
    depth: usize,
) {
    let Some(node) = nodes.get(&id) else { return };
    if depth > 200 {
        return;
    }
    if let Some(role) = role_name(node) {
        let label = name(nodes, node);
        let rect = node
            .bounds()
            .map(|b| [b.x0 * css, b.y0 * css, b.x1 * css, b.y1 * css]);
        out.push(serde_json::json!({
            "id": id.0.to_string(),
            "role": role,
            "label": label,
            "path": path,
            "context": context.unwrap_or(""),
            "index": 0,
            "rect": rect,
            "enabled": !node.is_disabled(),
            "toggled": node.toggled().map(|t| match t {
                Toggled::True => "true",
                Toggled::False => "false",
                Toggled::Mixed => "mixed",
            }),
            "expanded": node.is_expanded(),
            "value": node.value(),
            "numeric": node.numeric_value(),
            "placeholder": node.placeholder(),
        }));
    }
    let mut header: Option<String> = None;
    let mut row_label: Option<String> = None;
    for child in node.children() {
        let Some(c) = nodes.get(child) else { continue };
        let role = c.role();
        if role == Role::DisclosureTriangle {
            // The header itself belongs to the enclosing path.
            walk(nodes, *child, path, None, css, out, depth + 1);
            header = (c.is_expanded() == Some(true)).then(|| name(nodes, c));
            continue;
        }
        if role == Role::Label {
            row_label = c.value().or(c.label()).map(str::to_owned);
            header = None;
            continue;
        }
        let is_control = role_name(c).is_some();
        let body = (!is_control).then(|| header.take()).flatten();
        if let Some(h) = &body {
            path.push(h.clone());
        }
        walk(
            nodes,
            *child,
            path,
            if is_control {
                row_label.as_deref()
            } else {
                None
            },
            css,
            out,
            depth + 1,
        );
        if body.is_some() {
            path.pop();
        }
        if is_control {
            header = None;
        }
    }
}
