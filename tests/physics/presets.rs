//! The presets' thrust directions are those of MODEL.md. Each expected
//! vector is worked out by hand from `d = normalize(tan beta_y, tan beta_x, -1)`.

use tiltlab::physics::presets::Preset;
use tiltlab::physics::Spin;

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12)
}

#[test]
fn normal_axes_point_up() {
    for m in Preset::Normal
        .vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr())
        .motors
    {
        assert!(close(m.thrust_dir_body().to_array(), [0.0, 0.0, -1.0]));
    }
}

#[test]
fn dihedral_axes_lean_fourteen_degrees_toward_the_centre_about_both_axes() {
    let t = 14f64.to_radians().tan();
    let n = (1.0 + 2.0 * t * t).sqrt();
    let v = Preset::Dihedral.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    for m in &v.motors {
        let (x, y) = (m.position_body_m.x, m.position_body_m.y);
        // Toward the centre: the horizontal part opposes the arm.
        let want = [-x.signum() * t / n, -y.signum() * t / n, -1.0 / n];
        assert!(
            close(m.thrust_dir_body().to_array(), want),
            "{:?} vs {want:?}",
            m.thrust_dir_body()
        );
        assert_eq!(m.tilt_deg(), [-y.signum() * 14.0, -x.signum() * 14.0]);
    }
}

#[test]
fn vtail_rear_axes_lean_thirty_degrees_toward_each_other() {
    let v = Preset::VTail.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    assert!(close(
        v.motors[0].thrust_dir_body().to_array(),
        [0.0, 0.0, -1.0]
    ));
    assert!(close(
        v.motors[2].thrust_dir_body().to_array(),
        [0.0, 0.0, -1.0]
    ));
    // M2 rear-left leans right (+y), M4 rear-right leans left (-y).
    assert!(close(
        v.motors[1].thrust_dir_body().to_array(),
        [0.0, s, -c]
    ));
    assert!(close(
        v.motors[3].thrust_dir_body().to_array(),
        [0.0, -s, -c]
    ));
}

#[test]
fn table_one_layout_and_spins() {
    let v = Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    let pos: Vec<[f64; 3]> = v
        .motors
        .iter()
        .map(|m| m.position_body_m.to_array())
        .collect();
    assert_eq!(
        pos,
        vec![
            [0.2, 0.2, 0.0],
            [-0.2, -0.2, 0.0],
            [0.2, -0.2, 0.0],
            [-0.2, 0.2, 0.0]
        ]
    );
    let spins: Vec<Spin> = v.motors.iter().map(|m| m.spin).collect();
    assert_eq!(spins, vec![Spin::Cw, Spin::Cw, Spin::Ccw, Spin::Ccw]);
    assert_eq!(v.mass_kg, 1.2);
    assert_eq!(v.inertia_kg_m2.to_array(), [0.0125, 0.0125, 0.0215]);
    assert_eq!(v.rotor_inertia_kg_m2, 4e-5);
    assert_eq!(v.motors[0].propeller.diameter_m, 0.2286);
}
