//! The run CSV: `t,x,y,z,vx,vy,vz,roll,pitch,yaw,p,q,r`, then per motor
//! `mI_rpm,mI_j,mI_ct,mI_cp,mI_thrust,mI_torque,mI_v_axial`. Shortest
//! round-trip decimals, so every f64 is written exactly.

use crate::physics::StepRecord;

/// The header columns for `n` motors.
pub fn header(n: usize) -> Vec<String> {
    let mut h: Vec<String> = "t,x,y,z,vx,vy,vz,roll,pitch,yaw,p,q,r"
        .split(',')
        .map(String::from)
        .collect();
    for i in 1..=n {
        for c in ["rpm", "j", "ct", "cp", "thrust", "torque", "v_axial"] {
            h.push(format!("m{i}_{c}"));
        }
    }
    h
}

/// `fmt::Write` into a `String` only fails if a `Display` impl does, and f64's does not.
const STRING_WRITE: &str = "formatting an f64 into a String cannot fail";

/// Appends one record as a CSV line.
pub fn write_record(line: &mut String, r: &StepRecord) {
    use std::fmt::Write as _;
    let s = &r.state;
    let e = s.euler_rad();
    let fields = [
        r.t_s,
        s.position_nav_m.x,
        s.position_nav_m.y,
        s.position_nav_m.z,
        s.velocity_nav_m_s.x,
        s.velocity_nav_m_s.y,
        s.velocity_nav_m_s.z,
        e.roll,
        e.pitch,
        e.yaw,
        s.rate_body_rad_s.x,
        s.rate_body_rad_s.y,
        s.rate_body_rad_s.z,
    ];
    for (k, v) in fields.iter().enumerate() {
        if k > 0 {
            line.push(',');
        }
        write!(line, "{v}").expect(STRING_WRITE);
    }
    for m in &r.motors {
        for v in [
            m.rpm,
            m.j,
            m.ct,
            m.cp,
            m.thrust_n,
            m.torque_n_m,
            m.v_axial_m_s,
        ] {
            write!(line, ",{v}").expect(STRING_WRITE);
        }
    }
    line.push('\n');
}
