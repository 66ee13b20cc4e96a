//! The 3D scene through the app's own render path ([`SceneRenderer`] via
//! `render_offscreen`), on a software adapter. Each preset is drawn from
//! behind the vehicle; the images go to `target/test-images/` for a person
//! to look at. Checks: the thrust arrows are where their projected shafts must
//! be, the V-tail's rear arrows lean toward each other on screen while the
//! normal quad's stand upright, and the frame is not blank.
//!
//! Tolerances: lavapipe rasterises exactly, so a projected point lands on its
//! pixel; a 3 px search radius covers the 6 mm shaft's width at this zoom.

use crate::gpu;

use glam::Vec3;
use tiltlab::app::live::LiveSim;
use tiltlab::app::view::camera::OrbitCamera;
use tiltlab::app::view::scene::SceneOptions;
use tiltlab::physics::presets::Preset;

const W: u32 = 640;
const H: u32 = 480;

fn camera() -> OrbitCamera {
    OrbitCamera {
        target: [0.0, 0.05, 0.0],
        yaw_rad: 0.0,
        pitch_rad: 0.35,
        distance_m: 1.3,
        ..Default::default()
    }
}

fn images_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/test-images")
}

#[test]
fn presets_render_with_thrust_arrows_where_they_project() {
    let (device, queue, adapter) = gpu::device();
    eprintln!("adapter: {adapter}");
    let cam = camera();
    let size = glam::Vec2::new(W as f32, H as f32);
    for preset in Preset::ALL {
        let live = LiveSim::new(preset);
        let mesh = tiltlab::app::build_mesh(&live, &SceneOptions::default());
        assert_eq!(mesh.thrust_arrows.len(), 4);
        let img = gpu::render(
            &device,
            &queue,
            &mesh,
            cam.view_proj(W as f32 / H as f32),
            W,
            H,
        );
        img.save(&images_dir().join(format!("scene-{}.png", preset.key())));

        // Not blank: a good share of the pixels differ from the background.
        let bg = img.px(0, 0);
        let drawn = img
            .rgba
            .chunks(4)
            .filter(|p| {
                (p[0] as i32 - bg[0] as i32).abs() + (p[1] as i32 - bg[1] as i32).abs() > 30
            })
            .count();
        assert!(
            drawn > (W * H / 50) as usize,
            "{preset:?}: only {drawn} drawn pixels"
        );

        let mut screen = Vec::new();
        for (i, (from, to)) in mesh.thrust_arrows.iter().enumerate() {
            // A point 70 % along the shaft (the head starts at 75 %).
            let p = *from + (*to - *from) * 0.7;
            let px = cam.project(p, size).unwrap();
            assert!(
                img.any_near(px.x, px.y, 3, gpu::is_thrust_yellow),
                "{preset:?}: no thrust yellow near M{} shaft at {px:?}",
                i + 1
            );
            // An upright arrow of the same length from the same point, for
            // reference: perspective tilts even vertical lines on screen.
            let upright = *from + Vec3::Y * (*to - *from).length();
            screen.push((
                cam.project(*from, size).unwrap(),
                cam.project(*to, size).unwrap(),
                cam.project(upright, size).unwrap(),
            ));
        }
        // Screen-x lean of each arrow's tip against the upright arrow's tip, px.
        let lean = |i: usize| screen[i].1.x - screen[i].2.x;
        match preset {
            Preset::Normal => {
                for i in 0..4 {
                    assert!(
                        lean(i).abs() < 0.5,
                        "normal M{} leans {} px",
                        i + 1,
                        lean(i)
                    );
                }
            }
            Preset::VTail => {
                // Seen from behind, M2 (rear left) leans right and M4 (rear right) left.
                assert!(
                    lean(1) > 15.0 && lean(3) < -15.0,
                    "rear leans {} and {} px",
                    lean(1),
                    lean(3)
                );
                assert!(lean(0).abs() < 0.5 && lean(2).abs() < 0.5);
                // The rear tips are closer together than the rear hubs.
                let tips = (screen[1].1.x - screen[3].1.x).abs();
                let hubs = (screen[1].0.x - screen[3].0.x).abs();
                assert!(tips < hubs - 30.0, "tips {tips} px apart, hubs {hubs} px");
            }
            Preset::Dihedral => {
                // Every axis leans toward the centre: left motors lean right and vice versa.
                assert!(
                    lean(1) > 5.0 && lean(2) > 5.0,
                    "left motors lean {} {}",
                    lean(1),
                    lean(2)
                );
                assert!(
                    lean(0) < -5.0 && lean(3) < -5.0,
                    "right motors lean {} {}",
                    lean(0),
                    lean(3)
                );
            }
        }
    }
}

#[test]
fn a_bigger_thrust_draws_a_longer_arrow() {
    let mut live = LiveSim::new(Preset::Normal);
    let base: Vec<f32> = tiltlab::app::build_mesh(&live, &SceneOptions::default())
        .thrust_arrows
        .iter()
        .map(|(a, b)| (*b - *a).length())
        .collect();
    live.apply_patch_json(r#"{"rpm": [8000, 5000, 5000, 5000]}"#)
        .unwrap();
    live.advance(0.0);
    live.step_once();
    let mesh = tiltlab::app::build_mesh(&live, &SceneOptions::default());
    let after: Vec<f32> = mesh
        .thrust_arrows
        .iter()
        .map(|(a, b)| (*b - *a).length())
        .collect();
    // F ~ n^2: (8000 / 5000)^2 = 2.56 times the thrust of the others.
    assert!(
        (after[0] / after[1] - 2.56).abs() < 0.05,
        "{after:?} vs {base:?}"
    );
    let up = (mesh.thrust_arrows[1].1 - mesh.thrust_arrows[1].0).normalize();
    assert!(up.dot(Vec3::Y) > 0.999);
}
